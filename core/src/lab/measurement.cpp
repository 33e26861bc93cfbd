// SPDX-License-Identifier: MIT
#include "dem/lab/measurement.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dem/error.hpp"
#include "dem/units.hpp"

namespace dem::lab {
namespace {

void add_outer(Mat3& m, const Vec3& a, const Vec3& b) {
  const double av[3] = {a.x, a.y, a.z}, bv[3] = {b.x, b.y, b.z};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) += av[r] * bv[c];
}

Mat3 scaled(Mat3 m, double s) {
  for (double& x : m.v) x *= s;
  return m;
}

double sphere_volume(double r) { return 4.0 / 3.0 * units::kPi * r * r * r; }

// Inverse of a symmetric positive definite 3x3 matrix by cofactors; false when (nearly) singular.
bool invert_spd(const Mat3& a, Mat3& inv) {
  const double c00 = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
  const double c01 = a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2);
  const double c02 = a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0);
  const double det = a(0, 0) * c00 + a(0, 1) * c01 + a(0, 2) * c02;
  const double trace = a(0, 0) + a(1, 1) + a(2, 2);
  // Relative to the scale of the matrix: det / (trace/3)^3 is 1 for an isotropic cloud, 0 for a plane.
  if (!(trace > 0.0) || !(det > 1e-9 * std::pow(trace / 3.0, 3))) return false;
  const double s = 1.0 / det;
  inv(0, 0) = c00 * s;
  inv(0, 1) = (a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2)) * s;
  inv(0, 2) = (a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1)) * s;
  inv(1, 0) = c01 * s;
  inv(1, 1) = (a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0)) * s;
  inv(1, 2) = (a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2)) * s;
  inv(2, 0) = c02 * s;
  inv(2, 1) = (a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1)) * s;
  inv(2, 2) = (a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0)) * s;
  return true;
}

}  // namespace

Mat3 Mat3::symmetric() const {
  Mat3 s;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) s(r, c) = 0.5 * ((*this)(r, c) + (*this)(c, r));
  return s;
}

Mat3 love_weber_sum(const System& s, const std::vector<std::uint8_t>& inside) {
  const auto& p = s.particles;
  if (inside.size() != p.size()) throw InputError("love_weber_sum: selection size differs from the particle count");
  Mat3 sum;
  const auto& pairs = s.interaction_pairs();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [i, j] = pairs[k];
    if (!inside[i] && !inside[j]) continue;
    const Vec3 f = s.interaction_force_on_i(k);
    if (norm2(f) == 0.0) continue;
    // Contact point in the middle of the gap/overlap, as in contact::pair_geometry.
    const Vec3 d = p.position_m[j] - p.position_m[i];
    const double dist = norm(d);
    const Vec3 n = d * (1.0 / dist);
    const double half_gap = 0.5 * (dist - p.radius_m[i] - p.radius_m[j]);
    if (inside[i]) add_outer(sum, n * (p.radius_m[i] + half_gap), f);
    if (inside[j]) add_outer(sum, n * (-(p.radius_m[j] + half_gap)), -f);
  }
  for (const System::WallContact& c : s.wall_contacts())
    if (inside[c.particle]) add_outer(sum, c.point_m - p.position_m[c.particle], c.force_on_particle_n);
  return sum;
}

Mat3 average_stress(const System& s, std::span<const std::uint32_t> ids, double volume_m3) {
  if (!(volume_m3 > 0.0)) throw InputError("average_stress: volume must be > 0");
  std::vector<std::uint8_t> inside(s.particles.size(), 0);
  for (auto i : ids) {
    if (i >= inside.size()) throw InputError("average_stress: particle index " + std::to_string(i) + " out of range");
    inside[i] = 1;
  }
  // Love-Weber average ([Ammeri2009] eq. 20): sigma = (1/V) sum_p sum_c (x^c - x^p) (x) F^c.
  return scaled(love_weber_sum(s, inside), 1.0 / volume_m3);
}

double sphere_overlap_volume(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  if (d <= std::fabs(r1 - r2)) return sphere_volume(std::min(r1, r2));
  // Lens of two intersecting spheres: pi (r1 + r2 - d)^2 (d^2 + 2d(r1 + r2) - 3(r1 - r2)^2) / (12 d).
  const double h = r1 + r2 - d;
  return units::kPi * h * h * (d * d + 2.0 * d * (r1 + r2) - 3.0 * (r1 - r2) * (r1 - r2)) / (12.0 * d);
}

