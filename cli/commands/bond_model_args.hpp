// SPDX-License-Identifier: MIT
#pragma once
/// `--bond-model parallel|flat-joint` and the flat-joint flags (Potyondy 2012), shared by simulate,
/// calibrate, calibrate-properties, sweep, sensitivity and convergence. Parsing and validation only:
/// every bad value is refused naming its flag (InputError, exit 2) before anything runs or is written.
#include <CLI/CLI.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/material.hpp"
#include "dem/units.hpp"

namespace demcal::cli {

struct BondModelArgs {
  std::string model;  ///< empty: keep the configured model (default parallel)
  double radius_multiplier = NAN, modulus_gpa = NAN, stiffness_ratio = NAN, tensile_mpa = NAN, cohesion_mpa = NAN,
         sdev_fraction = NAN, friction_angle_deg = NAN, friction = NAN, bonded = NAN, gapped = NAN, slit = NAN,
         gap_ratio = NAN, damage = NAN;
  static constexpr int kUnset = -1000000;
  int radial = kUnset, circumferential = kUnset;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--bond-model", model, "bond model: parallel (default, Potyondy & Cundall 2004) | flat-joint (Potyondy 2012)");
    cmd->add_option("--fj-radius-multiplier", radius_multiplier, "flat joint: radius multiplier lambda (default 1)");
    cmd->add_option("--fj-radial-elements", radial, "flat joint: elements N_r in the radial direction (default 1, PFC)");
    cmd->add_option("--fj-circumferential-elements", circumferential,
                    "flat joint: elements N_alpha around the disc (default 3, PFC)");
    cmd->add_option("--fj-modulus-gpa", modulus_gpa, "flat joint: effective modulus E* [GPa] (default 30)");
    cmd->add_option("--fj-stiffness-ratio", stiffness_ratio, "flat joint: kn / ks (default 2)");
    cmd->add_option("--fj-tensile-strength-mpa", tensile_mpa,
                    "flat joint: element tensile strength sigma_c [MPa] (default: --pb-strength-mpa / the mix's)");
    cmd->add_option("--fj-cohesion-mpa", cohesion_mpa, "flat joint: element cohesion c [MPa] (default 0.85 sigma_c)");
    cmd->add_option("--fj-sdev-fraction", sdev_fraction, "flat joint: sdev / mean of sigma_c and c, drawn per contact");
    cmd->add_option("--fj-friction-angle-deg", friction_angle_deg, "flat joint: bonded friction angle phi [deg] (default 0)");
    cmd->add_option("--fj-friction", friction, "flat joint: friction coefficient mu of unbonded elements (default 0.5)");
    cmd->add_option("--fj-bonded-fraction", bonded, "flat joint: share of contacts bonded, phi_B (default 1)");
    cmd->add_option("--fj-gapped-fraction", gapped, "flat joint: share of contacts gapped, phi_G (default 0)");
    cmd->add_option("--fj-slit-fraction", slit, "flat joint: share of contacts slit, phi_S (default 0)");
    cmd->add_option("--fj-gap-ratio", gap_ratio, "flat joint: installation gap of gapped contacts / min radius (default 0)");
    cmd->add_option("--fj-damaged-element-fraction", damage,
                    "flat joint: partial damage, share of a bonded contact's elements left unbonded (default 0)");
  }

