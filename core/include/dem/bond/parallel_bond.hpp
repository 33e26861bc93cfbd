// SPDX-License-Identifier: MIT
#pragma once
/// Linear parallel bond (Potyondy & Cundall 2004, eqs. 4-12; REFERENCE.md "Bonded-particle model").
#include <cmath>
#include <cstdint>

#include "dem/contact/pair_geometry.hpp"
#include "dem/material.hpp"
#include "dem/units.hpp"

namespace dem::bond {

enum class BondStatus : std::uint8_t { Intact = 0, BrokenTension = 1, BrokenShear = 2 };

/// Cross-section of a bond of radius Rb: A = pi Rb^2, I = pi Rb^4 / 4, J = pi Rb^4 / 2.
struct BondSection {
  double radius_m, area_m2, inertia_m4, polar_m4;
};

inline BondSection bond_section(const ParallelBondParams& p, double ri, double rj) {
  const double rb = p.radius_multiplier * (ri < rj ? ri : rj);
  const double a = units::kPi * rb * rb;
  const double i = 0.25 * units::kPi * rb * rb * rb * rb;
  return {rb, a, i, 2.0 * i};
}

/// Normal stiffness per unit area kn_bar = E_bar / (Ri + Rj) (PFC linear pbond deformability).
inline double bond_normal_stiffness_per_area(const ParallelBondParams& p, double ri, double rj) {
  return p.effective_modulus_pa / (ri + rj);
}

/// Per-bond constants, computed once when the bond is installed (stiffness x section properties).
struct BondConstants {
  double kn_area, ks_area;        ///< kn_bar A, ks_bar A        [N/m]
  double kn_inertia, ks_polar;    ///< kn_bar I, ks_bar J        [N m/rad]
  double inv_area;                ///< 1 / A                     [1/m^2]
  double radius_over_inertia;     ///< Rb / I                    [1/m^3]
  double radius_over_polar;       ///< Rb / J                    [1/m^3]
  double contact_kn;              ///< linear-contact kn of the same pair (for when it overlaps) [N/m]
};

inline BondConstants bond_constants(const ParallelBondParams& p, double ri, double rj, double contact_kn) {
  const BondSection s = bond_section(p, ri, rj);
  const double kn = bond_normal_stiffness_per_area(p, ri, rj);
  const double ks = kn / p.stiffness_ratio;
  return {kn * s.area_m2, ks * s.area_m2, kn * s.inertia_m4, ks * s.polar_m4, 1.0 / s.area_m2,
          s.radius_m / s.inertia_m4, s.radius_m / s.polar_m4, contact_kn};
}

/// State carried by a bond, all acting on end i (end j gets the opposite force and moments).
struct BondState {
  double normal_force_n = 0.0;  ///< tension positive, total form: kn_bar A (d - d0)
  Vec3 shear_force_n;           ///< in the contact plane
  double twist_moment_nm = 0.0; ///< about n
  Vec3 bend_moment_nm;          ///< in the contact plane
};

struct BondStrength {
  double tensile_pa, cohesion_pa;
};

/// Peak stresses at the bond periphery: sigma = Fn/A + beta |Mb| Rb / I (tension positive),
/// tau = |Fs|/A + beta |Mt| Rb / J (Potyondy & Cundall 2004 eq. 9).
struct BondStress {
  double sigma_pa, tau_pa, sigma_n_pa;
};

inline BondStress bond_stress(double beta, const BondConstants& c, const BondState& b) {
  const double sn = b.normal_force_n * c.inv_area;
  return {sn + beta * norm(b.bend_moment_nm) * c.radius_over_inertia,
          norm(b.shear_force_n) * c.inv_area + beta * std::fabs(b.twist_moment_nm) * c.radius_over_polar, sn};
}

/// Advances a bond by one step and checks its strength. Returns Intact, or the mode it broke in
/// (tension: sigma >= sigma_c; shear: tau >= c - sigma_n tan(phi)); a broken bond's state is zeroed.
/// Increments: dFs = ks_bar A dUs, dMt = ks_bar J dtheta_t, dMb = kn_bar I dtheta_b, signed for the
/// force/moment on end i, which the relative motion of j drags along.
inline BondStatus update_bond(double beta, const BondConstants& c, double rest_distance_m, const BondStrength& strength,
                              const contact::PairGeometry& g, BondState& b, double tan_friction_angle) {
  const double dt = g.dt_s;
  b.normal_force_n = c.kn_area * (g.distance_m - rest_distance_m);
  contact::rotate_into_plane(b.shear_force_n, g);
  b.shear_force_n += g.tangential_velocity_mps * (c.ks_area * dt);
  const double twist = dot(g.relative_spin_radps, g.normal);
  const Vec3 bend = g.relative_spin_radps - g.normal * twist;
  b.twist_moment_nm += c.ks_polar * twist * dt;
  contact::rotate_into_plane(b.bend_moment_nm, g);
  b.bend_moment_nm += bend * (c.kn_inertia * dt);
  // Failure checks of bond_stress() without square roots: sigma >= sigma_c  <=>
  // beta |Mb| Rb/I >= sigma_c - Fn/A, and tau >= tau_c  <=>  |Fs|/A >= tau_c - beta |Mt| Rb/J.
  const double sigma_n = b.normal_force_n * c.inv_area;
  BondStatus status = BondStatus::Intact;
  const double bend_room = strength.tensile_pa - sigma_n;
  const double bend_stress2 = beta * beta * norm2(b.bend_moment_nm) * c.radius_over_inertia * c.radius_over_inertia;
  if (bend_room <= 0.0 || bend_stress2 >= bend_room * bend_room) {
    status = BondStatus::BrokenTension;
  } else {
    const double shear_room = strength.cohesion_pa - sigma_n * tan_friction_angle -
                              beta * std::fabs(b.twist_moment_nm) * c.radius_over_polar;
    const double shear_stress2 = norm2(b.shear_force_n) * c.inv_area * c.inv_area;
    if (shear_room <= 0.0 || shear_stress2 >= shear_room * shear_room) status = BondStatus::BrokenShear;
  }
  if (status != BondStatus::Intact) b = BondState{};
  return status;
}

/// Force on end i (normal + shear) and moment on end i (twist + bend, excluding lever-arm torques).
inline Vec3 bond_force_on_i(const BondState& b, const contact::PairGeometry& g) {
  return g.normal * b.normal_force_n + b.shear_force_n;
}
inline Vec3 bond_moment_on_i(const BondState& b, const contact::PairGeometry& g) {
  return g.normal * b.twist_moment_nm + b.bend_moment_nm;
}

}  // namespace dem::bond
