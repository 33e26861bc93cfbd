// SPDX-License-Identifier: MIT
#include "dem/lab/brazilian.hpp"

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>

#include "dem/error.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/system.hpp"
#include "dem/units.hpp"

namespace dem::lab {
namespace {


}  // namespace

std::vector<std::string> BrazilianOptions::validate() const {
  std::vector<std::string> e;
  if (!(loading_rate_per_s > 0.0) || !std::isfinite(loading_rate_per_s)) e.push_back("brazilian: loading_rate_per_s must be > 0");
  if (!(stop_fraction > 0.0 && stop_fraction < 1.0)) e.push_back("brazilian: stop_fraction outside (0, 1)");
  if (!(max_strain > 0.0 && max_strain < 1.0)) e.push_back("brazilian: max_strain outside (0, 1)");
  if (!(time_step_safety > 0.0 && time_step_safety <= 1.0)) e.push_back("brazilian: time_step_safety outside (0, 1]");
  if (sample_every_steps == 0) e.push_back("brazilian: sample_every_steps must be >= 1");
  if (measure_spheres < 0 || measure_spheres > 1000) e.push_back("brazilian: measure_spheres outside [0, 1000]");
  if (!(platen_friction >= 0.0 && platen_friction <= 10.0)) e.push_back("brazilian: platen_friction outside [0, 10]");
  if (!(jaw_radius_ratio == 0.0 || (jaw_radius_ratio > 1.0 && jaw_radius_ratio <= 100.0)))
    e.push_back("brazilian: jaw_radius_ratio must be 0 (flat platens) or in (1, 100] (ISRM curved jaws: 1.5)");
  return e;
}

PlaneStress brazilian_elastic_stress(double f, double d, double t, double x, double y) {
  // Frocht (1948) with the load along x: X = y (across), Y = x (along the load), R = D/2.
  const double r = 0.5 * d, k = 2.0 * f / (units::kPi * t);
  const double ax = r - x, bx = r + x;  // distances along the load to the two load points
  const double r1 = y * y + ax * ax, r2 = y * y + bx * bx;
  const double r14 = r1 * r1, r24 = r2 * r2;
  PlaneStress s;
  s.yy = -k * (ax * y * y / r14 + bx * y * y / r24 - 1.0 / d);
  s.xx = -k * (ax * ax * ax / r14 + bx * bx * bx / r24 - 1.0 / d);
  s.xy = k * (ax * ax * y / r14 - bx * bx * y / r24);
  return s;
}

PlaneStress brazilian_elastic_stress_in_sphere(double f, double d, double t, double cx, double cy, double a, int n) {
  if (!(a > 0.0) || n < 2) throw InputError("brazilian_elastic_stress_in_sphere: radius must be > 0 and n >= 2");
  const double r = 0.5 * d, h = 2.0 * a / n;
  PlaneStress sum;
  double wsum = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = cx - a + (i + 0.5) * h, y = cy - a + (j + 0.5) * h;
      const double rho2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      if (rho2 >= a * a || x * x + y * y >= r * r) continue;
      const double w = std::sqrt(a * a - rho2);  // half-chord of the sphere through (x, y)
      const PlaneStress s = brazilian_elastic_stress(f, d, t, x, y);
      sum.xx += w * s.xx;
      sum.yy += w * s.yy;
      sum.xy += w * s.xy;
      wsum += w;
    }
  if (wsum > 0.0) {
    sum.xx /= wsum;
    sum.yy /= wsum;
    sum.xy /= wsum;
  }
  return sum;
}

