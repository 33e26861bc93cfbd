// SPDX-License-Identifier: MIT
#include "estimator/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/SVD>

#include "dem/error.hpp"
#include "dem/units.hpp"
#include "residual.hpp"

namespace estimator {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::MatrixXd normalise_columns(const Eigen::MatrixXd& j) {
  Eigen::MatrixXd out = j;
  for (Eigen::Index c = 0; c < out.cols(); ++c) {
    const double norm = out.col(c).norm();
    if (norm > 0.0) out.col(c) /= norm;
  }
  return out;
}

// Rank of the column-normalised matrix: singular values above kRankTolerance * s_max.
std::size_t column_rank(const Eigen::MatrixXd& j) {
  if (j.cols() == 0 || j.rows() == 0) return 0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(normalise_columns(j));
  const auto& s = svd.singularValues();
  if (s.size() == 0 || s(0) <= 0.0) return 0;
  std::size_t rank = 0;
  for (Eigen::Index k = 0; k < s.size(); ++k)
    if (s(k) > kRankTolerance * s(0)) ++rank;
  return rank;
}

// Reduced row echelon form of a small matrix (rows = null vectors): gives a null-space basis whose
// vectors have small supports, so independent dependencies land in separate groups.
Eigen::MatrixXd rref(Eigen::MatrixXd a) {
  Eigen::Index lead = 0;
  for (Eigen::Index r = 0; r < a.rows() && lead < a.cols(); ++r, ++lead) {
    Eigen::Index pivot = r;
    while (true) {
      Eigen::Index best = r;
      for (Eigen::Index i = r; i < a.rows(); ++i)
        if (std::abs(a(i, lead)) > std::abs(a(best, lead))) best = i;
      if (std::abs(a(best, lead)) > 1e-9) {
        pivot = best;
        break;
      }
      if (++lead == a.cols()) return a;
    }
    a.row(pivot).swap(a.row(r));
    a.row(r) /= a(r, lead);
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      if (i != r) a.row(i) -= a(i, lead) * a.row(r);
  }
  return a;
}

std::vector<std::size_t> fitted_free(const std::vector<bool>& fixed) {
  std::vector<std::size_t> free;
  for (std::size_t j = 0; j < fixed.size(); ++j)
    if (!fixed[j]) free.push_back(j);
  return free;
}

}  // namespace

Linearisation linearise(const BoundModel& model, const Dataset& data, std::span<const double> params,
                        ResidualKind kind, std::span<const std::size_t> rows) {
  const std::size_t n = model.parameter_count();
  DEM_ASSERT(params.size() == n, "one value per model parameter");
  const auto fitted = internal::all_rows_if_empty(rows, data.size());
  const auto theta = internal::to_theta(model, {params.begin(), params.end()});
  std::vector<const double*> blocks;
  for (const double& t : theta) blocks.push_back(&t);
  Linearisation lin;
  lin.residuals.resize(static_cast<Eigen::Index>(fitted.size()));
  lin.jacobian.resize(static_cast<Eigen::Index>(fitted.size()), static_cast<Eigen::Index>(n));
  std::vector<double> jac(n);
  std::vector<double*> jac_blocks;
  for (double& v : jac) jac_blocks.push_back(&v);
  for (std::size_t i = 0; i < fitted.size(); ++i) {
    const auto cost = internal::make_row_cost(model, fitted[i], data.rows[fitted[i]].pb_strength_pa, kind);
    double residual = 0.0;
    const bool ok = cost->Evaluate(blocks.data(), &residual, jac_blocks.data());
    DEM_ASSERT(ok, "the residual functor never fails");
    const auto row = static_cast<Eigen::Index>(i);
    lin.residuals(row) = residual;
    for (std::size_t j = 0; j < n; ++j) lin.jacobian(row, static_cast<Eigen::Index>(j)) = jac[j];
  }
  return lin;
}

Eigen::MatrixXd select_columns(const Eigen::MatrixXd& jacobian, const std::vector<bool>& keep) {
  DEM_ASSERT(static_cast<Eigen::Index>(keep.size()) == jacobian.cols(), "one flag per column");
  const auto count = static_cast<Eigen::Index>(std::count(keep.begin(), keep.end(), true));
  Eigen::MatrixXd out(jacobian.rows(), count);
  Eigen::Index c = 0;
  for (std::size_t j = 0; j < keep.size(); ++j)
    if (keep[j]) out.col(c++) = jacobian.col(static_cast<Eigen::Index>(j));
  return out;
}

