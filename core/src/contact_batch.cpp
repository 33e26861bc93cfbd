// SPDX-License-Identifier: MIT
#include "contact_batch.hpp"

#include <cmath>

#include "dem/units.hpp"
#include "simd4.hpp"
#include "simd_dispatch.hpp"

namespace dem::detail {
using namespace simd4;

namespace {

// step_four_loose_pairs at one instruction-set level (simd_dispatch.hpp).
[[gnu::always_inline]] inline void four_loose_pairs(const BondBatchContext& c, const std::uint32_t* k4) {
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
    add_nothing(c.out, kk, ii, jj);
    return;
  }
  const W3 vi = gather(c.velocity_mps, ii), vj = gather(c.velocity_mps, jj);
  const W3 wi = gather(c.angular_velocity_radps, ii), wj = gather(c.angular_velocity_radps, jj);
  const V dt = all(c.dt_s);

  // contact::pair_geometry
  const Geometry g = pair_geometry(d, d2, ri, rj, vi, vj, wi, wj, dt);
  const V gap = g.gap, li = g.li, lj = g.lj, spin_dt = g.spin_dt;
  const W3 n = g.n, vt = g.vt;

  // contact::linear_normal_stiffness and contact::linear_contact_force
  const M overlap = near & (gap < all(0.0));
  const V rmin = ri < rj ? ri : rj;
  const V kn = all(c.contact.effective_modulus_pa * units::kPi) * rmin * rmin / (ri + rj);
  W3 sh = gather(c.shear_force_n, kk);
  const W3 f = linear_contact(overlap, kn, gap, n, vt, spin_dt, dt, c.contact.stiffness_ratio, c.contact.friction, sh);
  scatter(c.shear_force_n, kk, sh);
  add_outputs(c.out, kk, ii, jj, f, select(near, add(cross(mul(n, li), f), zero), zero),
              select(near, sub(cross(mul(n, lj), f), zero), zero));
}

}  // namespace

// At every level, as step_four_parallel_bonds.
DEMCAL_SIMD_KERNEL(void, step_four_loose_pairs, (const BondBatchContext& c, const std::uint32_t* k4), (c, k4),
                   four_loose_pairs)

}  // namespace dem::detail
