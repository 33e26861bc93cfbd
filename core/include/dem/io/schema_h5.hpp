// SPDX-License-Identifier: MIT
#pragma once
/// HDF5 attributes of a record by its field table (dem/schema/field.hpp): attribute `group_key`
/// (or the field's h5_name); reals as float64, counts and flags as int64, words as UTF-8 strings.
/// Fields with kNoH5, unset optionals and fields whose `present` is false are not written.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dem/error.hpp"
#include "dem/io/h5.hpp"
#include "dem/schema/field.hpp"

namespace dem::io {

void write_value_attr(hid_t loc, const std::string& name, const schema::Value& v);

template <class R>
void write_attrs(hid_t loc, schema::Table<R> table, const R& r) {
  for (const auto& f : table) {
    if (f.has(schema::kNoH5) || (f.present && !f.present(r))) continue;
    write_value_attr(loc, f.h5_attr(), f.get(r));
  }
}

/// One dataset per field of `table` (except kNoH5), one row per record: float64 with the field's
/// unit, int64 for counts and flags, variable-length strings for words (the `/runs` group of a study).
/// `empty_dimensionless`: a dimensionless column's `units` attribute is "" instead of "1" (the study tables
/// and the calibration history have always written it so).
template <class R>
void write_columns(hid_t loc, schema::Table<R> table, std::span<const R> rows, bool empty_dimensionless = false) {
  for (const auto& f : table) {
    if (f.has(schema::kNoH5)) continue;
    const std::string name = f.h5_attr();
    const std::string_view unit = empty_dimensionless && f.unit == "1" ? std::string_view() : f.unit;
    if (f.type == schema::Type::Text) {
      std::vector<std::string> col;
      for (const auto& r : rows) col.push_back(std::get<std::string>(f.get(r)));
      h5::write_strings(loc, name, col);
    } else if (f.type == schema::Type::Real) {
      std::vector<double> col;
      for (const auto& r : rows) col.push_back(schema::as_double(f.get(r)));
      h5::write_vector(loc, name, std::span<const double>(col), unit);
    } else {
      std::vector<std::int64_t> col;
      for (const auto& r : rows) {
        const schema::Value v = f.get(r);
        if (const auto* u = std::get_if<std::uint64_t>(&v)) col.push_back(static_cast<std::int64_t>(*u));
        else if (const auto* i = std::get_if<std::int64_t>(&v)) col.push_back(*i);
        else col.push_back(std::get<bool>(v) ? 1 : 0);
      }
      h5::write_vector(loc, name, std::span<const std::int64_t>(col), unit);
    }
  }
}

/// The attribute `name` as a value of type `t` (counts and flags from int64, words from strings);
/// InputError naming `where` and the attribute when it is missing or of another kind.
[[nodiscard]] schema::Value read_value_attr(hid_t loc, const std::string& name, schema::Type t, std::string_view where);

/// Reads every field of `table` written by write_attrs() back into `r` (fields without a setter and
/// kNoH5 fields are skipped; a missing kMayBeAbsent attribute keeps the default).
template <class R>
void read_attrs(hid_t loc, schema::Table<R> table, R& r, std::string_view where) {
  for (const auto& f : table) {
    if (f.has(schema::kNoH5) || !f.set) continue;
    const std::string name = f.h5_attr();
    if (f.has(schema::kMayBeAbsent) && !h5::has_attr(loc, name)) continue;
    if (!f.set(r, read_value_attr(loc, name, f.type, where)))
      throw InputError(std::string(where) + ": attribute '" + name + "' does not fit " + std::string(schema::to_string(f.type)));
  }
}

/// Reads the datasets written by write_columns() into `rows` (resized to `count`); InputError naming
/// `where` when a dataset is missing or its length is not `count`.
template <class R>
void read_columns(hid_t loc, schema::Table<R> table, std::vector<R>& rows, std::size_t count, std::string_view where) {
  for (const auto& f : table) {
    if (f.has(schema::kNoH5) || !f.set) continue;
    const std::string name = f.h5_attr();
    auto length_check = [&](std::size_t n) {  // before any allocation: `count` comes from the file
      if (n != count)
        throw InputError(std::string(where) + ": dataset '" + name + "' has " + std::to_string(n) + " rows, expected " +
                         std::to_string(count));
      rows.resize(count);
    };
    bool fits = true;
    if (f.type == schema::Type::Text) {
      const auto col = h5::read_strings(loc, name);
      length_check(col.size());
      for (std::size_t i = 0; i < count; ++i) fits = fits && f.set(rows[i], col[i]);
    } else if (f.type == schema::Type::Real) {
      const auto col = h5::read_vector(loc, name);
      length_check(col.size());
      for (std::size_t i = 0; i < count; ++i) fits = fits && f.set(rows[i], col[i]);
    } else {
      const auto col = h5::read_vector_int(loc, name);
      length_check(col.size());
      for (std::size_t i = 0; i < count; ++i)
        fits = fits && f.set(rows[i], f.type == schema::Type::Boolean ? schema::Value(col[i] != 0) : schema::Value(col[i]));
    }
    if (!fits) throw InputError(std::string(where) + ": dataset '" + name + "' holds a value out of its type");
  }
}

/// Root attributes every HDF5 file of demcal carries: `schema`, `demcal_version`, `git_revision`,
/// `created_utc` (ISO 8601, UTC) and `command_line`.
void write_root_attrs(hid_t file, const std::string& schema, const std::string& command_line);
/// "2026-12-17T08:01:02Z".
[[nodiscard]] std::string utc_now();

}  // namespace dem::io