StressMeasurement measure_stress(const System& s, const MeasurementSphere& sphere) {
  if (!(sphere.radius_m > 0.0)) throw InputError("measurement sphere: radius must be > 0");
  const auto& p = s.particles;
  StressMeasurement m;
  std::vector<std::uint8_t> inside(p.size(), 0);
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = norm(p.position_m[i] - sphere.centre_m);
    solid += sphere_overlap_volume(sphere.radius_m, p.radius_m[i], d);
    if (d < sphere.radius_m) {
      inside[i] = 1;
      ++m.particles;
      m.particle_volume_m3 += sphere_volume(p.radius_m[i]);
    }
  }
  const double vs = sphere_volume(sphere.radius_m);
  m.porosity = 1.0 - solid / vs;
  if (m.particles == 0 || !(solid > 0.0)) return m;
  m.volume_m3 = m.particle_volume_m3 * vs / solid;
  // PFC measurement sphere ([Ammeri2009] eq. 21): sigma = (1 - n) / sum V_p * sum_p sum_c (x^c - x^p) (x) F^c.
  m.full_stress_pa = scaled(love_weber_sum(s, inside), (1.0 - m.porosity) / m.particle_volume_m3);
  m.stress_pa = m.full_stress_pa.symmetric();
  return m;
}

StrainMeasurement measure_strain(const std::vector<Vec3>& ref, const std::vector<Vec3>& cur, const MeasurementSphere& sphere) {
  if (ref.size() != cur.size()) throw InputError("measure_strain: reference and current positions differ in count");
  if (!(sphere.radius_m > 0.0)) throw InputError("measurement sphere: radius must be > 0");
  std::vector<std::size_t> ids;
  Vec3 xm{}, um{};
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (norm(ref[i] - sphere.centre_m) >= sphere.radius_m) continue;
    ids.push_back(i);
    xm += ref[i];
    um += cur[i] - ref[i];
  }
  StrainMeasurement m;
  m.particles = ids.size();
  if (ids.size() < 4)
    throw InputError("measure_strain: " + std::to_string(ids.size()) + " particles in the sphere (at least 4 needed)");
  const double inv_n = 1.0 / static_cast<double>(ids.size());
  xm *= inv_n;
  um *= inv_n;
  // Normal equations of min sum |u~ - alpha x~|^2 ([Ammeri2009] eq. 24-26): alpha A = B,
  // A = sum x~ x~^T, B = sum u~ x~^T.
  Mat3 a, b;
  for (auto i : ids) {
    const Vec3 x = ref[i] - xm, u = cur[i] - ref[i] - um;
    add_outer(a, x, x);
    add_outer(b, u, x);
  }
  Mat3 ainv;
  if (!invert_spd(a, ainv))
    throw InputError("measure_strain: the particles in the sphere lie (nearly) on a plane; use a larger sphere");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double v = 0.0;
      for (int k = 0; k < 3; ++k) v += b(r, k) * ainv(k, c);
      m.displacement_gradient(r, c) = v;
    }
  m.strain = m.displacement_gradient.symmetric();
  double sq = 0.0;
  for (auto i : ids) {
    const Vec3 x = ref[i] - xm, u = cur[i] - ref[i] - um;
    const auto& g = m.displacement_gradient;
    const Vec3 pred{g(0, 0) * x.x + g(0, 1) * x.y + g(0, 2) * x.z, g(1, 0) * x.x + g(1, 1) * x.y + g(1, 2) * x.z,
                    g(2, 0) * x.x + g(2, 1) * x.y + g(2, 2) * x.z};
    sq += norm2(u - pred);
  }
  m.rms_residual_m = std::sqrt(sq * inv_n);
  return m;
}

std::vector<MeasurementSphere> spheres_along(const Vec3& a, const Vec3& b, int count, double max_radius_m) {
  if (count < 1) throw InputError("measurement spheres: count must be >= 1");
  const double len = norm(b - a);
  if (!(len > 0.0)) throw InputError("measurement spheres: the section line has zero length");
  const double r = std::min(len / (2.0 * count), max_radius_m);
  if (!(r > 0.0)) throw InputError("measurement spheres: radius must be > 0");
  std::vector<MeasurementSphere> out;
  for (int k = 0; k < count; ++k) out.push_back({a + (b - a) * ((k + 0.5) / count), r});
  return out;
}

StressProfile measure_profile(const System& s, const std::vector<MeasurementSphere>& spheres) {
  StressProfile p;
  p.spheres = spheres;
  for (const auto& sp : spheres) p.stress.push_back(measure_stress(s, sp));
  p.time_s = s.time_s;
  p.step = s.steps;
  return p;
}

void PeakProfileTracker::sample(const System& s, double load_n) {
  if (!enabled() || (have_ && load_n <= best_.load_n)) return;
  best_ = measure_profile(s, spheres_);
  best_.load_n = load_n;
  have_ = true;
}

}  // namespace dem::lab