BrazilianResult run_brazilian(const Packing& packing, double bulk_density, const MaterialParams& material,
                              const BrazilianOptions& opt) {
  material.require_valid();
  if (packing.geometry.shape != Shape::Cylinder)
    throw InputError("brazilian: the specimen must be a cylinder (disc), got shape '" +
                     std::string(to_string(packing.geometry.shape)) + "'");
  if (!(bulk_density > 0.0)) throw InputError("brazilian: bulk density must be > 0");
  if (const auto e = opt.validate(); !e.empty()) throw InputError(e.front());
  const auto t0 = std::chrono::steady_clock::now();
  BrazilianResult res;

  System s = make_bonded_specimen(packing, bulk_density, material, opt.bond_seed, opt.threads);
  // Platens: planes normal to x tangent to the disc, i.e. touching the outermost particle surface on
  // each side (the vessel radius would leave a rough rim out of contact); the vessel's cylinder and
  // end walls are removed, so both faces of the disc are free.
  const Vec3 centre = packing.box_min_m;  // cylinder genesis: a point on the axis (z = bottom)
  const double radius = packing.box_max_m.x;
  res.diameter_m = 2.0 * radius;
  res.thickness_m = packing.box_max_m.z - packing.box_min_m.z;
  double xmin = centre.x, xmax = centre.x;
  for (std::size_t i = 0; i < packing.radius_m.size(); ++i) {
    xmin = std::min(xmin, packing.position_m[i].x - packing.radius_m[i]);
    xmax = std::max(xmax, packing.position_m[i].x + packing.radius_m[i]);
  }
  Wall a, b;
  const bool curved = opt.jaw_radius_ratio > 0.0;
  if (!curved) {
    a.point_m = {xmin, centre.y, centre.z};
    a.normal = {1, 0, 0};
    b.point_m = {xmax, centre.y, centre.z};
    b.normal = {-1, 0, 0};
  } else {
    // ISRM jaws: the inside of a cylinder of radius Rj (axis z) on each side, placed as close as no
    // particle pierces it: axis x_a = min_i x_i + sqrt((Rj - r_i)^2 - dy_i^2), x_b = max_i of the mirror.
    const double rj = opt.jaw_radius_ratio * radius;
    double xa = std::numeric_limits<double>::infinity(), xb = -xa;
    for (std::size_t i = 0; i < packing.radius_m.size(); ++i) {
      const double dy = packing.position_m[i].y - centre.y, reach = rj - packing.radius_m[i];
      const double dx = std::sqrt(std::max(0.0, reach * reach - dy * dy));
      xa = std::min(xa, packing.position_m[i].x + dx);
      xb = std::max(xb, packing.position_m[i].x - dx);
    }
    for (Wall* w : {&a, &b}) {
      w->shape = WallShape::CylinderInside;
      w->normal = {0, 0, 1};
      w->radius_m = rj;
    }
    a.point_m = {xa, centre.y, centre.z};
    b.point_m = {xb, centre.y, centre.z};
  }
  s.walls = {a, b};
  s.material.wall.friction = opt.platen_friction;
  s.invalidate_neighbors();
  res.particle_density_kg_m3 = particle_density_for(packing, bulk_density);
  res.bonds = s.bonds.size();
  res.particles = s.particles.size();
  s.dt_s = s.critical_time_step(opt.time_step_safety, 1);
  res.dt_s = s.dt_s;
  res.threads = s.threads_used();
  auto fail = [&](const std::string& stage) {
    res.ok = false;
    res.message = "brazilian test (" + stage + "): " + s.health().message;
  };
  // Relaxation after the vessel is gone (platens fixed), as in the uniaxial test.
  if (!relax_specimen(s)) fail("relaxation");
  res.relax_steps = s.steps;

  const double d0 = s.walls[1].point_m.x - s.walls[0].point_m.x;  // closure = d0 - current gap of the axes
  const double v = 0.5 * opt.loading_rate_per_s * (curved ? xmax - xmin : d0);
  s.walls[0].velocity_mps = {v, 0, 0};
  s.walls[1].velocity_mps = {-v, 0, 0};
  const double zmid = 0.5 * (packing.box_min_m.z + packing.box_max_m.z);
  PeakProfileTracker tracker;
  if (opt.measure_spheres > 0)
    tracker = PeakProfileTracker(spheres_along({centre.x - radius, centre.y, zmid}, {centre.x + radius, centre.y, zmid},
                                               opt.measure_spheres, 0.5 * res.thickness_m));
  // sigma_t = 2F / (pi D t) (ISRM 1978 suggested method; elastic disc, Hertz 1883).
  const double to_stress = 2.0 / (units::kPi * res.diameter_m * res.thickness_m);
  const std::uint64_t start = s.steps;
  SnapshotRecorder snapshots(opt.keep_final_state ? opt.snapshots : 0);
  if (opt.keep_final_state) snapshots.start(s, res.states);
  const std::uint64_t max_steps = static_cast<std::uint64_t>(opt.max_strain / (opt.loading_rate_per_s * s.dt_s)) + 1;
  double peak = 0.0, imbalance = 0.0, initial_force = 0.0, disp_at_peak = 0.0;
  LoadPoint last;
  auto point = [&](std::uint64_t k) {
    LoadPoint c;
    // Load along x: the plane's normal force, or the x-component of the force on a curved jaw.
    c.force_a_n = curved ? -s.walls[0].force_n.x : s.walls[0].normal_force_n;
    c.force_b_n = curved ? s.walls[1].force_n.x : s.walls[1].normal_force_n;
    c.force_n = 0.5 * (c.force_a_n + c.force_b_n);
    c.stress_pa = to_stress * c.force_n;
    c.displacement_m = d0 - (s.walls[1].point_m.x - s.walls[0].point_m.x);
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
      disp_at_peak = last.displacement_m;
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
    // A drop counts as the post-peak only with bonds broken (not a platen losing a contact).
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
  res.tensile_strength_pa = to_stress * peak;
  res.displacement_at_peak_m = disp_at_peak;
  res.platen_imbalance_at_peak = imbalance;
  res.profile = tracker.at_peak();
  res.broken_tension = s.bonds.count(BondStatus::BrokenTension);
  res.broken_shear = s.bonds.count(BondStatus::BrokenShear);
  res.breaks = s.bonds.events;
  if (!res.breaks.empty()) {
    std::vector<double> d;
    for (const auto& ev : res.breaks) d.push_back(std::fabs(ev.position_m.x - centre.x) / radius);
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    res.break_distance_along_load = d[d.size() / 2];
  }
  if (opt.keep_final_state) {
    snapshots.finish(s, s.steps - start, res.states);
    res.final_position_m = s.particles.position_m;
    res.final_velocity_mps = s.particles.velocity_mps;
    res.radius_m = s.particles.radius_m;
    res.bond_ends = s.bonds.ends;
    res.bond_status = s.bonds.status;
  }
  if (res.ok && !res.peak_found)
    res.message = "no post-peak drop below " + std::to_string(opt.stop_fraction) + " x peak force before the closure limit " +
                  std::to_string(opt.max_strain) + " x D";
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace dem::lab
