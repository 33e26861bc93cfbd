// SPDX-License-Identifier: MIT
// Forward selection of extra factors with Ceres fits at every step (method: discover.hpp).
#include "estimator/discover.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "dem/error.hpp"
#include "estimator/descriptors.hpp"
#include "estimator/distributions.hpp"
#include "screen.hpp"

namespace estimator {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v, int digits = 3) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

std::string percent(double fraction) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  os << 100.0 * fraction << " %";
  return os.str();
}

void validate(const DiscoverOptions& o) {
  if (!(o.alpha > 0.0 && o.alpha < 1.0)) throw dem::InputError("--alpha " + fmt(o.alpha) + ": must be in (0, 1)");
  if (!(o.min_loo_gain >= 0.0 && o.min_loo_gain < 1.0))
    throw dem::InputError("--min-loo-gain " + fmt(o.min_loo_gain) + ": must be in [0, 1)");
  if (o.permutations < 19)
    throw dem::InputError("--permutations " + std::to_string(o.permutations) +
                          ": at least 19 are needed for a p-value of 0.05");
  if (o.max_effects && *o.max_effects == 0) throw dem::InputError("--max-effects must be >= 1");
}

// The model of a step as linear algebra: free Jacobian columns and log residuals at the fit.
internal::LinearModel linear_model(const BoundModel& model, const Dataset& data, const FitResult& f) {
  const Linearisation lin = linearise(model, data, f.params, ResidualKind::Relative);
  std::vector<bool> keep(f.fixed.size());
  std::vector<std::string> names;
  for (std::size_t j = 0; j < keep.size(); ++j) {
    keep[j] = !f.fixed[j];
    if (keep[j]) names.push_back(model.parameters[j].name);
  }
  return internal::make_linear_model(select_columns(lin.jacobian, keep), lin.residuals, std::move(names));
}

// Each candidate's Jacobian columns: constant in the solver coordinates, so any point will do.
std::vector<internal::CandidateColumns> candidate_columns(const CandidateList& list, const Dataset& data,
                                                          const std::vector<double>& base_params) {
  std::vector<internal::CandidateColumns> out;
  for (const auto& c : list.candidates) {
    const BoundModel m = bind_model(ModelSpec{{c.factor}}, data);
    std::vector<double> params(base_params.begin(), base_params.begin() + kBaseParameterCount);
    for (std::size_t j = kBaseParameterCount; j < m.parameter_count(); ++j) params.push_back(m.parameters[j].initial);
    const Linearisation lin = linearise(m, data, params, ResidualKind::Relative);
    const auto q = static_cast<Eigen::Index>(m.parameter_count() - kBaseParameterCount);
    internal::CandidateColumns cc;
    cc.z = lin.jacobian.rightCols(q);
    for (std::size_t j = kBaseParameterCount; j < m.parameter_count(); ++j) cc.parameter_names.push_back(m.parameters[j].name);
    out.push_back(std::move(cc));
  }
  return out;
}

std::size_t free_count(const FitResult& f) {
  return static_cast<std::size_t>(std::count(f.fixed.begin(), f.fixed.end(), false));
}

// LOO ln-residuals of a model: Ceres refits or the closed form.
std::vector<std::optional<double>> loo_rel_errors(const BoundModel& model, const Dataset& data, const FitResult& f,
                                                  bool refit) {
  std::vector<std::optional<double>> out(data.size());
  if (refit) {
    const LooResult loo = leave_one_out(model, data, f);
    for (const auto& r : loo.rows) out[r.row] = r.rel_error;
    return out;
  }
  const auto lm = linear_model(model, data, f);
  const auto logs = internal::loo_log_residuals(lm.residual, lm.leverage);
  for (std::size_t r = 0; r < logs.size(); ++r)
    if (logs[r]) out[r] = std::expm1(*logs[r]);
  return out;
}

