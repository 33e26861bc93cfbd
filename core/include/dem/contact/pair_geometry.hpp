// SPDX-License-Identifier: MIT
#pragma once
/// Kinematics of a particle pair computed once per step and shared by the contact and bond laws.
#include <cmath>

#include "dem/vec3.hpp"

namespace dem::contact {

struct PairGeometry {
  Vec3 normal;                   ///< unit vector from i to j
  double distance_m = 0.0;       ///< centre distance
  double gap_m = 0.0;            ///< distance - Ri - Rj (negative = overlap)
  double lever_i_m = 0.0;        ///< contact point at x_i + lever_i * n (middle of the gap/overlap)
  double lever_j_m = 0.0;        ///< contact point at x_j - lever_j * n
  Vec3 tangential_velocity_mps;  ///< velocity of j's contact point relative to i's, in the contact plane
  double normal_velocity_mps = 0.0;  ///< separation rate
  Vec3 relative_spin_radps;      ///< omega_j - omega_i
  double mean_spin_about_normal_radps = 0.0;  ///< ((omega_i + omega_j)/2) . n, rigid twist of the pair
  double dt_s = 0.0;
};

inline PairGeometry pair_geometry(const Vec3& xi, const Vec3& xj, const Vec3& vi, const Vec3& vj, const Vec3& wi,
                                  const Vec3& wj, double ri, double rj, double dt_s) {
  PairGeometry g;
  const Vec3 d = xj - xi;
  g.distance_m = norm(d);
  g.normal = d * (1.0 / g.distance_m);
  g.gap_m = g.distance_m - ri - rj;
  g.lever_i_m = ri + 0.5 * g.gap_m;
  g.lever_j_m = rj + 0.5 * g.gap_m;
  // v_c = (v_j + w_j x (-l_j n)) - (v_i + w_i x (l_i n))
  const Vec3 vc = vj - vi - cross(wj * g.lever_j_m + wi * g.lever_i_m, g.normal);
  g.normal_velocity_mps = dot(vc, g.normal);
  g.tangential_velocity_mps = vc - g.normal * g.normal_velocity_mps;
  g.relative_spin_radps = wj - wi;
  g.mean_spin_about_normal_radps = 0.5 * dot(wi + wj, g.normal);
  g.dt_s = dt_s;
  return g;
}

/// Keeps a stored contact-plane vector (shear force, bending moment) in the current contact plane:
/// rigid rotation about n by the pair's mean spin, then projection onto the plane (the frame update
/// of Potyondy & Cundall 2004, section 2.2). The projection shortens the vector by O(dtheta^2) per
/// step (dtheta = tilt of n in one step, ~1e-7 in a quasi-static test), which is negligible.
inline void rotate_into_plane(Vec3& v, const PairGeometry& g) {
  v += cross(g.normal, v) * (g.mean_spin_about_normal_radps * g.dt_s);
  v -= g.normal * dot(v, g.normal);
}

}  // namespace dem::contact
