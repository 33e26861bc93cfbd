// SPDX-License-Identifier: MIT
#include "dem/grading.hpp"

#include <algorithm>
#include <cmath>

#include "dem/error.hpp"
#include "dem/units.hpp"

namespace dem {
namespace {

// For number density ~ d^-3 on [lo, hi]: integral of d^-3 (up to constants).
double inv_square_span(double lo, double hi) { return 0.5 * (1.0 / (lo * lo) - 1.0 / (hi * hi)); }

// Mean particle volume in a band with mass uniform in d: (pi/6) (hi - lo) / int d^-3.
double band_mean_volume(double lo, double hi) { return units::kPi / 6.0 * (hi - lo) / inv_square_span(lo, hi); }

}  // namespace

double SizeDistribution::mean_volume_m3() const {
  double v = 0.0;
  for (const auto& b : bands) v += b.number_share * band_mean_volume(b.lower_m, b.upper_m);
  return v;
}

double SizeDistribution::max_diameter_m() const {
  double d = 0.0;
  for (const auto& b : bands) d = std::max(d, b.upper_m);
  return d;
}

double SizeDistribution::sample_diameter(Rng& rng) const {
  double u = rng.uniform();
  const SizeBand* band = &bands.back();
  for (const auto& b : bands) {
    if (u < b.number_share) {
      band = &b;
      break;
    }
    u -= b.number_share;
  }
  // Inverse CDF of the d^-3 number density on [lo, hi].
  const double lo2 = 1.0 / (band->lower_m * band->lower_m), hi2 = 1.0 / (band->upper_m * band->upper_m);
  const double w = rng.uniform();
  return 1.0 / std::sqrt(lo2 - w * (lo2 - hi2));
}

SizeDistribution size_distribution(const std::vector<SieveFraction>& fractions, double cutoff_m) {
  SizeDistribution d;
  d.cutoff_m = cutoff_m;
  double retained = 0.0, total = 0.0;
  for (const auto& f : fractions) {
    total += f.mass_percent;
    if (f.mass_percent <= 0.0 || f.upper_m <= cutoff_m) continue;
    const double lo = std::max(f.lower_m, cutoff_m);
    const double share = f.mass_percent * (f.upper_m - lo) / (f.upper_m - f.lower_m);
    retained += share;
    d.bands.push_back({lo, f.upper_m, share, 0.0});
  }
  if (d.bands.empty() || retained <= 0.0)
    throw InputError("grading: no aggregate above the lower size cut-off of " +
                     std::to_string(cutoff_m / units::kMillimetre) + " mm; lower the cut-off");
  double nsum = 0.0;
  for (auto& b : d.bands) {
    b.mass_share /= retained;
    b.number_share = b.mass_share / band_mean_volume(b.lower_m, b.upper_m);
    nsum += b.number_share;
  }
  for (auto& b : d.bands) b.number_share /= nsum;
  d.lumped_mass_percent = total - retained;
  return d;
}

double cutoff_for_count(const std::vector<SieveFraction>& fractions, double solid_volume_m3, double target_count,
                        double max_size_ratio) {
  double dmax = 0.0;
  for (const auto& f : fractions)
    if (f.mass_percent > 0.0) dmax = std::max(dmax, f.upper_m);
  double lo = dmax / max_size_ratio, hi = 0.5 * dmax;
  auto count = [&](double c) { return solid_volume_m3 / size_distribution(fractions, c).mean_volume_m3(); };
  if (count(lo) <= target_count) return lo;
  if (count(hi) >= target_count) return hi;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (count(mid) > target_count ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace dem
