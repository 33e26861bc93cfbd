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
std::vector<internal::CandidateColumns> columns_of(const CandidateList& list, const Dataset& data,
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
                                                  bool refit, const std::vector<std::size_t>& groups) {
  std::vector<std::optional<double>> out(data.size());
  if (!groups.empty()) {  // leave one group out: the closed form is exact for this model
    const auto lm = linear_model(model, data, f);
    const auto logs = internal::loo_group_residuals(lm.residual, lm.q, groups);
    for (std::size_t r = 0; r < logs.size(); ++r)
      if (logs[r]) out[r] = std::expm1(*logs[r]);
    return out;
  }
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


// --- ambiguity --------------------------------------------------------------------------------

std::string range_text(double lo, double hi) { return fmt(lo, 3) + "-" + fmt(hi, 3); }

// One fitted form's log factor at x (power law or exponential; NaN outside its domain).
double log_factor(const Candidate& c, double k, double x) {
  if (c.form == EffectForm::PowerLaw) return x > 0.0 ? k * std::log(x / std::get<PowerLawFactor>(c.factor).x_ref) : kNaN;
  return k * (x - std::get<ExponentialFactor>(c.factor).x_ref);
}

// Two forms on the same column (and the same class): where outside the data's range their fits,
// aligned to agree on average over the data, differ by more than two residual standard deviations.
std::string extrapolation_advice(const Candidate& a, double ka, const Candidate& b, double kb,
                                 const std::vector<double>& x, double sigma) {
  double lo = *std::min_element(x.begin(), x.end()), hi = *std::max_element(x.begin(), x.end());
  double shift = 0.0;
  for (const double v : x) shift += log_factor(a, ka, v) - log_factor(b, kb, v);
  shift /= static_cast<double>(x.size());
  auto gap = [&](double v) { return std::abs(log_factor(a, ka, v) - log_factor(b, kb, v) - shift); };
  const double need = 2.0 * sigma;
  std::optional<double> above, below;
  for (int i = 1; i <= 200 && !above; ++i) {
    const double v = hi * std::pow(1.02, i);  // up to 52x the largest value
    if (gap(v) > need) above = v;
  }
  for (int i = 1; i <= 200 && !below; ++i) {
    const double v = lo > 0.0 ? lo / std::pow(1.02, i) : lo - (hi - lo) * 0.02 * i;
    if (std::isfinite(gap(v)) && gap(v) > need) below = v;
  }
  std::string out = a.column + " spans only " + range_text(lo, hi) + " here, where the two curves differ by at most " +
                    percent(std::max(gap(lo), gap(hi))) + " (2 residual sd = " + percent(need) + ")";
  if (above || below) {
    out += "; rows with " + a.column;
    if (below) out += " <= " + fmt(*below, 3);
    if (above && below) out += " or";
    if (above) out += " >= " + fmt(*above, 3);
    out += " would tell them apart (the fits differ there by more than 2 sd)";
  } else {
    out += "; no value within 50x of the range separates them by 2 sd: more rows, or less noise, are needed";
  }
  return out;
}

void rivals_of(SelectionStep& step, const internal::StepScores& st, const std::vector<Candidate>& cands,
               const Dataset& data, const internal::LinearModel& lm, double alpha) {
  // Compared with: the chosen candidate, else the best testable one that passed the permutation test.
  const CandidateScore* best = nullptr;
  for (const auto& sc : st.scores) {
    if (sc.status != CandidateStatus::Testable || sc.same_fit_as) continue;
    if (step.chosen ? sc.candidate == *step.chosen : (sc.p_adjusted <= alpha && (!best || sc.p_f < best->p_f)))
      best = &sc;
  }
  if (!best || st.loo_row_index.size() < 3) return;
  step.compared = best->candidate;
  const auto& eb = st.loo_after_rows[best->candidate];
  const std::size_t m = eb.size();
  const double t_crit = student_t_quantile(0.975, static_cast<double>(m - 1));
  const Candidate& cb = cands[best->candidate];
  const double dof = static_cast<double>(lm.x.rows() - lm.x.cols() - static_cast<Eigen::Index>(cb.parameters));
  const double sigma = dof > 0.0 ? std::sqrt(std::max(best->sse_after, 0.0) / dof) : kNaN;
  for (const auto& sc : st.scores) {
    if (sc.candidate == best->candidate || sc.status != CandidateStatus::Testable || sc.same_fit_as ||
        sc.same_fit_as == best->candidate || !(sc.loo_gain > 0.0))
      continue;
    const auto& er = st.loo_after_rows[sc.candidate];
    if (er.size() != m) continue;
    double mean = 0.0;
    std::vector<double> d(m);
    for (std::size_t i = 0; i < m; ++i) mean += (d[i] = er[i] * er[i] - eb[i] * eb[i]);
    mean /= static_cast<double>(m);
    double var = 0.0;
    for (const double v : d) var += (v - mean) * (v - mean);
    var /= static_cast<double>(m - 1);
    const double se = std::sqrt(var / static_cast<double>(m));
    if (!(mean < t_crit * se)) continue;  // the chosen one predicts clearly better: not a rival
    Rival r;
    r.candidate = sc.candidate;
    r.p_f = sc.p_f;
    r.p_adjusted = sc.p_adjusted;
    r.loo_after = sc.loo_after;
    r.loo_gain = sc.loo_gain;
    r.coefficient = sc.coefficient;
    r.diff_mean = mean;
    r.diff_se = se;
    r.t = se > 0.0 ? mean / se : kNaN;
    r.t_critical = t_crit;
    r.residual_correlation = kNaN;
    const auto& za = st.residualised[best->candidate];
    const auto& zb = st.residualised[sc.candidate];
    if (za.cols() >= 1 && zb.cols() >= 1) {
      const Eigen::VectorXd a = za.col(0), b = zb.col(0);
      r.residual_correlation = a.dot(b) / std::sqrt(a.squaredNorm() * b.squaredNorm());
    }
    if (mean > 0.0 && se > 0.0)
      r.rows_needed = static_cast<std::size_t>(std::ceil(static_cast<double>(m) * std::pow(t_crit * se / mean, 2.0)));
    const Candidate& cr = cands[sc.candidate];
    const ClassRestriction* wa = cb.within();
    const ClassRestriction* wb = cr.within();
    const bool same_class = (!wa && !wb) || (wa && wb && wa->column == wb->column && wa->level == wb->level);
    if (cr.column == cb.column && same_class && cr.form != cb.form && cr.form != EffectForm::Category &&
        !best->coefficient.empty() && !sc.coefficient.empty()) {
      const auto all = data.numeric_column(cb.column);
      std::vector<double> x;
      const auto cls = wa ? data.text_column(wa->column) : std::vector<std::string>{};
      for (std::size_t i = 0; i < all.size(); ++i)
        if (!wa || cls[i] == wa->level) x.push_back(all[i]);
      r.advice = "power law or exponential: " +
                 extrapolation_advice(cb, best->coefficient[0], cr, sc.coefficient[0], x, sigma);
    } else if (cr.column == cb.column) {
      r.advice = "inside one class or in all rows: rows of the other classes over a wide range of " + cb.column +
                 " would show whether the effect is confined";
    } else {
      r.advice = cb.column + " and " + cr.column + " move together in these rows (correlation " +
                 fmt(r.residual_correlation, 3) + " once the model's terms are removed); rows where one is high and the " +
                 "other low would tell them apart";
    }
    if (r.rows_needed > 0)
      r.advice += "; at the present difference, about " + std::to_string(r.rows_needed) + " rows of this design would be " +
                  "needed to separate them (now " + std::to_string(m) + ")";
    step.rivals.push_back(std::move(r));
  }
  std::stable_sort(step.rivals.begin(), step.rivals.end(), [](const Rival& a, const Rival& b) { return a.t < b.t; });
  if (!step.rivals.empty()) {
    std::string names;
    for (const auto& r : step.rivals) names += (names.empty() ? "" : ", ") + cands[r.candidate].label();
    step.ambiguity = "the data cannot tell " + cb.label() + " from " + names +
                     ": their leave-one-out squared errors differ by less than " + fmt(t_crit, 3) +
                     " standard errors (paired, " + std::to_string(m) + " rows)";
  }
}

}  // namespace

