// SPDX-License-Identifier: MIT
#pragma once
/// Parallel bonds as a structure of arrays; ends[b][0] < ends[b][1] is an invariant.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/bond/parallel_bond.hpp"
#include "dem/vec3.hpp"

namespace dem {

using bond::BondStatus;

struct BreakEvent {
  double time_s = 0.0;
  Vec3 position_m;  ///< contact point at the moment of failure
  std::uint32_t bond = 0;
  BondStatus mode = BondStatus::Intact;
};

struct Bonds {
  std::vector<std::array<std::uint32_t, 2>> ends;
  std::vector<double> rest_distance_m;
  std::vector<bond::BondStrength> strength;
  std::vector<bond::BondConstants> constants;  ///< stiffness and section, fixed at installation
  std::vector<bond::BondState> state;
  std::vector<BondStatus> status;
  std::vector<BreakEvent> events;  ///< in order of time, then bond index

  [[nodiscard]] std::size_t size() const { return ends.size(); }
  [[nodiscard]] std::size_t count(BondStatus s) const;
  void clear();
};

}  // namespace dem
