// SPDX-License-Identifier: MIT
#pragma once
/// Closing the loop (issue 5): from the residuals of the base estimator against measured data, find
/// an effect the model lacks, add it, and report the error before and after, refusing effects that
/// the data cannot support.
///
/// Residuals are relative, r = ln(predicted / measured). In the solver coordinates (ln p for the
/// base parameters and category multipliers, k for power-law and exponential exponents) the model
/// ln sigma_pb = ln fc + sum of factor logs is then *linear*: every column of the Jacobian is
/// constant. Two consequences used here:
///   * a candidate's gain in SSE, its leverage and its leave-one-out residuals e_i / (1 - h_ii) have
///     closed forms on the Jacobian, so thousands of permutations cost microseconds each; the
///     reported fits (before, after, every step) are Ceres fits, and tests check that the closed
///     forms agree with Ceres refits;
///   * with Gaussian noise on ln sigma_pb the partial F statistic of a candidate is exactly
///     F(q, n - p - q) distributed; `p_f` is that (unadjusted) p-value.
///
/// Significance (why a permutation test): `p_f` holds for one candidate chosen in advance, but we
/// test every column x form and pick the best, and with 7 rows the Gaussian assumption cannot be
/// checked. The decision uses the Freedman-Lane permutation test (Freedman & Lane 1983; Winkler et
/// al. 2014, NeuroImage 92: the best-behaved method for a covariate in the presence of nuisance
/// regressors): the residuals of the current model are permuted across rows, added back to its fit,
/// and every candidate is refitted; the statistic is the smallest p_f over all candidates (min-p,
/// Westfall & Young 1993 single-step), so the adjusted p-value of a candidate accounts for having
/// searched all of them and for their correlation (power law and exponential on one column are
/// nearly the same candidate, which Bonferroni would count twice). With n! <= the exact limit
/// (n <= 8: Table 2 has 5040 orderings) every permutation is enumerated, otherwise a seeded Monte
/// Carlo sample is drawn and p = (1 + #{p*_min <= p_c}) / (1 + B).
///
/// Forward selection: at each step a candidate is eligible when its adjusted p <= alpha AND its
/// leave-one-out mean |error| improves by at least min_loo_gain (relative) on the same rows; the
/// eligible candidate with the smallest p_f is added (refitted with Ceres with all the base
/// parameters), then the next step tests the remaining columns against the enlarged model. The loop
/// stops at the first step with nothing eligible, so under "no effect at all" the chance of adding
/// anything is at most alpha (first step), reduced further by the LOO margin.
///
/// Refusals: a candidate whose columns are collinear with the current model (rank of the joint
/// Jacobian, analyse_identifiability) is not testable; on Table 2 every grading descriptor is a
/// function of the grading category, and Dmax of the aggregate, so this matters. Also not testable:
/// a candidate that some row alone would determine (leverage 1: its fit would be exact and its LOO
/// undefined), and one that would leave fewer than kMinResidualDof residual degrees of freedom.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "estimator/dataset.hpp"
#include "estimator/diagnostics.hpp"
#include "estimator/fit.hpp"
#include "estimator/model.hpp"

