// SPDX-License-Identifier: MIT
#include "dem/simd_level.hpp"

#include <algorithm>
#include <atomic>

#include "simd_dispatch.hpp"

namespace dem {

SimdLevel cpu_simd_level() {
#ifdef DEMCAL_SIMD_LEVELS
  __builtin_cpu_init();
  // x86-64-v4's AVX-512 subsets (F, BW, CD, DQ, VL) on top of AVX2.
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl"))
    return SimdLevel::avx512;
  if (__builtin_cpu_supports("avx2")) return SimdLevel::avx2;
#endif
  return SimdLevel::baseline;
}

// Set when the library loads (no step runs before main, so no kernel reads it earlier).
std::atomic<int> detail::simd_level_in_use{static_cast<int>(cpu_simd_level())};

SimdLevel set_simd_level(SimdLevel level) {
  const SimdLevel used = std::min(level, cpu_simd_level());
  detail::simd_level_in_use.store(static_cast<int>(used), std::memory_order_relaxed);
  return used;
}

std::string_view simd_level_name(SimdLevel level) {
  switch (level) {
    case SimdLevel::avx512: return "avx512";
    case SimdLevel::avx2: return "avx2";
    case SimdLevel::baseline: break;
  }
  return "baseline";
}

std::optional<SimdLevel> parse_simd_level(std::string_view name) {
  for (const SimdLevel l : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512})
    if (name == simd_level_name(l)) return l;
  return std::nullopt;
}

}  // namespace dem
