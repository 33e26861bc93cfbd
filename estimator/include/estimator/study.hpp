// SPDX-License-Identifier: MIT
#pragma once
/// The honesty study of `discover` (issue 5): over many seeded synthetic draws (synthetic.hpp),
/// how often it finds a hidden effect on the right column, how often it adds a wrong column, how
/// well it recovers the coefficient, and how often it adds anything on null data (no hidden
/// effect), which must be at most about alpha.
///
/// Scenarios (each `draws` draws, 1000 by default: the rates then carry a binomial standard error of
/// at most 1.6 %, 0.7 % near 5 %; draw d of a scenario uses seed + d):
///   power_law / exponential: 12-30 rows, the hidden factor on one of kSyntheticCovariates chosen at
///     random, |k| such that the factor's max/min over the covariate's range is 1.10-1.40 (random
///     sign), noise sigma 1-3 %;
///   power_law_weak: the same with max/min 1.02-1.08, about the size of the noise;
///   null: the same designs without a hidden factor;
///   null_table2 / power_law_table2: the seven Table 2 mixes (7 rows, one effect at most);
///   class_power_law: the power_law design with the factor acting inside one class only (aggregate
///     gravel or crushed, or one cement type), 1 in the other rows.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace estimator {

struct StudyOptions {
  std::size_t draws = 1000;
  std::uint64_t seed = 1;
  double alpha = 0.05;
  double min_loo_gain = 0.10;
  std::size_t permutations = 999;
  std::size_t min_rows = 12, max_rows = 30;
  double noise_min = 0.01, noise_max = 0.03;
  double ratio_min = 1.10, ratio_max = 1.40;
  bool class_effects = true;           ///< DiscoverOptions::class_effects
  std::vector<std::string> scenarios;  ///< names to run (empty: all); InputError for an unknown name
  std::function<void(const std::string&)> progress;  ///< one line per finished scenario (may be empty)
};

struct RecoveredCoefficient {
  double truth = 0.0, estimate = 0.0, ci_low = 0.0, ci_high = 0.0;
};

struct ScenarioResult {
  std::string name, description;
  bool hidden = false;
  std::size_t draws = 0, min_rows = 0, max_rows = 0;
  std::size_t any_added = 0;     ///< draws where at least one effect was added
  /// Draws where the first step's best candidate passed the permutation test alone (whether or not
  /// it also passed the LOO margin): the test's own rejection rate.
  std::size_t significant = 0;
  std::size_t detected = 0;      ///< the hidden column is among the effects added
  std::size_t wrong_column = 0;  ///< an effect on another column was added
  std::map<std::string, std::size_t> wrong_columns;  ///< how often each wrong column was added
  std::size_t right_form = 0;    ///< detected with the hidden form (and, in class scenarios, the hidden class)
  /// Detected in the hidden class (class scenarios) or unrestricted (the others).
  std::size_t right_class = 0;
  std::vector<RecoveredCoefficient> recovered;  ///< detected with the right form
  double before_mean = 0.0, after_mean = 0.0;          ///< mean over draws of the in-sample mean |error|
  double before_loo_mean = 0.0, after_loo_mean = 0.0;  ///< same, leave-one-out

  [[nodiscard]] double any_added_rate() const;
  [[nodiscard]] double significant_rate() const;
  [[nodiscard]] double detection_rate() const;       ///< NaN for null scenarios
  [[nodiscard]] double wrong_column_rate() const;
  [[nodiscard]] double right_form_rate() const;      ///< among detected
  [[nodiscard]] double right_class_rate() const;     ///< among detected
  [[nodiscard]] double coefficient_ratio_mean() const;         ///< mean k_hat / k_true
  [[nodiscard]] double coefficient_abs_rel_error_mean() const; ///< mean |k_hat - k| / |k|
  [[nodiscard]] double ci95_coverage() const;                  ///< share of intervals containing k
};

struct StudyReport {
  std::vector<ScenarioResult> scenarios;
  double elapsed_s = 0.0;
};

[[nodiscard]] StudyReport run_study(const StudyOptions& options);

}  // namespace estimator
