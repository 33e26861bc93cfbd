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

// What a group of four bonds carries into the step: constants, strengths, rest distance and state.
struct BondLanes {
  V kn_area, ks_area, kn_inertia, ks_polar, inv_area, r_over_i, r_over_j, contact_kn;
  V tensile, cohesion, rest, mt;
  W3 fs, mb;
};

// Four consecutive bonds b .. b + 3 (the usual group: pairs and bonds are both in (i, j) order):
// contiguous loads transposed in registers, the same values as the lane-by-lane loads.
[[gnu::always_inline]] inline BondLanes load_consecutive(const bond::ParallelBondModel& model, const bond::BondTable& table, std::uint32_t b) {
  BondLanes o;
  const double* k = &model.constants[b].kn_area;
  V r0 = load4(k), r1 = load4(k + 8), r2 = load4(k + 16), r3 = load4(k + 24);
  transpose4(r0, r1, r2, r3);
  o.kn_area = r0, o.ks_area = r1, o.kn_inertia = r2, o.ks_polar = r3;
  r0 = load4(k + 4), r1 = load4(k + 12), r2 = load4(k + 20), r3 = load4(k + 28);
  transpose4(r0, r1, r2, r3);
  o.inv_area = r0, o.r_over_i = r1, o.r_over_j = r2, o.contact_kn = r3;
  const double* g = &model.strength[b].tensile_pa;
  const V g0 = load4(g), g1 = load4(g + 4);  // t0 c0 t1 c1 | t2 c2 t3 c3
  o.tensile = __builtin_shuffle(g0, g1, M{0, 2, 4, 6});
  o.cohesion = __builtin_shuffle(g0, g1, M{1, 3, 5, 7});
  o.rest = load4(table.rest_distance_m.data() + b);
  const double* st = &model.state[b].normal_force_n;
  r0 = load4(st), r1 = load4(st + 8), r2 = load4(st + 16), r3 = load4(st + 24);
  transpose4(r0, r1, r2, r3);  // r0: normal force (recomputed, not read)
  o.fs = {r1, r2, r3};
  r0 = load4(st + 4), r1 = load4(st + 12), r2 = load4(st + 20), r3 = load4(st + 28);
  transpose4(r0, r1, r2, r3);
  o.mt = r0, o.mb = {r1, r2, r3};
  return o;
}

// Any four bonds, lane by lane.
[[gnu::always_inline]] inline BondLanes load_scattered(const bond::ParallelBondModel& model, const bond::BondTable& table, const Idx& bb) {
  BondLanes o;
  const auto& k_of = model.constants;
  auto field = [&](double BondConstants::*m) { return V{k_of[bb[0]].*m, k_of[bb[1]].*m, k_of[bb[2]].*m, k_of[bb[3]].*m}; };
  o.kn_area = field(&BondConstants::kn_area), o.ks_area = field(&BondConstants::ks_area);
  o.kn_inertia = field(&BondConstants::kn_inertia), o.ks_polar = field(&BondConstants::ks_polar);
  o.inv_area = field(&BondConstants::inv_area), o.r_over_i = field(&BondConstants::radius_over_inertia);
  o.r_over_j = field(&BondConstants::radius_over_polar), o.contact_kn = field(&BondConstants::contact_kn);
  const auto& sg = model.strength;
  o.tensile = V{sg[bb[0]].tensile_pa, sg[bb[1]].tensile_pa, sg[bb[2]].tensile_pa, sg[bb[3]].tensile_pa};
  o.cohesion = V{sg[bb[0]].cohesion_pa, sg[bb[1]].cohesion_pa, sg[bb[2]].cohesion_pa, sg[bb[3]].cohesion_pa};
  o.rest = gather(table.rest_distance_m.data(), bb);
  const auto& st = model.state;
  auto state3 = [&](Vec3 BondState::*m) {
    return W3{V{(st[bb[0]].*m).x, (st[bb[1]].*m).x, (st[bb[2]].*m).x, (st[bb[3]].*m).x},
              V{(st[bb[0]].*m).y, (st[bb[1]].*m).y, (st[bb[2]].*m).y, (st[bb[3]].*m).y},
              V{(st[bb[0]].*m).z, (st[bb[1]].*m).z, (st[bb[2]].*m).z, (st[bb[3]].*m).z}};
  };
  o.fs = state3(&BondState::shear_force_n);
  o.mb = state3(&BondState::bend_moment_nm);
  o.mt = V{st[bb[0]].twist_moment_nm, st[bb[1]].twist_moment_nm, st[bb[2]].twist_moment_nm, st[bb[3]].twist_moment_nm};
  return o;
}

// The new state of four consecutive intact bonds, transposed back and stored as blocks.
[[gnu::always_inline]] inline void store_consecutive(bond::ParallelBondModel& model, std::uint32_t b, V fnb, const W3& fs, V mt, const W3& mb) {
  double* st = &model.state[b].normal_force_n;
  V r0 = fnb, r1 = fs.x, r2 = fs.y, r3 = fs.z;
  transpose4(r0, r1, r2, r3);
  store4(st, r0), store4(st + 8, r1), store4(st + 16, r2), store4(st + 24, r3);
  r0 = mt, r1 = mb.x, r2 = mb.y, r3 = mb.z;
  transpose4(r0, r1, r2, r3);
  store4(st + 4, r0), store4(st + 12, r1), store4(st + 20, r2), store4(st + 28, r3);
}

