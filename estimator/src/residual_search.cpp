// SPDX-License-Identifier: MIT
// One discover step on the log residuals of any model (residual_search.hpp).
#include "estimator/residual_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "dem/error.hpp"
#include "screen.hpp"

namespace estimator {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// In-sample and LOO errors of ln residuals r (relative error exp(r) - 1) with free parameters p.
ErrorSummary errors(const Eigen::VectorXd& r, const std::vector<std::optional<double>>& loo, std::size_t p,
                    const std::vector<bool>& loo_row) {
  ErrorSummary e;
  e.free_parameters = p;
  e.sse_log = r.squaredNorm();
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    const double a = std::abs(std::expm1(r(i)));
    e.mean_abs_rel_error += a / static_cast<double>(r.size());
    e.max_abs_rel_error = std::max(e.max_abs_rel_error, a);
  }
  double sum = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < loo.size(); ++i) {
    if (!loo_row[i] || !loo[i]) continue;
    const double a = std::abs(std::expm1(*loo[i]));
    sum += a;
    worst = std::max(worst, a);
    ++e.loo_rows;
  }
  if (e.loo_rows > 0) {
    e.loo_mean_abs_rel_error = sum / static_cast<double>(e.loo_rows);
    e.loo_max_abs_rel_error = worst;
  }
  return e;
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

}  // namespace

ResidualSearchResult search_residuals(const Dataset& data, std::span<const double> log_residuals,
                                      const ResidualSearchOptions& o) {
  const std::size_t n = data.size();
  if (log_residuals.size() != n)
    throw dem::InputError("residual search: " + std::to_string(log_residuals.size()) + " residuals for " +
                          std::to_string(n) + " rows");
  if (n < 4) throw dem::InputError("residual search: " + std::to_string(n) + " rows; at least 4 are needed for a test");
  ResidualSearchResult res;
  res.rows = n;
  res.candidates = list_candidates(data, {}, {}, o.exclude, o.class_effects);
  Eigen::VectorXd r(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(log_residuals[i])) throw dem::InputError("residual search: row " + std::to_string(i + 1) + " has no residual");
    r(static_cast<Eigen::Index>(i)) = log_residuals[i];
  }
  const auto base = kPaperInitial.to_array();
  const auto columns = internal::candidate_columns(res.candidates, data, std::vector<double>(base.begin(), base.end()));
  const internal::LinearModel lm = internal::make_linear_model(Eigen::MatrixXd::Ones(static_cast<Eigen::Index>(n), 1), r, {"scale"});
  res.scale = std::exp(-r.mean());

  internal::StepInput in;
  in.model = &lm;
  in.columns = &columns;
  in.candidates = &res.candidates.candidates;
  in.column_used.assign(res.candidates.candidates.size(), false);
  for (const auto& row : data.rows) in.row_names.push_back(row.name);
  in.permutations = o.permutations;
  in.exact_permutation_limit = o.exact_permutation_limit;
  in.seed = o.seed;
  internal::StepScores st = internal::score_step(in);

  SelectionStep& s = res.step;
  s.model_parameters = 1;
  s.sse_before = lm.residual.squaredNorm();
  s.loo_before = st.loo_before;
  s.permutations = st.permutations;
  s.exact_permutations = st.exact;
  s.loo_rows = st.loo_rows;
  const CandidateScore* chosen = nullptr;
  for (auto& sc : st.scores) {
    sc.eligible = sc.status == CandidateStatus::Testable && !sc.same_fit_as && sc.p_adjusted <= o.alpha &&
                  sc.loo_gain >= o.min_loo_gain;
    if (sc.eligible && (!chosen || sc.p_f < chosen->p_f)) chosen = &sc;
  }
  const auto& cands = res.candidates.candidates;
  if (chosen) {
    s.chosen = res.added = chosen->candidate;
    s.decision = "added " + cands[chosen->candidate].label() + ": permutation p = " + fmt(chosen->p_adjusted) +
                 ", LOO gain " + fmt(100.0 * chosen->loo_gain) + " %";
  } else {
    const CandidateScore* best = nullptr;
    for (const auto& sc : st.scores)
      if (sc.status == CandidateStatus::Testable && !sc.same_fit_as && (!best || sc.p_f < best->p_f)) best = &sc;
    s.decision = best ? "stop: the best candidate, " + cands[best->candidate].label() + ", has permutation p " +
                            fmt(best->p_adjusted) + " and LOO gain " + fmt(100.0 * best->loo_gain) + " %"
                      : std::string("stop: no testable candidate");
  }
  internal::find_rivals(s, st, cands, data, lm, o.alpha);
  s.scores = st.scores;
  std::stable_sort(s.scores.begin(), s.scores.end(), [](const CandidateScore& a, const CandidateScore& b) {
    const bool ta = a.status == CandidateStatus::Testable, tb = b.status == CandidateStatus::Testable;
    if (ta != tb) return ta;
    return ta && a.p_f < b.p_f;
  });

  // Errors on the same LOO rows: the raw model has no free parameter (its LOO error is its error).
  std::vector<std::optional<double>> loo_raw(n), loo_scaled(n), loo_effect(n);
  const auto lo = internal::loo_log_residuals(lm.residual, lm.leverage);
  Eigen::VectorXd r_effect = lm.residual;
  std::vector<std::optional<double>> lo_effect = lo;
  if (res.added) {
    const Eigen::MatrixXd& basis = st.bases[*res.added];
    r_effect = lm.residual - basis * (basis.transpose() * lm.residual);
    lo_effect = internal::loo_log_residuals(r_effect, lm.leverage + basis.rowwise().squaredNorm());
  }
  std::vector<bool> row(n);
  for (std::size_t i = 0; i < n; ++i) {
    loo_raw[i] = r(static_cast<Eigen::Index>(i));
    row[i] = lo[i].has_value() && lo_effect[i].has_value();
  }
  res.raw = errors(r, loo_raw, 0, row);
  res.scaled = errors(lm.residual, lo, 1, row);
  res.with_effect = errors(r_effect, lo_effect, 1 + (res.added ? cands[*res.added].parameters : 0), row);
  (void)kNaN;
  return res;
}

}  // namespace estimator
