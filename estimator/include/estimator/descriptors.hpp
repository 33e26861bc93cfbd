// SPDX-License-Identifier: MIT
#pragma once
/// Covariates derived from the grading columns of a data set (frac_<lower mm>_<upper mm>, mass %),
/// for `discover`. The passing curve is linear in the diameter within each fraction (mass spread
/// uniformly over d between its sieves, as dem/grading.hpp assumes for particle sizes), so
///   passing(d) = sum over fractions of mass% * clamp((d - lower) / (upper - lower), 0, 1).
/// Definitions:
///   fines_pct = passing(4 mm): the mass % of sand (< 4 mm), the part that "no-fines" concrete omits;
///   d50_mm    = the d with passing(d) = 50 % (first crossing; inside a fraction, linear);
///   dmax_mm   = the upper sieve of the coarsest fraction with mass > 0.
#include <string>
#include <string_view>
#include <vector>

#include "dem/mix.hpp"
#include "estimator/dataset.hpp"

namespace estimator {

inline constexpr std::string_view kFinesColumn = "fines_pct";
inline constexpr std::string_view kD50Column = "d50_mm";
inline constexpr std::string_view kDmaxColumn = "dmax_mm";
/// Sieve that separates fines (sand) from coarse aggregate in fines_pct.
inline constexpr double kFinesSieveM = 4e-3;
/// Fractions must sum to 100 % within this (as dem::load_mix_table checks).
inline constexpr double kFractionSumTolerancePercent = 0.5;

struct GradingDescriptors {
  double fines_percent = 0.0;  ///< mass % passing kFinesSieveM
  double d50_m = 0.0;
  double dmax_m = 0.0;
};

/// Mass % passing diameter d (m) for fractions in any order; shares are normalised to their sum.
[[nodiscard]] double passing_percent(const std::vector<dem::SieveFraction>& fractions, double d_m);

/// The three descriptors; DEM_ASSERT on a total mass <= 0 (with_grading_descriptors checks input).
[[nodiscard]] GradingDescriptors grading_descriptors(const std::vector<dem::SieveFraction>& fractions);

struct DerivedColumns {
  Dataset data;                      ///< the input with the derived columns appended
  std::vector<std::string> added;    ///< names of the columns added, in order
  std::vector<std::string> notes;    ///< why a descriptor was not added
};

/// Appends fines_pct, d50_mm and dmax_mm when the data set has frac_* columns (a descriptor whose
/// name is already a column is not added, with a note). InputError (file:line: field) when a
/// fraction is negative or the fractions of a row do not sum to 100 +- 0.5 %, or when frac_*
/// columns overlap. Without frac_* columns, returns the data unchanged.
[[nodiscard]] DerivedColumns with_grading_descriptors(const Dataset& data);

}  // namespace estimator
