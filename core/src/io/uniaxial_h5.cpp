// SPDX-License-Identifier: MIT
#include "dem/io/uniaxial_h5.hpp"

#include <chrono>
#include <ctime>

#include "dem/io/h5.hpp"
#include "dem/io/record_h5.hpp"
#include "dem/io/tension_tests_h5.hpp"

namespace dem::io {
namespace {

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

void write_vec3(hid_t g, const std::string& name, const std::vector<Vec3>& v, const char* units) {
  std::vector<double> flat;
  flat.reserve(3 * v.size());
  for (const auto& x : v) {
    flat.push_back(x.x);
    flat.push_back(x.y);
    flat.push_back(x.z);
  }
  h5::write_matrix(g, name, flat, v.size(), 3, units);
}

}  // namespace

void write_material_attrs(hid_t g, const MaterialParams& m) {
  using h5::write_attr;
  write_attr(g, "contact_effective_modulus_pa", m.contact.effective_modulus_pa);
  write_attr(g, "contact_stiffness_ratio", m.contact.stiffness_ratio);
  write_attr(g, "contact_friction", m.contact.friction);
  write_attr(g, "bond_radius_multiplier", m.bond.radius_multiplier);
  write_attr(g, "bond_effective_modulus_pa", m.bond.effective_modulus_pa);
  write_attr(g, "bond_stiffness_ratio", m.bond.stiffness_ratio);
  write_attr(g, "bond_moment_factor", m.bond.moment_factor);
  write_attr(g, "bond_tensile_strength_pa", m.bond.tensile_strength_pa);
  write_attr(g, "bond_tensile_sdev_fraction", m.bond.tensile_sdev_fraction);
  write_attr(g, "bond_cohesion_pa", m.bond.cohesion_pa);
  write_attr(g, "bond_cohesion_sdev_fraction", m.bond.cohesion_sdev_fraction);
  write_attr(g, "bond_friction_angle_rad", m.bond.friction_angle_rad);
  write_attr(g, "bond_model", std::string(bond::to_string(m.bond_model)));
  if (m.bond_model == bond::BondModelKind::FlatJoint) {
    const FlatJointParams& j = m.flat_joint;
    write_attr(g, "flat_joint_radius_multiplier", j.radius_multiplier);
    write_attr(g, "flat_joint_radial_elements", static_cast<std::int64_t>(j.radial_elements));
    write_attr(g, "flat_joint_circumferential_elements", static_cast<std::int64_t>(j.circumferential_elements));
    write_attr(g, "flat_joint_effective_modulus_pa", j.effective_modulus_pa);
    write_attr(g, "flat_joint_stiffness_ratio", j.stiffness_ratio);
    write_attr(g, "flat_joint_tensile_strength_pa", j.tensile_strength_pa);
    write_attr(g, "flat_joint_tensile_sdev_fraction", j.tensile_sdev_fraction);
    write_attr(g, "flat_joint_cohesion_pa", j.cohesion_pa);
    write_attr(g, "flat_joint_cohesion_sdev_fraction", j.cohesion_sdev_fraction);
    write_attr(g, "flat_joint_friction_angle_rad", j.friction_angle_rad);
    write_attr(g, "flat_joint_friction", j.friction);
    write_attr(g, "flat_joint_bonded_fraction", j.bonded_fraction);
    write_attr(g, "flat_joint_gapped_fraction", j.gapped_fraction);
    write_attr(g, "flat_joint_slit_fraction", j.slit_fraction);
    write_attr(g, "flat_joint_gap_ratio", j.gap_ratio);
    write_attr(g, "flat_joint_damaged_element_fraction", j.damaged_element_fraction);
  }
  write_attr(g, "wall_modulus_pa", m.wall.modulus_pa);
  write_attr(g, "wall_friction", m.wall.friction);
  write_attr(g, "local_damping", m.local_damping);
}

void write_provenance(hid_t f, const std::string& schema, const std::string& command_line, const std::string& mix,
                      std::uint64_t seed, double bulk_density_kg_m3) {
  h5::write_attr(f, "schema", schema);
  h5::write_attr(f, "demcal_version", DEMCAL_VERSION);
  h5::write_attr(f, "git_revision", DEMCAL_GIT_REV);
  h5::write_attr(f, "created_utc", utc_now());
  h5::write_attr(f, "command_line", command_line);
  h5::write_attr(f, "mix", mix);
  h5::write_attr(f, "seed", static_cast<std::int64_t>(seed));
  h5::write_attr(f, "bulk_density_kg_m3", bulk_density_kg_m3);
}

void write_genesis_group(hid_t f, const GenesisOptions& go, const Packing& p) {
  h5::Handle gen = h5::create_group(f, "genesis");
  h5::write_attr(gen.id(), "shape", std::string(to_string(p.geometry.shape)));
  h5::write_attr(gen.id(), "width_m", p.geometry.width_m);
  h5::write_attr(gen.id(), "height_m", p.geometry.height_m);
  if (p.geometry.shape == Shape::Prism || p.geometry.shape == Shape::HollowBlock)
    h5::write_attr(gen.id(), "depth_m", p.geometry.depth_m);
  if (p.geometry.shape == Shape::HollowBlock) {
    h5::write_attr(gen.id(), "void_count", static_cast<std::int64_t>(p.geometry.void_count));
    h5::write_attr(gen.id(), "void_diameter_m", p.geometry.void_diameter_m);
  }
  h5::write_attr(gen.id(), "resolution", std::string(to_string(go.resolution)));
  h5::write_attr(gen.id(), "particles", static_cast<std::int64_t>(p.radius_m.size()));
  h5::write_attr(gen.id(), "cutoff_m", p.cutoff_m);
  h5::write_attr(gen.id(), "size_scale", p.size_scale);
  h5::write_attr(gen.id(), "lumped_mass_percent", p.lumped_mass_percent);
  h5::write_attr(gen.id(), "porosity", p.porosity);
  h5::write_attr(gen.id(), "target_porosity", go.target_porosity);
  h5::write_attr(gen.id(), "isotropic_stress_pa", p.isotropic_stress_pa);
  h5::write_attr(gen.id(), "bond_gap_m", p.bond_gap_m);
  h5::write_attr(gen.id(), "floaters_removed", static_cast<std::int64_t>(p.floaters_removed));
  h5::write_attr(gen.id(), "floaters_enlarged", static_cast<std::int64_t>(p.floaters_enlarged));
  h5::write_attr(gen.id(), "floaters_moved", static_cast<std::int64_t>(p.floaters_moved));
  h5::write_attr(gen.id(), "floaters", std::string(to_string(go.floaters)));
  h5::write_attr(gen.id(), "steps", static_cast<std::int64_t>(p.steps));
  h5::write_attr(gen.id(), "wall_seconds", p.wall_seconds);
  h5::write_attr(gen.id(), "packing_key", p.key);
}

namespace {

/// Per particle: how many of its bonds are broken (either mode).
std::vector<std::int64_t> broken_bonds_per_particle(std::size_t particles,
                                                    const std::vector<std::array<std::uint32_t, 2>>& ends,
                                                    const std::vector<BondStatus>& status) {
  std::vector<std::int64_t> n(particles, 0);
  for (std::size_t b = 0; b < ends.size() && b < status.size(); ++b) {
    if (status[b] == BondStatus::Intact) continue;
    for (const std::uint32_t p : ends[b]) {
      if (p < particles) ++n[p];
    }
  }
  return n;
}

/// Displacement from `start` (zero where the start is unknown).
std::vector<Vec3> displacement(const std::vector<Vec3>& position, const std::vector<Vec3>& start) {
  std::vector<Vec3> d(position.size(), Vec3{0, 0, 0});
  if (start.size() != position.size()) return d;
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = position[i] - start[i];
  return d;
}

std::vector<std::int64_t> status_codes(const std::vector<BondStatus>& status) {
  std::vector<std::int64_t> codes;
  codes.reserve(status.size());
  for (auto s : status) codes.push_back(static_cast<std::int64_t>(s));
  return codes;
}

constexpr const char* kStatusUnits = "0 = intact, 1 = broken in tension, 2 = broken in shear";

/// The particle and bond fields of one state (the final one or a snapshot) into `g` and `bonds`.
void write_state(hid_t g, hid_t bonds, const std::vector<Vec3>& position_m, const std::vector<Vec3>& velocity_mps,
                 const std::vector<Vec3>& start_m, const std::vector<std::array<std::uint32_t, 2>>& ends,
                 const std::vector<BondStatus>& status) {
  write_vec3(g, "position_m", position_m, "m");
  write_vec3(g, "velocity_mps", velocity_mps, "m/s");
  write_vec3(g, "displacement_m", displacement(position_m, start_m), "m");
  h5::write_vector(g, "broken_bonds", broken_bonds_per_particle(position_m.size(), ends, status),
                   "broken bonds of the particle");
  h5::write_vector(bonds, "status", status_codes(status), kStatusUnits);
}

}  // namespace

XdmfLayout write_breaks_and_state(hid_t f, const std::vector<BreakEvent>& breaks, const std::vector<Vec3>& position_m,
                                  const std::vector<Vec3>& velocity_mps, const std::vector<double>& radius_m,
                                  const std::vector<std::array<std::uint32_t, 2>>& bond_ends,
                                  const std::vector<BondStatus>& bond_status, const lab::StateHistory& states) {
  h5::Handle br = h5::create_group(f, "breaks");
  const std::size_t nb = breaks.size();
  std::vector<double> bt_s(nb);
  std::vector<Vec3> bpos(nb);
  std::vector<std::int64_t> mode(nb), bond(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    bt_s[i] = breaks[i].time_s;
    bpos[i] = breaks[i].position_m;
    mode[i] = static_cast<std::int64_t>(breaks[i].mode);
    bond[i] = breaks[i].bond;
  }
  h5::write_vector(br.id(), "time_s", bt_s, "s");
  write_vec3(br.id(), "position_m", bpos, "m");
  h5::write_vector(br.id(), "mode", mode, "1 = tension, 2 = shear");
  h5::write_vector(br.id(), "bond", bond, "index into /bonds");

  h5::Handle pg = h5::create_group(f, "particles");
  h5::Handle bg = h5::create_group(f, "bonds");
  h5::write_vector(pg.id(), "radius_m", radius_m, "m");
  write_state(pg.id(), bg.id(), position_m, velocity_mps, states.start_position_m, bond_ends, bond_status);
  std::vector<std::int64_t> ends_i;
  ends_i.reserve(2 * bond_ends.size());
  for (const auto& e : bond_ends) {
    ends_i.push_back(e[0]);
    ends_i.push_back(e[1]);
  }
  h5::write_matrix(bg.id(), "ends", ends_i, bond_ends.size(), 2, "particle index pairs (n x 2)");

  XdmfLayout layout;
  layout.particles = position_m.size();
  layout.bonds = bond_ends.size();
  layout.breaks = nb;
  if (states.snapshots.empty()) return layout;
  h5::Handle sg = h5::create_group(f, "snapshots");
  h5::write_attr(sg.id(), "layout", kSnapshotsLayout);
  h5::write_attr(sg.id(), "count", static_cast<std::int64_t>(states.snapshots.size()));
  for (std::size_t i = 0; i < states.snapshots.size(); ++i) {
    const lab::Snapshot& snap = states.snapshots[i];
    const std::string name = snapshot_group(i);
    h5::Handle g = h5::create_group(sg.id(), name);
    h5::write_attr(g.id(), "step", static_cast<std::int64_t>(snap.step));
    h5::write_attr(g.id(), "time_s", snap.time_s);
    write_state(g.id(), g.id(), snap.position_m, snap.velocity_mps, states.start_position_m, bond_ends,
                snap.bond_status);
    layout.snapshots.push_back({"/snapshots/" + name, snap.time_s, snap.step});
  }
  return layout;
}

void write_uniaxial_h5(const std::filesystem::path& path, const UniaxialRecord& rec) {
  const auto& r = *rec.result;
  h5::AtomicPath out(path);
  XdmfLayout layout;
  {
    h5::Handle f = h5::create_file(out.tmp());
    write_provenance(f.id(), kUniaxialSchema, rec.command_line, rec.mix, rec.seed, rec.bulk_density_kg_m3);

    h5::Handle par = h5::create_group(f.id(), "parameters");
    write_material_attrs(par.id(), *rec.material);
    h5::write_attr(par.id(), "strain_rate_per_s", rec.options->strain_rate_per_s);
    h5::write_attr(par.id(), "stop_fraction", rec.options->stop_fraction);
    h5::write_attr(par.id(), "max_strain", rec.options->max_strain);
    h5::write_attr(par.id(), "time_step_safety", rec.options->time_step_safety);

    write_genesis_group(f.id(), *rec.genesis, *rec.packing);

    h5::Handle sum = h5::create_group(f.id(), "summary");
    h5::write_attr(sum.id(), "ok", static_cast<std::int64_t>(r.ok));
    h5::write_attr(sum.id(), "peak_found", static_cast<std::int64_t>(r.peak_found));
    h5::write_attr(sum.id(), "message", r.message);
    h5::write_attr(sum.id(), "peak_stress_pa", r.peak_stress_pa);
    h5::write_attr(sum.id(), "peak_stress_gross_pa", r.peak_stress_gross_pa);
    h5::write_attr(sum.id(), "strain_at_peak", r.strain_at_peak);
    h5::write_attr(sum.id(), "young_modulus_pa", r.young_modulus_pa);
    h5::write_attr(sum.id(), "poisson_ratio", r.poisson_ratio);
    h5::write_attr(sum.id(), "platen_imbalance_at_peak", r.platen_imbalance_at_peak);
    h5::write_attr(sum.id(), "particle_density_kg_m3", r.particle_density_kg_m3);
    h5::write_attr(sum.id(), "cross_section_m2", r.cross_section_m2);
    h5::write_attr(sum.id(), "gross_cross_section_m2", r.gross_cross_section_m2);
    h5::write_attr(sum.id(), "height_m", r.height_m);
    h5::write_attr(sum.id(), "particles", static_cast<std::int64_t>(r.particles));
    h5::write_attr(sum.id(), "bonds", static_cast<std::int64_t>(r.bonds));
    h5::write_attr(sum.id(), "bonds_broken_tension", static_cast<std::int64_t>(r.broken_tension));
    h5::write_attr(sum.id(), "bonds_broken_shear", static_cast<std::int64_t>(r.broken_shear));
    h5::write_attr(sum.id(), "steps", static_cast<std::int64_t>(r.steps));
    h5::write_attr(sum.id(), "dt_s", r.dt_s);
    h5::write_attr(sum.id(), "wall_seconds", r.wall_seconds);
    h5::write_attr(sum.id(), "threads", static_cast<std::int64_t>(r.threads));

    h5::Handle cur = h5::create_group(f.id(), "curve");
    const std::size_t n = r.curve.size();
    std::vector<double> strain(n), stress(n), lat(n), t(n), top(n), bot(n);
    std::vector<std::int64_t> step(n), bt(n), bs(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& c = r.curve[i];
      strain[i] = c.strain;
      stress[i] = c.stress_pa;
      lat[i] = c.lateral_strain;
      t[i] = c.time_s;
      top[i] = c.top_force_n;
      bot[i] = c.bottom_force_n;
      step[i] = static_cast<std::int64_t>(c.step);
      bt[i] = static_cast<std::int64_t>(c.broken_tension);
      bs[i] = static_cast<std::int64_t>(c.broken_shear);
    }
    h5::write_vector(cur.id(), "strain", strain, "1");
    h5::write_vector(cur.id(), "stress_pa", stress, "Pa");
    h5::write_vector(cur.id(), "lateral_strain", lat, "1");
    h5::write_vector(cur.id(), "time_s", t, "s");
    h5::write_vector(cur.id(), "top_force_n", top, "N");
    h5::write_vector(cur.id(), "bottom_force_n", bot, "N");
    h5::write_vector(cur.id(), "step", step, "1");
    h5::write_vector(cur.id(), "broken_tension", bt, "1");
    h5::write_vector(cur.id(), "broken_shear", bs, "1");

    write_profile_group(f.id(), r.profile);  // with --measure-spheres only
    layout = write_breaks_and_state(f.id(), r.breaks, r.final_position_m, r.final_velocity_mps, r.radius_m,
                                    r.bond_ends, r.bond_status, r.states);
    h5::flush_file(f, out.tmp());
  }
  out.commit();
  write_xdmf(path, layout);
}

}  // namespace dem::io
