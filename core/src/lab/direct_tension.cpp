// SPDX-License-Identifier: MIT
#include "dem/lab/direct_tension.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dem/error.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/system.hpp"
#include "dem/units.hpp"

namespace dem::lab {
namespace {


// Force the specimen exerts on a grip along +z: the sum of the interaction forces on its particles
// (those between two particles of the same grip cancel).
double grip_force_z(const System& s, const std::vector<std::uint32_t>& grip) {
  double f = 0.0;
  for (auto i : grip) f += s.last_force()[i].z;
  return f;
}

}  // namespace

std::vector<std::string> DirectTensionOptions::validate() const {
  std::vector<std::string> e;
  if (!(strain_rate_per_s > 0.0) || !std::isfinite(strain_rate_per_s)) e.push_back("tension: strain_rate_per_s must be > 0");
  if (!(grip_layer_diameters > 0.0 && grip_layer_diameters <= 10.0)) e.push_back("tension: grip_layer_diameters outside (0, 10]");
  if (!(stop_fraction > 0.0 && stop_fraction < 1.0)) e.push_back("tension: stop_fraction outside (0, 1)");
  if (!(max_strain > 0.0 && max_strain < 1.0)) e.push_back("tension: max_strain outside (0, 1)");
  if (!(time_step_safety > 0.0 && time_step_safety <= 1.0)) e.push_back("tension: time_step_safety outside (0, 1]");
  if (sample_every_steps == 0) e.push_back("tension: sample_every_steps must be >= 1");
  if (measure_spheres < 0 || measure_spheres > 1000) e.push_back("tension: measure_spheres outside [0, 1000]");
  return e;
}

DirectTensionResult run_direct_tension(const Packing& packing, double bulk_density, const MaterialParams& material,
                                       const DirectTensionOptions& opt) {
  material.require_valid();
  if (!(bulk_density > 0.0)) throw InputError("tension: bulk density must be > 0");
  if (const auto e = opt.validate(); !e.empty()) throw InputError(e.front());
  if (packing.radius_m.empty()) throw InputError("tension: the packing has no particles");
  const auto t0 = std::chrono::steady_clock::now();
  DirectTensionResult res;

  System s = make_bonded_specimen(packing, bulk_density, material, opt.bond_seed, opt.threads);
  s.walls.clear();  // no platens: the grips load the specimen
  s.invalidate_neighbors();
  const bool cylinder = packing.geometry.shape == Shape::Cylinder;
  const double zmin = packing.box_min_m.z, zmax = packing.box_max_m.z;
  res.cross_section_m2 = cylinder ? units::kPi * packing.box_max_m.x * packing.box_max_m.x
                                  : (packing.box_max_m.x - packing.box_min_m.x) * (packing.box_max_m.y - packing.box_min_m.y);
  const double dmax = 2.0 * *std::max_element(packing.radius_m.begin(), packing.radius_m.end());
  res.grip_thickness_m = opt.grip_layer_diameters * dmax;
  res.gauge_length_m = (zmax - zmin) - 2.0 * res.grip_thickness_m;
  if (!(res.gauge_length_m > dmax))
    throw InputError("tension: specimen height " + std::to_string((zmax - zmin) * 1e3) +
                     " mm leaves no gauge length between two grip layers of " + std::to_string(res.grip_thickness_m * 1e3) +
                     " mm (largest particle " + std::to_string(dmax * 1e3) + " mm); use a taller specimen");
  std::vector<std::uint32_t> bottom, top;
  for (std::uint32_t i = 0; i < s.particles.size(); ++i) {
    const double z = s.particles.position_m[i].z;
    if (z < zmin + res.grip_thickness_m) bottom.push_back(i);
    else if (z > zmax - res.grip_thickness_m) top.push_back(i);
  }
  if (bottom.empty() || top.empty()) throw InputError("tension: a grip layer holds no particles");
  for (auto i : bottom) s.particles.kinematic[i] = 1;
  for (auto i : top) s.particles.kinematic[i] = 1;
  res.grip_particles_bottom = bottom.size();
  res.grip_particles_top = top.size();
  res.particle_density_kg_m3 = particle_density_for(packing, bulk_density);
  res.bonds = s.bonds.size();
  res.particles = s.particles.size();
  s.dt_s = s.critical_time_step(opt.time_step_safety, 1);
  res.dt_s = s.dt_s;
  res.threads = s.threads_used();
  auto fail = [&](const std::string& stage) {
    res.ok = false;
    res.message = "tension test (" + stage + "): " + s.health().message;
  };
  // Relaxation after the vessel is gone, grips held still.
  if (!relax_specimen(s)) fail("relaxation");
  res.relax_steps = s.steps;

  const double v = 0.5 * opt.strain_rate_per_s * res.gauge_length_m;
  for (auto i : bottom) s.particles.velocity_mps[i] = {0, 0, -v};
  for (auto i : top) s.particles.velocity_mps[i] = {0, 0, v};
  const Vec3 zref_b = s.particles.position_m[bottom.front()], zref_t = s.particles.position_m[top.front()];
  const double sep0 = zref_t.z - zref_b.z;
  const double zmid = 0.5 * (zmin + zmax);
  PeakProfileTracker tracker;
  if (opt.measure_spheres > 0) {
    const double half_y = cylinder ? packing.box_max_m.x : 0.5 * (packing.box_max_m.y - packing.box_min_m.y);
    const double cy = cylinder ? packing.box_min_m.y : 0.5 * (packing.box_min_m.y + packing.box_max_m.y);
    const double x0 = cylinder ? packing.box_min_m.x - packing.box_max_m.x : packing.box_min_m.x;
    const double x1 = cylinder ? packing.box_min_m.x + packing.box_max_m.x : packing.box_max_m.x;
    tracker = PeakProfileTracker(spheres_along({x0, cy, zmid}, {x1, cy, zmid}, opt.measure_spheres,
                                               std::min(half_y, 0.5 * res.gauge_length_m)));
  }
  const std::uint64_t start = s.steps;
  SnapshotRecorder snapshots(opt.keep_final_state ? opt.snapshots : 0);
  if (opt.keep_final_state) snapshots.start(s, res.states);
  const std::uint64_t max_steps = static_cast<std::uint64_t>(opt.max_strain / (opt.strain_rate_per_s * s.dt_s)) + 1;
  double peak = 0.0, imbalance = 0.0, initial_force = 0.0, strain_at_peak = 0.0, time_at_peak = 0.0;
  LoadPoint last;
  auto point = [&](std::uint64_t k) {
    LoadPoint c;
    c.force_a_n = grip_force_z(s, bottom);   // the specimen pulls the bottom grip up
    c.force_b_n = -grip_force_z(s, top);     // and the top grip down
    c.force_n = 0.5 * (c.force_a_n + c.force_b_n);
    c.stress_pa = c.force_n / res.cross_section_m2;
    c.displacement_m = (s.particles.position_m[top.front()].z - s.particles.position_m[bottom.front()].z) - sep0;
    c.time_s = s.time_s;
    c.step = k;
    return c;
  };
  auto record = [&](LoadPoint c) {
    c.broken_tension = s.bonds.count(BondStatus::BrokenTension);
    c.broken_shear = s.bonds.count(BondStatus::BrokenShear);
    res.curve.push_back(c);
  };
  while (res.ok) {
    if (!s.step()) {
      fail("loading");
      break;
    }
    const std::uint64_t k = s.steps - start;
    last = point(k);
    if (k == 1) initial_force = last.force_n;
    if (last.force_n > peak) {
      peak = last.force_n;
      strain_at_peak = last.displacement_m / res.gauge_length_m;
      time_at_peak = s.time_s;
      imbalance = std::fabs(last.force_a_n - last.force_b_n) / std::max(1e-300, last.force_n);
    }
    if (k % opt.sample_every_steps == 0 || k == 1) {
      record(last);
      tracker.sample(s, last.force_n);
      snapshots.offer(s, s.steps - start);
      if (opt.progress && k % 500 == 0)
        opt.progress({last.displacement_m, last.force_n, peak,
                      static_cast<std::size_t>(res.curve.back().broken_tension + res.curve.back().broken_shear), k});
    }
    // A drop counts as the post-peak only with bonds broken (not a dynamic oscillation).
    if (peak > 10.0 * std::max(std::fabs(initial_force), 1.0) && last.force_n < opt.stop_fraction * peak &&
        !s.bonds.events.empty()) {
      res.peak_found = true;
      break;
    }
    if (k >= max_steps) break;
  }
  res.steps = s.steps - start;
  if (res.ok && res.steps > 0 && (res.curve.empty() || res.curve.back().step != res.steps)) record(last);
  res.peak_force_n = peak;
  res.tensile_strength_pa = peak / res.cross_section_m2;
  res.strain_at_peak = strain_at_peak;
  res.grip_imbalance_at_peak = imbalance;
  res.profile = tracker.at_peak();
  // Modulus from the pre-peak window 10-50 % of the peak force.
  std::vector<double> e, sg;
  for (const auto& c : res.curve) {
    if (c.time_s > time_at_peak) break;
    if (c.force_n >= 0.1 * peak && c.force_n <= 0.5 * peak) {
      e.push_back(c.displacement_m / res.gauge_length_m);
      sg.push_back(c.stress_pa);
    }
  }
  res.young_modulus_pa = least_squares_slope(e, sg);
  res.modulus_degenerate = degenerate_window(e);
  // Fracture position: median height of the breaks after the peak, between the grip faces.
  std::vector<double> zb;
  for (const auto& ev : s.bonds.events)
    if (ev.time_s >= time_at_peak) zb.push_back((ev.position_m.z - (zmin + res.grip_thickness_m)) / res.gauge_length_m);
  if (!zb.empty()) {
    std::nth_element(zb.begin(), zb.begin() + static_cast<std::ptrdiff_t>(zb.size() / 2), zb.end());
    res.fracture_position = zb[zb.size() / 2];
  }
  res.broken_tension = s.bonds.count(BondStatus::BrokenTension);
  res.broken_shear = s.bonds.count(BondStatus::BrokenShear);
  res.breaks = s.bonds.events;
  if (opt.keep_final_state) {
    snapshots.finish(s, s.steps - start, res.states);
    res.final_position_m = s.particles.position_m;
    res.final_velocity_mps = s.particles.velocity_mps;
    res.radius_m = s.particles.radius_m;
    res.bond_ends = s.bonds.ends;
    res.bond_status = s.bonds.status;
  }
  if (res.ok && !res.peak_found)
    res.message = "no post-peak drop below " + std::to_string(opt.stop_fraction) + " x peak force before the strain limit " +
                  std::to_string(opt.max_strain);
  if (res.ok && res.modulus_degenerate)
    res.message += (res.message.empty() ? "" : "; ") + degenerate_window_warning(e.size());
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace dem::lab
