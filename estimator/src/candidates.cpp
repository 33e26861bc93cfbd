// SPDX-License-Identifier: MIT
// The candidate catalogue of `discover`: which column gets which factor forms, and why a column is
// skipped.
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "dem/csv.hpp"
#include "dem/error.hpp"
#include "estimator/discover.hpp"

namespace estimator {
namespace {

constexpr std::array<std::string_view, 6> kBaseColumns = {kNameColumn, kAggregateColumn, kGradingColumn,
                                                         kDensityColumn, kFcColumn, kTargetColumn};

bool is_base_column(std::string_view name) {
  return std::find(kBaseColumns.begin(), kBaseColumns.end(), name) != kBaseColumns.end();
}

std::string short_number(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

std::string join(const std::vector<std::string>& parts, std::string_view sep) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : std::string(sep)) + p;
  return out;
}

struct ColumnKind {
  bool numeric = false;
  std::vector<double> values;       // numeric
  std::vector<std::string> levels;  // text, in order of first appearance
};

// Every value a number, or none; an empty value or a mix is malformed input.
ColumnKind classify(const Dataset& data, std::size_t col) {
  const dem::CsvTable& t = data.table;
  ColumnKind k;
  std::optional<std::size_t> first_number, first_text;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string& s = t.text(r, col);
    if (s.find_first_not_of(" \t") == std::string::npos) t.fail(r, col, "empty value (discover needs every row)");
    const auto v = dem::parse_number(s);
    if (v && std::isfinite(*v)) {
      if (!first_number) first_number = r;
      k.values.push_back(*v);
    } else {
      if (!first_text) first_text = r;
      if (std::find(k.levels.begin(), k.levels.end(), s) == k.levels.end()) k.levels.push_back(s);
    }
  }
  if (first_number && first_text)
    t.fail(*first_text, col, "'" + t.text(*first_text, col) + "' is not a number, but line " +
                                 std::to_string(t.line_numbers[*first_number]) + " has the number '" +
                                 t.text(*first_number, col) + "' (a column is either numeric or text)");
  k.numeric = !first_text.has_value();
  return k;
}

// Effects confined to one class (list_candidates, class_effects): every numeric candidate column
// inside every level of aggregate, grading and the text candidate columns.
void add_class_candidates(const Dataset& data, CandidateList& out) {
  const dem::CsvTable& t = data.table;
  std::vector<std::string> class_columns = {std::string(kAggregateColumn), std::string(kGradingColumn)};
  std::vector<const Candidate*> numeric;
  for (const auto& c : out.candidates) {
    if (c.form == EffectForm::Category) class_columns.push_back(c.column);
    else if (c.form == EffectForm::Exponential) numeric.push_back(&c);  // one per numeric column
  }
  std::vector<Candidate> added;
  for (const auto& cc : class_columns) {
    const auto text = data.text_column(cc);
    std::vector<std::string> levels;
    for (const auto& v : text)
      if (std::find(levels.begin(), levels.end(), v) == levels.end()) levels.push_back(v);
    for (const auto& level : levels) {
      std::vector<std::size_t> rows;
      for (std::size_t r = 0; r < text.size(); ++r)
        if (text[r] == level) rows.push_back(r);
      if (rows.size() < kMinClassRows || rows.size() == text.size()) continue;
      for (const Candidate* x : numeric) {
        const std::size_t col = *t.column(x->column);
        std::vector<double> v;
        for (const std::size_t r : rows) v.push_back(*dem::parse_number(t.text(r, col)));
        std::vector<double> distinct = v;
        std::sort(distinct.begin(), distinct.end());
        distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
        if (distinct.size() < kMinClassRows) continue;
        const ClassRestriction within{cc, level};
        if (distinct.front() > 0.0) {
          double log_sum = 0.0;
          for (const double a : v) log_sum += std::log(a);
          const double geo = std::exp(log_sum / static_cast<double>(v.size()));
          added.push_back({x->column, EffectForm::PowerLaw, PowerLawFactor{x->column, geo, within}, 1, x->derived});
        }
        double sum = 0.0;
        for (const double a : v) sum += a;
        added.push_back({x->column, EffectForm::Exponential,
                         ExponentialFactor{x->column, sum / static_cast<double>(v.size()), within}, 1, x->derived});
      }
    }
  }
  for (auto& c : added) out.candidates.push_back(std::move(c));
}

}  // namespace

std::string_view to_string(EffectForm form) {
  switch (form) {
    case EffectForm::PowerLaw: return "power_law";
    case EffectForm::Exponential: return "exponential";
    case EffectForm::Category: return "category";
  }
  return "?";
}

std::optional<EffectForm> parse_effect_form(std::string_view s) {
  if (s == "power" || s == "power_law") return EffectForm::PowerLaw;
  if (s == "exp" || s == "exponential") return EffectForm::Exponential;
  if (s == "category") return EffectForm::Category;
  return std::nullopt;
}

std::string_view to_string(CandidateStatus status) {
  switch (status) {
    case CandidateStatus::Testable: return "testable";
    case CandidateStatus::Collinear: return "collinear with the model";
    case CandidateStatus::DeterminedByOneRow: return "determined by one row";
    case CandidateStatus::TooFewRows: return "too few rows";
    case CandidateStatus::ColumnInModel: return "column already in the model";
  }
  return "?";
}

