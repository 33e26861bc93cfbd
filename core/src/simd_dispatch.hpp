// SPDX-License-Identifier: MIT
#pragma once
/// One batch kernel compiled at every SimdLevel (dem/simd_level.hpp) and called at the level in
/// use. Private to core/src. The kernel's body is an always-inline function without a target; each
/// level's copy is that body compiled with the level's instruction set (GCC inlines a function into
/// one whose instruction set is a superset). Every file is compiled with -ffp-contract=off
/// (CMakeLists.txt): x86-64-v4 includes FMA, and a contracted a * b + c is not the scalar code's two
/// roundings. A test runs the step at every level the CPU has and compares
/// the bits (tests/core/simd_level_test.cpp).
#include "dem/simd_level.hpp"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
/// This build compiles the AVX2 and AVX-512 copies (cpu_simd_level() reports only levels that exist).
#define DEMCAL_SIMD_LEVELS 1
/// Defines `ret name params`, running `body args` at the level in use: `params` and `args` are the
/// parenthesised parameter and argument lists.
#define DEMCAL_SIMD_KERNEL(ret, name, params, args, body)                                  \
  __attribute__((target("arch=x86-64-v4"))) static ret name##_avx512 params { return body args; } \
  __attribute__((target("avx2"))) static ret name##_avx2 params { return body args; }            \
  static ret name##_baseline params { return body args; }                                    \
  ret name params {                                                                          \
    switch (::dem::simd_level()) {                                                           \
      case ::dem::SimdLevel::avx512: return name##_avx512 args;                              \
      case ::dem::SimdLevel::avx2: return name##_avx2 args;                                  \
      case ::dem::SimdLevel::baseline: break;                                                \
    }                                                                                        \
    return name##_baseline args;                                                             \
  }
#else
#define DEMCAL_SIMD_KERNEL(ret, name, params, args, body) \
  ret name params { return body args; }
#endif
