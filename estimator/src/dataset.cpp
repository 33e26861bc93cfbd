// SPDX-License-Identifier: MIT
#include "estimator/dataset.hpp"

#include <array>
#include <sstream>
#include <unordered_map>

#include "dem/error.hpp"
#include "dem/mix.hpp"
#include "dem/units.hpp"
#include "dem/validate.hpp"

namespace estimator {
namespace {

constexpr std::array<std::string_view, 6> kRequired = {kNameColumn, kAggregateColumn, kGradingColumn,
                                                      kDensityColumn, kFcColumn, kTargetColumn};

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

Dataset from_table(dem::CsvTable table) {
  Dataset d;
  d.source = table.source;
  const std::size_t c_name = table.require_column(kNameColumn);
  const std::size_t c_agg = table.require_column(kAggregateColumn);
  const std::size_t c_grad = table.require_column(kGradingColumn);
  const std::size_t c_rho = table.require_column(kDensityColumn);
  const std::size_t c_fc = table.require_column(kFcColumn);
  const std::size_t c_pb = table.require_column(kTargetColumn);
  std::unordered_map<std::string, std::size_t> first_line;  // name -> line (O(1) duplicate check)
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    Observation o;
    o.line = table.line_numbers[r];
    o.name = table.text(r, c_name);
    if (o.name.empty()) table.fail(r, c_name, "empty mix name");
    dem::validate::printable(o.name, dem::location(table.source, o.line, kNameColumn));
    if (const auto [it, fresh] = first_line.emplace(o.name, o.line); !fresh)
      table.fail(r, c_name, "duplicated mix name \"" + o.name + "\" (first on line " + std::to_string(it->second) + ")");
    const auto agg = dem::parse_aggregate(table.text(r, c_agg));
    if (!agg) table.fail(r, c_agg, "unknown aggregate '" + table.text(r, c_agg) + "' (expected " + dem::kAggregateChoices + ")");
    const auto grad = dem::parse_grading(table.text(r, c_grad));
    if (!grad) table.fail(r, c_grad, "unknown grading '" + table.text(r, c_grad) + "' (expected " + dem::kGradingChoices + ")");
    o.input.aggregate = *agg;
    o.input.grading = *grad;
    o.input.density_kg_m3 = table.in_range(r, c_rho, dem::validate::kDensityKgM3);
    o.input.fc_pa = table.in_range(r, c_fc, dem::validate::kStrengthMpa) * dem::units::kMPa;
    o.pb_strength_pa = table.in_range(r, c_pb, dem::validate::kStrengthMpa) * dem::units::kMPa;
    d.rows.push_back(std::move(o));
  }
  d.table = std::move(table);
  return d;
}

}  // namespace

std::vector<std::string> Dataset::extra_columns() const {
  std::vector<std::string> out;
  for (const auto& h : table.header) {
    bool required = false;
    for (auto name : kRequired) required = required || h == name;
    if (!required) out.push_back(h);
  }
  return out;
}

std::vector<double> Dataset::numeric_column(std::string_view name, bool positive) const {
  const std::size_t c = table.require_column(name);
  std::vector<double> v;
  v.reserve(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) v.push_back(positive ? table.positive(r, c) : table.number(r, c));
  return v;
}

std::vector<std::string> Dataset::text_column(std::string_view name) const {
  const std::size_t c = table.require_column(name);
  std::vector<std::string> v;
  v.reserve(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) v.push_back(table.text(r, c));
  return v;
}

Dataset load_dataset(const std::filesystem::path& path) { return from_table(dem::read_csv(path)); }

Dataset parse_dataset(std::string_view text, const std::filesystem::path& source) {
  return from_table(dem::parse_csv(text, source));
}

Dataset make_dataset(std::vector<Observation> rows, const std::filesystem::path& source) {
  std::ostringstream csv;
  csv << "name,aggregate,grading,density_kg_m3,fc_mpa,pb_strength_mpa\n";
  for (const auto& o : rows)
    csv << '"' << o.name << "\"," << dem::to_string(o.input.aggregate) << ',' << dem::to_string(o.input.grading) << ','
        << number_text(o.input.density_kg_m3) << ',' << number_text(o.input.fc_pa / dem::units::kMPa) << ','
        << number_text(o.pb_strength_pa / dem::units::kMPa) << '\n';
  Dataset d = parse_dataset(csv.str(), source);
  // Keep the exact values given (the text round trip through MPa may differ in the last bit).
  for (std::size_t r = 0; r < rows.size(); ++r) {
    d.rows[r].input = rows[r].input;
    d.rows[r].pb_strength_pa = rows[r].pb_strength_pa;
  }
  return d;
}

std::filesystem::path bundled_dataset() { return dem::bundled_mix_table(); }

}  // namespace estimator
