// SPDX-License-Identifier: MIT
#include "estimator/report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "dem/error.hpp"

namespace estimator {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string unit_product(const std::string& a, const std::string& b) {
  if (a == "-") return b;
  if (b == "-") return a;
  return a + "*" + b;
}

// Columns k and j of a Jacobian equal (or opposite) to rounding: their parameters enter as a product
// (or ratio) only.
int column_relation(const Eigen::MatrixXd& jac, std::size_t k, std::size_t j) {
  const auto a = jac.col(static_cast<Eigen::Index>(k));
  const auto b = jac.col(static_cast<Eigen::Index>(j));
  const double scale = std::max(a.norm(), b.norm());
  if (!(scale > 0.0)) return 0;
  if ((a - b).norm() <= 1e-9 * scale) return +1;
  if ((a + b).norm() <= 1e-9 * scale) return -1;
  return 0;
}

}  // namespace

std::vector<std::string> names_of(const BoundModel& model, const std::vector<std::size_t>& group) {
  std::vector<std::string> names;
  for (const std::size_t j : group) names.push_back(model.parameters.at(j).name);
  return names;
}

EstimatorReport run_estimator(const Dataset& data, const EstimatorOptions& options) {
  DEM_ASSERT(data.size() > 0, "load_dataset rejects empty data sets");
  const auto t0 = std::chrono::steady_clock::now();
  EstimatorReport rep;
  rep.source = data.source.string();
  rep.rows = data.size();
  rep.residual = options.residual;
  rep.model = bind_base_model(data);
  const BoundModel& model = rep.model;
  const std::size_t n = model.parameter_count();

  const auto paper = rep.paper_params.to_array();
  rep.paper = evaluate(model, data, paper);

  const auto start_array = options.start.to_array();
  const std::vector<double> start(start_array.begin(), start_array.end());
  const Linearisation at_start = linearise(model, data, start, options.residual);
  rep.at_start = analyse_identifiability(at_start.jacobian);
  const std::vector<bool> fixed = choose_fixed(at_start.jacobian, options.fix_preference);
  for (std::size_t j = 0; j < n; ++j)
    if (fixed[j]) rep.fixed_names.push_back(model.parameters[j].name);

  FitOptions free_options;
  free_options.residual = options.residual;
  free_options.start = start;
  rep.paper_style_fit = fit(model, data, free_options);
  rep.paper_style = evaluate(model, data, rep.paper_style_fit.params);

  FitOptions fixed_options = free_options;
  fixed_options.fixed = fixed;
  rep.fit = fit(model, data, fixed_options);
  rep.own = evaluate(model, data, rep.fit.params);

  const Linearisation at_opt = linearise(model, data, rep.fit.params, options.residual);
  rep.at_optimum = analyse_identifiability(at_opt.jacobian);
  std::vector<bool> keep(n);
  for (std::size_t j = 0; j < n; ++j) keep[j] = !fixed[j];
  rep.free_at_optimum = analyse_identifiability(select_columns(at_opt.jacobian, keep));
  rep.uncertainty = uncertainty(model, data, rep.fit);

  // Identifiable quantities: each free parameter; one that shares a null direction with a fixed
  // parameter through equal (opposite) Jacobian columns stands for their product (ratio).
  for (std::size_t j = 0; j < n; ++j) {
    if (fixed[j]) continue;
    IdentifiableQuantity q;
    q.name = model.parameters[j].name;
    q.unit = model.parameters[j].unit;
    q.value = rep.fit.params[j];
    q.std_error = rep.uncertainty.std_error[j];
    for (const auto& group : rep.at_start.unidentifiable) {
      if (std::find(group.begin(), group.end(), j) == group.end()) continue;
      for (const std::size_t k : group) {
        if (!fixed[k] || group.size() != 2) continue;
        const int rel = model.parameters[j].scale == Scale::Log && model.parameters[k].scale == Scale::Log
                            ? column_relation(at_start.jacobian, k, j)
                            : 0;
        if (rel == +1) {
          const auto [a, b] = std::minmax(j, k);
          q.name = model.parameters[a].name + "*" + model.parameters[b].name;
          q.unit = unit_product(model.parameters[a].unit, model.parameters[b].unit);
          q.value = rep.fit.params[j] * rep.fit.params[k];
          q.std_error = q.value * rep.uncertainty.theta_std_error[j];
        } else if (rel == -1) {
          q.name = model.parameters[j].name + "/" + model.parameters[k].name;
          q.unit = model.parameters[j].unit + " per " + model.parameters[k].unit;
          q.value = rep.fit.params[j] / rep.fit.params[k];
          q.std_error = q.value * rep.uncertainty.theta_std_error[j];
        }
      }
    }
    q.rel_std_error = q.value != 0.0 ? q.std_error / std::abs(q.value) : kNaN;
    rep.identifiable.push_back(std::move(q));
  }

  rep.leverage = leverage(model, data, rep.fit);
  rep.loo = leave_one_out(model, data, rep.fit);
  rep.starts_free = multi_start(model, data, free_options, options.multi_start);
  rep.starts_fixed = multi_start(model, data, fixed_options, options.multi_start);
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const auto& f : rep.starts_free.fits) {
    if (!f.solver.usable || f.sse > rep.starts_free.best_sse * (1.0 + 1e-6) + 1e-12) continue;
    const double product = f.params[kFRatio] * f.params[kCDensity];
    lo = std::min(lo, product);
    hi = std::max(hi, product);
  }
  rep.free_product_spread = hi > 0.0 ? hi / lo : kNaN;
  rep.multi_start_spread = options.multi_start.log_spread;
  rep.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace estimator