namespace internal {
std::vector<CandidateColumns> candidate_columns(const CandidateList& list, const Dataset& data,
                                                const std::vector<double>& base_params) {
  return columns_of(list, data, base_params);
}
void find_rivals(SelectionStep& step, const StepScores& st, const std::vector<Candidate>& cands, const Dataset& data,
                 const LinearModel& lm, double alpha) {
  rivals_of(step, st, cands, data, lm, alpha);
}
}  // namespace internal

std::vector<std::string> ambiguity_lines(const DiscoverReport& r, std::size_t step) {
  std::vector<std::string> out;
  const SelectionStep& s = r.steps.at(step);
  if (s.rivals.empty()) return out;
  const auto& cands = r.candidates.candidates;
  const CandidateScore* best = nullptr;
  for (const auto& sc : s.scores)
    if (sc.candidate == *s.compared) best = &sc;
  auto coef = [](const std::vector<double>& c) {
    std::string t;
    for (const double v : c) t += (t.empty() ? "" : " ") + fmt(v, 4);
    return t;
  };
  out.push_back("AMBIGUOUS: " + s.ambiguity + ".");
  out.push_back("  compared: " + cands[*s.compared].label() + ": coef " + coef(best->coefficient) + ", p perm " +
                fmt(best->p_adjusted) + ", p_F " + fmt(best->p_f) + ", LOO after " +
                (best->loo_after ? percent(*best->loo_after) : std::string("-")));
  for (const auto& rv : s.rivals) {
    out.push_back("  rival: " + cands[rv.candidate].label() + ": coef " + coef(rv.coefficient) + ", p perm " +
                  fmt(rv.p_adjusted) + ", p_F " + fmt(rv.p_f) + ", LOO after " +
                  (rv.loo_after ? percent(*rv.loo_after) : std::string("-")) + "; paired LOO difference " +
                  fmt(rv.diff_mean, 3) + " +- " + fmt(rv.diff_se, 3) + " (t " + fmt(rv.t, 3) + " < " +
                  fmt(rv.t_critical, 3) + ")");
    out.push_back("    to tell them apart: " + rv.advice + ".");
  }
  return out;
}

