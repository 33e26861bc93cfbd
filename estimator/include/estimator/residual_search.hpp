// SPDX-License-Identifier: MIT
#pragma once
/// The residual analysis of discover on any model's log residuals (used by `demcal validate` on
/// DEM vs lab, issue 16): r_i = ln(model_i / measured_i) per row of a descriptor table, a model
/// that is one global scale (ln s = mean r), and one forward step over the table's other columns
/// with the same catalogue (power law, exponential, category, optionally class-restricted), the same
/// family-wise Freedman-Lane permutation test, LOO gain and ambiguity report as discover.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "estimator/dataset.hpp"
#include "estimator/discover.hpp"

namespace estimator {

struct ResidualSearchOptions {
  double alpha = 0.05;
  double min_loo_gain = 0.10;
  std::size_t permutations = 999;
  std::size_t exact_permutation_limit = 40320;
  std::uint64_t seed = 1;
  std::vector<std::string> exclude;  ///< columns not to search
  bool class_effects = false;
};

struct ResidualSearchResult {
  std::size_t rows = 0;
  CandidateList candidates;
  SelectionStep step;  ///< the ranking against the scale-only model, its decision and rivals
  /// Errors of the model (no correction), of model x s, and of model x s x the added effect (= scaled
  /// when nothing is added); LOO over the rows where all are defined.
  ErrorSummary raw, scaled, with_effect;
  double scale = 1.0;  ///< exp(-mean r): the factor that makes the model right on average
  std::optional<std::size_t> added;  ///< candidate index
};

/// Runs the step. `descriptors` is a data set in the discover layout (its pb_strength_mpa column is
/// not used); `log_residuals` has one finite value per row. InputError when the sizes differ, fewer
/// than 4 rows, or no candidate column.
[[nodiscard]] ResidualSearchResult search_residuals(const Dataset& descriptors, std::span<const double> log_residuals,
                                                    const ResidualSearchOptions& options = {});

}  // namespace estimator
