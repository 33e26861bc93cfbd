// SPDX-License-Identifier: MIT
#include "dem/material.hpp"

#include <cmath>
#include <sstream>

#include "dem/error.hpp"

namespace dem {
namespace {

void positive(std::vector<std::string>& out, const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream s;
    s << name << " = " << v << " must be a finite number > 0";
    out.push_back(s.str());
  }
}

void in_range(std::vector<std::string>& out, const char* name, double v, double lo, double hi, bool hi_open) {
  if (!std::isfinite(v) || v < lo || v > hi || (hi_open && v == hi)) {
    std::ostringstream s;
    s << name << " = " << v << " outside [" << lo << ", " << hi << (hi_open ? ")" : "]");
    out.push_back(s.str());
  }
}

}  // namespace

std::vector<std::string> ContactParams::validate() const {
  std::vector<std::string> e;
  positive(e, "contact.effective_modulus_pa", effective_modulus_pa);
  positive(e, "contact.stiffness_ratio", stiffness_ratio);
  in_range(e, "contact.friction", friction, 0.0, 10.0, false);
  return e;
}

std::vector<std::string> ParallelBondParams::validate() const {
  std::vector<std::string> e;
  positive(e, "bond.radius_multiplier", radius_multiplier);
  positive(e, "bond.effective_modulus_pa", effective_modulus_pa);
  positive(e, "bond.stiffness_ratio", stiffness_ratio);
  in_range(e, "bond.moment_factor", moment_factor, 0.0, 1.0, false);
  positive(e, "bond.tensile_strength_pa", tensile_strength_pa);
  in_range(e, "bond.tensile_sdev_fraction", tensile_sdev_fraction, 0.0, 10.0, false);
  positive(e, "bond.cohesion_pa", cohesion_pa);
  in_range(e, "bond.cohesion_sdev_fraction", cohesion_sdev_fraction, 0.0, 10.0, false);
  in_range(e, "bond.friction_angle_rad", friction_angle_rad, 0.0, 1.5707963267948966, true);
  return e;
}

std::vector<std::string> FlatJointParams::validate() const {
  std::vector<std::string> e;
  positive(e, "flat_joint.radius_multiplier", radius_multiplier);
  if (radial_elements < 1 || radial_elements > 16)
    e.push_back("flat_joint.radial_elements = " + std::to_string(radial_elements) + " outside [1, 16]");
  if (circumferential_elements < 1 || circumferential_elements > 64)
    e.push_back("flat_joint.circumferential_elements = " + std::to_string(circumferential_elements) + " outside [1, 64]");
  positive(e, "flat_joint.effective_modulus_pa", effective_modulus_pa);
  positive(e, "flat_joint.stiffness_ratio", stiffness_ratio);
  positive(e, "flat_joint.tensile_strength_pa", tensile_strength_pa);
  in_range(e, "flat_joint.tensile_sdev_fraction", tensile_sdev_fraction, 0.0, 10.0, false);
  positive(e, "flat_joint.cohesion_pa", cohesion_pa);
  in_range(e, "flat_joint.cohesion_sdev_fraction", cohesion_sdev_fraction, 0.0, 10.0, false);
  in_range(e, "flat_joint.friction_angle_rad", friction_angle_rad, 0.0, 1.5707963267948966, true);
  in_range(e, "flat_joint.friction", friction, 0.0, 10.0, false);
  in_range(e, "flat_joint.bonded_fraction", bonded_fraction, 0.0, 1.0, false);
  in_range(e, "flat_joint.gapped_fraction", gapped_fraction, 0.0, 1.0, false);
  in_range(e, "flat_joint.slit_fraction", slit_fraction, 0.0, 1.0, false);
  if (bonded_fraction + gapped_fraction + slit_fraction > 1.0 + 1e-12) {
    std::ostringstream s;
    s << "flat_joint fractions bonded + gapped + slit = " << bonded_fraction + gapped_fraction + slit_fraction
      << " exceed 1";
    e.push_back(s.str());
  }
  in_range(e, "flat_joint.gap_ratio", gap_ratio, 0.0, 1.0, false);
  in_range(e, "flat_joint.damaged_element_fraction", damaged_element_fraction, 0.0, 1.0, false);
  return e;
}

std::vector<std::string> WallParams::validate() const {
  std::vector<std::string> e;
  positive(e, "wall.modulus_pa", modulus_pa);
  in_range(e, "wall.friction", friction, 0.0, 10.0, false);
  return e;
}

std::vector<std::string> MaterialParams::validate() const {
  std::vector<std::string> e = contact.validate();
  for (auto& s : bond.validate()) e.push_back(std::move(s));
  if (bond_model == bond::BondModelKind::FlatJoint)
    for (auto& s : flat_joint.validate()) e.push_back(std::move(s));
  for (auto& s : wall.validate()) e.push_back(std::move(s));
  in_range(e, "local_damping", local_damping, 0.0, 1.0, true);
  return e;
}

void MaterialParams::require_valid() const {
  const auto e = validate();
  if (e.empty()) return;
  std::string msg = "invalid micro-parameters:";
  for (const auto& s : e) msg += "\n  " + s;
  throw InputError(msg);
}

MaterialParams with_bond_strength(MaterialParams p, double sigma_pb_pa) {
  if (p.bond_model == bond::BondModelKind::FlatJoint) {
    const double r = p.flat_joint.cohesion_pa / p.flat_joint.tensile_strength_pa;
    p.flat_joint.tensile_strength_pa = sigma_pb_pa;
    p.flat_joint.cohesion_pa = r * sigma_pb_pa;
    return p;
  }
  const double ratio = p.bond.cohesion_pa / p.bond.tensile_strength_pa;
  p.bond.tensile_strength_pa = sigma_pb_pa;
  p.bond.cohesion_pa = ratio * sigma_pb_pa;
  return p;
}

}  // namespace dem
