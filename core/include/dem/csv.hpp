// SPDX-License-Identifier: MIT
#pragma once
/// A small strict CSV reader: a header line, then rows of the same width. Quoted fields ("a,b",
/// "" for a quote) are supported; blank lines and lines starting with '#' are skipped. Every access
/// that can fail throws InputError naming the file, the line and the column.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dem/validate.hpp"

namespace dem {

struct CsvTable {
  std::filesystem::path source;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> line_numbers;  ///< 1-based line in the file of each row
  std::size_t header_line = 1;

  [[nodiscard]] std::optional<std::size_t> column(std::string_view name) const;
  /// Index of a column that must be present; InputError names the file and the missing column.
  [[nodiscard]] std::size_t require_column(std::string_view name) const;
  [[nodiscard]] const std::string& text(std::size_t row, std::size_t col) const;
  /// A finite number; InputError (file:line: column 'x') when empty, non-numeric, NaN or infinite.
  [[nodiscard]] double number(std::size_t row, std::size_t col) const;
  /// A finite number > 0.
  [[nodiscard]] double positive(std::size_t row, std::size_t col) const;
  /// A finite number >= 0.
  [[nodiscard]] double non_negative(std::size_t row, std::size_t col) const;
  /// A finite number inside a physical range (validate.hpp); the message names file, line, column,
  /// the value and the range.
  [[nodiscard]] double in_range(std::size_t row, std::size_t col, const validate::Range& r) const;
  /// InputError at row/col with a message.
  [[noreturn]] void fail(std::size_t row, std::size_t col, const std::string& what) const;
};

/// Reads a CSV file. InputError when not a regular file, unreadable, binary (a NUL byte), empty, without data rows, with an empty or
/// duplicated header name, or with a row whose width differs from the header's. Line endings LF,
/// CRLF or CR-only (old Mac exports) are read; a semicolon-separated header gets a hint.
[[nodiscard]] CsvTable read_csv(const std::filesystem::path& path);
/// Same, from text (source is used in messages only).
[[nodiscard]] CsvTable parse_csv(std::string_view text, const std::filesystem::path& source);

/// Strict number parsing of a whole field (leading/trailing blanks allowed).
[[nodiscard]] std::optional<double> parse_number(std::string_view field);

}  // namespace dem
