// SPDX-License-Identifier: MIT
#include "integrate_batch.hpp"

#include <algorithm>
#include <limits>

#include "simd4.hpp"
#include "simd_dispatch.hpp"

namespace dem::detail {
using namespace simd4;

namespace {

// Four consecutive particles' Vec3s as they lie in memory: a = {x0 y0 z0 x1}, b = {y1 z1 x2 y2},
// c = {z2 x3 y3 z3}. Componentwise arithmetic needs no reordering in this form.
struct Flat {
  V a, b, c;
};
[[gnu::always_inline]] inline Flat load_flat(const Vec3* p) {
  const double* d = &p->x;
  return {load4(d), load4(d + 4), load4(d + 8)};
}
[[gnu::always_inline]] inline void store_flat(Vec3* p, const Flat& f) {
  double* d = &p->x;
  store4(d, f.a), store4(d + 4, f.b), store4(d + 8, f.c);
}
[[gnu::always_inline]] inline Flat operator+(const Flat& p, const Flat& q) { return {p.a + q.a, p.b + q.b, p.c + q.c}; }
[[gnu::always_inline]] inline Flat operator*(const Flat& p, const Flat& q) { return {p.a * q.a, p.b * q.b, p.c * q.c}; }
[[gnu::always_inline]] inline Flat operator*(const Flat& p, V s) { return {p.a * s, p.b * s, p.c * s}; }

// One value per particle, s = {s0 s1 s2 s3}, spread over the particles' components.
template <class T>
[[gnu::always_inline]] inline void spread(T s, T& a, T& b, T& c) {
  a = __builtin_shuffle(s, M{0, 0, 0, 1});
  b = __builtin_shuffle(s, M{1, 1, 2, 2});
  c = __builtin_shuffle(s, M{2, 3, 3, 3});
}
[[gnu::always_inline]] inline Flat spread(V s) {
  Flat f;
  spread(s, f.a, f.b, f.c);
  return f;
}

// The force and the torque of four consecutive ForceSlots (six doubles each: force, then torque).
[[gnu::always_inline]] inline void load_slots(const ForceSlot* s, Flat& force, Flat& torque) {
  const double* d = &s->force_n.x;
  const V l0 = load4(d), l1 = load4(d + 4), l2 = load4(d + 8), l3 = load4(d + 12), l4 = load4(d + 16),
          l5 = load4(d + 20);
  // l0 = f0x f0y f0z t0x | l1 = t0y t0z f1x f1y | l2 = f1z t1x t1y t1z | l3 = f2x f2y f2z t2x | ...
  force.a = __builtin_shuffle(l0, l1, M{0, 1, 2, 6});
  force.b = __builtin_shuffle(__builtin_shuffle(l1, l2, M{3, 4, 0, 0}), l3, M{0, 1, 4, 5});
  force.c = __builtin_shuffle(__builtin_shuffle(l3, l4, M{2, 6, 7, 0}), l5, M{0, 1, 2, 4});
  torque.a = __builtin_shuffle(__builtin_shuffle(l0, l1, M{3, 4, 5, 0}), l2, M{0, 1, 2, 5});
  torque.b = __builtin_shuffle(__builtin_shuffle(l2, l3, M{2, 3, 7, 0}), l4, M{0, 1, 2, 4});
  torque.c = __builtin_shuffle(l4, l5, M{1, 5, 6, 7});
}

// damped() componentwise: f - alpha |f| sign(v), the sign 1, -1 or +0 as in damping_sign().
[[gnu::always_inline]] inline V damped4(V f, V v, V alpha) {
  const M one = reinterpret_cast<M>(all(1.0));
  const V sign = reinterpret_cast<V>((v > all(0.0)) & one) - reinterpret_cast<V>((v < all(0.0)) & one);
  return f - alpha * fabs4(f) * sign;
}
[[gnu::always_inline]] inline Flat damped4(const Flat& f, const Flat& v, V alpha) {
  return {damped4(f.a, v.a, alpha), damped4(f.b, v.b, alpha), damped4(f.c, v.c, alpha)};
}

// The per-particle |v|^2 = (x x + y y) + z z of a Flat.
[[gnu::always_inline]] inline V norm2_per_particle(const Flat& v) {
  const V x = __builtin_shuffle(__builtin_shuffle(v.a, v.b, M{0, 3, 6, 0}), v.c, M{0, 1, 2, 5});
  const V y = __builtin_shuffle(__builtin_shuffle(v.a, v.b, M{1, 4, 7, 0}), v.c, M{0, 1, 2, 6});
  const V z = __builtin_shuffle(__builtin_shuffle(v.a, v.b, M{2, 5, 0, 0}), v.c, M{0, 1, 4, 7});
  return x * x + y * y + z * z;
}

// advance_particles at one instruction-set level (simd_dispatch.hpp).
[[gnu::always_inline]] inline void advance_four_at_a_time(const IntegrateContext& c, std::size_t begin, std::size_t end,
                                                          IntegrateExtremes& x) {
  const double dt = c.dt_s;
  const V vdt = all(dt), alpha = all(c.local_damping), keep = all(c.keep), inf = all(std::numeric_limits<double>::infinity());
  const ForceSources& src = c.forces;
  const Vec3 g = src.gravity_mps2;
  const Flat gravity{V{g.x, g.y, g.z, g.x}, V{g.y, g.z, g.x, g.y}, V{g.z, g.x, g.y, g.z}};
  V vmax2 = all(0.0);
  M fast{};
  std::size_t i = begin;
  for (; i + 4 <= end; i += 4) {
    // particle_sum(): (walls + gravity) + block sums, then any cross-block slots one by one.
    Flat f = load_flat(src.wall_force_n + i) + gravity * spread(load4(src.mass_kg + i));
    Flat t = load_flat(src.wall_torque_nm + i);
    Flat fa, ta;
    load_slots(src.accum + i, fa, ta);
    f = f + fa;
    t = t + ta;
    if (src.foreign_offset[i] != src.foreign_offset[i + 4]) {
      Vec3 fs[4], ts[4];
      store_flat(fs, f), store_flat(ts, t);
      for (std::size_t l = 0; l < 4; ++l)
        for (std::uint32_t e = src.foreign_offset[i + l]; e < src.foreign_offset[i + l + 1]; ++e) {
          fs[l] += src.foreign[e].force_n;
          ts[l] += src.foreign[e].torque_nm;
        }
      f = load_flat(fs), t = load_flat(ts);
    }
    // advance_particle(): kinematic particles keep their velocities.
    const Flat v0 = load_flat(c.velocity_mps + i), w0 = load_flat(c.angular_velocity_radps + i);
    Flat v = v0 + damped4(f, v0, alpha) * spread(load4(c.inv_mass_per_kg + i) * vdt);
    Flat w = w0 + damped4(t, w0, alpha) * spread(load4(c.inv_inertia_per_kgm2 + i) * vdt);
    if (c.keep != 1.0) v = v * keep, w = w * keep;
    const M kin = V{double(c.kinematic[i]), double(c.kinematic[i + 1]), double(c.kinematic[i + 2]),
                    double(c.kinematic[i + 3])} != all(0.0);
    M ka, kb, kc;
    spread(kin, ka, kb, kc);
    v = {ka ? v0.a : v.a, kb ? v0.b : v.b, kc ? v0.c : v.c};
    w = {ka ? w0.a : w.a, kb ? w0.b : w.b, kc ? w0.c : w.c};
    store_flat(c.velocity_mps + i, v);
    store_flat(c.angular_velocity_radps + i, w);
    store_flat(c.position_m + i, load_flat(c.position_m + i) + v * vdt);
    const V v2 = norm2_per_particle(v);
    const V v2f = v2 < inf ? v2 : inf;
    vmax2 = vmax2 < v2f ? v2f : vmax2;
    const V r = load4(c.radius_m + i);
    fast |= v2f * (vdt * vdt) > all(0.0099) * (r * r);
  }
  for (int l = 0; l < 4; ++l) {
    x.vmax2 = std::max(x.vmax2, vmax2[l]);
    x.fast |= fast[l] != 0;
  }
  for (; i < end; ++i) advance_particle(c, i, x);
}

}  // namespace

// At every level, as step_four_parallel_bonds.
DEMCAL_SIMD_KERNEL(void, advance_particles,
                   (const IntegrateContext& c, std::size_t begin, std::size_t end, IntegrateExtremes& x),
                   (c, begin, end, x), advance_four_at_a_time)

}  // namespace dem::detail
