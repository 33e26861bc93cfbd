// SPDX-License-Identifier: MIT
#pragma once
/// What every front end needs of one lab test, written once in the test's own traits header
/// (lab/<test>_traits.hpp) and read by the generic front ends (lab/lab_tests.hpp): `demcal simulate`
/// (its JSON, text table, flags and plot), the HDF5 record (dem/io/lab_h5.hpp), the calibration
/// tasks (calib/task.hpp) and the curve plots (calib/curve_plots.hpp). The types here are what a
/// traits struct is made of; the list of the tests' traits is lab/lab_tests.hpp.
///
/// A traits struct T holds:
///   using Options, Result, Point;             the test's options, result and curve point
///   static constexpr LabTest test;            its registry line (lab/registry.hpp)
///   static constexpr auto member;             &LabOptionsSet::<its options> (lab/lab_options.hpp)
///   static constexpr std::string_view schema; HDF5 layout name "demcal/<test>/1"
///   option_fields(), result_fields(), curve_fields(): its field tables (dem/schema/records.hpp)
///   parameter_fields(): result fields that go to HDF5 /parameters (what the run used; may be empty)
///   static constexpr std::string_view strength; result field key of its strength (outcomes)
///   static constexpr bool compressive;        its strength is compressive (calibration stand-in law)
///   static constexpr std::string_view rate_key; option field key `simulate --strain-rate-per-s` sets
///   static constexpr CurveAxes axes;          its curve as plotted (and kept in calibration outcomes)
///   static constexpr std::string_view profile_line; where its measurement spheres lie
///   run(packing, bulk density, material, options) -> Result
///   nominal_strain_at_peak(result)            the outcome's strain_at_peak
///   progress_text(progress)                   one progress line of `simulate`
///   simulate_options(test_section, variant)   its options before the flags: TOML [test], the variant
/// and may hold (detected with `requires`):
///   check_specimen(options, geometry) -> std::string   a problem of the specimen for these options
///   profile_columns(result, packing) -> ProfileColumns extra per-sphere columns of the profile
///   extra_rows(result) -> std::vector<ReportRow>       extra report rows (display units)
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "dem/schema/field.hpp"

namespace dem::lab {

/// A test's curve as plotted: the x and y fields of its curve table (by key) with the axis label
/// and display unit (value in display unit = SI / scale).
struct CurveAxes {
  std::string_view x, x_label, x_unit;
  double x_scale = 1.0;
  std::string_view y, y_label, y_unit;
  double y_scale = 1.0;
  bool in_outcome = true;  ///< a calibration outcome keeps this curve (SI) for the curve plots
};

/// One row of a report: key (with the display unit, e.g. "peak_stress_mpa"), the unit, the value
/// in that unit and the field's one-line doc.
struct ReportRow {
  std::string key, unit, doc;
  schema::Value value;
};

/// Extra per-sphere columns of a test's stress profile (the Brazilian test's elastic closed form):
/// HDF5 `/profile/<name>` (spheres x columns, `units`), and, for each column with a JSON key, the
/// JSON `profile.spheres[k][key]` = value / 1e6 (MPa).
struct ProfileColumns {
  std::string_view name, units;
  std::vector<std::string_view> json_keys;  ///< one per column; empty: HDF5 only
  std::vector<double> values;               ///< row-major, spheres x json_keys.size(), Pa
};

}  // namespace dem::lab
