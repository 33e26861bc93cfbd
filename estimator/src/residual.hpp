// SPDX-License-Identifier: MIT
#pragma once
/// Internal: the Ceres residual functor shared by fit.cpp and diagnostics.cpp.
#include <cmath>
#include <memory>
#include <span>
#include <vector>

#include <ceres/ceres.h>

#include "dem/units.hpp"
#include "estimator/dataset.hpp"
#include "estimator/fit.hpp"
#include "estimator/model.hpp"

namespace estimator::internal {

/// Maximum parameters per residual handled in one autodiff pass (stride of the dynamic functor).
inline constexpr int kStride = 8;

/// Residual of one row for solver coordinates theta (one size-1 parameter block per parameter):
/// p_j = exp(theta_j) for Log parameters, theta_j for Linear ones; then ResidualKind's residual.
struct RowResidual {
  const BoundModel* model = nullptr;
  std::size_t row = 0;
  double measured_pa = 0.0;
  ResidualKind kind = ResidualKind::Absolute;

  template <class T>
  bool operator()(T const* const* theta, T* residual) const {
    using std::exp;
    using std::log;
    const std::size_t n = model->parameter_count();
    std::vector<T> p(n);
    for (std::size_t j = 0; j < n; ++j)
      p[j] = model->parameters[j].scale == Scale::Log ? exp(theta[j][0]) : theta[j][0];
    const T predicted = model->predict(p.data(), model->rows[row]);
    if (kind == ResidualKind::Absolute) {
      residual[0] = (predicted - T(measured_pa)) / T(dem::units::kMPa);
    } else {
      residual[0] = log(predicted / T(measured_pa));
    }
    return true;
  }
};

/// A cost function for one row (caller owns it unless handed to a ceres::Problem).
inline std::unique_ptr<ceres::CostFunction> make_row_cost(const BoundModel& model, std::size_t row, double measured_pa,
                                                          ResidualKind kind) {
  auto* functor = new RowResidual{&model, row, measured_pa, kind};
  auto cost = std::make_unique<ceres::DynamicAutoDiffCostFunction<RowResidual, kStride>>(functor);
  for (std::size_t j = 0; j < model.parameter_count(); ++j) cost->AddParameterBlock(1);
  cost->SetNumResiduals(1);
  return cost;
}

/// Solver coordinates of natural parameters.
inline std::vector<double> to_theta(const BoundModel& model, const std::vector<double>& params) {
  std::vector<double> theta(params.size());
  for (std::size_t j = 0; j < params.size(); ++j)
    theta[j] = model.parameters[j].scale == Scale::Log ? std::log(params[j]) : params[j];
  return theta;
}

inline std::vector<double> from_theta(const BoundModel& model, const std::vector<double>& theta) {
  std::vector<double> params(theta.size());
  for (std::size_t j = 0; j < theta.size(); ++j)
    params[j] = model.parameters[j].scale == Scale::Log ? std::exp(theta[j]) : theta[j];
  return params;
}

/// Rows of a fit: `rows` or, when empty, all of them.
inline std::vector<std::size_t> all_rows_if_empty(std::span<const std::size_t> rows, std::size_t n) {
  if (!rows.empty()) return {rows.begin(), rows.end()};
  std::vector<std::size_t> all(n);
  for (std::size_t r = 0; r < n; ++r) all[r] = r;
  return all;
}

/// A Ceres problem over `rows` with theta as parameter blocks; fixed ones are set constant.
struct BuiltProblem {
  std::vector<double> theta;
  std::unique_ptr<ceres::Problem> problem;
};

inline BuiltProblem build_problem(const BoundModel& model, const Dataset& data, const std::vector<double>& params,
                                  const std::vector<bool>& fixed, const std::vector<std::size_t>& rows,
                                  ResidualKind kind) {
  BuiltProblem b;
  b.theta = to_theta(model, params);
  b.problem = std::make_unique<ceres::Problem>();
  std::vector<double*> blocks;
  for (auto& t : b.theta) blocks.push_back(&t);
  for (const std::size_t r : rows)
    b.problem->AddResidualBlock(make_row_cost(model, r, data.rows[r].pb_strength_pa, kind).release(), nullptr, blocks);
  for (std::size_t j = 0; j < b.theta.size(); ++j)
    if (!fixed.empty() && fixed[j]) b.problem->SetParameterBlockConstant(&b.theta[j]);
  return b;
}

}  // namespace estimator::internal
