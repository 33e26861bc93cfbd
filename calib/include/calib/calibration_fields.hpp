// SPDX-License-Identifier: MIT
#pragma once
/// The field tables (dem/schema/field.hpp) of a calibration's records: the history file's root
/// attributes (History), one evaluation (the `/evaluations` datasets and `calibrate --json`'s
/// `history_evaluations`) and the result (`calibrate --json`, the per-mix rows of `savings --json`).
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "calib/calibrate.hpp"
#include "calib/history.hpp"
#include "dem/schema/field.hpp"

namespace calib {

/// Root attributes of a history file (besides the common ones of dem::io::write_root_attrs).
[[nodiscard]] dem::schema::Table<History> history_fields();
/// One evaluation: the `/evaluations` vectors (per-seed matrices are written beside them).
[[nodiscard]] dem::schema::Table<EvaluationRecord> evaluation_fields();
/// A calibration's result as the CLI reports it (display keys: target_mpa, pb_strength_mpa, ...).
[[nodiscard]] dem::schema::Table<CalibrationResult> calibration_result_fields();
/// Fields of calibration_result_fields() chosen by SI key, in the given order; std::logic_error for an
/// unknown key.
[[nodiscard]] std::vector<dem::schema::Field<CalibrationResult>> calibration_result_columns(
    std::initializer_list<std::string_view> keys);

/// The section of docs/hdf5_schema.md on the calibration history (`demcal schema-docs`).
[[nodiscard]] std::string calibration_history_doc();

}  // namespace calib
