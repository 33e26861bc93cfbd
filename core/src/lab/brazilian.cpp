// SPDX-License-Identifier: MIT
#include "dem/lab/brazilian.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "dem/error.hpp"
#include "dem/lab/loading.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/system.hpp"
#include "dem/units.hpp"
#include "probe_parts.hpp"

namespace dem::lab {
namespace {

// The disc squeezed along x between walls 0 and 1 (planes or curved jaws) closing at a constant rate.
class BrazilianProbe final : public detail::LoadPointProbe<BrazilianOptions> {
 public:
  BrazilianProbe(const Packing& packing, const BrazilianOptions& opt, BrazilianResult& res, bool curved, double span)
      : LoadPointProbe(opt, res.curve), packing_(packing), res_(res), curved_(curved), span_(span),
        // sigma_t = 2F / (pi D t) (ISRM 1978 suggested method; elastic disc, Hertz 1883).
        to_stress_(2.0 / (units::kPi * res.diameter_m * res.thickness_m)) {}

  LoadingStart start(System& s) override {
    d0_ = s.walls[1].point_m.x - s.walls[0].point_m.x;  // closure = d0 - current gap of the axes
    const double v = 0.5 * opt_.loading_rate_per_s * (curved_ ? span_ : d0_);
    s.walls[0].velocity_mps = {v, 0, 0};
    s.walls[1].velocity_mps = {-v, 0, 0};
    LoadingStart begin;
    begin.max_steps = static_cast<std::uint64_t>(opt_.max_strain / (opt_.loading_rate_per_s * s.dt_s)) + 1;
    const Vec3 centre = packing_.box_min_m;
    const double radius = packing_.box_max_m.x, zmid = 0.5 * (packing_.box_min_m.z + packing_.box_max_m.z);
    if (opt_.measure_spheres > 0)
      begin.spheres = spheres_along({centre.x - radius, centre.y, zmid}, {centre.x + radius, centre.y, zmid},
                                    opt_.measure_spheres, 0.5 * res_.thickness_m);
    return begin;
  }

  LoadingReading read(const System& s, std::uint64_t k) override {
    LoadPoint& c = last_;
    // Load along x: the plane's normal force, or the x-component of the force on a curved jaw.
    c.force_a_n = curved_ ? -s.walls[0].force_n.x : s.walls[0].normal_force_n;
    c.force_b_n = curved_ ? s.walls[1].force_n.x : s.walls[1].normal_force_n;
    c.force_n = 0.5 * (c.force_a_n + c.force_b_n);
    c.stress_pa = to_stress_ * c.force_n;
    c.displacement_m = d0_ - (s.walls[1].point_m.x - s.walls[0].point_m.x);
    c.time_s = s.time_s;
    c.step = k;
    return loaded(k);
  }

  void on_new_peak(const System& /*s*/) override {
    res_.displacement_at_peak_m = last_.displacement_m;
    res_.platen_imbalance_at_peak = imbalance();
  }

  [[nodiscard]] double to_stress() const { return to_stress_; }

 private:
  const Packing& packing_;
  BrazilianResult& res_;
  bool curved_;
  double span_, to_stress_, d0_ = 0.0;
};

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
  BrazilianProbe probe(packing, opt, res, curved, xmax - xmin);
  const LoadingState st = run_loading(s, "brazilian", opt, probe, res);
  res.peak_force_n = st.peak;
  res.tensile_strength_pa = probe.to_stress() * st.peak;
  // Median |x - centre| / R of the breaks, all of them and those up to the peak's curve sample.
  const double peak_time = st.peak_sampled && st.peak_sample < res.curve.size() ? res.curve[st.peak_sample].time_s
                                                                                : std::numeric_limits<double>::infinity();
  auto median_distance = [&](double until_s) {
    std::vector<double> d;
    for (const auto& ev : res.breaks)
      if (ev.time_s <= until_s) d.push_back(std::fabs(ev.position_m.x - centre.x) / radius);
    if (d.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    return d[d.size() / 2];
  };
  if (!res.breaks.empty()) res.break_distance_along_load = median_distance(std::numeric_limits<double>::infinity());
  res.break_distance_at_peak = median_distance(peak_time);
  if (res.ok && !res.peak_found)
    res.message = "no post-peak drop below " + std::to_string(opt.stop_fraction) + " x peak force before the closure limit " +
                  std::to_string(opt.max_strain) + " x D";
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace dem::lab
