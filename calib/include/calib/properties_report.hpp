// SPDX-License-Identifier: MIT
#pragma once
/// The report of a multi-property calibration (calib/properties.hpp) as the CLI prints it: one JSON
/// object, or a headline and two tables (stages; targets). `demcal calibrate-properties` only
/// prints what these return; the per-evaluation progress lines use the same value format.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "calib/properties.hpp"
#include "dem/text.hpp"

namespace calib {

/// What the report says about the run beyond the result (the command's settings).
struct PropertiesReportContext {
  std::string tensile_test;  ///< "tension" | "brazilian"
  std::size_t seeds = 0;
  std::string resolution;    ///< "coarse" or "2000 particles"
  std::string backend;       ///< "dem" | "standin"
  std::string h5;            ///< the HDF5 record ("" without --h5)
};

/// A signed relative error: "+1.23 %", "n/a" for NaN.
inline constexpr dem::text::PercentStyle kSignedPercent{2, "n/a", true, false, " %"};

/// A property / parameter in its display unit: "31.20 GPa", "0.187", "4.125 MPa"; "n/a" for NaN.
[[nodiscard]] std::string show(MacroProperty p, double si);
[[nodiscard]] std::string show(CalibratedParameter p, double si);

/// The JSON object of `--json` (SI where a key says `_si`, else the unit in the key; null = not measured).
[[nodiscard]] nlohmann::json properties_report_json(const PropertyCalibrationResult& r, const PropertiesReportContext& c);
/// The headline, the stages table and the targets table.
[[nodiscard]] std::string properties_report_text(const PropertyCalibrationResult& r);

}  // namespace calib
