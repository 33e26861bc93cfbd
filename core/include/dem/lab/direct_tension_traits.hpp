// SPDX-License-Identifier: MIT
#pragma once
/// The direct tension test for the generic front ends (lab/test_traits.hpp).
#include <string>

#include "dem/lab/direct_tension.hpp"
#include "dem/lab/lab_options.hpp"
#include "dem/lab/registry.hpp"
#include "dem/lab/test_traits.hpp"
#include "dem/schema/records.hpp"
#include "dem/text.hpp"
#include "dem/units.hpp"

namespace dem::lab {

struct DirectTensionTraits {
  using Options = DirectTensionOptions;
  using Result = DirectTensionResult;
  using Point = LoadPoint;
  static constexpr LabTest test = LabTest::DirectTension;
  static constexpr auto member = &LabOptionsSet::tension;
  static constexpr std::string_view schema = "demcal/tension/1";
  static constexpr bool compressive = false;  ///< its strength is a compressive one (the stand-in's law)
  static constexpr std::string_view strength = "tensile_strength_pa";
  static constexpr std::string_view rate_key = "strain_rate_per_s";
  static constexpr CurveAxes axes{"displacement_m", "grip opening", "mm", units::kMillimetre,
                                  "stress_pa", "tensile stress F/A", "MPa", units::kMPa};
  static constexpr std::string_view profile_line = "x through the axis at mid-height";

  static schema::Table<Options> option_fields() { return schema::tension_option_fields(); }
  static schema::Table<Result> parameter_fields() { return {}; }
  static schema::Table<Result> result_fields() { return schema::tension_result_fields(); }
  static schema::Table<Point> curve_fields() { return schema::tension_curve_fields(); }

  static Result run(const Packing& p, double bulk_density, const MaterialParams& m, const Options& o) {
    return run_direct_tension(p, bulk_density, m, o);
  }
  static double nominal_strain_at_peak(const Result& r) { return r.strain_at_peak; }
  static std::string progress_text(const LoadProgress& p) {
    return "[loading] opening " + text::fixed(p.displacement_m * 1e3, 4) + " mm  force " + text::fixed(p.force_n / 1e3, 3) +
           " kN  peak " + text::fixed(p.peak_force_n / 1e3, 3) + " kN  broken bonds " + std::to_string(p.broken);
  }
  /// Its own loading rate and limits; the stop fraction and time-step safety of the TOML [test].
  static Options simulate_options(const UniaxialOptions& test_section, std::size_t /*variant*/) {
    return with_stop_rule_of<Options>(test_section);
  }
};

}  // namespace dem::lab
