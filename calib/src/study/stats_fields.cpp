// SPDX-License-Identifier: MIT
#include "calib/study/stats_fields.hpp"

#include <array>
#include <span>
#include <stdexcept>

#include "calib/study/output.hpp"
#include "dem/io/schema_h5.hpp"
#include "dem/units.hpp"

namespace calib::study {
namespace {

namespace s = dem::schema;
using P = PointStats;
constexpr unsigned kStat = s::kNoToml | s::kNoCheck;  // what the runs measured: no TOML key, no range check
using dem::units::kGPa;
using dem::units::kMPa;

const auto kPointStats = std::to_array<s::Field<P>>({
    {.group = "", .key = "runs", .unit = "1", .range = s::any(), .doc = "runs of the point (K seeds)",
     .flags = kStat | s::kNoH5, DEM_SCHEMA_MEMBER(P, runs)},
    {.group = "", .key = "ok_runs", .unit = "1", .range = s::any(), .doc = "runs that gave a positive peak",
     .flags = kStat, DEM_SCHEMA_MEMBER(P, ok_runs)},
    {.group = "", .key = "mean_peak_pa", .unit = "Pa", .range = s::any(), .doc = "mean peak stress over the ok runs",
     .display_key = "mean_peak_stress_mpa", .display_unit = "MPa", .scale = kMPa, .h5_name = "mean_peak_stress_pa",
     .label = "peak", .digits = 3, .flags = kStat, DEM_SCHEMA_MEMBER(P, mean_peak_pa)},
    {.group = "", .key = "sdev_peak_pa", .unit = "Pa", .range = s::any(),
     .doc = "sample standard deviation (n - 1) of the peak; NaN below two ok runs", .display_key = "sdev_peak_stress_mpa",
     .display_unit = "MPa", .scale = kMPa, .h5_name = "sdev_peak_stress_pa", .label = "sdev", .digits = 3, .flags = kStat | s::kSpread,
     DEM_SCHEMA_MEMBER(P, sdev_peak_pa)},
    {.group = "", .key = "mean_strain_at_peak", .unit = "1", .range = s::any(), .doc = "mean axial strain at the peak",
     .label = "strain at peak", .digits = 5, .flags = kStat, DEM_SCHEMA_MEMBER(P, mean_strain_at_peak)},
    {.group = "", .key = "sdev_strain_at_peak", .unit = "1", .range = s::any(),
     .doc = "sample standard deviation of the strain at the peak", .label = "sdev strain", .digits = 5, .flags = kStat | s::kSpread,
     DEM_SCHEMA_MEMBER(P, sdev_strain_at_peak)},
    {.group = "", .key = "mean_young_modulus_pa", .unit = "Pa", .range = s::any(), .doc = "mean Young's modulus",
     .display_key = "mean_young_modulus_gpa", .display_unit = "GPa", .scale = kGPa, .label = "E", .digits = 2, .flags = kStat,
     DEM_SCHEMA_MEMBER(P, mean_young_modulus_pa)},
    {.group = "", .key = "sdev_young_modulus_pa", .unit = "Pa", .range = s::any(),
     .doc = "sample standard deviation of Young's modulus", .display_key = "sdev_young_modulus_gpa",
     .display_unit = "GPa", .scale = kGPa, .label = "sdev", .digits = 2, .flags = kStat | s::kSpread, DEM_SCHEMA_MEMBER(P, sdev_young_modulus_pa)},
    {.group = "", .key = "mean_poisson_ratio", .unit = "1", .range = s::any(), .doc = "mean Poisson's ratio",
     .label = "nu", .digits = 3, .flags = kStat, DEM_SCHEMA_MEMBER(P, mean_poisson_ratio)},
    {.group = "", .key = "mean_particles", .unit = "1", .range = s::any(), .doc = "mean particle count",
     .label = "particles", .digits = 0, .flags = kStat, DEM_SCHEMA_MEMBER(P, mean_particles)},
    {.group = "", .key = "mean_bonds", .unit = "1", .range = s::any(), .doc = "mean count of installed bonds",
     .label = "bonds", .digits = 0, .flags = kStat, DEM_SCHEMA_MEMBER(P, mean_bonds)},
    {.group = "", .key = "mean_broken_tension", .unit = "1", .range = s::any(), .doc = "mean bonds broken in tension",
     .label = "broken in tension", .digits = 1, .flags = kStat, DEM_SCHEMA_MEMBER(P, mean_broken_tension)},
    {.group = "", .key = "mean_broken_shear", .unit = "1", .range = s::any(), .doc = "mean bonds broken in shear",
     .label = "broken in shear", .digits = 1, .flags = kStat, DEM_SCHEMA_MEMBER(P, mean_broken_shear)},
    {.group = "", .key = "tension_fraction", .unit = "1", .range = s::any(),
     .doc = "bonds broken in tension / all broken bonds, pooled over the runs", .label = "tension share", .digits = 3, .flags = kStat,
     DEM_SCHEMA_MEMBER(P, tension_fraction)},
    {.group = "", .key = "messages", .unit = "", .range = s::any(), .doc = "failures, \"seed 3: ...\" joined with \"; \"",
     .flags = kStat | s::kNoH5 | s::kNoJson, DEM_SCHEMA_MEMBER(P, messages)},
});

}  // namespace

s::Table<PointStats> point_stats_fields() { return kPointStats; }

StatsColumns stats_columns(std::initializer_list<std::string_view> keys) {
  StatsColumns cols;
  for (std::string_view k : keys) {
    const auto* f = s::find(point_stats_fields(), k);
    if (!f) throw std::logic_error("PointStats has no field " + std::string(k));
    cols.push_back(*f);
  }
  return cols;
}

const StatsColumns& sweep_columns() {
  static const StatsColumns cols = stats_columns(
      {"mean_peak_pa", "sdev_peak_pa", "mean_strain_at_peak", "sdev_strain_at_peak", "mean_young_modulus_pa",
       "sdev_young_modulus_pa", "mean_poisson_ratio", "mean_broken_tension", "mean_broken_shear", "tension_fraction",
       "ok_runs", "runs"});
  return cols;
}

const StatsColumns& convergence_columns() {
  static const StatsColumns cols = stats_columns(
      {"mean_particles", "mean_bonds", "mean_peak_pa", "sdev_peak_pa", "mean_young_modulus_pa", "sdev_young_modulus_pa",
       "mean_poisson_ratio", "mean_strain_at_peak", "mean_broken_tension", "mean_broken_shear", "tension_fraction"});
  return cols;
}

const StatsColumns& convergence_counts() {
  static const StatsColumns cols = stats_columns({"ok_runs", "runs"});
  return cols;
}

const StatsColumns& sensitivity_columns() {
  static const StatsColumns cols = stats_columns(
      {"mean_peak_pa", "sdev_peak_pa", "mean_strain_at_peak", "mean_young_modulus_pa", "mean_poisson_ratio"});
  return cols;
}

const StatsColumns& sensitivity_tail() {
  static const StatsColumns cols = stats_columns({"tension_fraction", "ok_runs"});
  return cols;
}

std::string study_tables_doc() {
  auto in = [](std::initializer_list<const StatsColumns*> lists, std::string_view key) {
    for (const auto* l : lists)
      for (const auto& f : *l)
        if (f.key == key) return std::string("yes");
    return std::string("-");
  };
  std::string o =
      "\n## Study tables: `/table/` (sweep, convergence) and `/points/` (sensitivity)\n\n"
      "One row per design point. The statistics of a point over its seeds (ok runs only) are generated from\n"
      "the field table of PointStats (calib/src/study/stats_fields.cpp); their CSV and `--json` columns are\n"
      "the display keys in brackets (else the dataset's name). Dimensionless datasets carry an empty `units`.\n"
      "Also in the groups: sweep `value` (the parameter's unit); convergence `level` (string),\n"
      "`nominal_particles`, `peak_change`, `modulus_change` (relative to the finer level); sensitivity `parameter`, `unit`, `note` (strings),\n"
      "`level`, `skipped` (int64), `value`, `peak_change`, `strain_at_peak_change`, `modulus_change`.\n\n"
      "| dataset | type | `units` | meaning | sweep | convergence | sensitivity |\n|---|---|---|---|---|---|---|\n";
  for (const auto& f : point_stats_fields()) {
    if (f.has(s::kNoH5)) continue;
    o += "| `" + f.h5_attr() + "` | " + (f.type == s::Type::Real ? "float64" : "int64") + " | " +
         (f.unit == "1" ? "-" : std::string(f.unit)) + " | " + std::string(f.doc) +
         (f.shown_key() == f.h5_attr() ? std::string()
                                       : " (`" + std::string(f.shown_key()) + "`, " + std::string(f.shown_unit()) + ")") +
         " | " +
         in({&sweep_columns()}, f.key) + " | " + in({&convergence_columns(), &convergence_counts()}, f.key) + " | " +
         in({&sensitivity_columns(), &sensitivity_tail()}, f.key) + " |\n";
  }
  return o;
}

bool is_spread(const s::Field<PointStats>& f) { return f.has(s::kSpread); }

void append_header(std::vector<std::string>& header, const StatsColumns& cols) {
  for (const auto& f : cols) header.emplace_back(f.shown_key());
}

void append_cells(std::vector<std::string>& row, const StatsColumns& cols, const PointStats& st) {
  for (const auto& f : cols) {
    const s::Value v = s::display_value(f, st);
    if (const auto* u = std::get_if<std::uint64_t>(&v)) row.push_back(std::to_string(*u));
    else if (const auto* t = std::get_if<std::string>(&v)) row.push_back(*t);
    else row.push_back(csv_number(s::as_double(v)));
  }
}

void append_text_header(std::vector<std::string>& header, const StatsColumns& cols) {
  for (const auto& f : cols) header.push_back(f.column_header());
}

void append_text_cells(std::vector<std::string>& row, const StatsColumns& cols, const PointStats& st) {
  for (const auto& f : cols) row.push_back(s::table_cell(f, st));
}

const StatsColumns& sweep_text_columns() {
  static const StatsColumns cols = stats_columns(
      {"mean_peak_pa", "sdev_peak_pa", "mean_strain_at_peak", "mean_young_modulus_pa", "mean_poisson_ratio",
       "tension_fraction"});
  return cols;
}

const StatsColumns& convergence_text_columns() {
  static const StatsColumns cols = stats_columns(
      {"mean_particles", "mean_peak_pa", "sdev_peak_pa", "mean_young_modulus_pa", "sdev_young_modulus_pa",
       "mean_poisson_ratio", "tension_fraction"});
  return cols;
}

std::string ok_of_runs(const PointStats& st) { return std::to_string(st.ok_runs) + "/" + std::to_string(st.runs); }

void write_stats_columns(hid_t group, const StatsColumns& cols, const std::vector<PointStats>& points) {
  dem::io::write_columns(group, s::Table<PointStats>(cols), std::span<const PointStats>(points), true);
}

}  // namespace calib::study
