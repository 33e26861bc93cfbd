// SPDX-License-Identifier: MIT
#include "dem/lab/uniaxial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dem/error.hpp"
#include "dem/lab/load_curve.hpp"
#include "dem/system.hpp"
#include "dem/units.hpp"

namespace dem::lab {
namespace {

constexpr std::uint64_t kMaxRelaxSteps = 3000;

// Lateral-strain gauge: particles within one largest diameter of the lateral faces.
struct Gauge {
  std::vector<std::uint32_t> minus[2], plus[2];  // cube: x and y faces
  std::vector<std::uint32_t> mantle;             // cylinder
  double initial[2] = {0, 0};
  double initial_radius = 0.0;
  Vec3 axis_point;
};

double mean_coord(const std::vector<Vec3>& x, const std::vector<std::uint32_t>& ids, int axis) {
  double s = 0.0;
  for (auto i : ids) s += axis == 0 ? x[i].x : x[i].y;
  return ids.empty() ? 0.0 : s / static_cast<double>(ids.size());
}

double mean_radius(const std::vector<Vec3>& x, const std::vector<std::uint32_t>& ids, const Vec3& c) {
  double s = 0.0;
  for (auto i : ids) s += std::hypot(x[i].x - c.x, x[i].y - c.y);
  return ids.empty() ? 0.0 : s / static_cast<double>(ids.size());
}

Gauge make_gauge(const Packing& p) {
  Gauge g;
  const double band = 2.0 * *std::max_element(p.radius_m.begin(), p.radius_m.end());
  const auto& x = p.position_m;
  if (p.geometry.shape != Shape::Cylinder) {  // box faces (cube, prism, hollow block: outer faces)
    for (std::uint32_t i = 0; i < x.size(); ++i) {
      if (x[i].x < p.box_min_m.x + band) g.minus[0].push_back(i);
      if (x[i].x > p.box_max_m.x - band) g.plus[0].push_back(i);
      if (x[i].y < p.box_min_m.y + band) g.minus[1].push_back(i);
      if (x[i].y > p.box_max_m.y - band) g.plus[1].push_back(i);
    }
    for (int a = 0; a < 2; ++a) g.initial[a] = mean_coord(x, g.plus[a], a) - mean_coord(x, g.minus[a], a);
  } else {
    g.axis_point = p.box_min_m;
    const double R = p.box_max_m.x;
    for (std::uint32_t i = 0; i < x.size(); ++i)
      if (std::hypot(x[i].x - g.axis_point.x, x[i].y - g.axis_point.y) > R - band) g.mantle.push_back(i);
    g.initial_radius = mean_radius(x, g.mantle, g.axis_point);
  }
  return g;
}

double lateral_strain(const Gauge& g, const std::vector<Vec3>& x, Shape shape) {
  if (shape != Shape::Cylinder) {
    double e = 0.0;
    for (int a = 0; a < 2; ++a) e += (mean_coord(x, g.plus[a], a) - mean_coord(x, g.minus[a], a)) / g.initial[a] - 1.0;
    return 0.5 * e;
  }
  return mean_radius(x, g.mantle, g.axis_point) / g.initial_radius - 1.0;
}

// Least-squares slope of y on x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  if (x.size() < 2) return 0.0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double den = n * sxx - sx * sx;
  return den != 0.0 ? (n * sxy - sx * sy) / den : 0.0;
}

}  // namespace

System make_bonded_specimen(const Packing& packing, double bulk_density, const MaterialParams& material,
                            std::uint64_t bond_seed, int threads) {
  System s;
  s.threads = threads;
  s.material = material;
  const double rho = particle_density_for(packing, bulk_density);
  s.particles.reserve(packing.radius_m.size());
  for (std::size_t i = 0; i < packing.radius_m.size(); ++i) s.particles.add(packing.position_m[i], packing.radius_m[i], rho);
  // Platens: the genesis vessel's end walls; the lateral walls are removed (seed 002).
  Wall bottom, top;
  bottom.point_m = {0, 0, packing.box_min_m.z};
  bottom.normal = {0, 0, 1};
  top.point_m = {0, 0, packing.box_max_m.z};
  top.normal = {0, 0, -1};
  s.walls = {bottom, top};
  s.install_bonds(packing.bond_gap_m, bond_seed);
  return s;
}

