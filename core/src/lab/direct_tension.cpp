// SPDX-License-Identifier: MIT
#include "dem/lab/direct_tension.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dem/error.hpp"
#include "dem/lab/loading.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/system.hpp"
#include "dem/units.hpp"
#include "probe_parts.hpp"

namespace dem::lab {
namespace {

// Force the specimen exerts on a grip along +z: the sum of the interaction forces on its particles
// (those between two particles of the same grip cancel).
double grip_force_z(const System& s, const std::vector<std::uint32_t>& grip) {
  double f = 0.0;
  for (auto i : grip) f += s.last_force(i).z;
  return f;
}

// The specimen pulled apart by its two kinematic grip layers moving at a constant speed.
class TensionProbe final : public detail::LoadPointProbe<DirectTensionOptions> {
 public:
  TensionProbe(const Packing& packing, const DirectTensionOptions& opt, DirectTensionResult& res,
               const std::vector<std::uint32_t>& bottom, const std::vector<std::uint32_t>& top)
      : LoadPointProbe(opt, res.curve), packing_(packing), res_(res), bottom_(bottom), top_(top) {}

  LoadingStart start(System& s) override {
    const double v = 0.5 * opt_.strain_rate_per_s * res_.gauge_length_m;
    for (auto i : bottom_) s.particles.velocity_mps[i] = {0, 0, -v};
    for (auto i : top_) s.particles.velocity_mps[i] = {0, 0, v};
    sep0_ = s.particles.position_m[top_.front()].z - s.particles.position_m[bottom_.front()].z;
    LoadingStart begin;
    begin.max_steps = static_cast<std::uint64_t>(opt_.max_strain / (opt_.strain_rate_per_s * s.dt_s)) + 1;
    if (opt_.measure_spheres > 0)
      begin.spheres = detail::mid_height_spheres(packing_, opt_.measure_spheres, 0.5 * res_.gauge_length_m);
    return begin;
  }

  LoadingReading read(const System& s, std::uint64_t k) override {
    LoadPoint& c = last_;
    c.force_a_n = grip_force_z(s, bottom_);   // the specimen pulls the bottom grip up
    c.force_b_n = -grip_force_z(s, top_);     // and the top grip down
    c.force_n = 0.5 * (c.force_a_n + c.force_b_n);
    c.stress_pa = c.force_n / res_.cross_section_m2;
    c.displacement_m = (s.particles.position_m[top_.front()].z - s.particles.position_m[bottom_.front()].z) - sep0_;
    c.time_s = s.time_s;
    c.step = k;
    return loaded(k);
  }

  void on_new_peak(const System& s) override {
    res_.strain_at_peak = last_.displacement_m / res_.gauge_length_m;
    time_at_peak_ = s.time_s;
    res_.grip_imbalance_at_peak = imbalance();
  }

  [[nodiscard]] double time_at_peak() const { return time_at_peak_; }

 private:
  const Packing& packing_;
  DirectTensionResult& res_;
  const std::vector<std::uint32_t>& bottom_;
  const std::vector<std::uint32_t>& top_;
  double sep0_ = 0.0, time_at_peak_ = 0.0;
};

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
  TensionProbe probe(packing, opt, res, bottom, top);
  const LoadingState st = run_loading(s, "tension", opt, probe, res);
  const double peak = st.peak, time_at_peak = probe.time_at_peak();
  res.peak_force_n = peak;
  res.tensile_strength_pa = peak / res.cross_section_m2;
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
  if (res.ok && !res.peak_found)
    res.message = "no post-peak drop below " + std::to_string(opt.stop_fraction) + " x peak force before the strain limit " +
                  std::to_string(opt.max_strain);
  if (res.ok && res.modulus_degenerate) res.warn(degenerate_window_warning(e.size()));
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace dem::lab