namespace estimator {

/// Residual degrees of freedom a model with its effects must keep: with one, the variance has one
/// degree of freedom (t_0.975 = 12.7, the F test has almost no power); two is the least usable.
inline constexpr std::size_t kMinResidualDof = 2;
/// Effects tested at most when the caller does not say (and the rows allow it).
inline constexpr std::size_t kDefaultMaxEffects = 3;

enum class EffectForm { PowerLaw, Exponential, Category };

/// "power_law", "exponential", "category".
[[nodiscard]] std::string_view to_string(EffectForm form);
/// Accepts power|power_law|exp|exponential|category.
[[nodiscard]] std::optional<EffectForm> parse_effect_form(std::string_view s);

/// One candidate effect: a column and a form, bound as an ExtraFactor (x_ref is the geometric mean
/// of the column for a power law, the arithmetic mean for an exponential, which keeps the base
/// parameters' meaning and conditioning; the exponent k does not depend on x_ref).
struct Candidate {
  std::string column;
  EffectForm form = EffectForm::PowerLaw;
  ExtraFactor factor;
  std::size_t parameters = 1;  ///< 1, or levels - 1 for a category
  bool derived = false;        ///< a grading descriptor (descriptors.hpp), not a column of the file
  /// "(d50_mm/4.47)^k", "exp(k*(age_days-40.2))", "m[cement_type]",
  /// "(age_days/30.1)^k in aggregate=lightweight" (class-restricted).
  [[nodiscard]] std::string label() const;
  /// The class a power law or exponential is confined to; nullptr for an unrestricted one.
  [[nodiscard]] const ClassRestriction* within() const;
};

/// The class of a factor, or nullptr.
[[nodiscard]] const ClassRestriction* restriction(const ExtraFactor& factor);

struct SkippedColumn {
  std::string column;
  std::string reason;
};

struct CandidateList {
  std::vector<Candidate> candidates;
  std::vector<SkippedColumn> skipped;
};

/// The candidates of a data set: for every column other than the six the base model uses, a power
/// law (all values > 0) and an exponential (numeric columns), or a category factor (text columns).
/// Skipped, with the reason: constant columns, non-positive ones for the power law, text columns
/// with one level per row. `columns` (non-empty) restricts the search to those names; then a
/// missing, base-model or constant column is an InputError. `exclude` drops columns from the search
/// (listed as skipped; a name that is not a column is an InputError). `derived` marks derived columns.
/// InputError (file:line: field) for a column that mixes numbers and text or has an empty value,
/// and when no candidate is left ("no candidate columns", listing why each column was skipped).
///
/// class_effects adds, for every numeric candidate column x and every level L of a text column
/// (aggregate, grading, or a text candidate column) with at least kMinClassRows rows, fewer than all,
/// and at least kMinClassRows distinct x values inside it: a power law (x > 0 in the class) and an
/// exponential on x confined to the rows of L (model.hpp ClassRestriction), with x_ref the geometric
/// (power law) or arithmetic (exponential) mean of x inside the class (model.hpp: a shift of the
/// class's level is then orthogonal to it). One parameter, k.
[[nodiscard]] CandidateList list_candidates(const Dataset& data, std::span<const std::string> columns = {},
                                            std::span<const std::string> derived = {},
                                            std::span<const std::string> exclude = {}, bool class_effects = false);

/// Rows and distinct values a class needs before an effect inside it is listed: a slope through
/// three points leaves one degree of freedom inside the class.
inline constexpr std::size_t kMinClassRows = 3;

enum class CandidateStatus {
  Testable,
  Collinear,           ///< its columns lie in the span of the current model's (rank check)
  DeterminedByOneRow,  ///< adding it gives some row leverage 1
  TooFewRows,          ///< fewer than kMinResidualDof residual degrees of freedom would be left
  ColumnInModel,       ///< an effect on this column was added at an earlier step
};
[[nodiscard]] std::string_view to_string(CandidateStatus status);

/// One candidate at one selection step, against the model of that step.
struct CandidateScore {
  std::size_t candidate = 0;  ///< index into CandidateList::candidates
  CandidateStatus status = CandidateStatus::Testable;
  std::string note;           ///< why not testable, or "same fit as <label>"
  /// Share of the covariate's variation the current model's columns already explain (0..1).
  double model_r_squared = 0.0;
  double sse_before = 0.0;    ///< sum of ln(pred/meas)^2 of the current model
  double sse_after = 0.0;     ///< with this candidate added (NaN when not testable)
  double f_statistic = 0.0;   ///< partial F (NaN when not testable)
  double p_f = 1.0;           ///< F(q, n - p - q) p-value, unadjusted (NaN when not testable)
  double p_adjusted = 1.0;    ///< Freedman-Lane max-statistic permutation p-value (NaN when not testable)
  std::optional<double> loo_before;  ///< mean |LOO rel. error| over the step's LOO rows
  std::optional<double> loo_after;
  double loo_gain = 0.0;      ///< 1 - loo_after / loo_before (NaN when undefined)
  std::vector<double> coefficient;   ///< closed-form estimate: k, or multiplier per non-reference level
  std::optional<std::size_t> same_fit_as;  ///< an earlier candidate spanning the same columns
  bool eligible = false;
};

/// A candidate the data cannot tell from the chosen one (ambiguity report). Criterion: the paired
/// difference of the two models' squared leave-one-out ln residuals, d_i = e_rival,i^2 - e_chosen,i^2
/// over the step's LOO rows, has a mean inside t_0.975(m - 1) standard errors of zero (the paired
/// form of Vuong's 1989 test for non-nested models, on out-of-sample errors so that a second
/// parameter buys nothing by itself). Inside that band the data do not say which one predicts better.
struct Rival {
  std::size_t candidate = 0;
  double p_f = 1.0, p_adjusted = 1.0;
  std::optional<double> loo_after;
  double loo_gain = 0.0;
  std::vector<double> coefficient;
  double diff_mean = 0.0;  ///< mean of d_i (ln units squared); > 0: the chosen one predicts better
  double diff_se = 0.0;    ///< its standard error
  double t = 0.0;          ///< diff_mean / diff_se
  double t_critical = 0.0; ///< t_0.975(m - 1)
  /// Correlation of the two candidates' columns once the model's columns are removed (one-parameter
  /// pairs; NaN otherwise).
  double residual_correlation = 0.0;
  std::size_t rows_needed = 0;  ///< rows of this design for a 95 % separation if d_i's mean holds (0: not estimable)
  std::string advice;           ///< what data would tell them apart
};

struct SelectionStep {
  std::size_t model_parameters = 0;  ///< free parameters of the model the step starts from
  double sse_before = 0.0;           ///< its sum of ln(pred/meas)^2
  std::optional<double> loo_before;  ///< its LOO mean |rel. error| over loo_rows
  std::vector<CandidateScore> scores;  ///< testable ones by p_f ascending, then the others
  std::size_t permutations = 0;
  bool exact_permutations = false;
  std::size_t loo_rows = 0;          ///< rows whose LOO error is defined (the LOO comparison's rows)
  std::optional<std::size_t> chosen;  ///< candidate index
  std::string decision;               ///< "added ..." or "stop: ..."
  /// Rivals of the chosen candidate (or of the best testable one when nothing is added) that the data
  /// cannot tell from it; empty when it stands out.
  std::optional<std::size_t> compared;  ///< the candidate the rivals are compared with
  std::vector<Rival> rivals;
  std::string ambiguity;  ///< "" or the sentence saying the data cannot tell them apart
};

/// Errors of one model on all rows; LOO over the rows where it is defined before and after.
struct ErrorSummary {
  std::size_t free_parameters = 0;
  double sse_log = 0.0;  ///< sum of ln(pred/meas)^2
  double mean_abs_rel_error = 0.0;
  double max_abs_rel_error = 0.0;
  std::optional<double> loo_mean_abs_rel_error;
  std::optional<double> loo_max_abs_rel_error;
  std::size_t loo_rows = 0;
};

struct AddedEffect {
  Candidate candidate;
  std::size_t step = 0;  ///< 1-based
  std::vector<std::string> parameter_names;
  std::vector<std::string> levels;           ///< category: the non-reference level of each coefficient
  std::string reference_level;               ///< category only
  std::vector<double> coefficient;           ///< k (power law, exponential) or multiplier per level
  std::vector<std::array<double, 2>> ci95;   ///< t-interval on k, or exp of the t-interval on ln m
  std::vector<double> std_error;             ///< of k, or of ln m (Ceres covariance)
  double p_value = 1.0;                      ///< adjusted permutation p-value at its step
  double p_f = 1.0;
  double loo_gain = 0.0;
};

struct RowResiduals {
  std::string name;
  double measured_pa = 0.0;
  double predicted_before_pa = 0.0, predicted_after_pa = 0.0;
  double rel_before = 0.0, rel_after = 0.0;  ///< (predicted - measured) / measured
  double log_before = 0.0, log_after = 0.0;  ///< ln(predicted / measured)
  std::optional<double> loo_rel_before, loo_rel_after;
  double leverage_before = 0.0, leverage_after = 0.0;
};

struct DiscoverOptions {
  double alpha = 0.05;
  std::optional<std::size_t> max_effects;  ///< unset: as many as the rows allow, at most kDefaultMaxEffects
  double min_loo_gain = 0.10;              ///< required relative drop of the LOO mean |error|
  std::size_t permutations = 999;          ///< Monte Carlo draws when n! exceeds the exact limit
  std::size_t exact_permutation_limit = 40320;  ///< enumerate all n! orderings up to this (n <= 8)
  std::uint64_t seed = 1;
  std::vector<std::string> columns;        ///< restrict the candidates (empty: all)
  std::vector<std::string> exclude;        ///< columns not to search (e.g. a calibration's seed or error column)
  bool derived_descriptors = true;         ///< add fines_pct, d50_mm, dmax_mm from frac_* columns
  /// Also search power laws and exponentials confined to one class (list_candidates, class_effects).
  bool class_effects = true;
  /// Rows that share a mix: "" detects them (rows with the same aggregate, grading, density and fc
  /// form a group when some group has more than one row), "none" treats rows as independent, any
  /// other value names a column whose equal values form the groups. With groups, the permutation test
  /// permutes whole groups and the LOO errors leave out a whole group.
  std::string group_by;
  /// true: the reported LOO errors come from Ceres refits (leave_one_out); false: from the closed
  /// form e_i / (1 - h_ii), which is exact for this model (faster, for studies).
  bool refit_loo = true;
  std::vector<std::size_t> fix_preference = {kFRatio, kCLightweight, kCNofines, kFCrushed, kCDensity};
};

struct DiscoverReport {
  std::string source;
  std::size_t rows = 0;
  Dataset data;                          ///< the input with derived columns
  std::vector<std::string> derived_columns;
  std::vector<std::string> notes;        ///< derived-column and option notes
  CandidateList candidates;
  std::vector<std::string> base_fixed;   ///< base parameters held at their start (unidentifiable)
  std::size_t max_effects = 0;           ///< the limit used
  DiscoverOptions options;

