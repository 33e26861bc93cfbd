// SPDX-License-Identifier: MIT
#pragma once
/// The three- and four-point bending test for the generic front ends (lab/test_traits.hpp).
#include <string>
#include <vector>

#include "dem/lab/bending.hpp"
#include "dem/lab/lab_options.hpp"
#include "dem/lab/registry.hpp"
#include "dem/lab/test_traits.hpp"
#include "dem/schema/records.hpp"
#include "dem/text.hpp"
#include "dem/units.hpp"

namespace dem::lab {

struct BendingTraits {
  using Options = BendingOptions;
  using Result = BendingResult;
  using Point = BendingPoint;
  static constexpr LabTest test = LabTest::Bending;
  static constexpr auto member = &LabOptionsSet::bending;
  static constexpr std::string_view schema = "demcal/bending/1";
  static constexpr bool compressive = false;  ///< its strength is a compressive one (the stand-in's law)
  static constexpr std::string_view strength = "flexural_strength_pa";
  static constexpr std::string_view rate_key = "fibre_strain_rate_per_s";
  /// Load on deflection: no stress curve, so a calibration outcome keeps none.
  static constexpr CurveAxes axes{"deflection_m", "midspan deflection", "mm", units::kMillimetre,
                                  "force_n", "load", "kN", 1e3, false};
  static constexpr std::string_view profile_line = "vertical line through midspan (mid-depth), bottom (tension) to top";

  static schema::Table<Options> option_fields() { return schema::bending_option_fields(); }
  /// Layout, spans, rollers and speed as the run used them (/parameters).
  static schema::Table<Result> parameter_fields() { return schema::bending_geometry_fields(); }
  static schema::Table<Result> result_fields() { return schema::bending_result_fields(); }
  static schema::Table<Point> curve_fields() { return schema::bending_curve_fields(); }

  static Result run(const Packing& p, double bulk_density, const MaterialParams& m, const Options& o) {
    return run_bending(p, bulk_density, m, o);
  }
  /// Extreme-fibre strain at the peak, 6 h delta / L^2 (elastic beam).
  static double nominal_strain_at_peak(const Result& r) {
    return r.span_m > 0.0 ? 6.0 * r.height_m * r.deflection_at_peak_m / (r.span_m * r.span_m) : 0.0;
  }
  static std::string progress_text(const BendingProgress& p) {
    return "[loading] deflection " + text::fixed(p.deflection_m * 1e3, 4) + " mm  load " + text::fixed(p.force_n / 1e3, 3) +
           " kN  peak " + text::fixed(p.peak_force_n / 1e3, 3) + " kN  broken bonds " + std::to_string(p.broken);
  }
  /// Variant 0: three-point (bending3), 1: four-point (bending4); the TOML [test] does not apply.
  static Options simulate_options(const UniaxialOptions& /*test_section*/, std::size_t variant) {
    Options o;
    o.layout = variant == 0 ? BendingLayout::ThreePoint : BendingLayout::FourPoint;
    return o;
  }
  /// The supports must fit on the beam: span + 2 roller radii <= beam length (x).
  static std::string check_specimen(const Options& o, const SpecimenGeometry& g) {
    const double span = o.span_m > 0.0 ? o.span_m : 3.0 * g.height_m;
    if (span + 2.0 * o.roller_radius_m <= g.width_m) return {};
    return "span " + text::fixed(span * 1e3, 1) + " mm + 2 roller radii does not fit the beam length (x) " +
           text::fixed(g.width_m * 1e3, 1) + " mm";
  }
  /// Ammeri et al. 2009: compressive vs tensile fibre stress at failure, read by the outermost spheres.
  static std::vector<ReportRow> extra_rows(const Result& r) {
    if (r.profile.spheres.empty()) return {};
    const double bottom = r.profile.stress.front().stress_pa(0, 0), top = r.profile.stress.back().stress_pa(0, 0);
    return {{"bottom_sphere_sxx_mpa", "MPa", "sxx of the lowest sphere (tension side)", bottom / 1e6},
            {"top_sphere_sxx_mpa", "MPa", "sxx of the highest sphere (compression side)", top / 1e6},
            {"compression_to_tension_ratio", "1", "-top / bottom sphere sxx", bottom != 0.0 ? -top / bottom : 0.0}};
  }
};

}  // namespace dem::lab
