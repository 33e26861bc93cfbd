// SPDX-License-Identifier: MIT
#include "estimator/descriptors.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dem/error.hpp"

namespace estimator {
namespace {

constexpr double kMillimetre = 1e-3;

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(12);  // mm and % to 12 digits: 8 stays "8", not 7.9999999999999991
  os << v;
  return os.str();
}

double total_mass(const std::vector<dem::SieveFraction>& fractions) {
  double total = 0.0;
  for (const auto& f : fractions) total += f.mass_percent;
  return total;
}

}  // namespace

double passing_percent(const std::vector<dem::SieveFraction>& fractions, double d_m) {
  const double total = total_mass(fractions);
  DEM_ASSERT(total > 0.0, "a grading has mass");
  double passing = 0.0;
  for (const auto& f : fractions) {
    const double share = std::clamp((d_m - f.lower_m) / (f.upper_m - f.lower_m), 0.0, 1.0);
    passing += f.mass_percent * share;
  }
  return 100.0 * passing / total;
}

GradingDescriptors grading_descriptors(const std::vector<dem::SieveFraction>& fractions) {
  std::vector<dem::SieveFraction> sorted = fractions;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.lower_m < b.lower_m; });
  const double total = total_mass(sorted);
  DEM_ASSERT(total > 0.0, "a grading has mass");
  GradingDescriptors g;
  g.fines_percent = passing_percent(sorted, kFinesSieveM);
  for (const auto& f : sorted)
    if (f.mass_percent > 0.0) g.dmax_m = std::max(g.dmax_m, f.upper_m);
  // d50: walk the fractions upwards; the passing curve rises linearly inside each one with mass.
  double below = 0.0;
  for (const auto& f : sorted) {
    const double share = 100.0 * f.mass_percent / total;
    if (share > 0.0 && below + share >= 50.0) {
      g.d50_m = f.lower_m + (50.0 - below) / share * (f.upper_m - f.lower_m);
      break;
    }
    below += share;
  }
  return g;
}

DerivedColumns with_grading_descriptors(const Dataset& data) {
  DerivedColumns out{data, {}, {}};
  const dem::CsvTable& t = data.table;
  struct FracColumn {
    std::size_t index;
    double lower_m, upper_m;
  };
  std::vector<FracColumn> frac;
  for (std::size_t c = 0; c < t.header.size(); ++c)
    if (const auto range = dem::parse_fraction_column(t.header[c]))
      frac.push_back({c, range->first * kMillimetre, range->second * kMillimetre});
  if (frac.empty()) return out;
  std::sort(frac.begin(), frac.end(), [](const auto& a, const auto& b) { return a.lower_m < b.lower_m; });
  for (std::size_t k = 1; k < frac.size(); ++k)
    if (frac[k].lower_m < frac[k - 1].upper_m - 1e-15)
      throw dem::InputError(dem::location(data.source, t.header_line, t.header[frac[k].index]) +
                            ": sieve fraction overlaps " + t.header[frac[k - 1].index]);

  std::vector<GradingDescriptors> per_row;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    std::vector<dem::SieveFraction> fractions;
    double sum = 0.0;
    for (const auto& f : frac) {
      const double mass = t.non_negative(r, f.index);
      fractions.push_back({f.lower_m, f.upper_m, mass});
      sum += mass;
    }
    if (std::abs(sum - 100.0) > kFractionSumTolerancePercent)
      t.fail(r, frac.front().index, "grading fractions sum to " + number_text(sum) + " %, expected 100 +- 0.5");
    per_row.push_back(grading_descriptors(fractions));
  }

  const std::vector<std::pair<std::string_view, double GradingDescriptors::*>> descriptors = {
      {kFinesColumn, &GradingDescriptors::fines_percent},
      {kD50Column, &GradingDescriptors::d50_m},
      {kDmaxColumn, &GradingDescriptors::dmax_m}};
  for (const auto& [name, member] : descriptors) {
    if (t.column(name)) {
      out.notes.push_back("derived column '" + std::string(name) + "' not added: the data already have a column of that name");
      continue;
    }
    const double scale = name == kFinesColumn ? 1.0 : 1.0 / kMillimetre;  // mass % or mm in the table
    out.data.table.header.emplace_back(name);
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      out.data.table.rows[r].push_back(number_text(per_row[r].*member * scale));
    out.added.emplace_back(name);
  }
  return out;
}

}  // namespace estimator
