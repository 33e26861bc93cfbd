// SPDX-License-Identifier: MIT
#include "calib/calibration_fields.hpp"

#include <array>
#include <stdexcept>

#include "dem/units.hpp"

namespace calib {
namespace {

namespace s = dem::schema;
using dem::units::kMPa;
constexpr unsigned kOut = s::kNoToml | s::kNoCheck;            // what a calibration reports
constexpr unsigned kReport = kOut | s::kNoH5;                   // ... and writes to no HDF5 file

using H = History;
const auto kHistory = std::to_array<s::Field<H>>({
    {.group = "", .key = "inputs", .unit = "", .range = s::any(),
     .doc = "canonical JSON of the inputs that must match for the history to be resumed", .flags = kOut,
     DEM_SCHEMA_MEMBER(H, inputs)},
    {.group = "", .key = "mix", .unit = "", .range = s::any(), .doc = "the mix calibrated", .flags = kOut,
     DEM_SCHEMA_MEMBER(H, mix)},
    {.group = "", .key = "target_pa", .unit = "Pa", .range = s::any(), .doc = "target mean compressive strength",
     .flags = kOut, DEM_SCHEMA_MEMBER(H, target_pa)},
    {.group = "", .key = "tolerance", .unit = "1", .range = s::any(), .doc = "relative tolerance on the mean peak stress",
     .flags = kOut, DEM_SCHEMA_MEMBER(H, tolerance)},
    {.group = "", .key = "seeds", .unit = "1", .range = s::any(), .doc = "packings (UCS runs) per evaluation",
     .flags = kOut, DEM_SCHEMA_MEMBER(H, seeds)},
    {.group = "", .key = "status", .unit = "", .range = s::any(), .doc = "state of the search when the file was written",
     .choices = "running|converged|max_evaluations|failed|stalled", .flags = kOut, DEM_SCHEMA_MEMBER(H, status)},
    {.group = "", .key = "message", .unit = "", .range = s::any(), .doc = "why the search stopped, or empty",
     .flags = kOut, DEM_SCHEMA_MEMBER(H, message)},
});

using E = EvaluationRecord;
const auto kEvaluation = std::to_array<s::Field<E>>({
    {.group = "", .key = "sigma_pb_pa", .unit = "Pa", .range = s::any(), .doc = "mean parallel-bond strength evaluated",
     .display_key = "sigma_pb_mpa", .display_unit = "MPa", .scale = kMPa, .label = "sigma_pb", .digits = 3,
     .flags = kOut, DEM_SCHEMA_MEMBER(E, sigma_pb_pa)},
    {.group = "", .key = "mean_peak_pa", .unit = "Pa", .range = s::any(),
     .doc = "mean peak stress over the runs that succeeded; NaN if none", .display_key = "simulated_mpa",
     .display_unit = "MPa", .scale = kMPa, .label = "simulated", .digits = 3, .flags = kOut,
     DEM_SCHEMA_MEMBER(E, mean_peak_pa)},
    {.group = "", .key = "rel_error", .unit = "1", .range = s::any(), .doc = "mean peak / target - 1; NaN if no run succeeded",
     .label = "error", .digits = 4, .flags = kOut, DEM_SCHEMA_MEMBER(E, rel_error)},
    {.group = "", .key = "ok_runs", .unit = "1", .range = s::any(), .doc = "runs that gave a positive peak",
     .label = "ok runs", .flags = kReport, DEM_SCHEMA_READ(E, ok_runs())},
    {.group = "", .key = "wall_seconds", .unit = "s", .range = s::any(), .doc = "the evaluation's batch, as the user waited for it",
     .label = "wall", .digits = 1, .flags = kOut, DEM_SCHEMA_MEMBER(E, wall_seconds)},
    {.group = "", .key = "replayed", .unit = "", .range = s::any(),
     .doc = "answered from the history file in this session (not stored)", .flags = kReport, DEM_SCHEMA_MEMBER(E, replayed)},
});

using C = CalibrationResult;
const auto kResult = std::to_array<s::Field<C>>({
    {.group = "", .key = "mix", .unit = "", .range = s::any(), .doc = "the mix calibrated", .flags = kReport,
     DEM_SCHEMA_MEMBER(C, mix)},
    {.group = "", .key = "target_pa", .unit = "Pa", .range = s::any(), .doc = "target mean compressive strength",
     .display_key = "target_mpa", .display_unit = "MPa", .scale = kMPa, .flags = kReport, DEM_SCHEMA_MEMBER(C, target_pa)},
    {.group = "", .key = "tolerance", .unit = "1", .range = s::any(), .doc = "relative tolerance on the mean peak stress",
     .flags = kReport, DEM_SCHEMA_MEMBER(C, tolerance)},
    {.group = "", .key = "pb_strength_pa", .unit = "Pa", .range = s::any(),
     .doc = "best mean parallel-bond strength found (smallest |relative error|)", .display_key = "pb_strength_mpa",
     .display_unit = "MPa", .scale = kMPa, .flags = kReport, DEM_SCHEMA_MEMBER(C, pb_strength_pa)},
    {.group = "", .key = "simulated_pa", .unit = "Pa", .range = s::any(),
     .doc = "mean peak stress there; null if no evaluation was usable", .display_key = "simulated_mpa",
     .display_unit = "MPa", .scale = kMPa, .flags = kReport, DEM_SCHEMA_MEMBER(C, simulated_pa)},
    {.group = "", .key = "rel_error", .unit = "1", .range = s::any(), .doc = "simulated / target - 1 there", .flags = kReport,
     DEM_SCHEMA_MEMBER(C, rel_error)},
    {.group = "", .key = "converged", .unit = "", .range = s::any(), .doc = "|relative error| <= tolerance", .flags = kReport,
     DEM_SCHEMA_MEMBER(C, converged)},
    {.group = "", .key = "status", .unit = "", .range = s::any(), .doc = "how the search ended",
     .choices = "converged|max_evaluations|failed|stalled", .flags = kReport, DEM_SCHEMA_READ(C, status)},
    {.group = "", .key = "message", .unit = "", .range = s::any(), .doc = "why it stopped, when not converged",
     .flags = kReport, DEM_SCHEMA_MEMBER(C, message)},
    {.group = "", .key = "evaluations", .unit = "1", .range = s::any(),
     .doc = "evaluations of this calibration, earlier sessions included", .flags = kReport, DEM_SCHEMA_MEMBER(C, evaluations)},
    {.group = "", .key = "ucs_runs", .unit = "1", .range = s::any(), .doc = "evaluations x seeds", .flags = kReport,
     DEM_SCHEMA_MEMBER(C, ucs_runs)},
    {.group = "", .key = "failed_runs", .unit = "1", .range = s::any(), .doc = "runs without a usable peak",
     .flags = kReport, DEM_SCHEMA_MEMBER(C, failed_runs)},
    {.group = "", .key = "new_evaluations", .unit = "1", .range = s::any(), .doc = "evaluations run in this session",
     .flags = kReport, DEM_SCHEMA_MEMBER(C, new_evaluations)},
    {.group = "", .key = "replayed_evaluations", .unit = "1", .range = s::any(),
     .doc = "evaluations answered from the history file in this session", .flags = kReport,
     DEM_SCHEMA_MEMBER(C, replayed_evaluations)},
    {.group = "", .key = "seeds", .unit = "1", .range = s::any(), .doc = "packings (UCS runs) per evaluation",
     .flags = kReport, DEM_SCHEMA_MEMBER(C, seeds)},
    {.group = "", .key = "method", .unit = "", .range = s::any(), .doc = "the search", .choices = "cobyla|bobyqa|secant",
     .flags = kReport, DEM_SCHEMA_READ(C, method)},
    {.group = "", .key = "start", .unit = "", .range = s::any(), .doc = "where the search started: estimator, cold#k or a value",
     .flags = kReport, .type = s::Type::Text,
     .get = [](const C& r) { return s::Value(to_string(r.start)); }, .set = nullptr},
    {.group = "", .key = "start_pb_strength_pa", .unit = "Pa", .range = s::any(), .doc = "the bond strength of the start",
     .display_key = "start_pb_strength_mpa", .display_unit = "MPa", .scale = kMPa, .flags = kReport,
     DEM_SCHEMA_MEMBER(C, start_pb_strength_pa)},
    {.group = "", .key = "wall_seconds", .unit = "s", .range = s::any(), .doc = "this session's wall time", .flags = kReport,
     DEM_SCHEMA_MEMBER(C, wall_seconds)},
    {.group = "", .key = "dem_wall_seconds", .unit = "s", .range = s::any(),
     .doc = "sum of the evaluations' wall times, all sessions", .flags = kReport, DEM_SCHEMA_MEMBER(C, dem_wall_seconds)},
    {.group = "", .key = "ucs_worker_seconds", .unit = "s", .range = s::any(),
     .doc = "sum of the UCS runs' own times (worker time), all sessions", .flags = kReport,
     DEM_SCHEMA_MEMBER(C, ucs_worker_seconds)},
    {.group = "", .key = "packings_generated", .unit = "1", .range = s::any(), .doc = "geneses run, all sessions",
     .flags = kReport, DEM_SCHEMA_MEMBER(C, packings_generated)},
    {.group = "", .key = "genesis_seconds", .unit = "s", .range = s::any(), .doc = "their worker time", .flags = kReport,
     DEM_SCHEMA_MEMBER(C, genesis_seconds)},
    {.group = "", .key = "repack_seconds_saved", .unit = "s", .range = s::any(),
     .doc = "genesis the packing cache avoided (re-packing before every run)", .flags = kReport,
     DEM_SCHEMA_MEMBER(C, repack_seconds_saved)},
    {.group = "", .key = "history_path", .unit = "", .range = s::any(), .doc = "the history file", .display_key = "history",
     .flags = kReport, .type = s::Type::Text,
     .get = [](const C& r) { return s::Value(r.history_path.string()); }, .set = nullptr},
});

}  // namespace

s::Table<History> history_fields() { return kHistory; }
s::Table<EvaluationRecord> evaluation_fields() { return kEvaluation; }
s::Table<CalibrationResult> calibration_result_fields() { return kResult; }

std::vector<s::Field<CalibrationResult>> calibration_result_columns(std::initializer_list<std::string_view> keys) {
  std::vector<s::Field<CalibrationResult>> cols;
  for (std::string_view k : keys) {
    const auto* f = s::find(calibration_result_fields(), k);
    if (!f) throw std::logic_error("CalibrationResult has no field " + std::string(k));
    cols.push_back(*f);
  }
  return cols;
}

namespace {
std::string choices_text(std::string_view choices) {  // "a|b" -> "a, b" (a pipe would split a Markdown cell)
  std::string out(choices);
  for (std::size_t p = out.find('|'); p != std::string::npos; p = out.find('|', p)) out.replace(p, 1, ", ");
  return out;
}
}  // namespace

std::string calibration_history_doc() {
  auto unit = [](std::string_view u) { return u.empty() || u == "1" ? std::string("-") : std::string(u); };
  std::string o =
      "\n## Calibration history (`demcal/calibration_history/1`, `demcal calibrate --h5`)\n\n"
      "Generated from the field tables of calib/src/calibration_fields.cpp. Besides the common root attributes\n"
      "(`schema`, `demcal_version`, `git_revision`, `created_utc`, `command_line`) and the aliases `format`,\n"
      "`git_rev` and `version` (int64, 1), the root carries:\n\n"
      "| attribute | type | unit | meaning |\n|---|---|---|---|\n";
  for (const auto& f : history_fields())
    o += "| `" + f.h5_attr() + "` | " + (f.type == s::Type::Text ? "string" : f.type == s::Type::Real ? "float64" : "int64") +
         " | " + unit(f.unit) + " | " + std::string(f.doc) + (f.choices.empty() ? "" : " (" + choices_text(f.choices) + ")") +
         " |\n";
  o += "\n`/evaluations/` (attribute `count` = n, the evaluations in the order they ran; `units` \"\" when\n"
       "dimensionless); `--json` prints them as `history_evaluations` under the display key in brackets:\n\n"
       "| dataset | shape | unit | meaning |\n|---|---|---|---|\n";
  for (const auto& f : evaluation_fields()) {
    if (f.has(s::kNoH5)) continue;
    o += "| `" + f.h5_attr() + "` | n | " + unit(f.unit) + " | " + std::string(f.doc) +
         (f.shown_key() == f.key ? std::string() : " (`" + std::string(f.shown_key()) + "`)") + " |\n";
  }
  o += "| `peak_pa` | n x seeds | Pa | peak stress per run (NaN when the run failed) |\n"
       "| `run_seconds` | n x seeds | s | each run's whole task |\n"
       "| `genesis_seconds` | n x seeds | s | genesis run by this evaluation (0 when the packing came from the cache) |\n"
       "| `packing_genesis_seconds` | n x seeds | s | what the run's packing cost to generate |\n"
       "| `run_ok` | n x seeds (flat) | - | 1: the run gave a positive peak |\n"
       "| `packing_from_cache` | n x seeds (flat) | - | 1: the packing was read from the cache |\n"
       "| `messages` | n x seeds (flat, strings) | - | per run, \"\" when clean |\n";
  return o;
}

}  // namespace calib
