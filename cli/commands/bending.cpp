// SPDX-License-Identifier: MIT
/// `demcal simulate --test bending3|bending4` (see bending.hpp).
#include "bending.hpp"

#include <iostream>

#include "../output.hpp"
#include "calib/curve_plots.hpp"
#include "dem/error.hpp"
#include "dem/io/bending_h5.hpp"

namespace demcal::cli {

int run_bending_command(BendingRun run) {
  const dem::Packing& packing = *run.packing;
  run.options.progress = [&](const dem::lab::BendingProgress& p) {
    if (run.progress)
      run.progress("[loading] deflection " + fixed(p.deflection_m * 1e3, 4) + " mm  load " + fixed(p.force_n / 1e3, 3) +
                   " kN  peak " + fixed(p.peak_force_n / 1e3, 3) + " kN  broken bonds " + std::to_string(p.broken));
  };
  const dem::lab::BendingResult r =
      dem::lab::run_bending(packing, run.mix->density_kg_m3, *run.material, run.options);
  if (!r.ok) throw dem::RunError(r.message);
  if (!r.peak_found) std::cerr << "warning: " << r.message << '\n';
  if (!run.h5.empty()) {
    dem::io::BendingRecord rec{run.mix->name, run.command_line, run.seed, run.mix->density_kg_m3, run.genesis, &packing,
                               run.material, &run.options, &r};
    dem::io::write_bending_h5(run.h5, rec);
  }
  if (!run.plot.empty())
    calib::write_curve_plot(run.plot,
                            run.mix->name + ": " + (r.layout == dem::lab::BendingLayout::ThreePoint ? "three" : "four") +
                                "-point bending (seed " + std::to_string(run.seed) + ")",
                            calib::CurveKind::LoadDeflection, {calib::bending_curve(r, "")});
  const double total_s = r.wall_seconds + packing.wall_seconds;
  const std::string test = r.layout == dem::lab::BendingLayout::ThreePoint ? "bending3" : "bending4";
  if (run.json) {
    nlohmann::json j{{"test", test},
                     {"mix", run.mix->name},
                     {"pb_strength_mpa", run.pb_strength_pa / 1e6},
                     {"peak_force_kn", r.peak_force_n / 1e3},
                     {"flexural_strength_mpa", r.flexural_strength_pa / 1e6},
                     {"deflection_at_peak_mm", r.deflection_at_peak_m * 1e3},
                     {"stiffness_kn_per_mm", r.stiffness_n_per_m / 1e6},
                     {"failure_x_mm", r.failure_x_m * 1e3},
                     {"failure_offset_mm", r.failure_offset_m * 1e3},
                     {"force_imbalance_at_peak", r.force_imbalance_at_peak},
                     {"peak_found", r.peak_found},
                     {"length_mm", r.length_m * 1e3},
                     {"width_mm", r.width_m * 1e3},
                     {"height_mm", r.height_m * 1e3},
                     {"span_mm", r.span_m * 1e3},
                     {"load_span_mm", r.load_span_m * 1e3},
                     {"roller_radius_mm", r.roller_radius_m * 1e3},
                     {"loading_speed_mm_per_s", r.loading_speed_mps * 1e3},
                     {"particles", r.particles},
                     {"bonds", r.bonds},
                     {"bonds_broken_tension", r.broken_tension},
                     {"bonds_broken_shear", r.broken_shear},
                     {"bonds_broken_tension_at_peak", r.broken_tension_at_peak},
                     {"bonds_broken_shear_at_peak", r.broken_shear_at_peak},
                     {"steps", r.steps},
                     {"relax_steps", r.relax_steps},
                     {"genesis_steps", packing.steps},
                     {"dt_s", r.dt_s},
                     {"resolution", std::string(dem::to_string(run.genesis->resolution))},
                     {"porosity", packing.porosity},
                     {"cutoff_mm", packing.cutoff_m * 1e3},
                     {"size_scale", packing.size_scale},
                     {"genesis_seconds", packing.wall_seconds},
                     {"test_seconds", r.wall_seconds},
                     {"wall_seconds", total_s},
                     {"threads", r.threads},
                     {"seed", run.seed}};
    if (!r.profile.spheres.empty()) {
      j["profile"] = profile_json(r.profile, "vertical line through midspan (mid-depth), bottom (tension) to top");
      // Ammeri et al. 2009: compressive vs tensile fibre stress at failure, read by the outermost spheres.
      const double bottom = r.profile.stress.front().stress_pa(0, 0), top = r.profile.stress.back().stress_pa(0, 0);
      j["bottom_sphere_sxx_mpa"] = bottom / 1e6;
      j["top_sphere_sxx_mpa"] = top / 1e6;
      j["compression_to_tension_ratio"] = bottom != 0.0 ? -top / bottom : 0.0;
    }
    if (!run.h5.empty()) j["h5"] = run.h5;
    print_json(j);
    return 0;
  }
  TextTable t;
  t.header = {"quantity", "value"};
  t.rows = {{"test", std::string(dem::lab::to_string(r.layout)) + " bending"},
            {"mix", run.mix->name},
            {"bond strength sigma_pb [MPa]", fixed(run.pb_strength_pa / 1e6, 2)},
            {"beam L x b x h [mm], span / load span [mm]",
             fixed(r.length_m * 1e3, 1) + " x " + fixed(r.width_m * 1e3, 1) + " x " + fixed(r.height_m * 1e3, 1) + ", " +
                 fixed(r.span_m * 1e3, 1) + " / " + fixed(r.load_span_m * 1e3, 1)},
            {"particles / bonds", std::to_string(r.particles) + " / " + std::to_string(r.bonds)},
            {"peak load [kN]", fixed(r.peak_force_n / 1e3, 3)},
            {"flexural strength [MPa]", fixed(r.flexural_strength_pa / 1e6, 3)},
            {"net deflection at peak [mm]", fixed(r.deflection_at_peak_m * 1e3, 4)},
            {"stiffness F/delta [kN/mm]", fixed(r.stiffness_n_per_m / 1e6, 2)},
            {"failure x / offset from midspan [mm]", fixed(r.failure_x_m * 1e3, 1) + " / " + fixed(r.failure_offset_m * 1e3, 1)},
            {"bonds broken tension / shear (at peak)", std::to_string(r.broken_tension) + " / " + std::to_string(r.broken_shear) +
                                                         " (" + std::to_string(r.broken_tension_at_peak) + " / " +
                                                         std::to_string(r.broken_shear_at_peak) + ")"},
            {"load / support imbalance at peak [%]", fixed(100.0 * r.force_imbalance_at_peak, 2) +
                                                        (r.force_imbalance_at_peak < 0.02 ? " (quasi-static)" : " (dynamic!)")},
            {"steps (genesis / test)", std::to_string(packing.steps) + " / " + std::to_string(r.steps)},
            {"wall time [s] (threads)", fixed(total_s, 2) + " (" + std::to_string(r.threads) + ")"}};
  for (std::size_t k = 0; k < r.profile.spheres.size(); ++k)
    t.rows.push_back({"sphere z = " + fixed(r.profile.spheres[k].centre_m.z * 1e3, 1) + " mm at midspan: sxx [MPa]",
                      fixed(r.profile.stress[k].stress_pa(0, 0) / 1e6, 3)});
  std::cout << t.render();
  if (!run.h5.empty()) std::cout << "results: " << run.h5 << '\n';
  return 0;
}

}  // namespace demcal::cli
