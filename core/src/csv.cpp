// SPDX-License-Identifier: MIT
#include "dem/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "dem/error.hpp"
#include "dem/resources.hpp"

namespace dem {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Splits one CSV record; a quoted field may contain commas and doubled quotes (RFC 4180).
std::vector<std::string> split_record(std::string_view line, const std::filesystem::path& src,
                                      std::size_t line_no) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"') {
      if (!trim(field).empty())
        throw InputError(location(src, line_no) + ": quote inside an unquoted field");
      field.clear();
      quoted = was_quoted = true;
    } else if (c == ',') {
      out.emplace_back(was_quoted ? field : std::string(trim(field)));
      field.clear();
      was_quoted = false;
    } else {
      field += c;
    }
  }
  if (quoted) throw InputError(location(src, line_no) + ": unterminated quoted field");
  out.emplace_back(was_quoted ? field : std::string(trim(field)));
  return out;
}

}  // namespace

std::optional<double> parse_number(std::string_view field) {
  field = trim(field);
  if (field.empty()) return std::nullopt;
  if (field.front() == '+') field.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || ptr != field.data() + field.size()) return std::nullopt;
  return v;
}

std::optional<std::size_t> CsvTable::column(std::string_view name) const {
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return c;
  return std::nullopt;
}

std::size_t CsvTable::require_column(std::string_view name) const {
  if (auto c = column(name)) return *c;
  std::string hint;
  if (header.size() == 1 && header.front().find(';') != std::string::npos)
    hint = " (the header is one field with ';' in it: the file looks semicolon-separated, as some spreadsheets "
           "export; save it as comma-separated CSV, with '.' as the decimal point)";
  else if (header.size() == 1 && header.front().find('\t') != std::string::npos)
    hint = " (the header is one field with tabs in it: the file looks tab-separated; save it as comma-separated CSV)";
  throw InputError(location(source, header_line) + ": missing required column '" + std::string(name) + "'" + hint);
}

const std::string& CsvTable::text(std::size_t row, std::size_t col) const { return rows.at(row).at(col); }

void CsvTable::fail(std::size_t row, std::size_t col, const std::string& what) const {
  throw InputError(location(source, line_numbers.at(row), header.at(col)) + ": " + what);
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& s = text(row, col);
  if (trim(s).empty()) fail(row, col, "empty value, expected a number");
  const auto v = parse_number(s);
  if (!v) fail(row, col, "'" + s + "' is not a number");
  if (!std::isfinite(*v)) fail(row, col, "'" + s + "' is not a finite number");
  return *v;
}

double CsvTable::in_range(std::size_t row, std::size_t col, const validate::Range& r) const {
  const double v = number(row, col);
  if (std::isfinite(v) && v >= r.lo && v <= r.hi) return v;
  std::ostringstream s;
  s << "value " << text(row, col) << " outside [" << r.lo << ", " << r.hi << "] " << r.unit;
  fail(row, col, s.str());
}

double CsvTable::positive(std::size_t row, std::size_t col) const {
  const double v = number(row, col);
  if (!(v > 0.0)) fail(row, col, "value " + text(row, col) + " must be > 0");
  return v;
}

double CsvTable::non_negative(std::size_t row, std::size_t col) const {
  const double v = number(row, col);
  if (!(v >= 0.0)) fail(row, col, "value " + text(row, col) + " must be >= 0");
  return v;
}

CsvTable parse_csv(std::string_view text, const std::filesystem::path& source) {
  CsvTable t;
  t.source = source;
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    const auto line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n'));
    throw InputError(location(source, line) + ": NUL byte in the file (a binary file, or UTF-16 text? save it as UTF-8 CSV)");
  }
  // CR-only line endings (classic Mac exports): no LF anywhere, so CR ends a line.
  const char eol = text.find('\n') == std::string_view::npos && text.find('\r') != std::string_view::npos ? '\r' : '\n';
  std::size_t line_no = 0, pos = 0;
  bool have_header = false;
  while (pos <= text.size()) {
    const std::size_t end = text.find(eol, pos);
    std::string_view line = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() + 1 : end + 1;
    ++line_no;
    if (line_no == 1 && line.size() >= 3 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
    const std::string_view stripped = trim(line);
    if (stripped.empty() || stripped.front() == '#') continue;
    auto fields = split_record(line, source, line_no);
    if (!have_header) {
      std::set<std::string> seen;
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty())
          throw InputError(location(source, line_no) + ": header column " + std::to_string(c + 1) +
                           " has no name");
        if (!seen.insert(fields[c]).second)
          throw InputError(location(source, line_no) + ": duplicated header column '" + fields[c] + "'");
      }
      t.header = std::move(fields);
      t.header_line = line_no;
      have_header = true;
      continue;
    }
    if (fields.size() != t.header.size())
      throw InputError(location(source, line_no) + ": " + std::to_string(fields.size()) +
                       " fields, but the header has " + std::to_string(t.header.size()));
    t.rows.push_back(std::move(fields));
    t.line_numbers.push_back(line_no);
  }
  if (!have_header) throw InputError(location(source, 0) + ": empty file (no header line)");
  if (t.rows.empty()) throw InputError(location(source, 0) + ": no data rows after the header");
  return t;
}

CsvTable read_csv(const std::filesystem::path& path) {
  validate::regular_file(path, "CSV file");
  resources::require_file_fits(path, "CSV file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(location(path, 0) + ": cannot open file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_csv(ss.str(), path);
}

}  // namespace dem
