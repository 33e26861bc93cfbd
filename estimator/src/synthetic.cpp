// SPDX-License-Identifier: MIT
#include "estimator/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dem/error.hpp"
#include "dem/random.hpp"
#include "dem/units.hpp"

namespace estimator {
namespace {

/// The seven Table 2 mixes with their Table 1 fractions (8/16, 4/8, 0.5/4, 0/0.5 mass %).
struct Cell {
  const char* name;
  dem::Aggregate aggregate;
  dem::Grading grading;
  std::array<double, 4> fractions;
  double density_kg_m3, fc_mpa;
};
constexpr std::array<Cell, 7> kCells = {{
    {"Gravel C", dem::Aggregate::Gravel, dem::Grading::C, {15, 15, 30, 40}, 2257, 26.7},
    {"Gravel A", dem::Aggregate::Gravel, dem::Grading::A, {30, 30, 25, 15}, 2343, 32.0},
    {"Gravel N", dem::Aggregate::Gravel, dem::Grading::N, {50, 50, 0, 0}, 2095, 22.5},
    {"Light N", dem::Aggregate::Lightweight, dem::Grading::N, {0, 100, 0, 0}, 1200, 16.0},
    {"Crushed C", dem::Aggregate::Crushed, dem::Grading::C, {15, 15, 30, 40}, 2364, 53.3},
    {"Crushed A", dem::Aggregate::Crushed, dem::Grading::A, {30, 30, 25, 15}, 2430, 40.6},
    {"Crushed N", dem::Aggregate::Crushed, dem::Grading::N, {50, 50, 0, 0}, 1854, 10.7},
}};
constexpr std::array<const char*, 3> kCementTypes = {"CEM I", "CEM II", "CEM III"};

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

double reference(const CovariateSpec& c, EffectForm form) {
  return form == EffectForm::PowerLaw ? std::sqrt(c.low * c.high) : 0.5 * (c.low + c.high);
}

double hidden_factor(const HiddenEffect& h, double x) {
  const CovariateSpec& c = synthetic_covariate(h.column);
  const double ref = reference(c, h.form);
  return h.form == EffectForm::PowerLaw ? std::pow(x / ref, h.coefficient) : std::exp(h.coefficient * (x - ref));
}

}  // namespace

const CovariateSpec& synthetic_covariate(std::string_view column) {
  for (const auto& c : kSyntheticCovariates)
    if (c.name == column) return c;
  std::string known;
  for (const auto& c : kSyntheticCovariates) known += (known.empty() ? "" : ", ") + std::string(c.name);
  throw dem::InputError("hidden effect on '" + std::string(column) + "': not a generator covariate (" + known + ")");
}

double coefficient_for_ratio(const CovariateSpec& c, EffectForm form, double ratio) {
  DEM_ASSERT(ratio > 1.0, "a factor ratio above 1");
  return form == EffectForm::PowerLaw ? std::log(ratio) / std::log(c.high / c.low) : std::log(ratio) / (c.high - c.low);
}

HiddenEffect parse_hidden_effect(std::string_view full) {
  const auto at = full.find('@');
  const std::string_view spec = full.substr(0, at);
  std::optional<ClassRestriction> within;
  if (at != std::string_view::npos) {
    const std::string_view cls = full.substr(at + 1);
    const auto eq = cls.find('=');
    if (eq == std::string_view::npos)
      throw dem::InputError("--hidden '" + std::string(full) + "': expected @class_column=level after the coefficient, "
                            "e.g. age_days:power:-0.3@aggregate=crushed");
    within = ClassRestriction{std::string(cls.substr(0, eq)), std::string(cls.substr(eq + 1))};
    const ClassColumnSpec* col = nullptr;
    for (const auto& c : kSyntheticClassColumns)
      if (c.name == within->column) col = &c;
    if (!col)
      throw dem::InputError("--hidden '" + std::string(full) + "': class column '" + within->column +
                            "' is not a text column of the generator (aggregate, grading, cement_type)");
    if (std::find(col->levels.begin(), col->levels.end(), within->level) == col->levels.end()) {
      std::string known;
      for (const auto l : col->levels) known += (known.empty() ? "" : ", ") + std::string(l);
      throw dem::InputError("--hidden '" + std::string(full) + "': '" + within->level + "' is not a level of " +
                            within->column + " (" + known + ")");
    }
  }
  const auto a = spec.find(':');
  const auto b = a == std::string_view::npos ? a : spec.find(':', a + 1);
  if (b == std::string_view::npos)
    throw dem::InputError("--hidden '" + std::string(spec) + "': expected column:form:coefficient, e.g. w_c_ratio:power:-0.6");
  HiddenEffect h;
  h.column = std::string(spec.substr(0, a));
  (void)synthetic_covariate(h.column);
  const auto form = parse_effect_form(spec.substr(a + 1, b - a - 1));
  if (!form || *form == EffectForm::Category)
    throw dem::InputError("--hidden '" + std::string(spec) + "': form must be power or exp");
  h.form = *form;
  const auto k = dem::parse_number(spec.substr(b + 1));
  if (!k) throw dem::InputError("--hidden '" + std::string(spec) + "': coefficient is not a number");
  h.coefficient = *k;
  h.within = within;
  return h;
}

std::string describe(const HiddenEffect& h) {
  const double ref = reference(synthetic_covariate(h.column), h.form);
  std::ostringstream os;
  os.precision(4);
  if (h.form == EffectForm::PowerLaw) os << "(" << h.column << "/" << ref << ")^" << h.coefficient;
  else os << "exp(" << h.coefficient << "*(" << h.column << "-" << ref << "))";
  if (h.within) os << " in " << h.within->column << "=" << h.within->level;
  return os.str();
}

SyntheticTable make_synthetic(const SyntheticOptions& o) {
  if (o.rows < kCells.size())
    throw dem::InputError("synthetic data: rows " + std::to_string(o.rows) + " < 7 (one per Table 2 mix at least)");
  if (o.table2_design && o.rows != kCells.size())
    throw dem::InputError("synthetic data: the Table 2 design has exactly 7 rows");
  if (!(o.noise >= 0.0)) throw dem::InputError("synthetic data: noise must be >= 0");
  if (o.hidden) {
    (void)synthetic_covariate(o.hidden->column);
    if (o.hidden->form == EffectForm::Category) throw dem::InputError("synthetic data: a hidden effect is power or exp");
  }
  dem::Rng rng(o.seed, "estimator/synthetic");
  const auto base = kPaperTable3.to_array();
  std::ostringstream csv;
  csv << "name,aggregate,grading,frac_8_16,frac_4_8,frac_0.5_4,frac_0_0.5,density_kg_m3,fc_mpa,pb_strength_mpa";
  for (const auto& c : kSyntheticCovariates) csv << ',' << c.name;
  csv << ",water_kg_m3,distractor_u,distractor_n,cement_type\n";
  for (std::size_t r = 0; r < o.rows; ++r) {
    const Cell& cell = kCells[r % kCells.size()];
    MixInput x;
    x.aggregate = cell.aggregate;
    x.grading = cell.grading;
    x.density_kg_m3 = o.table2_design ? cell.density_kg_m3 : cell.density_kg_m3 * std::exp(0.03 * rng.normal());
    x.fc_pa = (o.table2_design ? cell.fc_mpa : cell.fc_mpa * std::exp(0.15 * rng.normal())) * dem::units::kMPa;
    std::array<double, kSyntheticCovariates.size()> cov{};
    for (std::size_t k = 0; k < cov.size(); ++k) {
      const auto& c = kSyntheticCovariates[k];
      cov[k] = c.log_uniform ? std::exp(rng.uniform(std::log(c.low), std::log(c.high))) : rng.uniform(c.low, c.high);
    }
    const double distractor_u = rng.uniform();
    const double distractor_n = rng.normal();
    const char* cement = kCementTypes[static_cast<std::size_t>(rng.next() % kCementTypes.size())];
    double factor = 1.0;
    const std::string_view row_class[] = {dem::to_string(cell.aggregate), dem::to_string(cell.grading), cement};
    bool in_class = true;
    if (o.hidden && o.hidden->within)
      for (std::size_t k = 0; k < kSyntheticClassColumns.size(); ++k)
        if (kSyntheticClassColumns[k].name == o.hidden->within->column) in_class = row_class[k] == o.hidden->within->level;
    if (o.hidden && in_class)
      for (std::size_t k = 0; k < cov.size(); ++k)
        if (kSyntheticCovariates[k].name == o.hidden->column) factor = hidden_factor(*o.hidden, cov[k]);
    const double pb_pa = base_bond_strength(base.data(), x) * factor * std::exp(o.noise * rng.normal());
    const std::string name = o.table2_design ? std::string(cell.name) : std::string(cell.name) + " #" + std::to_string(r / kCells.size() + 1);
    csv << name << ',' << dem::to_string(cell.aggregate) << ',' << dem::to_string(cell.grading);
    for (const double f : cell.fractions) csv << ',' << num(f);
    csv << ',' << num(x.density_kg_m3) << ',' << num(x.fc_pa / dem::units::kMPa) << ',' << num(pb_pa / dem::units::kMPa);
    for (const double v : cov) csv << ',' << num(v);
    csv << ',' << num(cov[0] * cov[3]) << ',' << num(distractor_u) << ',' << num(distractor_n) << ',' << cement << '\n';
  }
  SyntheticTable t;
  t.csv = csv.str();
  std::ostringstream source;
  source << "synthetic(seed " << o.seed << ", " << o.rows << " rows, noise " << o.noise << ", "
         << (o.hidden ? describe(*o.hidden) : std::string("no hidden effect")) << ")";
  t.data = parse_dataset(t.csv, source.str());
  t.hidden = o.hidden;
  t.noise = o.noise;
  return t;
}

}  // namespace estimator
