// SPDX-License-Identifier: MIT
#pragma once
/// The lab tests as types: one traits struct per test (lab/<test>_traits.hpp, what a traits struct
/// holds: lab/test_traits.hpp) and the list of them, in the order of kLabTests (lab/registry.hpp).
/// The front ends are written once over this list: `visit(test, f)` calls `f.template
/// operator()<Traits>()` for the test's traits, `for_each_test(f)` for every test; the helpers below
/// read a result, its report rows and its curve through the test's field tables.
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dem/error.hpp"
#include "dem/lab/bending_traits.hpp"
#include "dem/lab/brazilian_traits.hpp"
#include "dem/lab/direct_tension_traits.hpp"
#include "dem/lab/test_traits.hpp"
#include "dem/lab/uniaxial_traits.hpp"

namespace dem::lab {

template <class... T>
struct TypeList {};

/// Every lab test's traits: a new test adds its traits here (and its kLabTests line).
using LabTestTypes = TypeList<UniaxialTraits, BendingTraits, BrazilianTraits, DirectTensionTraits>;

namespace detail {
template <class F, class First, class... Rest>
decltype(auto) visit_in(LabTest t, F& f, TypeList<First, Rest...>) {
  if constexpr (sizeof...(Rest) == 0) {
    DEM_ASSERT(First::test == t, "lab test missing from LabTestTypes");
    return f.template operator()<First>();
  } else {
    if (First::test == t) return f.template operator()<First>();
    return visit_in(t, f, TypeList<Rest...>{});
  }
}
template <class F, class... T>
void for_each_in(F& f, TypeList<T...>) {
  (f.template operator()<T>(), ...);
}
}  // namespace detail

/// Calls `f.template operator()<T>()` with the traits T of `test`; returns what it returns.
template <class F>
decltype(auto) visit(LabTest test, F&& f) {
  return detail::visit_in(test, f, LabTestTypes{});
}

/// Calls `f.template operator()<T>()` for every test's traits, in the registry's order.
template <class F>
void for_each_test(F&& f) {
  detail::for_each_in(f, LabTestTypes{});
}

/// The SI value of the field `key` of `r` (NaN when the table has no such numeric field).
template <class R>
double field_value(schema::Table<R> table, std::string_view key, const R& r) {
  const auto* f = schema::find(table, key);
  return f && f->numeric() ? schema::as_double(f->get(r)) : std::numeric_limits<double>::quiet_NaN();
}

/// The test's strength [Pa] (its traits' `strength` field).
template <class T>
double strength_pa(const typename T::Result& r) {
  return field_value(T::result_fields(), T::strength, r);
}

/// Appends the rows of `table` (display keys, units and values) that are not in `rows` yet;
/// fields with any of `skip` flags are left out.
template <class R>
void append_rows(std::vector<ReportRow>& rows, schema::Table<R> table, const R& r, unsigned skip = 0) {
  for (const auto& f : table) {
    if ((f.flags & skip) != 0) continue;
    const std::string key(f.shown_key());
    bool seen = false;
    for (const auto& row : rows) seen = seen || row.key == key;
    if (seen) continue;
    rows.push_back({key, std::string(f.shown_unit()), std::string(f.doc), schema::display_value(f, r)});
  }
}

/// What a run of test T reports: what the run used (its /parameters result fields), its results,
/// its loading options (those in HDF5 /parameters; not the run control) and the test's extra rows.
template <class T>
std::vector<ReportRow> report_rows(const typename T::Options& o, const typename T::Result& r) {
  std::vector<ReportRow> rows;
  append_rows(rows, T::parameter_fields(), r);
  append_rows(rows, T::result_fields(), r);
  append_rows(rows, T::option_fields(), o, schema::kNoH5);
  if constexpr (requires { T::extra_rows(r); })
    for (auto& row : T::extra_rows(r)) rows.push_back(std::move(row));
  return rows;
}

/// The column `key` of the test's curve in SI (empty when its curve table has no such field).
template <class T>
std::vector<double> curve_column(const typename T::Result& r, std::string_view key) {
  std::vector<double> col;
  const auto* f = schema::find(T::curve_fields(), key);
  if (!f) return col;
  col.reserve(r.curve.size());
  for (const auto& p : r.curve) col.push_back(schema::as_double(f->get(p)));
  return col;
}

/// The test's curve as plotted (T::axes): x and y in the axes' display units.
template <class T>
std::pair<std::vector<double>, std::vector<double>> plot_curve(const typename T::Result& r) {
  auto x = curve_column<T>(r, T::axes.x), y = curve_column<T>(r, T::axes.y);
  for (double& v : x) v = schema::to_display(v, T::axes.x_scale);
  for (double& v : y) v = schema::to_display(v, T::axes.y_scale);
  return {std::move(x), std::move(y)};
}

/// "uniaxial", "bending3": the `simulate --test` value of a test's variant.
[[nodiscard]] inline std::string_view variant_name(LabTest t, std::size_t variant) {
  const auto& v = info(t).variants;
  return variant < v.size() && !v[variant].name.empty() ? v[variant].name : info(t).name;
}

}  // namespace dem::lab
