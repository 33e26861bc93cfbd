// SPDX-License-Identifier: MIT
#pragma once
/// Four- and eight-lane helpers of the batch kernels (parallel_bond_batch.cpp, contact_batch.cpp): GCC vector
/// extensions, each operation the scalar Vec3 code's in its order (no contraction, no reassociation),
/// so a lane's result is bit-identical to the scalar one. Private to core/src.
#include <array>
#include <cmath>
#include <cstddef>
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
// Eight doubles: the AVX-512 copy of the bond kernel steps two groups of four at once.
using V8 = double __attribute__((vector_size(64)));
using M8 = long long __attribute__((vector_size(64)));
template <class T>
struct MaskOf;
template <>
struct MaskOf<V> {
  using type = M;
};
template <>
struct MaskOf<V8> {
  using type = M8;
};
template <class T>
inline constexpr int kLanes = sizeof(T) / sizeof(double);

template <class T>
struct W3T {
  T x, y, z;
};
using W3 = W3T<V>;
using W3x8 = W3T<V8>;

template <class T>
[[gnu::always_inline]] inline T splat(double s) {
  T v;
  for (int l = 0; l < kLanes<T>; ++l) v[l] = s;
  return v;
}
inline V all(double s) { return splat<V>(s); }
template <class T>
[[gnu::always_inline]] inline W3T<T> add(const W3T<T>& a, const W3T<T>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T>
[[gnu::always_inline]] inline W3T<T> sub(const W3T<T>& a, const W3T<T>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T>
[[gnu::always_inline]] inline W3T<T> mul(const W3T<T>& a, T s) { return {a.x * s, a.y * s, a.z * s}; }
template <class T>
[[gnu::always_inline]] inline T dot(const W3T<T>& a, const W3T<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T>
[[gnu::always_inline]] inline W3T<T> cross(const W3T<T>& a, const W3T<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T, class Mask>
[[gnu::always_inline]] inline W3T<T> select(Mask m, const W3T<T>& a, const W3T<T>& b) {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}
template <class T>
[[gnu::always_inline]] inline T fabs_lanes(T v) {
  using Mask = typename MaskOf<T>::type;
  return reinterpret_cast<T>(reinterpret_cast<Mask>(v) & ~(1LL << 63));
}
using M2 = long long __attribute__((vector_size(16)));
[[gnu::always_inline]] inline bool any(M m) {
  const M2 h = __builtin_shufflevector(m, m, 0, 1) | __builtin_shufflevector(m, m, 2, 3);
  return (h[0] | h[1]) != 0;
}
[[gnu::always_inline]] inline bool any(M8 m) {
  return any(M(__builtin_shufflevector(m, m, 0, 1, 2, 3) | __builtin_shufflevector(m, m, 4, 5, 6, 7)));
}// Lane by lane in one initialiser, which GCC turns into one vsqrtpd (a loop of std::sqrt it leaves
// scalar, each with its errno branch).
[[gnu::always_inline]] inline V sqrt_lanes(V v) { return V{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])}; }
[[gnu::always_inline]] inline V8 sqrt_lanes(V8 v) {
  return V8{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3]),
            std::sqrt(v[4]), std::sqrt(v[5]), std::sqrt(v[6]), std::sqrt(v[7])};
}

// Two groups of four as one of eight, and back.
[[gnu::always_inline]] inline V8 cat(V a, V b) { return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7); }
[[gnu::always_inline]] inline V lo(V8 v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3); }
[[gnu::always_inline]] inline V hi(V8 v) { return __builtin_shufflevector(v, v, 4, 5, 6, 7); }
[[gnu::always_inline]] inline W3x8 cat(const W3& a, const W3& b) { return {cat(a.x, b.x), cat(a.y, b.y), cat(a.z, b.z)}; }
[[gnu::always_inline]] inline M8 cat_mask(M a, M b) { return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7); }
[[gnu::always_inline]] inline W3 lo(const W3x8& v) { return {lo(v.x), lo(v.y), lo(v.z)}; }
[[gnu::always_inline]] inline W3 hi(const W3x8& v) { return {hi(v.x), hi(v.y), hi(v.z)}; }

// Comparisons. Eight lanes compare as two halves: in a body without a target (simd_dispatch.hpp)
// GCC 12 lowers an eight-lane comparison to eight scalar ones before it is inlined into the AVX-512
// copy, while four-lane ones stay vector instructions.
[[gnu::always_inline]] inline M lt(V a, V b) { return a < b; }
[[gnu::always_inline]] inline M le(V a, V b) { return a <= b; }
[[gnu::always_inline]] inline M8 lt(V8 a, V8 b) { return cat_mask(lo(a) < lo(b), hi(a) < hi(b)); }
[[gnu::always_inline]] inline M8 le(V8 a, V8 b) { return cat_mask(lo(a) <= lo(b), hi(a) <= hi(b)); }
template <class T>
[[gnu::always_inline]] inline auto gt(T a, T b) { return lt(b, a); }
template <class T>
[[gnu::always_inline]] inline auto ge(T a, T b) { return le(b, a); }

using Idx = std::uint32_t[4];

