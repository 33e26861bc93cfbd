// SPDX-License-Identifier: MIT
#pragma once
/// Broad phase: a uniform cell grid (cell edge >= largest diameter + skin) producing every pair
/// (i < j) whose surfaces are closer than the skin, sorted by (i, j). Deterministic and independent
/// of the number of threads.
#include <array>
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

using Pair = std::array<std::uint32_t, 2>;

[[nodiscard]] std::vector<Pair> find_pairs(const std::vector<Vec3>& position_m, const std::vector<double>& radius_m,
                                           double skin_m, int threads = 1);

/// Sorted union of two sorted, duplicate-free pair lists.
[[nodiscard]] std::vector<Pair> merge_pairs(const std::vector<Pair>& a, const std::vector<Pair>& b);

}  // namespace dem
