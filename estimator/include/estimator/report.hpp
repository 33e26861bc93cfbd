// SPDX-License-Identifier: MIT
#pragma once
/// The whole `demcal estimator fit` analysis of the base five-factor model on one data set: the
/// paper's published parameters evaluated, a fit as the paper did it (all five free from its start),
/// our identifiable fit (parameters the data cannot separate held at their start value) and the
/// diagnostics of diagnostics.hpp. The CLI only formats this.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "estimator/dataset.hpp"
#include "estimator/diagnostics.hpp"
#include "estimator/fit.hpp"
#include "estimator/model.hpp"

namespace estimator {

struct EstimatorOptions {
  ResidualKind residual = ResidualKind::Absolute;
  BaseParams start = kPaperInitial;
  /// Order in which parameters are held fixed when the data cannot separate them: f_ratio first
  /// (a pure multiplier, start value 1, so c_density then carries f_ratio * c_density).
  std::vector<std::size_t> fix_preference = {kFRatio, kCLightweight, kCNofines, kFCrushed, kCDensity};
  MultiStartOptions multi_start{};
};

/// An identifiable quantity of the reported fit with its standard error (NaN when unavailable).
struct IdentifiableQuantity {
  std::string name;   ///< a parameter name, or "f_ratio*c_density" for a product of a fixed and a free one
  std::string unit;
  double value = 0.0;
  double std_error = 0.0;
  double rel_std_error = 0.0;
};

struct EstimatorReport {
  std::string source;
  std::size_t rows = 0;
  ResidualKind residual = ResidualKind::Absolute;
  BoundModel model;

  BaseParams paper_params = kPaperTable3;
  Evaluation paper;                 ///< published Table 3 on this data

  FitResult paper_style_fit;        ///< all five free, from `start` (the paper's procedure)
  Evaluation paper_style;

  FitResult fit;                    ///< the reported fit: `fixed` chosen by choose_fixed
  Evaluation own;
  std::vector<std::string> fixed_names;

  Identifiability at_start;         ///< all five columns at the start point
  Identifiability at_optimum;       ///< all five columns at the reported optimum
  Identifiability free_at_optimum;  ///< the free columns only (should be full rank)
  Uncertainty uncertainty;
  std::vector<IdentifiableQuantity> identifiable;
  std::vector<double> leverage;     ///< per row
  LooResult loo;
  MultiStartResult starts_free;     ///< all five free
  MultiStartResult starts_fixed;    ///< the reported (identifiable) fit
  /// Spread (max / min) of f_ratio*c_density over the free starts that reached the best SSE.
  double free_product_spread = 0.0;
  double multi_start_spread = 0.0;  ///< MultiStartOptions::log_spread used
  double elapsed_s = 0.0;
};

/// Runs the analysis; DEM_ASSERT on an empty data set (load_dataset rejects those).
[[nodiscard]] EstimatorReport run_estimator(const Dataset& data, const EstimatorOptions& options = {});

/// The parameter names of a group of indices, e.g. {"f_ratio", "c_density"}.
[[nodiscard]] std::vector<std::string> names_of(const BoundModel& model, const std::vector<std::size_t>& group);

}  // namespace estimator
