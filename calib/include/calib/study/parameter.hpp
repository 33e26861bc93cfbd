// SPDX-License-Identifier: MIT
#pragma once
/// The micro-parameters a study can vary, by name: the one place where a flag or column name such
/// as `bond_friction_angle_deg` maps to a field of dem::MaterialParams (STYLE §9). Names carry the
/// unit the user writes values in (`_mpa`, `_gpa`, `_deg`, `_percent`; no suffix: dimensionless);
/// inside, values are SI (or fractions) as in dem/material.hpp.
///
/// Only parameters that act at the test are listed: the packing (genesis) does not depend on them,
/// so a study generates each packing once and re-installs the bonds per value (calib/task.hpp).
/// Particle size is the resolution study's variable (convergence.hpp), not a micro-parameter here.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dem/material.hpp"

namespace calib::study {

struct MicroParameter {
  std::string_view name;         ///< flag/column name with the unit, e.g. "bond_modulus_gpa"
  std::string_view unit;         ///< "MPa", "GPa", "deg", "%", "" (dimensionless)
  std::string_view description;  ///< what it sets, in the model's notation
  double unit_to_si;             ///< value in `unit` x this = the stored (SI or fraction) value
  /// Step used by the one-at-a-time design when the initial value is 0 (a relative step would not
  /// move it), in `unit`.
  double zero_step;
  double (*get)(const dem::MaterialParams&);       ///< stored value (SI or fraction)
  void (*set)(dem::MaterialParams&, double stored);
};

/// Every parameter, in a fixed order (the default order of the sensitivity study).
[[nodiscard]] std::span<const MicroParameter> micro_parameters();

/// The parameter of that name; InputError listing the known names otherwise.
[[nodiscard]] const MicroParameter& find_parameter(std::string_view name);

/// "bond_modulus_gpa, contact_friction, ..." (for help texts and messages).
[[nodiscard]] std::string parameter_names();

/// The name without its unit suffix, words spaced: "bond strength", "contact friction".
[[nodiscard]] std::string display_name(const MicroParameter& p);

/// Axis title for plots: the name without its unit suffix, words spaced, unit in brackets:
/// "bond strength [MPa]", "bond strength sdev [%]", "contact friction".
[[nodiscard]] std::string axis_title(const MicroParameter& p);

/// The parameter's value in its unit.
[[nodiscard]] double value_in_unit(const MicroParameter& p, const dem::MaterialParams& m);

/// `base` with the parameter set to `value` (in its unit). InputError naming the parameter and the
/// value when it is not finite or the result fails dem::MaterialParams::validate(), e.g.
/// "bond_friction_angle_deg = 95: bond.friction_angle_rad = 1.65806 outside [0, 1.5708)".
[[nodiscard]] dem::MaterialParams with_parameter(dem::MaterialParams base, const MicroParameter& p, double value);

/// Empty when `value` is a valid setting of the parameter on `base`, else why not.
[[nodiscard]] std::string check_value(const dem::MaterialParams& base, const MicroParameter& p, double value);

}  // namespace calib::study