inline V gather(const double* a, const std::uint32_t* i) { return V{a[i[0]], a[i[1]], a[i[2]], a[i[3]]}; }
inline W3 gather(const Vec3* a, const std::uint32_t* i) {
  return {V{a[i[0]].x, a[i[1]].x, a[i[2]].x, a[i[3]].x}, V{a[i[0]].y, a[i[1]].y, a[i[2]].y, a[i[3]].y},
          V{a[i[0]].z, a[i[1]].z, a[i[2]].z, a[i[3]].z}};
}
inline void scatter(Vec3* a, const std::uint32_t* i, const W3& v) {
  for (int l = 0; l < 4; ++l) a[i[l]] = {v.x[l], v.y[l], v.z[l]};
}
// Eight lanes as two groups of four.
[[gnu::always_inline]] inline void gather(const Vec3* a, const std::uint32_t* i, W3x8& v) { v = cat(gather(a, i), gather(a, i + 4)); }
[[gnu::always_inline]] inline void gather(const Vec3* a, const std::uint32_t* i, W3& v) { v = gather(a, i); }
[[gnu::always_inline]] inline void scatter(Vec3* a, const std::uint32_t* i, const W3x8& v) {
  scatter(a, i, lo(v));
  scatter(a, i + 4, hi(v));
}
template <class T>
[[gnu::always_inline]] inline Vec3 lane(const W3T<T>& v, int l) { return {v.x[l], v.y[l], v.z[l]}; }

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

// Four or eight particles' position and radius, and their velocity and spin, from the particle
// arrays of `p` (BondBatchContext).
template <class P>
[[gnu::always_inline]] inline void gather_position(const P& p, const std::uint32_t* i, W3& x, V& r) {
  x = gather(p.position_m, i), r = gather(p.radius_m, i);
}
template <class P>
[[gnu::always_inline]] inline void gather_motion(const P& p, const std::uint32_t* i, W3& v, W3& w) {
  v = gather(p.velocity_mps, i), w = gather(p.angular_velocity_radps, i);
}
template <class P>
[[gnu::always_inline]] inline void gather_position(const P& p, const std::uint32_t* i, W3x8& x, V8& r) {
  W3 x0, x1;
  V r0, r1;
  gather_position(p, i, x0, r0), gather_position(p, i + 4, x1, r1);
  x = cat(x0, x1), r = cat(r0, r1);
}
template <class P>
[[gnu::always_inline]] inline void gather_motion(const P& p, const std::uint32_t* i, W3x8& v, W3x8& w) {
  W3 v0, v1, w0, w1;
  gather_motion(p, i, v0, w0), gather_motion(p, i + 4, v1, w1);
  v = cat(v0, v1), w = cat(w0, w1);
}

// Each lane's force f and torques on i and j into System's force accumulation: PairOutputs::add lane
// by lane, in lane order, with the same additions (a ForceSlot is six doubles: force, then torque),
// the lanes' values moved into rows by transposes and added six at a time instead of one by one.
// For j, a - (-t) is the same IEEE operation as a + t, so -f and tj are subtracted as f and -tj.
[[gnu::always_inline]] inline void add_outputs(const PairOutputs& out, const std::uint32_t* k, const std::uint32_t* i,
                                               const std::uint32_t* j, const W3& f, const W3& ti, const W3& tj) {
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
// Eight lanes: the first four, then the last four (the lanes' order).
[[gnu::always_inline]] inline void add_outputs(const PairOutputs& out, const std::uint32_t* k, const std::uint32_t* i,
                                               const std::uint32_t* j, const W3x8& f, const W3x8& ti, const W3x8& tj) {
  add_outputs(out, k, i, j, lo(f), lo(ti), lo(tj));
  add_outputs(out, k + 4, i + 4, j + 4, hi(f), hi(ti), hi(tj));
}
inline void add_nothing(const PairOutputs& out, const std::uint32_t* k, const std::uint32_t* i, const std::uint32_t* j) {
  for (int l = 0; l < 4; ++l) out.add_nothing(k[l], i[l], j[l]);
}

// contact::rotate_into_plane on four lanes (rigid spin about n, then projection onto the plane).
template <class T>
[[gnu::always_inline]] inline void rotate_into_plane(W3T<T>& v, const W3T<T>& n, T spin_dt) {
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
template <class T, class Mask>
[[gnu::always_inline]] inline W3T<T> linear_contact(Mask overlap, T kn, T gap, const W3T<T>& n, const W3T<T>& vt, T spin_dt, T dt,
                                                    double stiffness_ratio, double friction, W3T<T>& sh) {
  const W3T<T> zero{};
  const T ks = kn / splat<T>(stiffness_ratio);
  const T fn = -kn * gap;
  rotate_into_plane(sh, n, spin_dt);
  sh = add(sh, mul(vt, ks * dt));
  const T fs2 = dot(sh, sh), limit = splat<T>(friction) * fn;
  const Mask slip = overlap & gt(fs2, limit * limit);
  if (any(slip)) {  // scaled back to the Coulomb limit (the other lanes' quotients are not used)
    const T scale = slip ? limit / sqrt_lanes(fs2) : splat<T>(1.0);
    sh = select(slip, mul(sh, scale), sh);
  }
  const W3T<T> f = select(overlap, add(zero, sub(sh, mul(n, fn))), zero);
  sh = select(overlap, sh, zero);
  return f;
}

}  // namespace dem::detail::simd4
