// SPDX-License-Identifier: MIT
#pragma once
/// The parameter file written by `demcal estimator fit --save FILE` and read by `predict --params`:
/// a small JSON object
///   {"format": "demcal-estimator-params", "version": 1, "residual": "absolute",
///    "params": {"c_lightweight": 2438.1, "f_crushed": 1.04, ...},        // kg/m^3 or dimensionless
///    "units": {...}, "fixed": ["f_ratio"], "source": "...", "rows": 7,
///    "range": {"density_kg_m3": [1200, 2430], "fc_mpa": [10.7, 53.3]},
///    "categories": ["crushed/A", ...]}
/// "range" and "categories" describe the fitted data so that predict can warn on extrapolation.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "estimator/fit.hpp"
#include "estimator/model.hpp"

namespace estimator {

inline constexpr std::string_view kParamsFormat = "demcal-estimator-params";
inline constexpr int kParamsVersion = 1;

struct SavedParams {
  BaseParams params;
  ResidualKind residual = ResidualKind::Absolute;
  std::vector<std::string> fixed;
  std::string source;      ///< data file the parameters were fitted on ("" if unknown)
  std::size_t rows = 0;
  std::optional<std::pair<double, double>> density_range_kg_m3;
  std::optional<std::pair<double, double>> fc_range_pa;
  std::vector<std::string> categories;  ///< "aggregate/grading" pairs seen in the data
};

/// The published Table 3 parameters, described as such.
[[nodiscard]] SavedParams paper_saved_params();
/// Fitted parameters of the base model with the range of the data they were fitted on.
[[nodiscard]] SavedParams make_saved_params(const Dataset& data, const FitResult& fit,
                                            const std::vector<std::string>& fixed_names);

[[nodiscard]] std::string to_json_text(const SavedParams& saved);
/// InputError (naming `source` and the key) on malformed JSON, a wrong format/version, a missing or
/// non-positive parameter, an unknown residual kind.
[[nodiscard]] SavedParams parse_params(std::string_view text, const std::filesystem::path& source);
[[nodiscard]] SavedParams load_params(const std::filesystem::path& path);

/// Plain-language warnings when `x` lies outside the data the parameters were fitted on.
[[nodiscard]] std::vector<std::string> extrapolation_warnings(const SavedParams& saved, const MixInput& x);

}  // namespace estimator
