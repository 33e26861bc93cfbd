// SPDX-License-Identifier: MIT
#include "contact_batch.hpp"

#include <cmath>

#include "dem/units.hpp"
#include "simd4.hpp"

namespace dem::detail {
using namespace simd4;

// A clone for AVX2 machines beside the baseline one, as step_four_parallel_bonds (no FMA).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
__attribute__((target_clones("avx2", "default")))
#endif
void step_four_loose_pairs(const BondBatchContext& c, const std::uint32_t* k4) {
  Idx kk, ii, jj;
  for (int l = 0; l < 4; ++l) {
    kk[l] = k4[l];
    ii[l] = c.pair[k4[l]][0];
    jj[l] = c.pair[k4[l]][1];
  }
  const W3 xi = gather(c.position_m, ii), xj = gather(c.position_m, jj);
  const V ri = gather(c.radius_m, ii), rj = gather(c.radius_m, jj);
  const W3 zero{};
  const W3 d = sub(xj, xi);
  const V d2 = dot(d, d);
  const V reach = ri + rj;
  const M near = ~(d2 >= reach * reach);  // the scalar step skips a pair only where this is false
  if (!any(near)) {
    scatter(c.shear_force_n, kk, zero);
    scatter(c.out_force_n, kk, zero);
    scatter(c.out_torque_i_nm, kk, zero);
    scatter(c.out_torque_j_nm, kk, zero);
    return;
  }
  const W3 vi = gather(c.velocity_mps, ii), vj = gather(c.velocity_mps, jj);
  const W3 wi = gather(c.angular_velocity_radps, ii), wj = gather(c.angular_velocity_radps, jj);
  const V dt = all(c.dt_s);

  // contact::pair_geometry
  const V dist{std::sqrt(d2[0]), std::sqrt(d2[1]), std::sqrt(d2[2]), std::sqrt(d2[3])};
  const W3 n = mul(d, all(1.0) / dist);
  const V gap = dist - ri - rj;
  const V li = ri + all(0.5) * gap, lj = rj + all(0.5) * gap;
  const W3 vc = sub(sub(vj, vi), cross(add(mul(wj, lj), mul(wi, li)), n));
  const W3 vt = sub(vc, mul(n, dot(vc, n)));
  const V spin_dt = (all(0.5) * dot(add(wi, wj), n)) * dt;

  // contact::linear_normal_stiffness and contact::linear_contact_force
  const M overlap = near & (gap < all(0.0));
  const V rmin = ri < rj ? ri : rj;
  const V kn = all(c.contact.effective_modulus_pa * units::kPi) * rmin * rmin / (ri + rj);
  const V ks = kn / all(c.contact.stiffness_ratio);
  const V fn = -kn * gap;
  W3 sh = gather(c.shear_force_n, kk);
  rotate_into_plane(sh, n, spin_dt);
  sh = add(sh, mul(vt, ks * dt));
  const V fs2 = dot(sh, sh), limit = all(c.contact.friction) * fn;
  const M slip = overlap & (fs2 > limit * limit);
  if (any(slip)) {
    V scale{};
    for (int l = 0; l < 4; ++l) scale[l] = slip[l] ? limit[l] / std::sqrt(fs2[l]) : 1.0;
    sh = select(slip, mul(sh, scale), sh);
  }
  const W3 f = select(overlap, add(zero, sub(sh, mul(n, fn))), zero);
  scatter(c.shear_force_n, kk, select(overlap, sh, zero));
  scatter(c.out_force_n, kk, f);
  scatter(c.out_torque_i_nm, kk, select(near, add(cross(mul(n, li), f), zero), zero));
  scatter(c.out_torque_j_nm, kk, select(near, sub(cross(mul(n, lj), f), zero), zero));
}

}  // namespace dem::detail
