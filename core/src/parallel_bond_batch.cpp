// SPDX-License-Identifier: MIT
#include "parallel_bond_batch.hpp"

#include "simd4.hpp"

#include <cmath>


namespace dem::detail {
using namespace simd4;

// A clone for AVX2 machines (4 lanes per instruction, no FMA: the same roundings) beside the
// baseline one, chosen when the library loads; builds stay -march independent.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
__attribute__((target_clones("avx2", "default")))
#endif
bool step_four_parallel_bonds(const BondBatchContext& c, bond::ParallelBondModel& model, bond::BondTable& table,
                              const std::uint32_t* k4, std::vector<bond::BreakEvent>& broken) {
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

  // contact::linear_contact_force while the bonded pair overlaps (kn cached with the bond)
  const auto& k_of = model.constants;
  const M overlap = gap < all(0.0);
  const V kn{k_of[bb[0]].contact_kn, k_of[bb[1]].contact_kn, k_of[bb[2]].contact_kn, k_of[bb[3]].contact_kn};
  W3 sh = gather(c.shear_force_n, kk);
  W3 f = linear_contact(overlap, kn, gap, n, vt, spin_dt, dt, c.contact.stiffness_ratio, c.contact.friction, sh);
  scatter(c.shear_force_n, kk, sh);

  // bond::update_bond
  auto field = [&](double bond::BondConstants::*m) {
    return V{k_of[bb[0]].*m, k_of[bb[1]].*m, k_of[bb[2]].*m, k_of[bb[3]].*m};
  };
  const V kn_area = field(&bond::BondConstants::kn_area), ks_area = field(&bond::BondConstants::ks_area);
  const V kn_inertia = field(&bond::BondConstants::kn_inertia), ks_polar = field(&bond::BondConstants::ks_polar);
  const V inv_area = field(&bond::BondConstants::inv_area);
  const V r_over_i = field(&bond::BondConstants::radius_over_inertia);
  const V r_over_j = field(&bond::BondConstants::radius_over_polar);
  const auto& sg = model.strength;
  const V tensile{sg[bb[0]].tensile_pa, sg[bb[1]].tensile_pa, sg[bb[2]].tensile_pa, sg[bb[3]].tensile_pa};
  const V cohesion{sg[bb[0]].cohesion_pa, sg[bb[1]].cohesion_pa, sg[bb[2]].cohesion_pa, sg[bb[3]].cohesion_pa};
  auto& st = model.state;
  bond::BondState* s4[4] = {&st[bb[0]], &st[bb[1]], &st[bb[2]], &st[bb[3]]};
  auto state3 = [&](Vec3 bond::BondState::*m) {
    return W3{V{(s4[0]->*m).x, (s4[1]->*m).x, (s4[2]->*m).x, (s4[3]->*m).x},
              V{(s4[0]->*m).y, (s4[1]->*m).y, (s4[2]->*m).y, (s4[3]->*m).y},
              V{(s4[0]->*m).z, (s4[1]->*m).z, (s4[2]->*m).z, (s4[3]->*m).z}};
  };
  W3 fs = state3(&bond::BondState::shear_force_n);
  W3 mb = state3(&bond::BondState::bend_moment_nm);
  V mt{s4[0]->twist_moment_nm, s4[1]->twist_moment_nm, s4[2]->twist_moment_nm, s4[3]->twist_moment_nm};
  const V rest = gather(table.rest_distance_m.data(), bb);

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
  for (int l = 0; l < 4; ++l) {
    bond::BondState& s = *s4[l];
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
  scatter_slots(c.slot, c.slot_of, kk, f, add(cross(mul(n, li), f), mom), sub(cross(mul(n, lj), f), mom));
  return true;
}

}  // namespace dem::detail
