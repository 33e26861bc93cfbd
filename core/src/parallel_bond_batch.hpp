// SPDX-License-Identifier: MIT
#pragma once
/// The step of engaged parallel bonds four at a time, eight in the AVX-512 copy
/// (core/src/parallel_bond_batch.cpp): the pair kinematics, the linear contact of an overlapping
/// bonded pair and the bond law of contact/pair_geometry.hpp, contact/linear_contact.hpp and
/// bond/parallel_bond.hpp, written on vectors of doubles. Every lane performs the same IEEE
/// operations in the same order as the scalar code (no contraction, no reassociation), so the result
/// is bit-identical to it; a wide machine only does several pairs with one instruction.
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

/// Steps the pairs pairs[0 .. 4 groups) in groups of four, up to the first group with a lane whose
/// bond is not engaged (left untouched); returns the number of groups stepped.
std::size_t step_parallel_bond_groups(const BondBatchContext& c, bond::ParallelBondModel& model, bond::BondTable& table,
                                      const std::uint32_t* pairs, std::size_t groups,
                                      std::vector<bond::BreakEvent>& broken);

template <class ScalarPair>
void step_engaged_parallel_bonds(const BondBatchContext& c, bond::ParallelBondModel& model, bond::BondTable& table,
                                 const std::uint32_t* pairs, std::size_t count, std::vector<bond::BreakEvent>& broken,
                                 ScalarPair&& scalar_pair) {
  const std::size_t groups = count / 4;
  for (std::size_t g = 0; g < groups; ++g) {
    g += step_parallel_bond_groups(c, model, table, pairs + 4 * g, groups - g, broken);
    if (g < groups)
      for (std::size_t l = 0; l < 4; ++l) scalar_pair(pairs[4 * g + l]);
  }
  for (std::size_t k = 4 * groups; k < count; ++k) scalar_pair(pairs[k]);
}

}  // namespace dem::detail