bool relax_specimen(System& s) {
  while (s.steps < kMaxRelaxSteps) {
    if (!s.step()) return false;
    if (s.steps % 100 == 0 && s.unbalanced_force_ratio() < 1e-3) break;
  }
  return true;
}

UniaxialResult run_uniaxial(const Packing& packing, double bulk_density, const MaterialParams& material,
                            const UniaxialOptions& opt) {
  material.require_valid();
  if (!(bulk_density > 0.0)) throw InputError("uniaxial: bulk density must be > 0");
  if (!(opt.strain_rate_per_s > 0.0)) throw InputError("uniaxial: strain rate must be > 0");
  if (!(opt.stop_fraction > 0.0 && opt.stop_fraction < 1.0)) throw InputError("uniaxial: stop fraction outside (0, 1)");
  const auto t0 = std::chrono::steady_clock::now();
  UniaxialResult res;

  System s = make_bonded_specimen(packing, bulk_density, material, opt.bond_seed, opt.threads);
  res.particle_density_kg_m3 = s.particles.mass_kg.empty() ? 0.0 : particle_density_for(packing, bulk_density);
  res.height_m = packing.box_max_m.z - packing.box_min_m.z;
  res.gross_cross_section_m2 =
      packing.geometry.shape != Shape::Cylinder
          ? (packing.box_max_m.x - packing.box_min_m.x) * (packing.box_max_m.y - packing.box_min_m.y)
          : units::kPi * packing.box_max_m.x * packing.box_max_m.x;
  res.cross_section_m2 = res.gross_cross_section_m2;
  for (const VoidCylinder& v : packing.geometry.voids()) res.cross_section_m2 -= units::kPi * v.radius_m * v.radius_m;
  res.bonds = s.bonds.size();
  res.particles = s.particles.size();
  res.mean_coordination = 2.0 * static_cast<double>(res.bonds) / static_cast<double>(res.particles);
  s.dt_s = s.critical_time_step(opt.time_step_safety, 1);
  res.dt_s = s.dt_s;
  res.threads = s.threads_used();

  auto fail = [&](const std::string& stage) {
    res.ok = false;
    res.message = "uniaxial test (" + stage + "): " + s.health().message;
  };
  // Relaxation after the lateral walls are gone (platens fixed).
  if (!relax_specimen(s)) fail("relaxation");
  res.relax_steps = s.steps;

  const Gauge gauge = make_gauge(packing);
  const double h0 = s.walls[1].point_m.z - s.walls[0].point_m.z;
  const double v = 0.5 * opt.strain_rate_per_s * h0;
  s.walls[0].velocity_mps = {0, 0, v};
  s.walls[1].velocity_mps = {0, 0, -v};
  // Lateral strain is measured from the gauge positions at the start of loading.
  Gauge g = gauge;
  if (packing.geometry.shape != Shape::Cylinder) {
    for (int a = 0; a < 2; ++a)
      g.initial[a] = mean_coord(s.particles.position_m, g.plus[a], a) - mean_coord(s.particles.position_m, g.minus[a], a);
  } else {
    g.initial_radius = mean_radius(s.particles.position_m, g.mantle, g.axis_point);
  }
  PeakProfileTracker tracker;
  if (opt.measure_spheres > 0) {
    const bool cyl = packing.geometry.shape == Shape::Cylinder;
    const double zmid = 0.5 * (packing.box_min_m.z + packing.box_max_m.z);
    const double cy = cyl ? packing.box_min_m.y : 0.5 * (packing.box_min_m.y + packing.box_max_m.y);
    const double x0 = cyl ? packing.box_min_m.x - packing.box_max_m.x : packing.box_min_m.x;
    const double x1 = cyl ? packing.box_min_m.x + packing.box_max_m.x : packing.box_max_m.x;
    const double half_y = cyl ? packing.box_max_m.x : 0.5 * (packing.box_max_m.y - packing.box_min_m.y);
    tracker = PeakProfileTracker(
        spheres_along({x0, cy, zmid}, {x1, cy, zmid}, opt.measure_spheres, std::min(half_y, 0.5 * h0)));
  }
  const std::uint64_t start = s.steps;
  SnapshotRecorder snapshots(opt.keep_final_state ? opt.snapshots : 0);
  if (opt.keep_final_state) snapshots.start(s, res.states);
  double peak = 0.0;
  std::size_t peak_index = 0;
  double imbalance = 0.0;
  const std::uint64_t max_steps = static_cast<std::uint64_t>(opt.max_strain / (opt.strain_rate_per_s * s.dt_s)) + 1;
  auto record = [&](std::uint64_t k, double strain, double stress, double ftop, double fbot) {
    CurvePoint c;
    c.strain = strain;
    c.stress_pa = stress;
    c.lateral_strain = lateral_strain(g, s.particles.position_m, packing.geometry.shape);
    c.time_s = s.time_s;
    c.top_force_n = ftop;
    c.bottom_force_n = fbot;
    c.step = k;
    c.broken_tension = s.bonds.count(BondStatus::BrokenTension);
    c.broken_shear = s.bonds.count(BondStatus::BrokenShear);
    res.curve.push_back(c);
  };
  double last_strain = 0.0, last_stress = 0.0, last_top = 0.0, last_bottom = 0.0;
  while (res.ok) {
    if (!s.step()) {
      fail("loading");
      break;
    }
    const std::uint64_t k = s.steps - start;
    const double h = s.walls[1].point_m.z - s.walls[0].point_m.z;
    const double strain = (h0 - h) / h0;
    const double ftop = s.walls[1].normal_force_n, fbot = s.walls[0].normal_force_n;
    const double stress = 0.5 * (ftop + fbot) / res.cross_section_m2;
    last_strain = strain;
    last_stress = stress;
    last_top = ftop;
    last_bottom = fbot;
    if (stress > peak) {
      peak = stress;
      imbalance = std::fabs(ftop - fbot) / std::max(1e-300, 0.5 * (ftop + fbot));
    }
    if (k % opt.sample_every_steps == 0 || k == 1) {
      record(k, strain, stress, ftop, fbot);
      tracker.sample(s, stress * res.cross_section_m2);
      snapshots.offer(s, s.steps - start);
      if (stress >= peak) peak_index = res.curve.size() - 1;
      if (opt.progress && k % 500 == 0)
        opt.progress({strain, stress, peak, static_cast<std::size_t>(res.curve.back().broken_tension + res.curve.back().broken_shear), k});
    }
    const double initial_stress = res.curve.empty() ? 0.0 : res.curve.front().stress_pa;
    if (peak > 10.0 * std::max(initial_stress, 1.0) && stress < opt.stop_fraction * peak) {
      res.peak_found = true;
      break;
    }
    if (k >= max_steps) break;
  }
  res.steps = s.steps - start;
  if (res.ok && (res.curve.empty() || res.curve.back().step != res.steps))
    record(res.steps, last_strain, last_stress, last_top, last_bottom);  // the point that stopped the test
  res.peak_stress_pa = peak;
  res.peak_stress_gross_pa = peak * res.cross_section_m2 / res.gross_cross_section_m2;
  res.platen_imbalance_at_peak = imbalance;
  if (!res.curve.empty()) res.strain_at_peak = res.curve[peak_index].strain;
  // Elastic constants from the pre-peak window 10-50 % of the peak.
  std::vector<double> ea, sa, la;
  for (std::size_t i = 0; i <= peak_index && i < res.curve.size(); ++i) {
    const auto& c = res.curve[i];
    if (c.stress_pa >= 0.1 * peak && c.stress_pa <= 0.5 * peak) {
      ea.push_back(c.strain);
      sa.push_back(c.stress_pa);
      la.push_back(c.lateral_strain);
    }
  }
  res.young_modulus_pa = slope(ea, sa);
  res.poisson_ratio = slope(ea, la);
  res.modulus_degenerate = degenerate_window(ea);
  res.broken_tension = s.bonds.count(BondStatus::BrokenTension);
  res.broken_shear = s.bonds.count(BondStatus::BrokenShear);
  res.breaks = s.bonds.events;
  res.profile = tracker.at_peak();
  if (opt.keep_final_state) {
    snapshots.finish(s, s.steps - start, res.states);
    res.final_position_m = s.particles.position_m;
    res.final_velocity_mps = s.particles.velocity_mps;
    res.radius_m = s.particles.radius_m;
    res.bond_ends = s.bonds.ends;
    res.bond_status = s.bonds.status;
  }
  if (res.ok && !res.peak_found)
    res.message = "no post-peak drop below " + std::to_string(opt.stop_fraction) + " x peak before the strain limit " +
                  std::to_string(opt.max_strain);
  if (res.ok && res.modulus_degenerate)
    res.message += (res.message.empty() ? "" : "; ") + degenerate_window_warning(ea.size());
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace dem::lab
