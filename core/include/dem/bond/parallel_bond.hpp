// SPDX-License-Identifier: MIT
#pragma once
/// Linear parallel bond (Potyondy & Cundall 2004, eqs. 4-12; docs/sources.md).
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dem/bond/bond_common.hpp"
#include "dem/contact/pair_geometry.hpp"
#include "dem/random.hpp"
#include "dem/units.hpp"

namespace dem {

/// Parallel bond of radius Rb = radius_multiplier * min(Ri, Rj); normal stiffness per area
/// kn_bar = E_bar / (Ri + Rj), ks_bar = kn_bar / stiffness_ratio. Strength: tensile sigma_c and
/// cohesion c with friction angle phi (shear strength tau_c = c - sigma_n tan(phi), tension positive).
/// Per-bond strengths are drawn from normal distributions truncated at > 0 (sdev as a fraction of the mean).
struct ParallelBondParams {
  double radius_multiplier = 1.0;       ///< lambda_bar                            [-]
  double effective_modulus_pa = 30e9;   ///< E_bar                                 [Pa]
  double stiffness_ratio = 2.0;         ///< kn_bar / ks_bar                       [-]
  double moment_factor = 1.0;           ///< beta_bar in [0, 1]                    [-]
  double tensile_strength_pa = 20e6;    ///< mean sigma_c                          [Pa]
  double tensile_sdev_fraction = 0.0;   ///< sdev / mean of sigma_c (Potyondy & Cundall 2004 sweeps 0..1)
  double cohesion_pa = 17e6;            ///< mean c (default c/sigma_c = 0.85, see README) [Pa]
  double cohesion_sdev_fraction = 0.0;  ///< sdev / mean of c
  double friction_angle_rad = 0.0;      ///< phi_bar                               [rad]
  [[nodiscard]] std::vector<std::string> validate() const;
};

}  // namespace dem

namespace dem::bond {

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
/// core/src/parallel_bond_batch.cpp repeats these operations four lanes wide for the System's step:
/// change both (tests/core/bond_batch_test.cpp compares them to the bit).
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

/// The parallel bond in the bond-model registry (bond/registry.hpp): per-bond constants, strengths and
/// state as parallel arrays indexed like the common table (Bonds::ends). A parallel bond acts beside
/// the linear contact of the same pair (Potyondy & Cundall 2004: the bond is a second spring set).
struct ParallelBondModel {
  using Params = ParallelBondParams;
  static constexpr std::string_view kName = "parallel";
  static constexpr bool kWithLinearContact = true;
  static constexpr std::string_view kRandomStream = "bond-strengths";

  Params params;
  double tan_friction_angle = 0.0;
  std::vector<BondConstants> constants;  ///< stiffness and section, fixed at installation
  std::vector<BondStrength> strength;
  std::vector<BondState> state;

  void reset(const Params& p) {
    params = p;
    tan_friction_angle = std::tan(p.friction_angle_rad);
    constants.clear();
    strength.clear();
    state.clear();
  }

  /// Installs one bond at `site`; strengths drawn tensile first, then cohesion (the draw order keeps
  /// every seed's bonds as they were). Always installs; returns Intact.
  std::optional<BondStatus> install(const BondSite& site, Rng& rng) {
    const double sc = truncated_normal(rng, params.tensile_strength_pa, params.tensile_sdev_fraction, "tensile strength");
    const double c = truncated_normal(rng, params.cohesion_pa, params.cohesion_sdev_fraction, "cohesion");
    strength.push_back({sc, c});
    constants.push_back(bond_constants(params, site.ri_m, site.rj_m, site.contact_kn_n_per_m));
    state.emplace_back();
    return BondStatus::Intact;
  }

  /// Linear-contact normal stiffness to use while the bonded pair overlaps.
  [[nodiscard]] double contact_kn(std::size_t b) const { return constants[b].contact_kn; }

  /// One step of bond b (engaged): adds its force and moment on end i to f and mom, or, when it
  /// breaks, records the break and disengages it.
  void update(std::size_t b, const contact::PairGeometry& g, const StepSite& at, BondTable& table, Vec3& f,
              Vec3& mom, std::vector<BreakEvent>& broken) {
    BondState& st = state[b];
    const BondStatus status = update_bond(params.moment_factor, constants[b], table.rest_distance_m[b], strength[b], g,
                                          st, tan_friction_angle);
    if (status != BondStatus::Intact) {
      table.status[b] = status;
      table.engaged[b] = 0;
      broken.push_back({at.time_s, at.contact_point_m, static_cast<std::uint32_t>(b), status, 0});
    } else {
      f += bond_force_on_i(st, g);
      mom += bond_moment_on_i(st, g);
    }
  }

  /// Stiffness of an engaged bond for the critical time step, added to each end.
  [[nodiscard]] LinkStiffness stiffness(std::size_t b, double r_end) const {
    const auto& c = constants[b];
    return {c.kn_area + c.ks_area, c.kn_inertia + c.ks_polar + c.ks_area * r_end * r_end};
  }

  /// Elastic energy of an engaged bond (normal + shear springs, twist + bend).
  [[nodiscard]] double strain_energy(std::size_t b) const {
    const auto& c = constants[b];
    const auto& st = state[b];
    return 0.5 * st.normal_force_n * st.normal_force_n / c.kn_area + 0.5 * norm2(st.shear_force_n) / c.ks_area +
           0.5 * st.twist_moment_nm * st.twist_moment_nm / c.ks_polar + 0.5 * norm2(st.bend_moment_nm) / c.kn_inertia;
  }
};

}  // namespace dem::bond
