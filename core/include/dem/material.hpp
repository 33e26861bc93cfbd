// SPDX-License-Identifier: MIT
#pragma once
/// Micro-parameters of the linear parallel-bond model (Potyondy & Cundall 2004; PFC linear pbond).
/// SI units throughout. Defaults are documented in README.md ("Default micro-parameters").
#include <string>
#include <vector>

namespace dem {

/// Linear contact: kn = E_c * pi * rmin^2 / (Ri + Rj), ks = kn / stiffness_ratio, Coulomb friction.
struct ContactParams {
  double effective_modulus_pa = 30e9;  ///< E_c
  double stiffness_ratio = 2.0;        ///< kn / ks
  double friction = 0.5;               ///< mu
  [[nodiscard]] std::vector<std::string> validate() const;
};

/// Parallel bond of radius Rb = radius_multiplier * min(Ri, Rj); normal stiffness per area
/// kn_bar = E_bar / (Ri + Rj), ks_bar = kn_bar / stiffness_ratio. Strength: tensile sigma_c and
/// cohesion c with friction angle phi (shear strength tau_c = c - sigma_n tan(phi), tension positive).
/// Per-bond strengths are drawn from normal distributions truncated at > 0 (sdev as a fraction of the mean).
struct ParallelBondParams {
  double radius_multiplier = 1.0;       ///< lambda_bar
  double effective_modulus_pa = 30e9;   ///< E_bar
  double stiffness_ratio = 2.0;         ///< kn_bar / ks_bar
  double moment_factor = 1.0;           ///< beta_bar in [0, 1]
  double tensile_strength_pa = 20e6;    ///< mean sigma_c
  double tensile_sdev_fraction = 0.0;   ///< sdev / mean of sigma_c (seed 001 sweeps 0..1)
  double cohesion_pa = 17e6;            ///< mean c (default c/sigma_c = 0.85, see README)
  double cohesion_sdev_fraction = 0.0;  ///< sdev / mean of c
  double friction_angle_rad = 0.0;      ///< phi_bar
  [[nodiscard]] std::vector<std::string> validate() const;
};

/// Rigid-wall contact: kn = wall_modulus * pi * R (PFC wall-ball deformability, L = R).
struct WallParams {
  double modulus_pa = 30e9;
  double friction = 0.0;  ///< frictionless platens by default
  [[nodiscard]] std::vector<std::string> validate() const;
};

struct MaterialParams {
  ContactParams contact;
  ParallelBondParams bond;
  WallParams wall;
  double local_damping = 0.7;  ///< alpha of local non-viscous damping (Cundall)
  [[nodiscard]] std::vector<std::string> validate() const;
  /// Throws InputError listing every problem when validate() is not empty.
  void require_valid() const;
};

/// Sets the mean bond tensile strength to `sigma_pb_pa` and scales cohesion by the same factor
/// (keeps the c / sigma_c ratio): the calibration variable of seed 000.
[[nodiscard]] MaterialParams with_bond_strength(MaterialParams p, double sigma_pb_pa);

}  // namespace dem