Identifiability analyse_identifiability(const Eigen::MatrixXd& jacobian) {
  Identifiability id;
  const auto n = jacobian.cols();
  id.parameters = static_cast<std::size_t>(n);
  if (n == 0) return id;
  if (jacobian.rows() == 0) {  // no data: nothing is determined, each parameter on its own
    id.singular_values.assign(static_cast<std::size_t>(n), 0.0);
    id.condition_number = kNaN;
    id.null_space = Eigen::MatrixXd::Identity(n, n);
    for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) id.unidentifiable.push_back({j});
    return id;
  }
  const Eigen::MatrixXd jn = normalise_columns(jacobian);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jn, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  id.singular_values.assign(s.data(), s.data() + s.size());
  id.singular_values.resize(static_cast<std::size_t>(n), 0.0);  // fewer rows than columns: zeros
  const double s_max = id.singular_values.front();
  for (const double v : id.singular_values)
    if (s_max > 0.0 && v > kRankTolerance * s_max) ++id.rank;
  id.condition_number = id.rank > 0 ? s_max / id.singular_values[id.rank - 1] : kNaN;

  const auto nullity = n - static_cast<Eigen::Index>(id.rank);
  id.null_space = svd.matrixV().rightCols(nullity);
  if (nullity == 0) return id;

  const Eigen::MatrixXd basis = rref(id.null_space.transpose());
  // Union of overlapping supports.
  std::vector<std::size_t> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  std::vector<bool> in_null(static_cast<std::size_t>(n), false);
  for (Eigen::Index r = 0; r < basis.rows(); ++r) {
    std::optional<std::size_t> first;
    for (Eigen::Index c = 0; c < n; ++c) {
      if (std::abs(basis(r, c)) <= 1e-6) continue;
      const auto j = static_cast<std::size_t>(c);
      in_null[j] = true;
      if (first) parent[find(j)] = find(*first);
      else first = j;
    }
  }
  for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
    if (!in_null[j]) continue;
    const std::size_t root = find(j);
    auto it = std::find_if(id.unidentifiable.begin(), id.unidentifiable.end(),
                           [&](const auto& g) { return find(g.front()) == root; });
    if (it == id.unidentifiable.end()) id.unidentifiable.push_back({j});
    else it->push_back(j);
  }
  return id;
}

std::vector<bool> choose_fixed(const Eigen::MatrixXd& jacobian, std::span<const std::size_t> preference,
                               std::vector<bool> already_fixed) {
  const auto n = static_cast<std::size_t>(jacobian.cols());
  // A non-finite Jacobian has no rank: say so instead of failing the assertion below (values at the
  // edge of the validated ranges can still overflow a model term).
  if (!jacobian.allFinite())
    throw dem::RunError("estimator: the model's Jacobian is not finite at the start values (extreme values in the "
                        "data overflow a model term; check the density, fc and pb_strength columns)");
  std::vector<bool> fixed = already_fixed.empty() ? std::vector<bool>(n, false) : std::move(already_fixed);
  DEM_ASSERT(fixed.size() == n, "one flag per column");
  std::vector<std::size_t> order(preference.begin(), preference.end());
  for (std::size_t j = 0; j < n; ++j)
    if (std::find(order.begin(), order.end(), j) == order.end()) order.push_back(j);
  auto free_mask = [&] {
    std::vector<bool> keep(n);
    for (std::size_t j = 0; j < n; ++j) keep[j] = !fixed[j];
    return keep;
  };
  while (true) {
    const auto keep = free_mask();
    const auto free_count = static_cast<std::size_t>(std::count(keep.begin(), keep.end(), true));
    const std::size_t rank = column_rank(select_columns(jacobian, keep));
    if (rank == free_count) return fixed;
    bool dropped = false;
    for (const std::size_t j : order) {
      if (fixed[j]) continue;
      auto trial = keep;
      trial[j] = false;
      if (column_rank(select_columns(jacobian, trial)) == rank) {
        fixed[j] = true;
        dropped = true;
        break;
      }
    }
    DEM_ASSERT(dropped, "a rank-deficient set of columns has a column in the span of the others");
  }
}

