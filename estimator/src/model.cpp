// SPDX-License-Identifier: MIT
#include "estimator/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "dem/error.hpp"
#include "estimator/dataset.hpp"

namespace estimator {
namespace {

std::string format_value(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

// Which rows a (possibly) class-restricted factor acts on; InputError when the class has no row.
std::vector<bool> class_rows(const Dataset& data, const std::optional<ClassRestriction>& within) {
  std::vector<bool> inside(data.size(), true);
  if (!within) return inside;
  const auto text = data.text_column(within->column);
  std::size_t count = 0;
  for (std::size_t r = 0; r < text.size(); ++r) count += (inside[r] = text[r] == within->level) ? 1 : 0;
  if (count == 0)
    throw dem::InputError(dem::location(data.source, data.table.header_line, within->column) + ": no row has the level '" +
                          within->level + "'");
  return inside;
}

std::string class_suffix(const std::optional<ClassRestriction>& within) {
  return within ? "_in_" + within->column + "_" + within->level : std::string();
}

}  // namespace

std::vector<std::string> BaseParams::validate() const {
  std::vector<std::string> problems;
  const auto values = to_array();
  for (std::size_t k = 0; k < kBaseParameterCount; ++k)
    if (!(std::isfinite(values[k]) && values[k] > 0.0))
      problems.push_back(std::string(kBaseParameterNames[k]) + " = " + format_value(values[k]) +
                         " must be > 0 and finite");
  return problems;
}

std::array<double, kBaseParameterCount> BaseParams::to_array() const {
  return {c_lightweight_kg_m3, f_crushed, c_nofines_kg_m3, f_ratio, c_density_kg_m3};
}

BaseParams BaseParams::from(std::span<const double> params) {
  DEM_ASSERT(params.size() >= kBaseParameterCount, "a parameter vector holds at least the five base parameters");
  return {params[kCLightweight], params[kFCrushed], params[kCNofines], params[kFRatio], params[kCDensity]};
}

double predict_pb_pa(const BaseParams& params, const MixInput& x) {
  const auto p = params.to_array();
  return base_bond_strength(p.data(), x);
}

std::vector<double> BoundModel::initial() const {
  std::vector<double> v;
  v.reserve(parameters.size());
  for (const auto& p : parameters) v.push_back(p.initial);
  return v;
}

std::vector<std::string> BoundModel::parameter_names() const {
  std::vector<std::string> v;
  v.reserve(parameters.size());
  for (const auto& p : parameters) v.push_back(p.name);
  return v;
}

double predict_pa(const BoundModel& model, std::span<const double> params, const RowInputs& x) {
  DEM_ASSERT(params.size() == model.parameter_count(), "one value per model parameter");
  return model.predict(params.data(), x);
}

BoundModel bind_base_model(const Dataset& data) { return bind_model(ModelSpec{}, data); }

BoundModel bind_model(const ModelSpec& spec, const Dataset& data) {
  BoundModel m;
  m.spec = spec;
  const auto initial = kPaperInitial.to_array();
  for (std::size_t k = 0; k < kBaseParameterCount; ++k) {
    const bool dimensionless = k == kFCrushed || k == kFRatio;
    m.parameters.push_back({std::string(kBaseParameterNames[k]), dimensionless ? "-" : "kg/m^3", initial[k], Scale::Log});
  }
  m.rows.resize(data.size());
  for (std::size_t r = 0; r < data.size(); ++r) m.rows[r].base = data.rows[r].input;

  for (auto& factor : m.spec.extra) {
    m.factor_offset.push_back(m.parameters.size());
    std::visit(Overloaded{
                   [&](const PowerLawFactor& f) {
                     if (!(f.x_ref > 0.0))
                       throw dem::InputError("power-law factor on '" + f.column + "': x_ref must be > 0");
                     const auto inside = class_rows(data, f.within);
                     const auto x = data.numeric_column(f.column, !f.within);
                     for (std::size_t r = 0; r < x.size(); ++r) {
                       if (inside[r] && !(x[r] > 0.0))
                         data.table.fail(r, data.table.require_column(f.column), "must be > 0 for a power law");
                       m.rows[r].extra.push_back(inside[r] ? x[r] : std::numeric_limits<double>::quiet_NaN());
                     }
                     m.parameters.push_back({"k_pow_" + f.column + class_suffix(f.within), "-", 0.0, Scale::Linear});
                   },
                   [&](const ExponentialFactor& f) {
                     const auto inside = class_rows(data, f.within);
                     const auto x = data.numeric_column(f.column, false);
                     for (std::size_t r = 0; r < x.size(); ++r)
                       m.rows[r].extra.push_back(inside[r] ? x[r] : std::numeric_limits<double>::quiet_NaN());
                     m.parameters.push_back(
                         {"k_exp_" + f.column + class_suffix(f.within), "1/unit of " + f.column, 0.0, Scale::Linear});
                   },
                   [&](CategoryFactor& f) {
                     const auto text = data.text_column(f.column);
                     const bool given = !f.levels.empty();
                     if (!given)
                       for (const auto& t : text)
                         if (std::find(f.levels.begin(), f.levels.end(), t) == f.levels.end()) f.levels.push_back(t);
                     const std::size_t col = data.table.require_column(f.column);
                     for (std::size_t r = 0; r < text.size(); ++r) {
                       const auto it = std::find(f.levels.begin(), f.levels.end(), text[r]);
                       if (it == f.levels.end()) data.table.fail(r, col, "level '" + text[r] + "' is not listed");
                       m.rows[r].extra.push_back(static_cast<double>(it - f.levels.begin()));
                     }
                     for (std::size_t l = 1; l < f.levels.size(); ++l)
                       m.parameters.push_back({"m_" + f.column + "_" + f.levels[l], "-", 1.0, Scale::Log});
                   },
               },
               factor);
  }
  return m;
}

}  // namespace estimator
