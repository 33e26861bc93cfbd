// SPDX-License-Identifier: MIT
#pragma once
/// The Brazilian test for the generic front ends (lab/test_traits.hpp).
#include <string>

#include "dem/lab/brazilian.hpp"
#include "dem/lab/lab_options.hpp"
#include "dem/lab/registry.hpp"
#include "dem/lab/test_traits.hpp"
#include "dem/schema/records.hpp"
#include "dem/text.hpp"
#include "dem/units.hpp"

namespace dem::lab {

struct BrazilianTraits {
  using Options = BrazilianOptions;
  using Result = BrazilianResult;
  using Point = LoadPoint;
  static constexpr LabTest test = LabTest::Brazilian;
  static constexpr auto member = &LabOptionsSet::brazilian;
  static constexpr std::string_view schema = "demcal/brazilian/1";
  static constexpr bool compressive = false;  ///< its strength is a compressive one (the stand-in's law)
  static constexpr std::string_view strength = "tensile_strength_pa";
  static constexpr std::string_view rate_key = "loading_rate_per_s";
  static constexpr CurveAxes axes{"displacement_m", "platen closure", "mm", units::kMillimetre,
                                  "stress_pa", "splitting stress 2F/(πDt)", "MPa", units::kMPa};
  static constexpr std::string_view profile_line = "loaded diameter (x through the centre, mid-thickness)";

  static schema::Table<Options> option_fields() { return schema::brazilian_option_fields(); }
  static schema::Table<Result> parameter_fields() { return {}; }
  static schema::Table<Result> result_fields() { return schema::brazilian_result_fields(); }
  static schema::Table<Point> curve_fields() { return schema::brazilian_curve_fields(); }

  static Result run(const Packing& p, double bulk_density, const MaterialParams& m, const Options& o) {
    return run_brazilian(p, bulk_density, m, o);
  }
  /// Platen closure / D at the peak.
  static double nominal_strain_at_peak(const Result& r) {
    return r.diameter_m > 0.0 ? r.displacement_at_peak_m / r.diameter_m : 0.0;
  }
  static std::string progress_text(const LoadProgress& p) {
    return "[loading] closure " + text::fixed(p.displacement_m * 1e3, 4) + " mm  force " + text::fixed(p.force_n / 1e3, 3) +
           " kN  peak " + text::fixed(p.peak_force_n / 1e3, 3) + " kN  broken bonds " + std::to_string(p.broken);
  }
  /// Its own loading rate and limits; the stop fraction and time-step safety of the TOML [test].
  static Options simulate_options(const UniaxialOptions& test_section, std::size_t /*variant*/) {
    return with_stop_rule_of<Options>(test_section);
  }
  /// The elastic closed form the profile is compared with, averaged over each sphere, same load.
  static ProfileColumns profile_columns(const Result& r, const Packing& packing) {
    ProfileColumns c{"elastic_stress_pa", "Pa (xx, yy, xy of the Hertz disc solution averaged over the sphere)",
                     {"elastic_sxx_mpa", "elastic_syy_mpa", ""}, {}};
    const double cx = packing.box_min_m.x, cy = packing.box_min_m.y;
    for (const auto& s : r.profile.spheres) {
      const auto e = brazilian_elastic_stress_in_sphere(r.profile.load_n, r.diameter_m, r.thickness_m, s.centre_m.x - cx,
                                                        s.centre_m.y - cy, s.radius_m);
      c.values.insert(c.values.end(), {e.xx, e.yy, e.xy});
    }
    return c;
  }
};

}  // namespace dem::lab
