// SPDX-License-Identifier: MIT
#pragma once
/// What every bond model shares (docs/dev/adding_a_bond_model.md): the break status and record, the
/// common per-bond table (ends, rest distance, status, engaged), and the small structs the System
/// hands a model at installation and at each step.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace dem::bond {

/// Intact: the bond (or, for a flat joint, at least one bonded element) holds. Broken*: how it (its
/// last bonded element) failed. Unbonded: an interface installed without bond (flat-joint gapped/slit).
enum class BondStatus : std::uint8_t { Intact = 0, BrokenTension = 1, BrokenShear = 2, Unbonded = 3 };

struct BreakEvent {
  double time_s = 0.0;
  Vec3 position_m;  ///< contact point (flat joint: element centroid) at the moment of failure
  std::uint32_t bond = 0;
  BondStatus mode = BondStatus::Intact;
  std::uint32_t element = 0;  ///< flat joint: element of the interface (0 for a parallel bond)
};

/// The model-independent columns, one row per installed bond (interface); ends[b][0] < ends[b][1].
struct BondTable {
  std::vector<std::array<std::uint32_t, 2>> ends;
  std::vector<double> rest_distance_m;  ///< centre distance at installation
  std::vector<BondStatus> status;
  /// 1 while the interface carries force and keeps its pair in the interaction list (parallel bond:
  /// intact; flat joint: until the fully broken interface has opened, see flat_joint.hpp).
  std::vector<std::uint8_t> engaged;
  std::vector<BreakEvent> events;  ///< in order of time, then bond index, then element
};

/// Where a bond is being installed.
struct BondSite {
  double ri_m = 0.0, rj_m = 0.0, distance_m = 0.0;
  Vec3 normal;                      ///< unit vector from i to j
  double contact_kn_n_per_m = 0.0;  ///< linear-contact kn of the same pair
};

/// Per-step context of one engaged bond besides the pair geometry.
struct StepSite {
  double time_s = 0.0;
  Vec3 contact_point_m;
};

/// Translational and rotational stiffness a link adds to one end (critical time step).
struct LinkStiffness {
  double translational_n_per_m = 0.0, rotational_nm_per_rad = 0.0;
};

}  // namespace dem::bond