Uncertainty uncertainty(const BoundModel& model, const Dataset& data, const FitResult& result) {
  const std::size_t n = model.parameter_count();
  Uncertainty u;
  u.theta_std_error.assign(n, kNaN);
  u.std_error.assign(n, kNaN);
  u.free = fitted_free(result.fixed);
  if (u.free.empty()) {
    u.message = "no free parameters";
    return u;
  }
  u.dof = result.rows.size() > u.free.size() ? result.rows.size() - u.free.size() : 0;
  const auto lin = linearise(model, data, result.params, result.residual, result.rows);
  std::vector<bool> keep(n);
  for (std::size_t j = 0; j < n; ++j) keep[j] = !result.fixed[j];
  if (column_rank(select_columns(lin.jacobian, keep)) < u.free.size()) {
    u.message = "the free parameters are not identifiable (rank-deficient Jacobian)";
    return u;
  }
  if (u.dof == 0) {
    u.message = "no degrees of freedom left (as many free parameters as rows), residual variance unknown";
    return u;
  }
  u.residual_variance = result.sse / static_cast<double>(u.dof);

  auto built = internal::build_problem(model, data, result.params, result.fixed, result.rows, result.residual);
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t a = 0; a < u.free.size(); ++a)
    for (std::size_t b = a; b < u.free.size(); ++b) pairs.emplace_back(&built.theta[u.free[a]], &built.theta[u.free[b]]);
  if (!covariance.Compute(pairs, built.problem.get())) {
    u.message = "Ceres could not compute the covariance (ill-conditioned J^T J)";
    return u;
  }
  const auto m = static_cast<Eigen::Index>(u.free.size());
  u.covariance.resize(m, m);
  for (Eigen::Index a = 0; a < m; ++a) {
    for (Eigen::Index b = a; b < m; ++b) {
      double c = 0.0;
      covariance.GetCovarianceBlock(&built.theta[u.free[static_cast<std::size_t>(a)]],
                                    &built.theta[u.free[static_cast<std::size_t>(b)]], &c);
      u.covariance(a, b) = u.covariance(b, a) = c * u.residual_variance;
    }
  }
  for (Eigen::Index a = 0; a < m; ++a) {
    const std::size_t j = u.free[static_cast<std::size_t>(a)];
    u.theta_std_error[j] = std::sqrt(u.covariance(a, a));
    u.std_error[j] = model.parameters[j].scale == Scale::Log ? result.params[j] * u.theta_std_error[j]
                                                             : u.theta_std_error[j];
  }
  u.ok = true;
  return u;
}

std::vector<double> leverage(const BoundModel& model, const Dataset& data, const FitResult& result) {
  const auto lin = linearise(model, data, result.params, result.residual, result.rows);
  std::vector<bool> keep(result.fixed.size());
  for (std::size_t j = 0; j < keep.size(); ++j) keep[j] = !result.fixed[j];
  const Eigen::MatrixXd j = normalise_columns(select_columns(lin.jacobian, keep));  // H is scale-invariant
  std::vector<double> h(result.rows.size(), 0.0);
  if (j.cols() == 0) return h;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinU);
  const auto& s = svd.singularValues();
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    if (!(s(k) > kRankTolerance * s(0))) break;
    for (Eigen::Index i = 0; i < j.rows(); ++i) h[static_cast<std::size_t>(i)] += svd.matrixU()(i, k) * svd.matrixU()(i, k);
  }
  return h;
}

