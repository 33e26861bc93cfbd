// SPDX-License-Identifier: MIT
#include "parallel_bond_batch.hpp"

#include "simd4.hpp"
#include "simd_dispatch.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>


namespace dem::detail {
using namespace simd4;

namespace {

using bond::BondConstants;
using bond::BondState;
using bond::BondStrength;

// The block loads below read a struct as two groups of four doubles in declaration order.
static_assert(sizeof(BondConstants) == 8 * sizeof(double) && offsetof(BondConstants, kn_area) == 0 &&
              offsetof(BondConstants, inv_area) == 4 * sizeof(double) &&
              offsetof(BondConstants, contact_kn) == 7 * sizeof(double));
static_assert(sizeof(BondState) == 8 * sizeof(double) && offsetof(BondState, shear_force_n) == sizeof(double) &&
              offsetof(BondState, twist_moment_nm) == 4 * sizeof(double) &&
              offsetof(BondState, bend_moment_nm) == 5 * sizeof(double));
static_assert(sizeof(BondStrength) == 2 * sizeof(double) && offsetof(BondStrength, cohesion_pa) == sizeof(double));

// What a group of bonds carries into the step: constants, strengths, rest distance and state.
template <class T>
struct BondLanes {
  T kn_area, ks_area, kn_inertia, ks_polar, inv_area, r_over_i, r_over_j, contact_kn;
  T tensile, cohesion, rest, mt;
  W3T<T> fs, mb;
};

// Any four bonds b0 .. b3: each lane's constants and state as two rows of four doubles, transposed
// in registers (the same values as lane-by-lane loads; four consecutive bonds are the usual group,
// as pairs and bonds are both in (i, j) order, and then the rows are contiguous).
[[gnu::always_inline]] inline void load_lanes(const bond::ParallelBondModel& model, const bond::BondTable& table,
                                              const std::uint32_t* bb, BondLanes<V>& o) {
  const double* k[4];
  const double* st[4];
  for (int l = 0; l < 4; ++l) k[l] = &model.constants[bb[l]].kn_area, st[l] = &model.state[bb[l]].normal_force_n;
  V r0 = load4(k[0]), r1 = load4(k[1]), r2 = load4(k[2]), r3 = load4(k[3]);
  transpose4(r0, r1, r2, r3);
  o.kn_area = r0, o.ks_area = r1, o.kn_inertia = r2, o.ks_polar = r3;
  r0 = load4(k[0] + 4), r1 = load4(k[1] + 4), r2 = load4(k[2] + 4), r3 = load4(k[3] + 4);
  transpose4(r0, r1, r2, r3);
  o.inv_area = r0, o.r_over_i = r1, o.r_over_j = r2, o.contact_kn = r3;
  const double* g[4];
  for (int l = 0; l < 4; ++l) g[l] = &model.strength[bb[l]].tensile_pa;
  const V2 g0 = load2(g[0]), g1 = load2(g[1]), g2 = load2(g[2]), g3 = load2(g[3]);  // {tensile, cohesion}
  o.tensile = V{g0[0], g1[0], g2[0], g3[0]};
  o.cohesion = V{g0[1], g1[1], g2[1], g3[1]};
  const bool consecutive = bb[1] == bb[0] + 1 && bb[2] == bb[0] + 2 && bb[3] == bb[0] + 3;
  o.rest = consecutive ? load4(table.rest_distance_m.data() + bb[0]) : gather(table.rest_distance_m.data(), bb);
  r0 = load4(st[0]), r1 = load4(st[1]), r2 = load4(st[2]), r3 = load4(st[3]);
  transpose4(r0, r1, r2, r3);  // r0: normal force (recomputed, not read)
  o.fs = {r1, r2, r3};
  r0 = load4(st[0] + 4), r1 = load4(st[1] + 4), r2 = load4(st[2] + 4), r3 = load4(st[3] + 4);
  transpose4(r0, r1, r2, r3);
  o.mt = r0, o.mb = {r1, r2, r3};
}
// Eight bonds as two groups of four.
[[gnu::always_inline]] inline void load_lanes(const bond::ParallelBondModel& model, const bond::BondTable& table,
                                              const std::uint32_t* bb, BondLanes<V8>& o) {
  BondLanes<V> a{}, b{};
  load_lanes(model, table, bb, a), load_lanes(model, table, bb + 4, b);
  o = {cat(a.kn_area, b.kn_area),   cat(a.ks_area, b.ks_area),   cat(a.kn_inertia, b.kn_inertia),
       cat(a.ks_polar, b.ks_polar), cat(a.inv_area, b.inv_area), cat(a.r_over_i, b.r_over_i),
       cat(a.r_over_j, b.r_over_j), cat(a.contact_kn, b.contact_kn), cat(a.tensile, b.tensile),
       cat(a.cohesion, b.cohesion), cat(a.rest, b.rest),         cat(a.mt, b.mt),
       cat(a.fs, b.fs),             cat(a.mb, b.mb)};
}

// The new state of four intact bonds, transposed back and stored as rows.
[[gnu::always_inline]] inline void store_lanes(bond::ParallelBondModel& model, const std::uint32_t* bb, V fnb, const W3& fs, V mt,
                                               const W3& mb) {
  double* st[4];
  for (int l = 0; l < 4; ++l) st[l] = &model.state[bb[l]].normal_force_n;
  V r0 = fnb, r1 = fs.x, r2 = fs.y, r3 = fs.z;
  transpose4(r0, r1, r2, r3);
  store4(st[0], r0), store4(st[1], r1), store4(st[2], r2), store4(st[3], r3);
  r0 = mt, r1 = mb.x, r2 = mb.y, r3 = mb.z;
  transpose4(r0, r1, r2, r3);
  store4(st[0] + 4, r0), store4(st[1] + 4, r1), store4(st[2] + 4, r2), store4(st[3] + 4, r3);
}
[[gnu::always_inline]] inline void store_lanes(bond::ParallelBondModel& model, const std::uint32_t* bb, V8 fnb, const W3x8& fs,
                                               V8 mt, const W3x8& mb) {
  store_lanes(model, bb, lo(fnb), lo(fs), lo(mt), lo(mb));
  store_lanes(model, bb + 4, hi(fnb), hi(fs), hi(mt), hi(mb));
}

// One group of kLanes<T> (four or eight) pairs; returns false (touching nothing) when a lane's
// bond is not engaged.
template <class T>
[[gnu::always_inline]] inline bool parallel_bond_lanes(const BondBatchContext& c, bond::ParallelBondModel& model,
                                                       bond::BondTable& table, const std::uint32_t* pairs,
                                                       std::vector<bond::BreakEvent>& broken) {
  using Mask = typename MaskOf<T>::type;
  constexpr int N = kLanes<T>;
  std::uint32_t kk[N], ii[N], jj[N], bb[N];
  for (int l = 0; l < N; ++l) {
    const std::uint32_t k = pairs[l];
    const std::int32_t b = c.bond_of[k];
    if (b < 0 || !table.engaged[static_cast<std::size_t>(b)]) return false;
    kk[l] = k;
    ii[l] = c.pair[k][0];
    jj[l] = c.pair[k][1];
    bb[l] = static_cast<std::uint32_t>(b);
  }
  W3T<T> xi, xj, vi, vj, wi, wj;
  T ri, rj;
  gather_position(c, ii, xi, ri), gather_position(c, jj, xj, rj);
  gather_motion(c, ii, vi, wi), gather_motion(c, jj, vj, wj);
  const T dt = splat<T>(c.dt_s), half = splat<T>(0.5), zero_t = splat<T>(0.0);
  const W3T<T> zero{};

  // contact::pair_geometry (simd4::pair_geometry's operations written out: with that helper and
  // simd4::linear_contact this kernel measured about 4 % slower, BM_DamagedSpecimenStep 242 vs 233 us
  // per step over 10 repetitions; with simd4::linear_contact alone it was level)
  const W3T<T> d = sub(xj, xi);
  const T d2 = dot(d, d);
  const T dist = sqrt_lanes(d2);
  const W3T<T> n = mul(d, splat<T>(1.0) / dist);
  const T gap = dist - ri - rj;
  const T li = ri + half * gap, lj = rj + half * gap;
  const W3T<T> vc = sub(sub(vj, vi), cross(add(mul(wj, lj), mul(wi, li)), n));
  const W3T<T> vt = sub(vc, mul(n, dot(vc, n)));
  const W3T<T> spin = sub(wj, wi);
  const T spin_dt = (half * dot(add(wi, wj), n)) * dt;

  // The bonds' constants, strengths and state.
  BondLanes<T> bl{};
  load_lanes(model, table, bb, bl);

  // contact::linear_contact_force while the bonded pair overlaps (kn cached with the bond)
  const Mask overlap = lt(gap, zero_t);
  W3T<T> sh;
  gather(c.shear_force_n, kk, sh);
  W3T<T> f = linear_contact(overlap, bl.contact_kn, gap, n, vt, spin_dt, dt, c.contact.stiffness_ratio, c.contact.friction, sh);
  scatter(c.shear_force_n, kk, sh);

  // bond::update_bond
  W3T<T> fs = bl.fs, mb = bl.mb;
  T mt = bl.mt;
  const T fnb = bl.kn_area * (dist - bl.rest);
  rotate_into_plane(fs, n, spin_dt);
  fs = add(fs, mul(vt, bl.ks_area * dt));
  const T twist = dot(spin, n);
  const W3T<T> bend = sub(spin, mul(n, twist));
  mt = mt + bl.ks_polar * twist * dt;
  rotate_into_plane(mb, n, spin_dt);
  mb = add(mb, mul(bend, bl.kn_inertia * dt));
  const T sigma_n = fnb * bl.inv_area;
  const T beta = splat<T>(model.params.moment_factor);
  const T bend_room = bl.tensile - sigma_n;
  const T bend_stress2 = beta * beta * dot(mb, mb) * bl.r_over_i * bl.r_over_i;
  const Mask tension = le(bend_room, zero_t) | ge(bend_stress2, bend_room * bend_room);
  const T shear_room = bl.cohesion - sigma_n * splat<T>(model.tan_friction_angle) - beta * fabs_lanes(mt) * bl.r_over_j;
  const T shear_stress2 = dot(fs, fs) * bl.inv_area * bl.inv_area;
  const Mask shear = ~tension & (le(shear_room, zero_t) | ge(shear_stress2, shear_room * shear_room));
  const Mask intact = ~(tension | shear);

  f = select(intact, add(f, add(mul(n, fnb), fs)), f);
  const W3T<T> mom = select(intact, add(zero, add(mul(n, mt), mb)), zero);
  if (!any(~intact)) {
    store_lanes(model, bb, fnb, fs, mt, mb);
  } else {
    for (int l = 0; l < N; ++l) {
      bond::BondState& s = model.state[bb[l]];
      if (intact[l]) {
        s.normal_force_n = fnb[l];
        s.shear_force_n = lane(fs, l);
        s.twist_moment_nm = mt[l];
        s.bend_moment_nm = lane(mb, l);
      } else {  // as ParallelBondModel::update: zeroed, disengaged, recorded at the contact point
        s = bond::BondState{};
        const bond::BondStatus status = tension[l] ? bond::BondStatus::BrokenTension : bond::BondStatus::BrokenShear;
        table.status[bb[l]] = status;
        table.engaged[bb[l]] = 0;
        const Vec3 point = lane(xi, l) + lane(n, l) * li[l];
        broken.push_back({c.time_s, point, bb[l], status, 0});
      }
    }
  }
  add_outputs(c.out, kk, ii, jj, f, add(cross(mul(n, li), f), mom), sub(cross(mul(n, lj), f), mom));
  return true;
}

// The groups' loop at one level: its constants stay in registers, one call per run of groups. The
// AVX-512 copy steps two groups at once where both are engaged: each lane's operations, the state
// and break writes and the force additions (lane by lane, in lane order) are those of two groups
// of four one after the other, so every level gives the same bits.
template <SimdLevel level>
[[gnu::always_inline]] inline std::size_t parallel_bond_groups(const BondBatchContext& context, bond::ParallelBondModel& model,
                                                               bond::BondTable& table, const std::uint32_t* pairs,
                                                               std::size_t groups, std::vector<bond::BreakEvent>& broken) {
  const BondBatchContext c = context;  // a local copy: no store in the loop can change it, so its values stay in registers
  std::size_t g = 0;
  while (g < groups) {
    if constexpr (level == SimdLevel::avx512)
      if (g + 2 <= groups && parallel_bond_lanes<V8>(c, model, table, pairs + 4 * g, broken)) {
        g += 2;
        continue;
      }
    if (!parallel_bond_lanes<V>(c, model, table, pairs + 4 * g, broken)) break;
    ++g;
  }
  return g;
}

}  // namespace

// Compiled for AVX-512, AVX2 and the baseline, builds staying -march independent (no FMA at any
// level: the same roundings).
DEMCAL_SIMD_KERNEL(std::size_t, step_parallel_bond_groups,
                   (const BondBatchContext& c, bond::ParallelBondModel& model, bond::BondTable& table,
                    const std::uint32_t* pairs, std::size_t groups, std::vector<bond::BreakEvent>& broken),
                   (c, model, table, pairs, groups, broken), parallel_bond_groups)

}  // namespace dem::detail
