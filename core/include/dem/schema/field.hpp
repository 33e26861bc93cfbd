// SPDX-License-Identifier: MIT
#pragma once
/// One description per record (issue 17): a table of fields, each with its name, the member it
/// reads and writes, SI unit, display unit and scale, valid range and a one-line doc. The drivers
/// read the tables: JSON in and out (dem/schema/json.hpp), the TOML configuration (core/src/config.cpp),
/// HDF5 attributes (dem/io/schema_h5.hpp), validate() (check_all below) and the generated pages
/// docs/configuration.md and docs/hdf5_schema.md (dem/schema/docs.hpp, `demcal schema-docs`).
/// Every table lives in dem/schema/records.hpp.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace dem::schema {

/// What a field holds. Boolean is written to HDF5 as an int64 0/1 (as every record did before).
enum class Type { Real, Integer, Unsigned, Boolean, Text };
[[nodiscard]] std::string_view to_string(Type t);

/// Valid values of a numeric field, in SI. Unbounded ends are +-infinity.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  /// Finite and inside.
  [[nodiscard]] bool contains(double v) const {
    return std::isfinite(v) && v >= lo && v <= hi && !(lo_open && v == lo) && !(hi_open && v == hi);
  }
  [[nodiscard]] bool bounded() const { return std::isfinite(lo) || std::isfinite(hi); }
  /// "[0, 90)" with both ends divided by `scale` (the display unit: SI / scale).
  [[nodiscard]] std::string text(double scale = 1.0) const;
};
inline constexpr double kInf = std::numeric_limits<double>::infinity();
[[nodiscard]] constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
[[nodiscard]] constexpr Range half_open(double lo, double hi) { return {lo, hi, false, true}; }  ///< [lo, hi)
[[nodiscard]] constexpr Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }  ///< (lo, hi]
[[nodiscard]] constexpr Range any() { return {}; }

/// A field's value: nothing (an unset optional), a real, a signed or unsigned integer, a flag, a word.
using Value = std::variant<std::monostate, double, std::int64_t, std::uint64_t, bool, std::string>;

/// The value as a double (booleans 0/1); NaN for text and nothing.
[[nodiscard]] double as_double(const Value& v);
/// "1.5", "12", "true", "\"cube\"", "null" (messages and docs).
[[nodiscard]] std::string to_text(const Value& v);

enum Flag : unsigned {
  kOptional = 1u << 0,    ///< may be unset (std::optional): null in JSON, absent in HDF5
  kMayBeAbsent = 1u << 1, ///< JSON readers keep the default when the key is missing (older files)
  kNoJson = 1u << 2,      ///< not in the JSON of the record
  kNoH5 = 1u << 3,        ///< not an HDF5 attribute of the record
  kNoToml = 1u << 4,      ///< not a key of the TOML configuration
  kNoCheck = 1u << 5,     ///< range is documentation only (results: what a run measured)
  kWhole = 1u << 6,       ///< a count stored as a real (target_particles): TOML refuses 2.5
  kSpread = 1u << 7,      ///< a sample standard deviation: NaN (null, "\u2013") below two samples
};

template <class R>
struct Field {
  std::string_view group;  ///< sub-object in JSON, prefix "group_" in HDF5, "group." in messages; "" = top level
  std::string_view key;    ///< SI name: JSON key, HDF5 attribute after the prefix
  std::string_view unit;   ///< SI unit ("1" = dimensionless)
  Range range;             ///< valid values, in SI
  std::string_view doc;    ///< one line, in the model's notation
  std::string_view display_key = {};   ///< TOML key / CLI column with the display unit ("friction_angle_deg"); empty: key
  std::string_view display_unit = {};  ///< empty: unit
  double scale = 1.0;                  ///< value in display unit x scale = SI value
  std::string_view toml_section = {};  ///< TOML table; empty: group
  std::string_view h5_name = {};       ///< HDF5 attribute when it is not group_key (e.g. "bonds_broken_tension")
  std::string_view choices = {};       ///< Text: the accepted words "a|b|c"
  std::string_view label = {};         ///< text-table column header before the unit ("peak" -> "peak MPa"); empty: display key
  int digits = -1;                     ///< decimals in a text table (display unit); -1: 6 significant digits
  unsigned flags = 0;
  bool (*present)(const R&) = nullptr;  ///< HDF5: written only when this is true (nullptr: always)
  Type type = Type::Real;
  Value (*get)(const R&) = nullptr;
  bool (*set)(R&, const Value&) = nullptr;  ///< false: a value of the wrong kind or a word not among the choices