LooResult leave_one_out(const BoundModel& model, const Dataset& data, const FitResult& full) {
  LooResult loo;
  loo.closed_form = full.rows.size() > kLooRefitMaxRows;
  const auto h = leverage(model, data, full);
  const auto lin = linearise(model, data, full.params, full.residual, full.rows);
  std::vector<bool> keep(full.fixed.size());
  for (std::size_t j = 0; j < keep.size(); ++j) keep[j] = !full.fixed[j];
  const Eigen::MatrixXd j_free = select_columns(lin.jacobian, keep);
  const auto free = fitted_free(full.fixed);

  double sum = 0.0, worst = 0.0;
  std::size_t defined = 0;
  for (std::size_t i = 0; i < full.rows.size(); ++i) {
    LooRow row;
    row.row = full.rows[i];
    row.leverage = h[i];
    if (h[i] >= 1.0 - kLeverageOneTolerance) {
      // Which free parameters the remaining rows leave undetermined.
      Eigen::MatrixXd rest(j_free.rows() - 1, j_free.cols());
      for (Eigen::Index r = 0, o = 0; r < j_free.rows(); ++r)
        if (r != static_cast<Eigen::Index>(i)) rest.row(o++) = j_free.row(r);
      const auto id = analyse_identifiability(rest);
      std::string names;
      for (const auto& g : id.unidentifiable)
        for (const std::size_t c : g) {
          row.undetermined.push_back(model.parameters[free[c]].name);
          names += (names.empty() ? "" : ", ") + model.parameters[free[c]].name;
        }
      row.note = "undefined: leverage 1, without this row the data do not determine " +
                 (names.empty() ? std::string("its prediction") : names);
      ++loo.undefined;
      loo.rows.push_back(std::move(row));
      continue;
    }
    const double measured = data.rows[row.row].pb_strength_pa;
    double predicted = 0.0;
    if (loo.closed_form) {
      // One-step LOO residual r_i / (1 - h_ii), mapped back through the residual's definition.
      const double r = lin.residuals(static_cast<Eigen::Index>(i)) / (1.0 - h[i]);
      predicted = full.residual == ResidualKind::Absolute ? measured + r * dem::units::kMPa : measured * std::exp(r);
    } else {
      FitOptions options;
      options.residual = full.residual;
      options.start = full.params;
      options.fixed = full.fixed;
      for (const std::size_t r : full.rows)
        if (r != row.row) options.rows.push_back(r);
      const FitResult f = fit(model, data, options);
      if (!f.solver.usable) row.note = "refit unusable: " + f.solver.message;
      predicted = predict_pa(model, f.params, model.rows[row.row]);
    }
    row.predicted_pa = predicted;
    row.rel_error = (predicted - measured) / measured;
    sum += std::abs(*row.rel_error);
    worst = std::max(worst, std::abs(*row.rel_error));
    ++defined;
    loo.rows.push_back(std::move(row));
  }
  if (defined > 0) {
    loo.mean_abs_rel_error = sum / static_cast<double>(defined);
    loo.max_abs_rel_error = worst;
  }
  return loo;
}

MultiStartResult multi_start(const BoundModel& model, const Dataset& data, const FitOptions& base,
                             const MultiStartOptions& options) {
  const std::size_t n = model.parameter_count();
  MultiStartResult out;
  const std::vector<double> p0 = base.start.empty() ? model.initial() : base.start;
  const std::vector<bool> fixed = base.fixed.empty() ? std::vector<bool>(n, false) : base.fixed;
  // SplitMix64 and a 53-bit mantissa: the same starts on every platform (std:: distributions are not).
  std::uint64_t state = options.seed;
  auto uniform_pm1 = [&state] {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return 2.0 * (static_cast<double>(z >> 11) * 0x1.0p-53) - 1.0;
  };
  for (std::size_t s = 0; s < std::max<std::size_t>(options.starts, 1); ++s) {
    std::vector<double> start = p0;
    if (s > 0)
      for (std::size_t j = 0; j < n; ++j) {
        if (fixed[j]) continue;
        const double u = uniform_pm1();
        start[j] = model.parameters[j].scale == Scale::Log ? p0[j] * std::exp(u * std::log(options.log_spread))
                                                           : p0[j] + u * options.linear_spread;
      }
    FitOptions o = base;
    o.start = start;
    o.fixed = fixed;
    out.starts.push_back(start);
    out.fits.push_back(fit(model, data, o));
  }
  out.best_sse = std::numeric_limits<double>::infinity();
  out.worst_sse = 0.0;
  for (const auto& f : out.fits) {
    if (!f.solver.usable) continue;
    out.best_sse = std::min(out.best_sse, f.sse);
    out.worst_sse = std::max(out.worst_sse, f.sse);
  }
  out.min_param.assign(n, std::numeric_limits<double>::infinity());
  out.max_param.assign(n, -std::numeric_limits<double>::infinity());
  for (const auto& f : out.fits) {
    if (!f.solver.usable || f.sse > out.best_sse * (1.0 + 1e-6) + 1e-12) continue;
    ++out.reached_best;
    for (std::size_t j = 0; j < n; ++j) {
      out.min_param[j] = std::min(out.min_param[j], f.params[j]);
      out.max_param[j] = std::max(out.max_param[j], f.params[j]);
    }
  }
  return out;
}

}  // namespace estimator