const ClassRestriction* restriction(const ExtraFactor& factor) {
  if (const auto* p = std::get_if<PowerLawFactor>(&factor)) return p->within ? &*p->within : nullptr;
  if (const auto* e = std::get_if<ExponentialFactor>(&factor)) return e->within ? &*e->within : nullptr;
  return nullptr;
}

const ClassRestriction* Candidate::within() const { return restriction(factor); }

std::string Candidate::label() const {
  std::string in;
  if (const auto* w = within()) in = " in " + w->column + "=" + w->level;
  switch (form) {
    case EffectForm::PowerLaw:
      return "(" + column + "/" + short_number(std::get<PowerLawFactor>(factor).x_ref) + ")^k" + in;
    case EffectForm::Exponential: {
      const double ref = std::get<ExponentialFactor>(factor).x_ref;
      return "exp(k*(" + column + (ref < 0.0 ? "+" : "-") + short_number(std::abs(ref)) + "))" + in;
    }
    case EffectForm::Category: return "m[" + column + "]";
  }
  return column;
}

CandidateList list_candidates(const Dataset& data, std::span<const std::string> columns,
                              std::span<const std::string> derived, std::span<const std::string> exclude,
                              bool class_effects) {
  const dem::CsvTable& t = data.table;
  const bool explicit_list = !columns.empty();
  std::vector<std::string> names;
  if (explicit_list) {
    for (const auto& c : columns) {
      if (is_base_column(c))
        throw dem::InputError(dem::location(data.source, t.header_line, c) +
                              ": column is used by the base model, it cannot be a candidate effect");
      if (!t.column(c)) {
        const auto extra = data.extra_columns();
        throw dem::InputError(dem::location(data.source, t.header_line, c) + ": no such column; candidate columns are: " +
                              (extra.empty() ? std::string("none") : join(extra, ", ")));
      }
      if (std::find(names.begin(), names.end(), c) == names.end()) names.push_back(c);
    }
  } else {
    names = data.extra_columns();
  }

  CandidateList out;
  for (const auto& x : exclude)
    if (!t.column(x))
      throw dem::InputError(dem::location(data.source, t.header_line, x) + ": --exclude names no column of the data");
  for (const auto& name : names) {
    if (std::find(exclude.begin(), exclude.end(), name) != exclude.end()) {
      out.skipped.push_back({name, "excluded"});
      continue;
    }
    const std::size_t col = *t.column(name);
    const bool is_derived = std::find(derived.begin(), derived.end(), name) != derived.end();
    const ColumnKind kind = classify(data, col);
    auto skip = [&](const std::string& reason) {
      if (explicit_list)
        throw dem::InputError(dem::location(data.source, t.header_line, name) + ": " + reason +
                              ": it cannot explain residuals");
      out.skipped.push_back({name, reason});
    };
    if (kind.numeric) {
      const auto [lo, hi] = std::minmax_element(kind.values.begin(), kind.values.end());
      if (*lo == *hi) {
        skip("constant (every row " + short_number(*lo) + ")");
        continue;
      }
      if (*lo > 0.0) {
        double log_sum = 0.0;
        for (const double v : kind.values) log_sum += std::log(v);
        const double geo_mean = std::exp(log_sum / static_cast<double>(kind.values.size()));
        out.candidates.push_back({name, EffectForm::PowerLaw, PowerLawFactor{name, geo_mean, std::nullopt}, 1, is_derived});
      } else {
        out.skipped.push_back({name + " (power law)", "has values <= 0 (min " + short_number(*lo) + ")"});
      }
      double sum = 0.0;
      for (const double v : kind.values) sum += v;
      const double mean = sum / static_cast<double>(kind.values.size());
      out.candidates.push_back({name, EffectForm::Exponential, ExponentialFactor{name, mean, std::nullopt}, 1, is_derived});
    } else {
      if (kind.levels.size() < 2) {
        skip("constant (every row '" + kind.levels.front() + "')");
        continue;
      }
      if (kind.levels.size() == t.rows.size()) {
        skip("one level per row (an identifier, not a covariate)");
        continue;
      }
      out.candidates.push_back(
          {name, EffectForm::Category, CategoryFactor{name, kind.levels}, kind.levels.size() - 1, is_derived});
    }
  }
  if (class_effects) add_class_candidates(data, out);
  if (out.candidates.empty()) {
    std::string why;
    for (const auto& s : out.skipped) why += (why.empty() ? "" : "; ") + s.column + ": " + s.reason;
    throw dem::InputError(dem::location(data.source, 0) +
                          ": no candidate columns: the base model uses name, aggregate, grading, density_kg_m3, "
                          "fc_mpa and pb_strength_mpa, and " +
                          (why.empty() ? std::string("the file has no other column (add a numeric or text column "
                                                     "such as w_c_ratio, or frac_* grading columns)")
                                       : "every other column was skipped (" + why + ")"));
  }
  return out;
}

}  // namespace estimator