  [[nodiscard]] bool has(Flag f) const { return (flags & f) != 0; }
  /// "bond.friction_angle_rad" (messages, validate()).
  [[nodiscard]] std::string qualified() const {
    return group.empty() ? std::string(key) : std::string(group) + "." + std::string(key);
  }
  [[nodiscard]] std::string_view shown_key() const { return display_key.empty() ? key : display_key; }
  [[nodiscard]] std::string_view shown_unit() const { return display_unit.empty() ? unit : display_unit; }
  /// "peak MPa", "nu" (text tables: the label, or the display key, and the display unit unless dimensionless).
  [[nodiscard]] std::string column_header() const {
    const std::string_view u = shown_unit();
    return std::string(label.empty() ? shown_key() : label) + (u.empty() || u == "1" ? "" : " " + std::string(u));
  }
  [[nodiscard]] std::string_view section() const { return toml_section.empty() ? group : toml_section; }
  /// "bond_friction_angle_rad" (or h5_name).
  [[nodiscard]] std::string h5_attr() const {
    if (!h5_name.empty()) return std::string(h5_name);
    return group.empty() ? std::string(key) : std::string(group) + "_" + std::string(key);
  }
  [[nodiscard]] bool numeric() const { return type != Type::Text; }
};

template <class R>
using Table = std::span<const Field<R>>;

/// A value in its display unit: si / scale, or si x (1 / scale) for a scale below 1 (so that mm is
/// m x 1000 exactly, as the hand-written reports computed it).
[[nodiscard]] inline double to_display(double si, double scale) {
  if (scale == 1.0) return si;
  return scale < 1.0 ? si * (1.0 / scale) : si / scale;
}

/// The field's value in its display unit (reals scaled; counts, flags and words as they are).
template <class R>
Value display_value(const Field<R>& f, const R& r) {
  Value v = f.get(r);
  if (const auto* d = std::get_if<double>(&v)) return to_display(*d, f.scale);
  return v;
}

/// A display value as text-table text: reals with `digits` decimals (-1: 6 significant digits) and
/// "\u2013" when not finite (an undefined spread, no usable run); counts as they are; flags yes/no;
/// an empty word "-".
[[nodiscard]] std::string table_text(const Value& v, int digits);

/// The field's cell in a text table (display unit, the field's digits).
template <class R>
std::string table_cell(const Field<R>& f, const R& r) {
  return table_text(display_value(f, r), f.digits);
}

// ---- value conversion of the members (used by DEM_SCHEMA_MEMBER) ----

template <class T>
constexpr Type type_of() {
  if constexpr (std::is_same_v<T, bool>) return Type::Boolean;
  else if constexpr (std::is_floating_point_v<T>) return Type::Real;
  else if constexpr (std::is_same_v<T, std::optional<double>>) return Type::Real;
  else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) return Type::Integer;
  else if constexpr (std::is_integral_v<T>) return Type::Unsigned;
  else return Type::Text;
}

template <class T>
Value to_value(const T& x) {
  if constexpr (std::is_same_v<T, bool>) return x;
  else if constexpr (std::is_floating_point_v<T>) return static_cast<double>(x);
  else if constexpr (std::is_same_v<T, std::optional<double>>) return x ? Value(*x) : Value();
  else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) return static_cast<std::int64_t>(x);
  else if constexpr (std::is_integral_v<T>) return static_cast<std::uint64_t>(x);
  else if constexpr (std::is_enum_v<T>) return std::string(to_string(x));  // the enum's own to_string (ADL)
  else return std::string(x);
}

