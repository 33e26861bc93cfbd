// SPDX-License-Identifier: MIT
#pragma once
/// Micro-parameters of the bonded-particle model: linear contact, the bond model (parallel bond,
/// Potyondy & Cundall 2004, or flat joint, Potyondy 2012) and walls.
/// SI units throughout. Defaults are documented in README.md ("Default micro-parameters").
#include <string>
#include <vector>

#include "dem/bond/registry.hpp"

namespace dem {

/// Linear contact: kn = E_c * pi * rmin^2 / (Ri + Rj), ks = kn / stiffness_ratio, Coulomb friction.
struct ContactParams {
  double effective_modulus_pa = 30e9;  ///< E_c
  double stiffness_ratio = 2.0;        ///< kn / ks
  double friction = 0.5;               ///< mu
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
  ParallelBondParams bond;  ///< used when bond_model is Parallel
  bond::BondModelKind bond_model = bond::BondModelKind::Parallel;
  FlatJointParams flat_joint;  ///< used when bond_model is FlatJoint
  WallParams wall;
  double local_damping = 0.7;  ///< alpha of local non-viscous damping (Cundall)
  [[nodiscard]] std::vector<std::string> validate() const;
  /// Throws InputError listing every problem when validate() is not empty.
  void require_valid() const;
};

/// Sets the mean bond tensile strength of the selected bond model to `sigma_pb_pa` and scales its
/// cohesion by the same factor (keeps c / sigma_c): the calibration variable (Gyurko & Nemes).
[[nodiscard]] MaterialParams with_bond_strength(MaterialParams p, double sigma_pb_pa);

}  // namespace dem
