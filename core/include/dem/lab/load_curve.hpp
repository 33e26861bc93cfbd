// SPDX-License-Identifier: MIT
#pragma once
/// The load-displacement record shared by the Brazilian and direct tension tests (lab/brazilian.hpp,
/// lab/direct_tension.hpp): one row per sample, forces of the two loading sides kept apart for the
/// quasi-static check.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace dem::lab {

struct LoadPoint {
  double displacement_m = 0.0;  ///< relative platen/grip displacement (closure or opening), >= 0
  double force_n = 0.0;         ///< mean of the two sides' forces, positive in the test's sense
  double stress_pa = 0.0;       ///< the test's stress measure (sigma_t of the Brazilian, F/A of tension)
  double force_a_n = 0.0, force_b_n = 0.0;  ///< the two sides (platens or grips)
  double time_s = 0.0;
  std::uint64_t step = 0;       ///< loading step
  std::uint64_t broken_tension = 0, broken_shear = 0;
};

struct LoadProgress {
  double displacement_m = 0.0, force_n = 0.0, peak_force_n = 0.0;
  std::size_t broken = 0;
  std::uint64_t step = 0;
};

/// True when a modulus fit over a window of these abscissae is degenerate (fewer than two points,
/// or all at the same strain): the slope is then reported as 0 and must be flagged, not used.
[[nodiscard]] inline bool degenerate_window(std::span<const double> x) {
  if (x.size() < 2) return true;
  for (const double v : x)
    if (v != x.front()) return false;
  return true;
}

/// The warning for a degenerate modulus window of `points` curve points.
[[nodiscard]] inline std::string degenerate_window_warning(std::size_t points) {
  return "Young's modulus undefined (reported as 0): " + std::to_string(points) +
         " distinct curve points in the 10-50 % of peak window, need >= 2 (lower the loading rate or sample more often)";
}

/// Least-squares slope of y on x (0 for fewer than two points or constant x).
[[nodiscard]] inline double least_squares_slope(std::span<const double> x, std::span<const double> y) {
  if (x.size() < 2 || x.size() != y.size()) return 0.0;
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double den = n * sxx - sx * sx;
  return den != 0.0 ? (n * sxy - sx * sy) / den : 0.0;
}

}  // namespace dem::lab
