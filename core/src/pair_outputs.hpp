// SPDX-License-Identifier: MIT
#pragma once
/// The write side of System's force accumulation (dem/system.hpp), shared by the scalar pair step
/// and the batch kernels (parallel_bond_batch.cpp, contact_batch.cpp). Private to core/src.
#include <cstdint>

#include "dem/system.hpp"
#include "dem/vec3.hpp"

namespace dem::detail {

/// Where a pair's force f (on i) and torques go: System's force accumulation (dem/system.hpp).
struct PairOutputs {
  ForceSlot* accum;                  ///< per particle
  Vec3* pair_force;                  ///< per pair
  ForceSlot* foreign;                ///< per cross-block pair
  const std::uint32_t* foreign_of;   ///< per pair
  unsigned block_shift;
  /// {f, ti} onto i, {-f, tj} onto j (f - a and f + (-a) are the same IEEE operation).
  void add(std::uint32_t k, std::uint32_t i, std::uint32_t j, const Vec3& f, const Vec3& ti, const Vec3& tj) const {
    pair_force[k] = f;
    accum[i].force_n += f;
    accum[i].torque_nm += ti;
    if (((i ^ j) >> block_shift) == 0) {
      accum[j].force_n += -f;
      accum[j].torque_nm += tj;
    } else {
      foreign[foreign_of[k]] = {-f, tj};
    }
  }
  /// A pair that exerts nothing (out of reach): add() with zeros, whose additions change no sum (a
  /// sum starts at +0 and never becomes -0, and x + (+/-0) is x), so they are skipped.
  void add_nothing(std::uint32_t k, std::uint32_t i, std::uint32_t j) const {
    pair_force[k] = {};
    if ((i ^ j) >> block_shift) foreign[foreign_of[k]] = {-Vec3{}, {}};
  }
};

}  // namespace dem::detail
