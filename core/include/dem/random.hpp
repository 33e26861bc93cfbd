// SPDX-License-Identifier: MIT
#pragma once
/// Deterministic random numbers: SplitMix64 seeding of a xoshiro256** generator, with our own
/// uniform and normal transforms so results do not depend on the standard library's distributions.
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string_view>

#include "dem/error.hpp"

namespace dem {

constexpr std::uint64_t splitmix64(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// FNV-1a hash of a stream name, to derive independent streams from one user seed.
constexpr std::uint64_t stream_id(std::string_view name) {
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return h;
}

class Rng {
 public:
  Rng(std::uint64_t seed, std::string_view stream) {
    std::uint64_t s = seed ^ stream_id(stream);
    for (auto& w : s_) w = splitmix64(s);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box–Muller, one value per call).
  double normal() {
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
};

/// mean * (1 + sdev_fraction N(0,1)), redrawn until > 0: the bond strength draw of Potyondy &
/// Cundall 2004 (normal distribution truncated at zero). For mean > 0 and sdev <= 10 (the validated
/// range) a positive draw comes within a few tries; 1,000 rejections mean the parameters admit none.
inline double truncated_normal(Rng& rng, double mean, double sdev_fraction, const char* what = "strength") {
  if (sdev_fraction <= 0.0) return mean;
  for (int k = 0; k < 1000; ++k) {
    const double v = mean * (1.0 + sdev_fraction * rng.normal());
    if (v > 0.0) return v;
  }
  std::ostringstream s;
  s << "bond " << what << ": mean " << mean << " Pa with sdev fraction " << sdev_fraction
    << " gave no positive strength in 1000 draws (the mean must be > 0)";
  throw InputError(s.str());
}

}  // namespace dem
