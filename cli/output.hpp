// SPDX-License-Identifier: MIT
#pragma once
/// Shared output helpers for CLI commands: JSON to stdout, text tables, atomic text files.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dem::lab {
struct StressProfile;
}

namespace demcal::cli {

/// Prints exactly one JSON object (and a newline) to stdout.
void print_json(const nlohmann::json& j);

/// Writes text to `path` atomically (temporary + rename); InputError if the folder is unwritable.
void write_text_file(const std::filesystem::path& path, const std::string& text);

/// A plain-text table with right-aligned numeric columns.
struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::string render() const;
};

/// Measurement-sphere profile as JSON (MPa, mm; tension positive): `line`, `load_kn`, `step` and per
/// sphere its centre, radius, particles, porosity and the six stress components.
[[nodiscard]] nlohmann::json profile_json(const dem::lab::StressProfile& p, const char* line);

/// Fixed-point formatting with `digits` decimals.
[[nodiscard]] std::string fixed(double v, int digits);

}  // namespace demcal::cli
