// SPDX-License-Identifier: MIT
#include "dem/io/bending_h5.hpp"

#include "dem/io/h5.hpp"
#include "dem/io/record_h5.hpp"
#include "dem/io/tension_tests_h5.hpp"

namespace dem::io {

void write_bending_h5(const std::filesystem::path& path, const BendingRecord& rec) {
  const lab::BendingResult& r = *rec.result;
  const lab::BendingOptions& o = *rec.options;
  h5::AtomicPath out(path);
  XdmfLayout layout;
  {
    h5::Handle f = h5::create_file(out.tmp());
    write_provenance(f.id(), kBendingSchema, rec.command_line, rec.mix, rec.seed, rec.bulk_density_kg_m3);

    h5::Handle par = h5::create_group(f.id(), "parameters");
    write_material_attrs(par.id(), *rec.material);
    h5::write_attr(par.id(), "layout", std::string(lab::to_string(r.layout)));
    h5::write_attr(par.id(), "span_m", r.span_m);
    h5::write_attr(par.id(), "load_span_m", r.load_span_m);
    h5::write_attr(par.id(), "roller_radius_m", r.roller_radius_m);
    h5::write_attr(par.id(), "fibre_strain_rate_per_s", o.fibre_strain_rate_per_s);
    h5::write_attr(par.id(), "loading_speed_mps", r.loading_speed_mps);
    h5::write_attr(par.id(), "stop_fraction", o.stop_fraction);
    h5::write_attr(par.id(), "max_fibre_strain", o.max_fibre_strain);
    h5::write_attr(par.id(), "time_step_safety", o.time_step_safety);

    write_genesis_group(f.id(), *rec.genesis, *rec.packing);

    h5::Handle sum = h5::create_group(f.id(), "summary");
    h5::write_attr(sum.id(), "ok", static_cast<std::int64_t>(r.ok));
    h5::write_attr(sum.id(), "peak_found", static_cast<std::int64_t>(r.peak_found));
    h5::write_attr(sum.id(), "message", r.message);
    h5::write_attr(sum.id(), "length_m", r.length_m);
    h5::write_attr(sum.id(), "width_m", r.width_m);
    h5::write_attr(sum.id(), "height_m", r.height_m);
    h5::write_attr(sum.id(), "peak_force_n", r.peak_force_n);
    h5::write_attr(sum.id(), "deflection_at_peak_m", r.deflection_at_peak_m);
    h5::write_attr(sum.id(), "flexural_strength_pa", r.flexural_strength_pa);
    h5::write_attr(sum.id(), "stiffness_n_per_m", r.stiffness_n_per_m);
    h5::write_attr(sum.id(), "failure_x_m", r.failure_x_m);
    h5::write_attr(sum.id(), "failure_offset_m", r.failure_offset_m);
    h5::write_attr(sum.id(), "force_imbalance_at_peak", r.force_imbalance_at_peak);
    h5::write_attr(sum.id(), "bonds_broken_tension_at_peak", static_cast<std::int64_t>(r.broken_tension_at_peak));
    h5::write_attr(sum.id(), "bonds_broken_shear_at_peak", static_cast<std::int64_t>(r.broken_shear_at_peak));
    h5::write_attr(sum.id(), "particles", static_cast<std::int64_t>(r.particles));
    h5::write_attr(sum.id(), "bonds", static_cast<std::int64_t>(r.bonds));
    h5::write_attr(sum.id(), "bonds_broken_tension", static_cast<std::int64_t>(r.broken_tension));
    h5::write_attr(sum.id(), "bonds_broken_shear", static_cast<std::int64_t>(r.broken_shear));
    h5::write_attr(sum.id(), "steps", static_cast<std::int64_t>(r.steps));
    h5::write_attr(sum.id(), "relax_steps", static_cast<std::int64_t>(r.relax_steps));
    h5::write_attr(sum.id(), "dt_s", r.dt_s);
    h5::write_attr(sum.id(), "wall_seconds", r.wall_seconds);
    h5::write_attr(sum.id(), "threads", static_cast<std::int64_t>(r.threads));

    h5::Handle cur = h5::create_group(f.id(), "curve");
    const std::size_t n = r.curve.size();
    std::vector<double> defl(n), travel(n), load(n), support(n), t(n);
    std::vector<std::int64_t> step(n), bt(n), bs(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& c = r.curve[i];
      defl[i] = c.deflection_m;
      travel[i] = c.roller_travel_m;
      load[i] = c.force_n;
      support[i] = c.support_force_n;
      t[i] = c.time_s;
      step[i] = static_cast<std::int64_t>(c.step);
      bt[i] = static_cast<std::int64_t>(c.broken_tension);
      bs[i] = static_cast<std::int64_t>(c.broken_shear);
    }
    h5::write_vector(cur.id(), "deflection_m", defl, "m");
    h5::write_vector(cur.id(), "roller_travel_m", travel, "m");
    h5::write_vector(cur.id(), "force_n", load, "N");
    h5::write_vector(cur.id(), "support_force_n", support, "N");
    h5::write_vector(cur.id(), "time_s", t, "s");
    h5::write_vector(cur.id(), "step", step, "1");
    h5::write_vector(cur.id(), "broken_tension", bt, "1");
    h5::write_vector(cur.id(), "broken_shear", bs, "1");

    write_profile_group(f.id(), r.profile);  // nothing without measurement spheres
    layout = write_breaks_and_state(f.id(), r.breaks, r.final_position_m, r.final_velocity_mps, r.radius_m,
                                    r.bond_ends, r.bond_status, r.states);
    h5::flush_file(f, out.tmp());
  }
  out.commit();
  write_xdmf(path, layout);
}

}  // namespace dem::io
