// SPDX-License-Identifier: MIT
#pragma once
/// The step of the pairs without an engaged bond four at a time (core/src/contact_batch.cpp): the
/// pair kinematics of contact/pair_geometry.hpp and the linear contact of contact/linear_contact.hpp
/// on 4-wide vectors, every lane the scalar code's IEEE operations in its order, so the result is
/// bit-identical to System's scalar pair step. Genesis steps only such pairs; a lab test steps them
/// beside the bonded ones (parallel_bond_batch.hpp).
#include <cstddef>
#include <cstdint>

#include "parallel_bond_batch.hpp"

namespace dem::detail {

/// Four pairs of the list, none with an engaged bond: a pair whose spheres do not overlap gets zero
/// force, torques and shear history, as in the scalar step.
void step_four_loose_pairs(const BondBatchContext& c, const std::uint32_t* k4);

/// Steps pairs[0 .. count) in groups of four, the last count % 4 through `scalar_pair`.
template <class ScalarPair>
void step_loose_pairs(const BondBatchContext& c, const std::uint32_t* pairs, std::size_t count, ScalarPair&& scalar_pair) {
  std::size_t g = 0;
  for (; g + 4 <= count; g += 4) step_four_loose_pairs(c, pairs + g);
  for (; g < count; ++g) scalar_pair(pairs[g]);
}

}  // namespace dem::detail
