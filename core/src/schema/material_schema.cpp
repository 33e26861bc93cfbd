// SPDX-License-Identifier: MIT
// The field tables of the micro-parameters (dem/schema/records.hpp). Ranges are the one limit of
// each parameter: validate(), the TOML reader and the generated docs/configuration.md use them.
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "dem/schema/from_display.hpp"
#include "dem/schema/records.hpp"
#include "dem/units.hpp"

namespace dem::schema {
namespace {

constexpr double kDeg = units::kPi / 180.0;
constexpr double kHalfPi = 1.5707963267948966;
constexpr Range kModulus = open_closed(0.0, 1e13);   // (0, 10^4 GPa]
constexpr Range kStrength = open_closed(0.0, 1e11);  // (0, 10^5 MPa]
constexpr Range kRatio = open_closed(0.0, 100.0);
constexpr Range kFriction = closed(0.0, 10.0);
constexpr Range kSdev = closed(0.0, 10.0);
constexpr Range kFraction = closed(0.0, 1.0);
constexpr Range kAngle = half_open(0.0, kHalfPi);    // [0, 90) deg

using C = ContactParams;
const auto kContact = std::to_array<Field<C>>({
    {.group = "contact", .key = "effective_modulus_pa", .unit = "Pa", .range = kModulus,
     .doc = "contact effective modulus E_c (kn = E_c pi rmin^2 / (Ri + Rj))", .display_key = "effective_modulus_gpa",
     .display_unit = "GPa", .scale = units::kGPa, DEM_SCHEMA_MEMBER(C, effective_modulus_pa)},
    {.group = "contact", .key = "stiffness_ratio", .unit = "1", .range = kRatio,
     .doc = "contact normal-to-shear stiffness ratio kn / ks", DEM_SCHEMA_MEMBER(C, stiffness_ratio)},
    {.group = "contact", .key = "friction", .unit = "1", .range = kFriction, .doc = "particle friction coefficient mu",
     DEM_SCHEMA_MEMBER(C, friction)},
});

using B = ParallelBondParams;
const auto kBond = std::to_array<Field<B>>({
    {.group = "bond", .key = "radius_multiplier", .unit = "1", .range = open_closed(0.0, 10.0),
     .doc = "bond radius multiplier lambda_bar (R_bar = lambda_bar min(Ri, Rj))", DEM_SCHEMA_MEMBER(B, radius_multiplier)},
    {.group = "bond", .key = "effective_modulus_pa", .unit = "Pa", .range = kModulus,
     .doc = "bond effective modulus E_bar (kn_bar = E_bar / (Ri + Rj))", .display_key = "effective_modulus_gpa",
     .display_unit = "GPa", .scale = units::kGPa, DEM_SCHEMA_MEMBER(B, effective_modulus_pa)},
    {.group = "bond", .key = "stiffness_ratio", .unit = "1", .range = kRatio,
     .doc = "bond normal-to-shear stiffness ratio kn_bar / ks_bar", DEM_SCHEMA_MEMBER(B, stiffness_ratio)},
    {.group = "bond", .key = "moment_factor", .unit = "1", .range = kFraction,
     .doc = "moment contribution factor beta_bar", DEM_SCHEMA_MEMBER(B, moment_factor)},
    {.group = "bond", .key = "tensile_strength_pa", .unit = "Pa", .range = kStrength,
     .doc = "mean bond tensile strength sigma_c (the calibration variable sigma_pb; TOML: applied after the mix's)",
     .display_key = "tensile_strength_mpa", .display_unit = "MPa", .scale = units::kMPa,
     DEM_SCHEMA_MEMBER(B, tensile_strength_pa)},
    {.group = "bond", .key = "tensile_sdev_fraction", .unit = "1", .range = kSdev,
     .doc = "standard deviation / mean of sigma_c (drawn per bond)", DEM_SCHEMA_MEMBER(B, tensile_sdev_fraction)},
    {.group = "bond", .key = "cohesion_pa", .unit = "Pa", .range = kStrength,
     .doc = "mean bond cohesion c (TOML: or cohesion_ratio = c / sigma_c)", .display_key = "cohesion_mpa",
     .display_unit = "MPa", .scale = units::kMPa, DEM_SCHEMA_MEMBER(B, cohesion_pa)},
    {.group = "bond", .key = "cohesion_sdev_fraction", .unit = "1", .range = kSdev,
     .doc = "standard deviation / mean of c (drawn per bond)", DEM_SCHEMA_MEMBER(B, cohesion_sdev_fraction)},
    {.group = "bond", .key = "friction_angle_rad", .unit = "rad", .range = kAngle,
     .doc = "bond friction angle phi (tau_c = c - sigma_n tan phi)", .display_key = "friction_angle_deg",
     .display_unit = "deg", .scale = kDeg, DEM_SCHEMA_MEMBER(B, friction_angle_rad)},
});

using J = FlatJointParams;
const auto kFlatJoint = std::to_array<Field<J>>({
    {.group = "flat_joint", .key = "radius_multiplier", .unit = "1", .range = open_closed(0.0, 10.0),
     .doc = "flat-joint radius multiplier lambda (R = lambda min(Ri, Rj))", DEM_SCHEMA_MEMBER(J, radius_multiplier)},
    {.group = "flat_joint", .key = "radial_elements", .unit = "1", .range = closed(1, 16),
     .doc = "elements along the radius N_r", DEM_SCHEMA_MEMBER(J, radial_elements)},
    {.group = "flat_joint", .key = "circumferential_elements", .unit = "1", .range = closed(1, 64),
     .doc = "elements around the circumference N_alpha", DEM_SCHEMA_MEMBER(J, circumferential_elements)},
    {.group = "flat_joint", .key = "effective_modulus_pa", .unit = "Pa", .range = kModulus,
     .doc = "flat-joint effective modulus E* (kn = E* / (Ri + Rj))", .display_key = "effective_modulus_gpa",
     .display_unit = "GPa", .scale = units::kGPa, DEM_SCHEMA_MEMBER(J, effective_modulus_pa)},
    {.group = "flat_joint", .key = "stiffness_ratio", .unit = "1", .range = kRatio,
     .doc = "flat-joint normal-to-shear stiffness ratio kappa*", DEM_SCHEMA_MEMBER(J, stiffness_ratio)},
    {.group = "flat_joint", .key = "tensile_strength_pa", .unit = "Pa", .range = kStrength,
     .doc = "mean tensile strength sigma_c of the bonded elements (wins over the mix's sigma_pb)",
     .display_key = "tensile_strength_mpa", .display_unit = "MPa", .scale = units::kMPa,
     DEM_SCHEMA_MEMBER(J, tensile_strength_pa)},
    {.group = "flat_joint", .key = "tensile_sdev_fraction", .unit = "1", .range = kSdev,
     .doc = "standard deviation / mean of sigma_c (drawn per contact)", DEM_SCHEMA_MEMBER(J, tensile_sdev_fraction)},
    {.group = "flat_joint", .key = "cohesion_pa", .unit = "Pa", .range = kStrength, .doc = "mean cohesion c",
     .display_key = "cohesion_mpa", .display_unit = "MPa", .scale = units::kMPa, DEM_SCHEMA_MEMBER(J, cohesion_pa)},
    {.group = "flat_joint", .key = "cohesion_sdev_fraction", .unit = "1", .range = kSdev,
     .doc = "standard deviation / mean of c (drawn per contact)", DEM_SCHEMA_MEMBER(J, cohesion_sdev_fraction)},
    {.group = "flat_joint", .key = "friction_angle_rad", .unit = "rad", .range = kAngle,
     .doc = "bonded friction angle phi (tau_c = c - sigma tan phi)", .display_key = "friction_angle_deg",
     .display_unit = "deg", .scale = kDeg, DEM_SCHEMA_MEMBER(J, friction_angle_rad)},
    {.group = "flat_joint", .key = "friction", .unit = "1", .range = kFriction,
     .doc = "friction coefficient mu of unbonded elements", DEM_SCHEMA_MEMBER(J, friction)},
    {.group = "flat_joint", .key = "bonded_fraction", .unit = "1", .range = kFraction,
     .doc = "share phi_B of installed contacts that are bonded", DEM_SCHEMA_MEMBER(J, bonded_fraction)},
    {.group = "flat_joint", .key = "gapped_fraction", .unit = "1", .range = kFraction,
     .doc = "share phi_G of installed contacts that are gapped (unbonded, opened by g0)",
     DEM_SCHEMA_MEMBER(J, gapped_fraction)},
    {.group = "flat_joint", .key = "slit_fraction", .unit = "1", .range = kFraction,
     .doc = "share phi_S of installed contacts that are slit (unbonded, closed)", DEM_SCHEMA_MEMBER(J, slit_fraction)},
    {.group = "flat_joint", .key = "gap_ratio", .unit = "1", .range = kFraction,
     .doc = "installation gap of gapped contacts g0 / min(Ri, Rj)", DEM_SCHEMA_MEMBER(J, gap_ratio)},
    {.group = "flat_joint", .key = "damaged_element_fraction", .unit = "1", .range = kFraction,
     .doc = "partial damage: share of a bonded contact's elements left unbonded",
     DEM_SCHEMA_MEMBER(J, damaged_element_fraction)},
});

using W = WallParams;
const auto kWall = std::to_array<Field<W>>({
    {.group = "wall", .key = "modulus_pa", .unit = "Pa", .range = kModulus,
     .doc = "wall contact modulus (kn = modulus pi R)", .display_key = "modulus_gpa", .display_unit = "GPa",
     .scale = units::kGPa, DEM_SCHEMA_MEMBER(W, modulus_pa)},
    {.group = "wall", .key = "friction", .unit = "1", .range = kFriction,
     .doc = "platen friction coefficient (0: frictionless platens)", DEM_SCHEMA_MEMBER(W, friction)},
});

using M = MaterialParams;
const auto kMaterial = std::to_array<Field<M>>({
    {.group = "", .key = "bond_model", .unit = "", .range = any(),
     .doc = "bond model: parallel bond (Potyondy & Cundall 2004) or flat joint (Potyondy 2012)",
     .display_key = "model", .toml_section = "bond", .choices = "parallel|flat-joint", .flags = kMayBeAbsent,
     DEM_SCHEMA_ENUM(M, bond_model, bond::to_string, bond::parse_bond_model)},
    {.group = "", .key = "local_damping", .unit = "1", .range = half_open(0.0, 1.0),
     .doc = "local non-viscous damping alpha (Cundall)", .toml_section = "test", DEM_SCHEMA_MEMBER(M, local_damping)},
});

}  // namespace

Table<ContactParams> contact_fields() { return kContact; }
Table<ParallelBondParams> bond_fields() { return kBond; }
Table<FlatJointParams> flat_joint_fields() { return kFlatJoint; }
Table<WallParams> wall_fields() { return kWall; }
Table<MaterialParams> material_fields() { return kMaterial; }

namespace {

template <class R>
std::optional<std::string> set_in(Table<R> table, R& r, std::string_view name, double display_value) {
  for (const auto& f : table) {
    if (f.has(kNoToml) || !f.numeric() || f.type == Type::Boolean) continue;
    if (std::string(f.section()) + "." + std::string(f.shown_key()) != name) continue;
    const FromDisplay d = from_display(f, display_value);
    if (d.problem == FromDisplay::Problem::NotWhole) return std::string("is not a whole number");
    if (d.problem == FromDisplay::Problem::OutOfRange)
      return "outside " + f.range.text(f.scale) +
             (f.shown_unit() == "1" || f.shown_unit().empty() ? "" : " " + std::string(f.shown_unit()));
    if (!f.set(r, d.value)) return std::string("does not fit the field");
    return std::string();
  }
  return std::nullopt;
}

template <class R>
std::optional<double> get_in(Table<R> table, const R& r, std::string_view name) {
  for (const auto& f : table)
    if (!f.has(kNoToml) && f.numeric() && std::string(f.section()) + "." + std::string(f.shown_key()) == name)
      return as_double(display_value(f, r));
  return std::nullopt;
}

}  // namespace

std::optional<double> get_material_value(const MaterialParams& m, std::string_view name) {
  if (auto v = get_in(contact_fields(), m.contact, name)) return v;
  if (auto v = get_in(bond_fields(), m.bond, name)) return v;
  if (auto v = get_in(flat_joint_fields(), m.flat_joint, name)) return v;
  if (auto v = get_in(wall_fields(), m.wall, name)) return v;
  return get_in(material_fields(), m, name);
}

std::optional<std::string> set_material_value(MaterialParams& m, std::string_view name, double display_value) {
  if (auto r = set_in(contact_fields(), m.contact, name, display_value)) return r;
  if (auto r = set_in(bond_fields(), m.bond, name, display_value)) return r;
  if (auto r = set_in(flat_joint_fields(), m.flat_joint, name, display_value)) return r;
  if (auto r = set_in(wall_fields(), m.wall, name, display_value)) return r;
  return set_in(material_fields(), m, name, display_value);
}

}  // namespace dem::schema
