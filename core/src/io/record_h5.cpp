// SPDX-License-Identifier: MIT
// The groups every lab record shares (dem/io/record_h5.hpp); the record itself: dem/io/lab_h5.hpp.
#include "dem/io/record_h5.hpp"

#include "dem/io/h5.hpp"
#include "dem/io/schema_h5.hpp"
#include "dem/schema/records.hpp"

namespace dem::io {
namespace {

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
  write_attrs(g, schema::contact_fields(), m.contact);
  write_attrs(g, schema::bond_fields(), m.bond);
  write_attrs(g, schema::material_fields(), m);  // bond_model, local_damping
  if (m.bond_model == bond::BondModelKind::FlatJoint) write_attrs(g, schema::flat_joint_fields(), m.flat_joint);
  write_attrs(g, schema::wall_fields(), m.wall);
}

void write_provenance(hid_t f, const std::string& schema, const std::string& command_line, const std::string& mix,
                      std::uint64_t seed, double bulk_density_kg_m3) {
  write_root_attrs(f, schema, command_line);
  h5::write_attr(f, "mix", mix);
  h5::write_attr(f, "seed", static_cast<std::int64_t>(seed));
  h5::write_attr(f, "bulk_density_kg_m3", bulk_density_kg_m3);
}

void write_genesis_group(hid_t f, const GenesisOptions& go, const Packing& p) {
  h5::Handle gen = h5::create_group(f, "genesis");
  write_attrs(gen.id(), schema::genesis_record_fields(), schema::GenesisRecord{&go, &p});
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

void write_profile_group(hid_t f, const lab::StressProfile& p) {
  if (p.spheres.empty()) return;
  h5::Handle g = h5::create_group(f, "profile");
  h5::write_attr(g.id(), "load_n", p.load_n);
  h5::write_attr(g.id(), "time_s", p.time_s);
  h5::write_attr(g.id(), "step", static_cast<std::int64_t>(p.step));
  const std::size_t n = p.spheres.size();
  std::vector<double> centre, radius, stress, porosity;
  std::vector<std::int64_t> particles;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& s = p.spheres[k];
    centre.insert(centre.end(), {s.centre_m.x, s.centre_m.y, s.centre_m.z});
    radius.push_back(s.radius_m);
    const auto& m = p.stress[k];
    stress.insert(stress.end(), m.stress_pa.v.begin(), m.stress_pa.v.end());
    porosity.push_back(m.porosity);
    particles.push_back(static_cast<std::int64_t>(m.particles));
  }
  h5::write_matrix(g.id(), "centre_m", centre, n, 3, "m");
  h5::write_vector(g.id(), "radius_m", radius, "m");
  h5::write_matrix(g.id(), "stress_pa", stress, n, 9, "Pa (row-major 3x3, tension positive)");
  h5::write_vector(g.id(), "porosity", porosity, "1");
  h5::write_vector(g.id(), "particles", particles, "1");
}

}  // namespace dem::io