// step_four_parallel_bonds at one instruction-set level (simd_dispatch.hpp).
[[gnu::always_inline]] inline bool four_parallel_bonds(const BondBatchContext& c, bond::ParallelBondModel& model,
                                                       bond::BondTable& table, const std::uint32_t* k4,
                                                       std::vector<bond::BreakEvent>& broken) {
  Idx kk, ii, jj, bb;
  for (int l = 0; l < 4; ++l) {
    const std::uint32_t k = k4[l];
    const std::int32_t b = c.bond_of[k];
    if (b < 0 || !table.engaged[static_cast<std::size_t>(b)]) return false;
    kk[l] = k;
    ii[l] = c.pair[k][0];
    jj[l] = c.pair[k][1];
    bb[l] = static_cast<std::uint32_t>(b);
  }
  const W3 xi = gather(c.position_m, ii), xj = gather(c.position_m, jj);
  const W3 vi = gather(c.velocity_mps, ii), vj = gather(c.velocity_mps, jj);
  const W3 wi = gather(c.angular_velocity_radps, ii), wj = gather(c.angular_velocity_radps, jj);
  const V ri = gather(c.radius_m, ii), rj = gather(c.radius_m, jj);
  const V dt = all(c.dt_s);
  const W3 zero{};

  // contact::pair_geometry (simd4::pair_geometry's operations written out: with that helper and
  // simd4::linear_contact this kernel measured about 4 % slower, BM_DamagedSpecimenStep 242 vs 233 us
  // per step over 10 repetitions; with simd4::linear_contact alone it was level)
  const W3 d = sub(xj, xi);
  const V d2 = dot(d, d);
  const V dist{std::sqrt(d2[0]), std::sqrt(d2[1]), std::sqrt(d2[2]), std::sqrt(d2[3])};
  const W3 n = mul(d, all(1.0) / dist);
  const V gap = dist - ri - rj;
  const V li = ri + all(0.5) * gap, lj = rj + all(0.5) * gap;
  const W3 vc = sub(sub(vj, vi), cross(add(mul(wj, lj), mul(wi, li)), n));
  const W3 vt = sub(vc, mul(n, dot(vc, n)));
  const W3 spin = sub(wj, wi);
  const V spin_dt = (all(0.5) * dot(add(wi, wj), n)) * dt;

  // The bonds' constants, strengths and state (four consecutive bonds: block loads).
  const bool consecutive = bb[1] == bb[0] + 1 && bb[2] == bb[0] + 2 && bb[3] == bb[0] + 3;
  const BondLanes bl = consecutive ? load_consecutive(model, table, bb[0]) : load_scattered(model, table, bb);

  // contact::linear_contact_force while the bonded pair overlaps (kn cached with the bond)
  const M overlap = gap < all(0.0);
  W3 sh = gather(c.shear_force_n, kk);
  W3 f = linear_contact(overlap, bl.contact_kn, gap, n, vt, spin_dt, dt, c.contact.stiffness_ratio, c.contact.friction, sh);
  scatter(c.shear_force_n, kk, sh);

  // bond::update_bond
  const V kn_area = bl.kn_area, ks_area = bl.ks_area, kn_inertia = bl.kn_inertia, ks_polar = bl.ks_polar;
  const V inv_area = bl.inv_area, r_over_i = bl.r_over_i, r_over_j = bl.r_over_j;
  const V tensile = bl.tensile, cohesion = bl.cohesion, rest = bl.rest;
  W3 fs = bl.fs, mb = bl.mb;
  V mt = bl.mt;

  const V fnb = kn_area * (dist - rest);
  rotate_into_plane(fs, n, spin_dt);
  fs = add(fs, mul(vt, ks_area * dt));
  const V twist = dot(spin, n);
  const W3 bend = sub(spin, mul(n, twist));
  mt = mt + ks_polar * twist * dt;
  rotate_into_plane(mb, n, spin_dt);
  mb = add(mb, mul(bend, kn_inertia * dt));
  const V sigma_n = fnb * inv_area;
  const V beta = all(model.params.moment_factor);
  const V bend_room = tensile - sigma_n;
  const V bend_stress2 = beta * beta * dot(mb, mb) * r_over_i * r_over_i;
  const M tension = (bend_room <= all(0.0)) | (bend_stress2 >= bend_room * bend_room);
  const V shear_room = cohesion - sigma_n * all(model.tan_friction_angle) - beta * fabs4(mt) * r_over_j;
  const V shear_stress2 = dot(fs, fs) * inv_area * inv_area;
  const M shear = ~tension & ((shear_room <= all(0.0)) | (shear_stress2 >= shear_room * shear_room));
  const M intact = ~(tension | shear);

  f = select(intact, add(f, add(mul(n, fnb), fs)), f);
  const W3 mom = select(intact, add(zero, add(mul(n, mt), mb)), zero);
  if (consecutive && !any(~intact)) {
    store_consecutive(model, bb[0], fnb, fs, mt, mb);
  } else {
    for (int l = 0; l < 4; ++l) {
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

}  // namespace

// Compiled for AVX-512, AVX2 and the baseline, builds staying -march independent (no FMA at any
// level: the same roundings).
DEMCAL_SIMD_KERNEL(bool, step_four_parallel_bonds,
                   (const BondBatchContext& c, bond::ParallelBondModel& model, bond::BondTable& table,
                    const std::uint32_t* k4, std::vector<bond::BreakEvent>& broken),
                   (c, model, table, k4, broken), four_parallel_bonds)

}  // namespace dem::detail
