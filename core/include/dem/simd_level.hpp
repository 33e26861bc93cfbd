// SPDX-License-Identifier: MIT
#pragma once
/// Which instruction set the batch kernels of the step run with (core/src/simd_dispatch.hpp). Every
/// level performs the same IEEE operations in the same order (no FMA contraction, no reassociation),
/// so a run's results are bit-identical at every level; a higher one is only faster. The best level
/// the CPU has is chosen when the library loads; tests and benchmarks may lower it.
#include <atomic>
#include <optional>
#include <string_view>

namespace dem {

enum class SimdLevel : int {
  baseline = 0,  ///< x86-64 (SSE2), or any other architecture: 4 lanes as pairs of 2
  avx2 = 1,      ///< x86-64-v3 without FMA: 4 lanes per instruction, 16 vector registers
  avx512 = 2,    ///< x86-64-v4 without FMA: 4 lanes per instruction, 32 vector registers
};

/// The best level this CPU runs and this build has (baseline only where the build has no other copy:
/// clang, or another architecture).
[[nodiscard]] SimdLevel cpu_simd_level();

namespace detail {
extern std::atomic<int> simd_level_in_use;  ///< read before every group of four pairs: no call, no guard
}
/// The level the kernels use now.
[[nodiscard]] inline SimdLevel simd_level() {
  return static_cast<SimdLevel>(detail::simd_level_in_use.load(std::memory_order_relaxed));
}
/// Uses `level` from now on, or the CPU's best where that is lower; returns the level in use. Not
/// to be called while a step runs on another thread.
SimdLevel set_simd_level(SimdLevel level);

[[nodiscard]] std::string_view simd_level_name(SimdLevel level);
/// "baseline", "avx2" or "avx512"; nullopt for anything else.
[[nodiscard]] std::optional<SimdLevel> parse_simd_level(std::string_view name);

}  // namespace dem
