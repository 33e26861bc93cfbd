// SPDX-License-Identifier: MIT
#pragma once
/// The field table (dem/schema/field.hpp) of a study point's statistics (PointStats): SI key, unit,
/// the CSV / JSON column in its display unit (mean_peak_pa -> mean_peak_stress_mpa, MPa) and the
/// `/table` dataset of the study's HDF5 file (mean_peak_stress_pa). Each study picks its columns from
/// it by SI key, in its own column order (the CSV headers, datasets and JSON keys of issue 6 are kept).
#include <hdf5.h>

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "calib/study/runs.hpp"
#include "dem/schema/field.hpp"

namespace calib::study {

[[nodiscard]] dem::schema::Table<PointStats> point_stats_fields();

/// Fields of point_stats_fields() chosen by SI key, in the given order; std::logic_error for an
/// unknown key (a programming error).
using StatsColumns = std::vector<dem::schema::Field<PointStats>>;
[[nodiscard]] StatsColumns stats_columns(std::initializer_list<std::string_view> keys);

/// Each study's columns, in its CSV order (the HDF5 datasets are the same columns but `runs`).
/// Sweep: after the swept value.
[[nodiscard]] const StatsColumns& sweep_columns();
/// Convergence: after level and nominal_particles, before the changes (convergence_counts() after them).
[[nodiscard]] const StatsColumns& convergence_columns();
[[nodiscard]] const StatsColumns& convergence_counts();
/// Sensitivity (CSV and `/points`): after the parameter's value, before the changes
/// (sensitivity_tail() after them).
[[nodiscard]] const StatsColumns& sensitivity_columns();
[[nodiscard]] const StatsColumns& sensitivity_tail();

/// The section of docs/hdf5_schema.md on the study tables: every PointStats dataset and the groups
/// that carry it (`demcal schema-docs`).
[[nodiscard]] std::string study_tables_doc();

/// A sample standard deviation (n - 1): undefined, and shown as null / "–", below two runs.
[[nodiscard]] bool is_spread(const dem::schema::Field<PointStats>& f);

/// The CSV header cells (display keys) and one row's cells (display unit, shortest round-trip form).
void append_header(std::vector<std::string>& header, const StatsColumns& cols);
void append_cells(std::vector<std::string>& row, const StatsColumns& cols, const PointStats& s);

/// The text-table (CLI) header cells ("peak MPa") and one row's cells (the fields' digits; "\u2013" for
/// an undefined spread).
void append_text_header(std::vector<std::string>& header, const StatsColumns& cols);
void append_text_cells(std::vector<std::string>& row, const StatsColumns& cols, const PointStats& s);
/// The statistics columns of the text tables of `demcal sweep` and `demcal convergence`.
[[nodiscard]] const StatsColumns& sweep_text_columns();
[[nodiscard]] const StatsColumns& convergence_text_columns();
/// "4/5": ok runs of all runs (the tables' last column).
[[nodiscard]] std::string ok_of_runs(const PointStats& s);

/// One dataset per column (SI, named by h5_attr(), units attribute "" for dimensionless columns as
/// the study tables always wrote), one value per point.
void write_stats_columns(hid_t group, const StatsColumns& cols, const std::vector<PointStats>& points);

}  // namespace calib::study