std::vector<std::size_t> find_groups(const Dataset& data, const std::string& group_by, std::string& how) {
  const std::size_t n = data.size();
  std::vector<std::string> keys(n);
  if (group_by == "none") {
    how = "none (rows exchangeable)";
    return {};
  }
  if (group_by.empty()) {
    for (std::size_t r = 0; r < n; ++r) {
      const MixInput& x = data.rows[r].input;
      std::ostringstream k;
      k.precision(17);
      k << static_cast<int>(x.aggregate) << '|' << static_cast<int>(x.grading) << '|' << x.density_kg_m3 << '|' << x.fc_pa;
      keys[r] = k.str();
    }
  } else {
    if (!data.table.column(group_by))
      throw dem::InputError(dem::location(data.source, data.table.header_line, group_by) + ": --group-by names no column");
    keys = data.text_column(group_by);
  }
  std::vector<std::string> seen;
  std::vector<std::size_t> g(n);
  for (std::size_t r = 0; r < n; ++r) {
    auto it = std::find(seen.begin(), seen.end(), keys[r]);
    if (it == seen.end()) {
      seen.push_back(keys[r]);
      it = seen.end() - 1;
    }
    g[r] = static_cast<std::size_t>(it - seen.begin());
  }
  if (seen.size() == n) {
    how = group_by.empty() ? "none (no two rows share a mix)" : "none (column " + group_by + " has one value per row)";
    return {};
  }
  if (seen.size() < 2)
    throw dem::InputError(dem::location(data.source, data.table.header_line, group_by.empty() ? "name" : group_by) +
                          ": every row is in one group: whole-group permutations cannot test anything (use --group-by "
                          "none, or a column that splits the rows)");
  how = group_by.empty() ? "detected: rows with the same aggregate, grading, density and fc share a mix (" +
                               std::to_string(seen.size()) + " groups)"
                         : "column " + group_by + " (" + std::to_string(seen.size()) + " groups)";
  return g;
}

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
  rep.candidates = list_candidates(data, options.columns, rep.derived_columns, options.exclude, options.class_effects);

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
  const auto& cands = rep.candidates.candidates;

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

  rep.groups = find_groups(data, options.group_by, rep.grouping);
  if (!rep.groups.empty()) rep.group_count = *std::max_element(rep.groups.begin(), rep.groups.end()) + 1;
  const auto columns = columns_of(rep.candidates, data, rep.base_fit.params);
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
    in.groups = rep.groups;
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
    rivals_of(s, st, cands, data, lm, options.alpha);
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
  const auto loo_before = loo_rel_errors(rep.base_model, data, rep.base_fit, options.refit_loo, rep.groups);
  const auto loo_after =
      added.empty() ? loo_before : loo_rel_errors(model, data, current, options.refit_loo, rep.groups);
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
      if (category) e.levels.push_back(category->levels[j + 1]);
      if (model.parameters[idx].scale == Scale::Log) {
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
