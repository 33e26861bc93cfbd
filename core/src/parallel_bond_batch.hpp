// SPDX-License-Identifier: MIT
#pragma once
/// The step of engaged parallel bonds four at a time (core/src/parallel_bond_batch.cpp): the pair
/// kinematics, the linear contact of an overlapping bonded pair and the bond law of
/// contact/pair_geometry.hpp, contact/linear_contact.hpp and bond/parallel_bond.hpp, written on
/// 4-wide vectors of doubles. Every lane performs the same IEEE operations in the same order as the
/// scalar code (no contraction, no reassociation), so the result is bit-identical to it; a wide
/// machine only does four pairs with one instruction.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/bond/parallel_bond.hpp"
#include "dem/material.hpp"
#include "dem/system.hpp"
#include "dem/vec3.hpp"
#include "pair_outputs.hpp"

namespace dem::detail {

/// What the batch reads and writes besides the bond model: particle state, the per-pair arrays of
/// System (indexed by pair), and the step constants.
struct BondBatchContext {
  const Vec3 *position_m, *velocity_mps, *angular_velocity_radps;
  const double* radius_m;
  const std::array<std::uint32_t, 2>* pair;
  const std::int32_t* bond_of;
  Vec3* shear_force_n;
  PairOutputs out;
  double dt_s, time_s;
  ContactParams contact;
};

/// Steps the pairs pairs[0 .. count) (each with an engaged parallel bond) in groups of four; a group
/// with a disengaged lane, and the last count % 4 pairs, go through `scalar_pair` one by one.
/// Broken bonds are disengaged in `table` and recorded in `broken`.
template <class ScalarPair>
void step_engaged_parallel_bonds(const BondBatchContext& c, bond::ParallelBondModel& model, bond::BondTable& table,
                                 const std::uint32_t* pairs, std::size_t count, std::vector<bond::BreakEvent>& broken,
                                 ScalarPair&& scalar_pair);

/// Four lanes; returns false (touching nothing) when a lane's bond is not engaged.
bool step_four_parallel_bonds(const BondBatchContext& c, bond::ParallelBondModel& model, bond::BondTable& table,
                              const std::uint32_t* k4, std::vector<bond::BreakEvent>& broken);

template <class ScalarPair>
void step_engaged_parallel_bonds(const BondBatchContext& c, bond::ParallelBondModel& model, bond::BondTable& table,
                                 const std::uint32_t* pairs, std::size_t count, std::vector<bond::BreakEvent>& broken,
                                 ScalarPair&& scalar_pair) {
  std::size_t g = 0;
  for (; g + 4 <= count; g += 4)
    if (!step_four_parallel_bonds(c, model, table, pairs + g, broken))
      for (std::size_t l = 0; l < 4; ++l) scalar_pair(pairs[g + l]);
  for (; g < count; ++g) scalar_pair(pairs[g]);
}

}  // namespace dem::detail