/// Stores `v` into `x`; false when it does not fit (text for a number, 2.5 for a count, -1 for an unsigned).
template <class T>
bool from_value(const Value& v, T& x) {
  if constexpr (std::is_same_v<T, std::optional<double>>) {
    if (std::holds_alternative<std::monostate>(v)) {
      x.reset();
      return true;
    }
    double d = 0.0;
    if (!from_value(v, d)) return false;
    x = d;
    return true;
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (const auto* s = std::get_if<std::string>(&v)) {
      x = *s;
      return true;
    }
    return false;
  } else if constexpr (std::is_same_v<T, bool>) {
    if (const auto* b = std::get_if<bool>(&v)) {
      x = *b;
      return true;
    }
    return false;
  } else if constexpr (std::is_floating_point_v<T>) {
    if (const auto* d = std::get_if<double>(&v)) x = static_cast<T>(*d);
    else if (const auto* i = std::get_if<std::int64_t>(&v)) x = static_cast<T>(*i);
    else if (const auto* u = std::get_if<std::uint64_t>(&v)) x = static_cast<T>(*u);
    else return false;
    return true;
  } else {
    static_assert(std::is_integral_v<T>);
    if (const auto* i = std::get_if<std::int64_t>(&v)) {
      if (*i < 0 && std::is_unsigned_v<T>) return false;
      x = static_cast<T>(*i);
      return true;
    }
    if (const auto* u = std::get_if<std::uint64_t>(&v)) {
      if (std::is_signed_v<T> && *u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return false;
      x = static_cast<T>(*u);
      return true;
    }
    if (const auto* d = std::get_if<double>(&v)) {  // 1e4 is a count, 2.5 is not
      if (!std::isfinite(*d) || std::floor(*d) != *d) return false;
      if (std::is_unsigned_v<T> && *d < 0.0) return false;
      if (std::fabs(*d) > 9.007199254740992e15) return false;  // beyond 2^53 a double is no exact count
      x = static_cast<T>(*d);
      return true;
    }
    return false;
  }
}

/// Empty when the value is valid for the field, else "bond.friction_angle_rad = 1.65806 outside [0, 1.5708)".
template <class R>
std::string check(const Field<R>& f, const Value& v) {
  if (f.type == Type::Text || f.has(kNoCheck)) return {};
  if (std::holds_alternative<std::monostate>(v)) return {};  // an unset optional
  const double d = as_double(v);
  if (f.range.contains(d)) return {};
  return f.qualified() + " = " + to_text(v) + " outside " + f.range.text() + (f.unit == "1" ? "" : " " + std::string(f.unit));
}

/// Every problem of `r` by the ranges of `table` (validate() of the records).
template <class R>
void check_all(Table<R> table, const R& r, std::vector<std::string>& problems) {
  for (const auto& f : table)
    if (std::string why = check(f, f.get(r)); !why.empty()) problems.push_back(std::move(why));
}

template <class R>
const Field<R>* find(Table<R> table, std::string_view key) {
  for (const auto& f : table)
    if (f.key == key) return &f;
  return nullptr;
}

}  // namespace dem::schema

/// The accessors of a plain member (nested paths allowed): `DEM_SCHEMA_MEMBER(MaterialParams, bond.cohesion_pa)`.
/// Last in a field's designated initializer (type, get and set are the last members of Field).
#define DEM_SCHEMA_MEMBER(R, path)                                                                       \
  .type = ::dem::schema::type_of<std::remove_cvref_t<decltype(std::declval<R&>().path)>>(),            \
  .get = [](const R& r) { return ::dem::schema::to_value(r.path); },                                   \
  .set = [](R& r, const ::dem::schema::Value& v) { return ::dem::schema::from_value(v, r.path); }

/// A read-only field (records of references, such as GenesisRecord): no set.
#define DEM_SCHEMA_READ(R, path)                                                                         \
  .type = ::dem::schema::type_of<std::remove_cvref_t<decltype(std::declval<const R&>().path)>>(),      \
  .get = [](const R& r) { return ::dem::schema::to_value(r.path); }, .set = nullptr

/// The accessors of an enum member with `to_string(E)` and `parse(std::string_view) -> std::optional<E>`.
#define DEM_SCHEMA_ENUM(R, path, to_string_fn, parse_fn)                                                  \
  .type = ::dem::schema::Type::Text,                                                                     \
  .get = [](const R& r) { return ::dem::schema::Value(std::string(to_string_fn(r.path))); },             \
  .set = [](R& r, const ::dem::schema::Value& v) {                                                       \
    const auto* s = std::get_if<std::string>(&v);                                                        \
    if (!s) return false;                                                                                \
    const auto e = parse_fn(*s);                                                                         \
    if (!e) return false;                                                                                \
    r.path = *e;                                                                                         \
    return true;                                                                                         \
  }
