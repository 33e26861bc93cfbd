// SPDX-License-Identifier: MIT
#include "dem/mix.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <unordered_map>

#include "dem/error.hpp"
#include "dem/units.hpp"
#include "dem/validate.hpp"

namespace dem {

std::optional<Aggregate> parse_aggregate(std::string_view s) {
  if (s == "gravel") return Aggregate::Gravel;
  if (s == "crushed") return Aggregate::Crushed;
  if (s == "lightweight") return Aggregate::Lightweight;
  if (s == "recycled" || s == "other") return Aggregate::Other;
  return std::nullopt;
}

std::optional<Grading> parse_grading(std::string_view s) {
  if (s == "A") return Grading::A;
  if (s == "C") return Grading::C;
  if (s == "N") return Grading::N;
  if (s == "other") return Grading::Other;
  // A sieve range d/D in mm (EN 12620 style), e.g. 0/32: a graded mix with fines.
  const auto slash = s.find('/');
  if (slash != std::string_view::npos && slash > 0 && slash + 1 < s.size()) {
    const auto d = parse_number(s.substr(0, slash)), big_d = parse_number(s.substr(slash + 1));
    if (d && big_d && *d >= 0.0 && *big_d > *d) return Grading::Other;
  }
  return std::nullopt;
}

std::string_view to_string(Aggregate a) {
  switch (a) {
    case Aggregate::Gravel: return "gravel";
    case Aggregate::Crushed: return "crushed";
    case Aggregate::Lightweight: return "lightweight";
    case Aggregate::Other: return "other";
  }
  return "?";
}

std::string_view to_string(Grading g) {
  switch (g) {
    case Grading::A: return "A";
    case Grading::C: return "C";
    case Grading::N: return "N";
    case Grading::Other: return "other";
  }
  return "?";
}

std::optional<std::pair<double, double>> parse_fraction_column(std::string_view name) {
  constexpr std::string_view kPrefix = "frac_";
  if (name.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  name.remove_prefix(kPrefix.size());
  const auto us = name.find('_');
  if (us == std::string_view::npos) return std::nullopt;
  const auto lo = parse_number(name.substr(0, us));
  const auto hi = parse_number(name.substr(us + 1));
  if (!lo || !hi || *lo < 0.0 || !(*hi > *lo)) return std::nullopt;
  return std::pair{*lo, *hi};
}

const Mix& MixTable::find(std::string_view name) const {
  for (const Mix& m : mixes)
    if (m.name == name) return m;
  std::string known;
  for (const Mix& m : mixes) known += (known.empty() ? "" : ", ") + ("\"" + m.name + "\"");
  throw InputError(location(source, 0) + ": unknown mix \"" + std::string(name) + "\"; known mixes: " + known);
}

MixTable load_mix_table(const std::filesystem::path& path) {
  MixTable t;
  t.source = path;
  t.table = read_csv(path);
  const CsvTable& csv = t.table;
  const std::size_t c_name = csv.require_column("name");
  const std::size_t c_agg = csv.require_column("aggregate");
  const std::size_t c_grad = csv.require_column("grading");
  const std::size_t c_rho = csv.require_column("density_kg_m3");
  const std::size_t c_fc = csv.require_column("fc_mpa");
  const auto c_pb = csv.column("pb_strength_mpa");
  std::vector<std::pair<std::size_t, std::pair<double, double>>> frac_cols;
  for (std::size_t c = 0; c < csv.header.size(); ++c) {
    if (csv.header[c].rfind("frac_", 0) != 0) continue;
    const auto range = parse_fraction_column(csv.header[c]);
    if (!range)
      throw InputError(location(path, csv.header_line, csv.header[c]) +
                       ": fraction columns must be named frac_<lower mm>_<upper mm> with lower < upper");
    frac_cols.emplace_back(c, *range);
  }
  if (frac_cols.empty())
    throw InputError(location(path, csv.header_line) + ": no grading columns (frac_<lower mm>_<upper mm>)");
  std::sort(frac_cols.begin(), frac_cols.end(),
            [](const auto& a, const auto& b) { return a.second.first < b.second.first; });
  for (std::size_t k = 1; k < frac_cols.size(); ++k)
    if (frac_cols[k].second.first < frac_cols[k - 1].second.second - 1e-12)
      throw InputError(location(path, csv.header_line, csv.header[frac_cols[k].first]) +
                       ": sieve fraction overlaps " + csv.header[frac_cols[k - 1].first]);

  std::unordered_map<std::string, std::size_t> first_line;  // name -> line (O(1) duplicate check)
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    Mix m;
    m.line = csv.line_numbers[r];
    m.name = csv.text(r, c_name);
    if (m.name.empty()) csv.fail(r, c_name, "empty mix name");
    validate::printable(m.name, location(path, m.line, "name"));
    if (const auto [it, fresh] = first_line.emplace(m.name, m.line); !fresh)
      csv.fail(r, c_name, "duplicated mix name \"" + m.name + "\" (first on line " + std::to_string(it->second) + ")");
    const auto agg = parse_aggregate(csv.text(r, c_agg));
    if (!agg) csv.fail(r, c_agg, "unknown aggregate '" + csv.text(r, c_agg) + "' (" + kAggregateChoices + ")");
    m.aggregate = *agg;
    const auto grad = parse_grading(csv.text(r, c_grad));
    if (!grad) csv.fail(r, c_grad, "unknown grading '" + csv.text(r, c_grad) + "' (" + kGradingChoices + ")");
    m.grading = *grad;
    double sum = 0.0;
    for (const auto& [c, range] : frac_cols) {
      const double pct = csv.non_negative(r, c);
      if (pct > 100.0) csv.fail(r, c, "mass fraction " + csv.text(r, c) + " % exceeds 100 %");
      sum += pct;
      m.fractions.push_back({range.first * units::kMillimetre, range.second * units::kMillimetre, pct});
    }
    if (std::abs(sum - 100.0) > 0.5)
      throw InputError(location(path, m.line, "frac_*") + ": grading fractions sum to " + std::to_string(sum) +
                       " %, expected 100 %");
    m.density_kg_m3 = csv.in_range(r, c_rho, validate::kDensityKgM3);
    m.fc_pa = csv.in_range(r, c_fc, validate::kStrengthMpa) * units::kMPa;
    if (c_pb && !csv.text(r, *c_pb).empty()) m.pb_strength_pa = csv.in_range(r, *c_pb, validate::kStrengthMpa) * units::kMPa;
    t.mixes.push_back(std::move(m));
  }
  return t;
}

std::filesystem::path bundled_mix_table() {
  if (const char* env = std::getenv("DEMCAL_DATA_DIR")) return std::filesystem::path(env) / "no_fines_concrete.csv";
  return std::filesystem::path(DEMCAL_DATA_DIR) / "no_fines_concrete.csv";
}

}  // namespace dem
