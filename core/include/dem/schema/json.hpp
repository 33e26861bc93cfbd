// SPDX-License-Identifier: MIT
#pragma once
/// JSON in and out of a record by its field table (dem/schema/field.hpp), SI keys: a field of group
/// "bond" is `j["bond"][key]`. Header-only over nlohmann::json (link nlohmann_json to use it).
#include <string>

#include <nlohmann/json.hpp>

#include "dem/error.hpp"
#include "dem/schema/field.hpp"

namespace dem::schema {

inline nlohmann::json value_json(const Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  if (const auto* u = std::get_if<std::uint64_t>(&v)) return *u;
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  return nullptr;
}

inline Value json_value(const nlohmann::json& j) {
  if (j.is_boolean()) return j.get<bool>();
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer()) return j.get<std::int64_t>();
  if (j.is_number_float()) return j.get<double>();
  if (j.is_string()) return j.get<std::string>();
  return std::monostate{};
}

/// Adds every field of `table` (except kNoJson) to `j`.
template <class R>
void to_json(Table<R> table, const R& r, nlohmann::json& j) {
  for (const auto& f : table) {
    if (f.has(kNoJson)) continue;
    nlohmann::json& obj = f.group.empty() ? j : j[std::string(f.group)];
    obj[std::string(f.key)] = value_json(f.get(r));
  }
}

/// Adds every field of `table` (except kNoJson) to `j` by its display key, in its display unit (the
/// CLI's `--json`: "pb_strength_mpa"); a real that is not finite is null.
template <class R>
void to_display_json(Table<R> table, const R& r, nlohmann::json& j) {
  for (const auto& f : table) {
    if (f.has(kNoJson)) continue;
    const Value v = display_value(f, r);
    const auto* d = std::get_if<double>(&v);
    nlohmann::json& obj = f.group.empty() ? j : j[std::string(f.group)];
    obj[std::string(f.shown_key())] = d && !std::isfinite(*d) ? nlohmann::json(nullptr) : value_json(v);
  }
}

template <class R>
nlohmann::json display_json(Table<R> table, const R& r) {
  nlohmann::json j = nlohmann::json::object();
  to_display_json(table, r, j);
  return j;
}

template <class R>
nlohmann::json to_json(Table<R> table, const R& r) {
  nlohmann::json j = nlohmann::json::object();
  to_json(table, r, j);
  return j;
}

/// Reads every field of `table` from `j` into `r`. A missing key is an InputError naming `where`
/// and the field, unless the field is kMayBeAbsent (then `r` keeps its value); so is a value of the
/// wrong kind. Ranges are not checked here (validate() and the TOML reader do).
template <class R>
void from_json(Table<R> table, const nlohmann::json& j, R& r, std::string_view where) {
  for (const auto& f : table) {
    if (f.has(kNoJson) || !f.set) continue;
    const nlohmann::json* obj = &j;
    if (!f.group.empty()) {
      const auto g = j.find(std::string(f.group));
      obj = g == j.end() ? nullptr : &*g;
    }
    const auto it = obj && obj->is_object() ? obj->find(std::string(f.key)) : j.end();
    if (!obj || !obj->is_object() || it == obj->end()) {
      if (f.has(kMayBeAbsent)) continue;
      throw InputError(std::string(where) + ": missing key '" + f.qualified() + "'");
    }
    const Value v = json_value(*it);
    if ((std::holds_alternative<std::monostate>(v) && !f.has(kOptional)) || !f.set(r, v)) {
      std::string expected(to_string(f.type));
      if (!f.choices.empty()) expected = "one of " + std::string(f.choices);
      throw InputError(std::string(where) + ": '" + f.qualified() + "' = " + it->dump() + ": expected " + expected);
    }
  }
}

}  // namespace dem::schema