  /// Applies the given flags to `m` (after the strength of the selected model was set). InputError
  /// naming the flag for a bad value; flat-joint flags without `--bond-model flat-joint` are refused.
  void apply(dem::MaterialParams& m) const {
    if (!model.empty()) {
      const auto k = dem::bond::parse_bond_model(model);
      if (!k) throw dem::InputError("--bond-model: '" + model + "' is not " + std::string(dem::bond::kBondModelNames));
      m.bond_model = *k;
    }
    const bool any = radial != kUnset || circumferential != kUnset ||
                     !(std::isnan(radius_multiplier) && std::isnan(modulus_gpa) && std::isnan(stiffness_ratio) &&
                       std::isnan(tensile_mpa) && std::isnan(cohesion_mpa) && std::isnan(sdev_fraction) &&
                       std::isnan(friction_angle_deg) && std::isnan(friction) && std::isnan(bonded) &&
                       std::isnan(gapped) && std::isnan(slit) && std::isnan(gap_ratio) && std::isnan(damage));
    if (any && m.bond_model != dem::bond::BondModelKind::FlatJoint)
      throw dem::InputError("--fj-* flags need --bond-model flat-joint");
    dem::FlatJointParams& j = m.flat_joint;
    set(j.radius_multiplier, radius_multiplier, "--fj-radius-multiplier", 0.0, 10.0, true);
    set(j.effective_modulus_pa, modulus_gpa, "--fj-modulus-gpa", 0.0, 1e4, true, dem::units::kGPa);
    set(j.stiffness_ratio, stiffness_ratio, "--fj-stiffness-ratio", 0.0, 100.0, true);
    if (!std::isnan(tensile_mpa)) {
      // The cohesion keeps its ratio to sigma_c unless given too (as --pb-strength-mpa for the parallel bond).
      const double ratio = j.cohesion_pa / j.tensile_strength_pa;
      set(j.tensile_strength_pa, tensile_mpa, "--fj-tensile-strength-mpa", 0.0, 1e5, true, dem::units::kMPa);
      j.cohesion_pa = ratio * j.tensile_strength_pa;
    }
    set(j.cohesion_pa, cohesion_mpa, "--fj-cohesion-mpa", 0.0, 1e5, true, dem::units::kMPa);
    if (!std::isnan(sdev_fraction)) {
      set(j.tensile_sdev_fraction, sdev_fraction, "--fj-sdev-fraction", 0.0, 10.0, false);
      j.cohesion_sdev_fraction = j.tensile_sdev_fraction;
    }
    set(j.friction_angle_rad, friction_angle_deg, "--fj-friction-angle-deg", 0.0, 89.99, false, dem::units::kPi / 180.0);
    set(j.friction, friction, "--fj-friction", 0.0, 10.0, false);
    set(j.bonded_fraction, bonded, "--fj-bonded-fraction", 0.0, 1.0, false);
    set(j.gapped_fraction, gapped, "--fj-gapped-fraction", 0.0, 1.0, false);
    set(j.slit_fraction, slit, "--fj-slit-fraction", 0.0, 1.0, false);
    set(j.gap_ratio, gap_ratio, "--fj-gap-ratio", 0.0, 1.0, false);
    set(j.damaged_element_fraction, damage, "--fj-damaged-element-fraction", 0.0, 1.0, false);
    if (radial != kUnset) j.radial_elements = count(radial, "--fj-radial-elements", 16);
    if (circumferential != kUnset) j.circumferential_elements = count(circumferential, "--fj-circumferential-elements", 64);
    if (j.bonded_fraction + j.gapped_fraction + j.slit_fraction > 1.0 + 1e-12) {
      std::ostringstream s;
      s << "--fj-bonded-fraction + --fj-gapped-fraction + --fj-slit-fraction = "
        << j.bonded_fraction + j.gapped_fraction + j.slit_fraction << " (" << j.bonded_fraction << " + "
        << j.gapped_fraction << " + " << j.slit_fraction << "): the fractions must sum to at most 1";
      throw dem::InputError(s.str());
    }
  }

 private:
  static void set(double& target, double v, const char* flag, double lo, double hi, bool lo_open, double scale = 1.0) {
    if (std::isnan(v)) return;
    if (!std::isfinite(v) || v < lo || v > hi || (lo_open && v == lo)) {
      std::ostringstream s;
      s << flag << ": " << v << " outside " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
      throw dem::InputError(s.str());
    }
    target = v * scale;
  }
  static int count(int v, const char* flag, int hi) {
    if (v < 1 || v > hi) throw dem::InputError(std::string(flag) + ": " + std::to_string(v) + " outside [1, " + std::to_string(hi) + "]");
    return v;
  }
};

}  // namespace demcal::cli
