// SPDX-License-Identifier: MIT
#pragma once
/// The uniaxial compression test for the generic front ends (lab/test_traits.hpp).
#include <string>

#include "dem/lab/lab_options.hpp"
#include "dem/lab/registry.hpp"
#include "dem/lab/test_traits.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/schema/records.hpp"
#include "dem/text.hpp"
#include "dem/units.hpp"

namespace dem::lab {

struct UniaxialTraits {
  using Options = UniaxialOptions;
  using Result = UniaxialResult;
  using Point = CurvePoint;
  static constexpr LabTest test = LabTest::Uniaxial;
  static constexpr auto member = &LabOptionsSet::uniaxial;
  static constexpr std::string_view schema = "demcal/uniaxial/1";
  static constexpr bool compressive = true;  ///< its strength is a compressive one (the stand-in's law)
  static constexpr std::string_view strength = "peak_stress_pa";
  static constexpr std::string_view rate_key = "strain_rate_per_s";
  static constexpr CurveAxes axes{"strain", "axial strain", "%", 0.01, "stress_pa", "axial stress", "MPa", units::kMPa};
  static constexpr std::string_view profile_line = "x through the centre at mid-height";

  static schema::Table<Options> option_fields() { return schema::uniaxial_option_fields(); }
  static schema::Table<Result> parameter_fields() { return {}; }
  static schema::Table<Result> result_fields() { return schema::uniaxial_result_fields(); }
  static schema::Table<Point> curve_fields() { return schema::uniaxial_curve_fields(); }

  static Result run(const Packing& p, double bulk_density, const MaterialParams& m, const Options& o) {
    return run_uniaxial(p, bulk_density, m, o);
  }
  static double nominal_strain_at_peak(const Result& r) { return r.strain_at_peak; }
  static std::string progress_text(const UniaxialProgress& p) {
    return "[loading] strain " + text::fixed(100.0 * p.strain, 4) + " %  stress " + text::fixed(p.stress_pa / 1e6, 2) +
           " MPa  peak " + text::fixed(p.peak_stress_pa / 1e6, 2) + " MPa  broken bonds " + std::to_string(p.broken);
  }
  /// The TOML [test] section is this test's options.
  static Options simulate_options(const UniaxialOptions& test_section, std::size_t /*variant*/) { return test_section; }
};

}  // namespace dem::lab
