// SPDX-License-Identifier: MIT
#include "estimator/fit.hpp"

#include <cmath>

#include "dem/error.hpp"
#include "dem/units.hpp"
#include "residual.hpp"

namespace estimator {

std::optional<ResidualKind> parse_residual_kind(std::string_view s) {
  if (s == "absolute") return ResidualKind::Absolute;
  if (s == "relative") return ResidualKind::Relative;
  return std::nullopt;
}

std::string_view to_string(ResidualKind kind) {
  return kind == ResidualKind::Absolute ? "absolute" : "relative";
}

FitResult fit(const BoundModel& model, const Dataset& data, const FitOptions& options) {
  const std::size_t n = model.parameter_count();
  DEM_ASSERT(model.rows.size() == data.size(), "the model is bound to this data set");
  DEM_ASSERT(options.start.empty() || options.start.size() == n, "one start value per parameter");
  DEM_ASSERT(options.fixed.empty() || options.fixed.size() == n, "one fixed flag per parameter");

  FitResult result;
  result.residual = options.residual;
  result.rows = internal::all_rows_if_empty(options.rows, data.size());
  result.fixed = options.fixed.empty() ? std::vector<bool>(n, false) : options.fixed;
  const std::vector<double> start = options.start.empty() ? model.initial() : options.start;
  for (const std::size_t r : result.rows) DEM_ASSERT(r < data.size(), "fitted rows exist");
  for (std::size_t j = 0; j < n; ++j)
    DEM_ASSERT(model.parameters[j].scale == Scale::Linear || start[j] > 0.0, "Log parameters start > 0");

  auto built = internal::build_problem(model, data, start, result.fixed, result.rows, options.residual);

  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-18;
  solver_options.gradient_tolerance = 1e-11;
  solver_options.parameter_tolerance = 1e-14;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;

  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, built.problem.get(), &summary);

  result.params = internal::from_theta(model, built.theta);
  for (std::size_t j = 0; j < n; ++j)
    if (result.fixed[j]) result.params[j] = start[j];  // exactly, not exp(log(x))
  result.solver.usable = summary.IsSolutionUsable();
  result.solver.termination = ceres::TerminationTypeToString(summary.termination_type);
  result.solver.message = summary.message;
  result.solver.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  result.solver.initial_sse = 2.0 * summary.initial_cost;
  result.solver.final_sse = 2.0 * summary.final_cost;

  const Evaluation e = evaluate(model, data, result.params);
  result.sse = 0.0;
  for (const std::size_t r : result.rows) {
    const double res = options.residual == ResidualKind::Absolute
                           ? (e.rows[r].predicted_pa - e.rows[r].measured_pa) / dem::units::kMPa
                           : std::log(e.rows[r].predicted_pa / e.rows[r].measured_pa);
    result.sse += res * res;
  }
  return result;
}

Evaluation evaluate(const BoundModel& model, const Dataset& data, std::span<const double> params) {
  DEM_ASSERT(model.rows.size() == data.size(), "the model is bound to this data set");
  Evaluation e;
  double sum_abs = 0.0;
  for (std::size_t r = 0; r < data.size(); ++r) {
    RowPrediction p;
    p.name = data.rows[r].name;
    p.measured_pa = data.rows[r].pb_strength_pa;
    p.predicted_pa = predict_pa(model, params, model.rows[r]);
    p.rel_error = (p.predicted_pa - p.measured_pa) / p.measured_pa;
    const double d_mpa = (p.predicted_pa - p.measured_pa) / dem::units::kMPa;
    const double d_log = std::log(p.predicted_pa / p.measured_pa);
    e.sse_absolute_mpa2 += d_mpa * d_mpa;
    e.sse_relative += d_log * d_log;
    sum_abs += std::abs(p.rel_error);
    if (std::abs(p.rel_error) > e.max_abs_rel_error) {
      e.max_abs_rel_error = std::abs(p.rel_error);
      e.max_row = r;
    }
    e.rows.push_back(std::move(p));
  }
  e.mean_abs_rel_error = data.size() > 0 ? sum_abs / static_cast<double>(data.size()) : 0.0;
  return e;
}

}  // namespace estimator
