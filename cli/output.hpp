// SPDX-License-Identifier: MIT
#pragma once
/// Shared output helpers for CLI commands: JSON to stdout, text tables, atomic text files.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/text.hpp"

namespace dem::lab {
struct StressProfile;
}

namespace demcal::cli {

/// Prints exactly one JSON object (and a newline) to stdout; while an OutputCapture is active on
/// this thread, hands it to the capture instead.
void print_json(const nlohmann::json& j);

/// A command's result for an embedding caller (the Python module): the JSON object the CLI prints
/// and the arrays (curves, particles) the CLI leaves out. Thread-local: one per running command.
struct CapturedArray {
  std::vector<double> data;         ///< row-major
  std::vector<std::size_t> shape;   ///< e.g. {n} or {n, 3}
};
struct OutputCapture {
  nlohmann::json json;
  std::vector<std::pair<std::string, CapturedArray>> arrays;
  OutputCapture();
  ~OutputCapture();
  OutputCapture(const OutputCapture&) = delete;
  OutputCapture& operator=(const OutputCapture&) = delete;
};
/// True while an OutputCapture is active on this thread (a command then also emits its arrays).
[[nodiscard]] bool capturing();
/// Hands an array to the active capture (no-op without one). `name` carries the unit, e.g. "stress_mpa".
void emit_array(std::string name, std::vector<double> data, std::vector<std::size_t> shape);

/// Writes text to `path` atomically (temporary + rename); InputError if the folder is unwritable.
void write_text_file(const std::filesystem::path& path, const std::string& text);

/// A plain-text table with right-aligned numeric columns (dem/text.hpp).
using TextTable = dem::text::TextTable;

/// Measurement-sphere profile as JSON (MPa, mm; tension positive): `line`, `load_kn`, `step` and per
/// sphere its centre, radius, particles, porosity and the six stress components.
[[nodiscard]] nlohmann::json profile_json(const dem::lab::StressProfile& p, const char* line);

/// Fixed-point formatting with `digits` decimals.
using dem::text::fixed;
using dem::text::pct;
using dem::text::sig;
using dem::text::PercentStyle;

/// "1 evaluation", "2 evaluations": `count` and the noun, plural unless count == 1.
[[nodiscard]] std::string count_of(std::size_t count, const std::string& noun, const std::string& plural = {});

}  // namespace demcal::cli
