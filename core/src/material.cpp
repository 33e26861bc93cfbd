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

std::vector<std::string> WallParams::validate() const {
  std::vector<std::string> e;
  positive(e, "wall.modulus_pa", modulus_pa);
  in_range(e, "wall.friction", friction, 0.0, 10.0, false);
  return e;
}

std::vector<std::string> MaterialParams::validate() const {
  std::vector<std::string> e = contact.validate();
  for (auto& s : bond.validate()) e.push_back(std::move(s));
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
  const double ratio = p.bond.cohesion_pa / p.bond.tensile_strength_pa;
  p.bond.tensile_strength_pa = sigma_pb_pa;
  p.bond.cohesion_pa = ratio * sigma_pb_pa;
  return p;
}

}  // namespace dem