  BoundModel base_model;
  FitResult base_fit;
  BoundModel final_model;
  FitResult final_fit;
  Uncertainty final_uncertainty;
  ErrorSummary before, after;
  std::vector<RowResiduals> residuals;
  std::vector<SelectionStep> steps;
  std::vector<AddedEffect> effects;
  /// Exchangeability groups (one id per row; empty: rows independent) and how they were found.
  std::vector<std::size_t> groups;
  std::size_t group_count = 0;
  std::string grouping;  ///< "none", "detected: same mix (aggregate, grading, density, fc)", "column <c>"
  double elapsed_s = 0.0;
};

/// The ambiguity of step `step` (0-based) as text: one line saying which candidates the data cannot
/// tell apart and why, then one line per rival with its fit, the paired LOO comparison and what data
/// would separate them. Empty when the step has no rival.
[[nodiscard]] std::vector<std::string> ambiguity_lines(const DiscoverReport& report, std::size_t step);

/// The exchangeability groups of a data set for DiscoverOptions::group_by (empty: none); InputError
/// for a missing column, or a column with one value (nothing can be permuted). `how` receives the
/// description.
[[nodiscard]] std::vector<std::size_t> find_groups(const Dataset& data, const std::string& group_by, std::string& how);

/// Runs the loop. InputError for: no candidate columns, a requested column that is missing or
/// constant, a column mixing numbers and text, bad grading fractions, an option out of range
/// (alpha not in (0, 1), min_loo_gain < 0, permutations < 19, max_effects 0), and too few rows:
/// rows - identifiable base parameters - max_effects < kMinResidualDof (the message gives the
/// numbers and the largest max_effects the rows allow).
[[nodiscard]] DiscoverReport discover(const Dataset& data, const DiscoverOptions& options = {});

}  // namespace estimator
