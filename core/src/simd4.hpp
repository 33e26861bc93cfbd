// SPDX-License-Identifier: MIT
#pragma once
/// Four-lane helpers of the batch kernels (parallel_bond_batch.cpp, contact_batch.cpp): GCC vector
/// extensions, each operation the scalar Vec3 code's in its order (no contraction, no reassociation),
/// so a lane's result is bit-identical to the scalar one. Private to core/src.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "dem/system.hpp"
#include "pair_outputs.hpp"
#include "dem/vec3.hpp"

namespace dem::detail::simd4 {

// GCC vector extensions: four doubles, and the lane masks comparisons return (all ones = true).
// On a machine without AVX each operation is two SSE2 instructions; IEEE results are the same.
using V = double __attribute__((vector_size(32)));
using M = long long __attribute__((vector_size(32)));

struct W3 {
  V x, y, z;
};

inline V all(double s) { return V{s, s, s, s}; }
inline W3 add(const W3& a, const W3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline W3 sub(const W3& a, const W3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline W3 mul(const W3& a, V s) { return {a.x * s, a.y * s, a.z * s}; }
inline V dot(const W3& a, const W3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline W3 cross(const W3& a, const W3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline W3 select(M m, const W3& a, const W3& b) { return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z}; }
inline V fabs4(V v) { return reinterpret_cast<V>(reinterpret_cast<M>(v) & M{~(1LL << 63), ~(1LL << 63), ~(1LL << 63), ~(1LL << 63)}); }
inline bool any(M m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }

using Idx = std::uint32_t[4];

inline V gather(const double* a, const Idx& i) { return V{a[i[0]], a[i[1]], a[i[2]], a[i[3]]}; }
inline W3 gather(const Vec3* a, const Idx& i) {
  return {V{a[i[0]].x, a[i[1]].x, a[i[2]].x, a[i[3]].x}, V{a[i[0]].y, a[i[1]].y, a[i[2]].y, a[i[3]].y},
          V{a[i[0]].z, a[i[1]].z, a[i[2]].z, a[i[3]].z}};
}
inline void scatter(Vec3* a, const Idx& i, const W3& v) {
  for (int l = 0; l < 4; ++l) a[i[l]] = {v.x[l], v.y[l], v.z[l]};
}
inline Vec3 lane(const W3& v, int l) { return {v.x[l], v.y[l], v.z[l]}; }

using V2 = double __attribute__((vector_size(16)));
[[gnu::always_inline]] inline V load4(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store4(double* p, V v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline V2 load2(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store2(double* p, V2 v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline V2 low(V v) { return V2{v[0], v[1]}; }
[[gnu::always_inline]] inline V2 high(V v) { return V2{v[2], v[3]}; }

// Rows a, b, c, d (four doubles each) to columns: out[q] = {a[q], b[q], c[q], d[q]} (its own inverse).
[[gnu::always_inline]] inline void transpose4(V& a, V& b, V& c, V& d) {
  const V t0 = __builtin_shuffle(a, b, M{0, 4, 2, 6}), t1 = __builtin_shuffle(a, b, M{1, 5, 3, 7});
  const V t2 = __builtin_shuffle(c, d, M{0, 4, 2, 6}), t3 = __builtin_shuffle(c, d, M{1, 5, 3, 7});
  a = __builtin_shuffle(t0, t2, M{0, 1, 4, 5});
  b = __builtin_shuffle(t1, t3, M{0, 1, 4, 5});
  c = __builtin_shuffle(t0, t2, M{2, 3, 6, 7});
  d = __builtin_shuffle(t1, t3, M{2, 3, 6, 7});
}

// Each lane's force f and torques on i and j into System's force accumulation: PairOutputs::add lane
// by lane, in lane order, with the same additions (a ForceSlot is six doubles: force, then torque),
// the lanes' values moved into rows by transposes and added six at a time instead of one by one.
// For j, a - (-t) is the same IEEE operation as a + t, so -f and tj are subtracted as f and -tj.
[[gnu::always_inline]] inline void add_outputs(const PairOutputs& out, const Idx& k, const Idx& i, const Idx& j,
                                               const W3& f, const W3& ti, const W3& tj) {
  static_assert(sizeof(ForceSlot) == 6 * sizeof(double) && sizeof(Vec3) == 3 * sizeof(double));
  V a0 = f.x, a1 = f.y, a2 = f.z, a3 = ti.x;    // lane l: {f, ti.x}
  V b0 = ti.y, b1 = ti.z, b2 = -tj.y, b3 = -tj.z;  // {ti.y, ti.z, -tj.y, -tj.z}
  V c0 = f.x, c1 = f.y, c2 = f.z, c3 = -tj.x;   // {f, -tj.x}
  transpose4(a0, a1, a2, a3);
  transpose4(b0, b1, b2, b3);
  transpose4(c0, c1, c2, c3);
  const V a[4] = {a0, a1, a2, a3}, b[4] = {b0, b1, b2, b3}, c[4] = {c0, c1, c2, c3};
  for (int l = 0; l < 4; ++l) {
    double* pf = &out.pair_force[k[l]].x;
    store2(pf, low(a[l]));
    pf[2] = a[l][2];
    double* si = &out.accum[i[l]].force_n.x;
    store4(si, load4(si) + a[l]);
    store2(si + 4, load2(si + 4) + low(b[l]));
    if (((i[l] ^ j[l]) >> out.block_shift) == 0) {
      double* sj = &out.accum[j[l]].force_n.x;
      store4(sj, load4(sj) - c[l]);
      store2(sj + 4, load2(sj + 4) - high(b[l]));
    } else {  // {-f, tj}
      double* sf = &out.foreign[out.foreign_of[k[l]]].force_n.x;
      store4(sf, -c[l]);
      store2(sf + 4, -high(b[l]));
    }
  }
}
inline void add_nothing(const PairOutputs& out, const Idx& k, const Idx& i, const Idx& j) {
  for (int l = 0; l < 4; ++l) out.add_nothing(k[l], i[l], j[l]);
}

// contact::rotate_into_plane on four lanes (rigid spin about n, then projection onto the plane).
inline void rotate_into_plane(W3& v, const W3& n, V spin_dt) {
  v = add(v, mul(cross(n, v), spin_dt));
  v = sub(v, mul(n, dot(v, n)));
}

// contact::pair_geometry on four lanes, from d = x_j - x_i and d2 = d . d.
struct Geometry {
  V dist, gap, li, lj, spin_dt;
  W3 n, vt;
};
[[gnu::always_inline]] inline Geometry pair_geometry(const W3& d, V d2, V ri, V rj, const W3& vi, const W3& vj, const W3& wi, const W3& wj,
                              V dt) {
  Geometry g;
  g.dist = V{std::sqrt(d2[0]), std::sqrt(d2[1]), std::sqrt(d2[2]), std::sqrt(d2[3])};
  g.n = mul(d, all(1.0) / g.dist);
  g.gap = g.dist - ri - rj;
  g.li = ri + all(0.5) * g.gap;
  g.lj = rj + all(0.5) * g.gap;
  const W3 vc = sub(sub(vj, vi), cross(add(mul(wj, g.lj), mul(wi, g.li)), g.n));
  g.vt = sub(vc, mul(g.n, dot(vc, g.n)));
  g.spin_dt = (all(0.5) * dot(add(wi, wj), g.n)) * dt;
  return g;
}

// contact::linear_contact_force on four lanes: the shear history sh is rotated, incremented and
// capped in place (and zeroed where the lane does not overlap); returns the force on i (zero there).
[[gnu::always_inline]] inline W3 linear_contact(M overlap, V kn, V gap, const W3& n, const W3& vt, V spin_dt, V dt, double stiffness_ratio,
                         double friction, W3& sh) {
  const W3 zero{};
  const V ks = kn / all(stiffness_ratio);
  const V fn = -kn * gap;
  rotate_into_plane(sh, n, spin_dt);
  sh = add(sh, mul(vt, ks * dt));
  const V fs2 = dot(sh, sh), limit = all(friction) * fn;
  const M slip = overlap & (fs2 > limit * limit);
  // Branch-free: every lane's cap computed, kept only where the lane slips (a lane that does not slip
  // may divide by zero here; its value is discarded).
  const V scale = limit / V{std::sqrt(fs2[0]), std::sqrt(fs2[1]), std::sqrt(fs2[2]), std::sqrt(fs2[3])};
  sh = select(slip, mul(sh, scale), sh);
  const W3 f = select(overlap, add(zero, sub(sh, mul(n, fn))), zero);
  sh = select(overlap, sh, zero);
  return f;
}

}  // namespace dem::detail::simd4