ErrorSummary summarise(const Evaluation& e, const FitResult& f, const std::vector<std::optional<double>>& loo,
                       const std::vector<bool>& loo_row) {
  ErrorSummary s;
  s.free_parameters = free_count(f);
  s.sse_log = e.sse_relative;
  s.mean_abs_rel_error = e.mean_abs_rel_error;
  s.max_abs_rel_error = e.max_abs_rel_error;
  double sum = 0.0, worst = 0.0;
  for (std::size_t r = 0; r < loo.size(); ++r) {
    if (!loo_row[r]) continue;
    sum += std::abs(*loo[r]);
    worst = std::max(worst, std::abs(*loo[r]));
    ++s.loo_rows;
  }
  if (s.loo_rows > 0) {
    s.loo_mean_abs_rel_error = sum / static_cast<double>(s.loo_rows);
    s.loo_max_abs_rel_error = worst;
  }
  return s;
}

std::string stop_reason(const internal::StepScores& st, const std::vector<Candidate>& cands, const DiscoverOptions& o) {
  const CandidateScore* best = nullptr;
  for (const auto& s : st.scores)
    if (s.status == CandidateStatus::Testable && !s.same_fit_as && (!best || s.p_f < best->p_f)) best = &s;
  if (!best) return "stop: no testable candidate left (collinear with the model, determined by one row, or too few rows)";
  std::string why;
  if (!(best->p_adjusted <= o.alpha))
    why = "permutation p = " + fmt(best->p_adjusted) + " > alpha " + fmt(o.alpha);
  if (!(best->loo_gain >= o.min_loo_gain))
    why += (why.empty() ? "" : " and ") + std::string("LOO gain ") +
           (std::isfinite(best->loo_gain) ? percent(best->loo_gain) : std::string("undefined")) + " < " +
           percent(o.min_loo_gain);
  return "stop: the best candidate, " + cands[best->candidate].label() + " (p_F " + fmt(best->p_f) + "), is not added: " + why;
}

}  // namespace

