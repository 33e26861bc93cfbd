// SPDX-License-Identifier: MIT
#include "contact_batch.hpp"

#include <cmath>

#include "dem/units.hpp"
#include "simd4.hpp"
#include "simd_dispatch.hpp"

namespace dem::detail {
using namespace simd4;

namespace {

// Four pairs of the list.
[[gnu::always_inline]] inline void four_loose_pairs(const BondBatchContext& c, const std::uint32_t* k4) {
  Idx kk, ii, jj;
  for (int l = 0; l < 4; ++l) {
    kk[l] = k4[l];
    ii[l] = c.pair[k4[l]][0];
    jj[l] = c.pair[k4[l]][1];
  }
  W3 xi, xj;
  V ri, rj;
  gather_position(c, ii, xi, ri), gather_position(c, jj, xj, rj);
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
  W3 vi, vj, wi, wj;
  gather_motion(c, ii, vi, wi), gather_motion(c, jj, vj, wj);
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

// The groups' loop at one level (simd_dispatch.hpp).
template <SimdLevel>
[[gnu::always_inline]] inline void loose_pair_groups(const BondBatchContext& c, const std::uint32_t* pairs, std::size_t groups) {
  for (std::size_t g = 0; g < groups; ++g) four_loose_pairs(c, pairs + 4 * g);
}

}  // namespace

// At every level, as step_parallel_bond_groups.
DEMCAL_SIMD_KERNEL(void, step_loose_pair_groups, (const BondBatchContext& c, const std::uint32_t* pairs, std::size_t groups),
                   (c, pairs, groups), loose_pair_groups)

}  // namespace dem::detail