DiscoverReport discover(const Dataset& input, const DiscoverOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(options);
  DiscoverReport rep;
  rep.options = options;
  rep.source = input.source.string();
  rep.rows = input.size();
  if (options.derived_descriptors) {
    DerivedColumns d = with_grading_descriptors(input);
    rep.data = std::move(d.data);
    rep.derived_columns = std::move(d.added);
    rep.notes = std::move(d.notes);
  } else {
    rep.data = input;
  }
  const Dataset& data = rep.data;
  rep.candidates = list_candidates(data, options.columns, rep.derived_columns, options.exclude);
  const auto& cands = rep.candidates.candidates;

  // Base fit: relative residuals; parameters the data cannot separate held at the paper's start.
  rep.base_model = bind_base_model(data);
  const auto start_array = kPaperInitial.to_array();
  const std::vector<double> start(start_array.begin(), start_array.end());
  const Linearisation at_start = linearise(rep.base_model, data, start, ResidualKind::Relative);
  FitOptions fo;
  fo.residual = ResidualKind::Relative;
  fo.start = start;
  fo.fixed = choose_fixed(at_start.jacobian, options.fix_preference);
  rep.base_fit = fit(rep.base_model, data, fo);
  if (!rep.base_fit.solver.usable) throw dem::RunError("base fit failed: " + rep.base_fit.solver.message);
  for (std::size_t j = 0; j < kBaseParameterCount; ++j)
    if (rep.base_fit.fixed[j]) rep.base_fixed.push_back(rep.base_model.parameters[j].name);

  const std::size_t n = data.size();
  const std::size_t p0 = free_count(rep.base_fit);
  const std::size_t allowed = n >= p0 + kMinResidualDof ? n - p0 - kMinResidualDof : 0;
  auto rows_text = [&](std::size_t effects) {
    return std::to_string(n) + " rows - " + std::to_string(p0) + " identifiable base parameters - " +
           std::to_string(effects) + " effect parameter(s) leaves " +
           (n >= p0 + effects ? std::to_string(n - p0 - effects) : "a negative number of") +
           " residual degrees of freedom; at least " + std::to_string(kMinResidualDof) + " are needed for a test";
  };
  if (options.max_effects) {
    if (*options.max_effects > allowed)
      throw dem::InputError(dem::location(data.source, 0) + ": too few rows for --max-effects " +
                            std::to_string(*options.max_effects) + ": " + rows_text(*options.max_effects) + " (" +
                            (allowed == 0 ? std::string("no effect can be tested")
                                          : "at most " + std::to_string(allowed) + " here") + ")");
    rep.max_effects = *options.max_effects;
  } else {
    if (allowed == 0)
      throw dem::InputError(dem::location(data.source, 0) + ": too few rows to test an effect: " + rows_text(1));
    rep.max_effects = std::min(kDefaultMaxEffects, allowed);
    if (allowed < kDefaultMaxEffects)
      rep.notes.push_back("at most " + std::to_string(allowed) + " effect(s) can be tested: " + rows_text(allowed));
  }

  const auto columns = candidate_columns(rep.candidates, data, rep.base_fit.params);
  std::vector<std::string> row_names;
  for (const auto& r : data.rows) row_names.push_back(r.name);

  ModelSpec spec;
  BoundModel model = rep.base_model;
  FitResult current = rep.base_fit;
  std::vector<bool> used(cands.size(), false);
  std::vector<std::size_t> added;
  for (std::size_t step = 0; step < rep.max_effects; ++step) {
    const internal::LinearModel lm = linear_model(model, data, current);
    internal::StepInput in;
    in.model = &lm;
    in.columns = &columns;
    in.candidates = &cands;
    in.column_used = used;
    in.row_names = row_names;
    in.permutations = options.permutations;
    in.exact_permutation_limit = options.exact_permutation_limit;
    in.seed = options.seed + step;
    internal::StepScores st = internal::score_step(in);

    SelectionStep s;
    s.model_parameters = free_count(current);
    s.permutations = st.permutations;
    s.exact_permutations = st.exact;
    s.loo_rows = st.loo_rows;
    s.sse_before = lm.residual.squaredNorm();
    s.loo_before = st.loo_before;
    const CandidateScore* chosen = nullptr;
    for (auto& sc : st.scores) {
      sc.eligible = sc.status == CandidateStatus::Testable && !sc.same_fit_as && sc.p_adjusted <= options.alpha &&
                    sc.loo_gain >= options.min_loo_gain;
      if (sc.eligible && (!chosen || sc.p_f < chosen->p_f || (sc.p_f == chosen->p_f && sc.loo_gain > chosen->loo_gain)))
        chosen = &sc;
    }
    if (chosen) {
      s.chosen = chosen->candidate;
      s.decision = "added " + cands[chosen->candidate].label() + ": permutation p = " + fmt(chosen->p_adjusted) +
                   " <= " + fmt(options.alpha) + ", LOO mean |error| " + percent(*chosen->loo_before) + " -> " +
                   percent(*chosen->loo_after) + " (gain " + percent(chosen->loo_gain) + " >= " +
                   percent(options.min_loo_gain) + ")";
    } else {
      s.decision = stop_reason(st, cands, options);
    }
    // Testable ones by p_F, each followed by the candidates that give the same fit; then the rest.
    s.scores = st.scores;
    const auto& all = st.scores;
    auto representative = [&](const CandidateScore& x) { return x.same_fit_as ? *x.same_fit_as : x.candidate; };
    std::stable_sort(s.scores.begin(), s.scores.end(), [&](const CandidateScore& a, const CandidateScore& b) {
      const bool ta = a.status == CandidateStatus::Testable, tb = b.status == CandidateStatus::Testable;
      if (ta != tb) return ta;
      if (!ta) return static_cast<int>(a.status) < static_cast<int>(b.status);
      const std::size_t ra = representative(a), rb = representative(b);
      if (ra != rb) return all[ra].p_f != all[rb].p_f ? all[ra].p_f < all[rb].p_f : ra < rb;
      return a.same_fit_as.has_value() < b.same_fit_as.has_value();
    });
    rep.steps.push_back(std::move(s));
    if (!rep.steps.back().chosen) break;

    // Add the effect and refit everything with Ceres, starting from the current optimum.
    const std::size_t c = *rep.steps.back().chosen;
    added.push_back(c);
    for (std::size_t k = 0; k < cands.size(); ++k)
      if (cands[k].column == cands[c].column) used[k] = true;
    spec.extra.push_back(cands[c].factor);
    const BoundModel next = bind_model(spec, data);
    FitOptions o;
    o.residual = ResidualKind::Relative;
    o.start = current.params;
    o.fixed = current.fixed;
    for (std::size_t j = current.params.size(); j < next.parameter_count(); ++j) {
      o.start.push_back(next.parameters[j].initial);
      o.fixed.push_back(false);
    }
    FitResult refit = fit(next, data, o);
    if (!refit.solver.usable) throw dem::RunError("refit with " + cands[c].label() + " failed: " + refit.solver.message);
    model = next;
    current = std::move(refit);
  }

  rep.final_model = model;
  rep.final_fit = current;
  rep.final_uncertainty = uncertainty(model, data, current);

  const Evaluation before = evaluate(rep.base_model, data, rep.base_fit.params);
  const Evaluation after = evaluate(model, data, current.params);
  const auto loo_before = loo_rel_errors(rep.base_model, data, rep.base_fit, options.refit_loo);
  const auto loo_after = added.empty() ? loo_before : loo_rel_errors(model, data, current, options.refit_loo);
  std::vector<bool> loo_row(n);
  for (std::size_t r = 0; r < n; ++r) loo_row[r] = loo_before[r].has_value() && loo_after[r].has_value();
  rep.before = summarise(before, rep.base_fit, loo_before, loo_row);
  rep.after = summarise(after, current, loo_after, loo_row);

  const auto h_before = leverage(rep.base_model, data, rep.base_fit);
  const auto h_after = leverage(model, data, current);
  for (std::size_t r = 0; r < n; ++r) {
    RowResiduals row;
    row.name = data.rows[r].name;
    row.measured_pa = data.rows[r].pb_strength_pa;
    row.predicted_before_pa = before.rows[r].predicted_pa;
    row.predicted_after_pa = after.rows[r].predicted_pa;
    row.rel_before = before.rows[r].rel_error;
    row.rel_after = after.rows[r].rel_error;
    row.log_before = std::log(row.predicted_before_pa / row.measured_pa);
    row.log_after = std::log(row.predicted_after_pa / row.measured_pa);
    row.loo_rel_before = loo_before[r];
    row.loo_rel_after = loo_after[r];
    row.leverage_before = h_before[r];
    row.leverage_after = h_after[r];
    rep.residuals.push_back(std::move(row));
  }

  // Effects with Ceres standard errors and t intervals on the final model's residual dof.
  const double dof = static_cast<double>(rep.final_uncertainty.dof);
  const double t975 = dof > 0.0 ? student_t_quantile(0.975, dof) : kNaN;
  for (std::size_t k = 0; k < added.size(); ++k) {
    const Candidate& cand = cands[added[k]];
    AddedEffect e;
    e.candidate = cand;
    e.step = k + 1;
    const auto& score = *std::find_if(rep.steps[k].scores.begin(), rep.steps[k].scores.end(),
                                      [&](const CandidateScore& s) { return s.candidate == added[k]; });
    e.p_value = score.p_adjusted;
    e.p_f = score.p_f;
    e.loo_gain = score.loo_gain;
    const std::size_t offset = model.factor_offset[k];
    const auto* category = std::get_if<CategoryFactor>(&model.spec.extra[k]);
    if (category) e.reference_level = category->levels.front();
    for (std::size_t j = 0; j < cand.parameters; ++j) {
      const std::size_t idx = offset + j;
      const double value = current.params[idx];
      const double se = rep.final_uncertainty.ok ? rep.final_uncertainty.theta_std_error[idx] : kNaN;
      e.parameter_names.push_back(model.parameters[idx].name);
      e.coefficient.push_back(value);
      e.std_error.push_back(se);
      if (category) {
        e.levels.push_back(category->levels[j + 1]);
        e.ci95.push_back({value * std::exp(-t975 * se), value * std::exp(t975 * se)});
      } else {
        e.ci95.push_back({value - t975 * se, value + t975 * se});
      }
    }
    rep.effects.push_back(std::move(e));
  }
  rep.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace estimator
