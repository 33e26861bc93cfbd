// SPDX-License-Identifier: MIT
#pragma once
/// A numeric field's value from a number in its display unit, checked as every edge that takes one
/// checks it (the TOML reader, `schema::set_material_value`): a whole number for counts, the field's
/// range in SI. Each caller words the refusal in its own message.
#include <cstdint>

#include "dem/schema/field.hpp"
#include "dem/validate.hpp"

namespace dem::schema {

struct FromDisplay {
  enum class Problem { None, NotWhole, OutOfRange } problem = Problem::None;
  Value value;  ///< the SI value of the field's type when problem is None
};

template <class R>
FromDisplay from_display(const Field<R>& f, double display_value) {
  const bool whole = f.type != Type::Real || f.has(kWhole);
  if (whole && !validate::is_whole(display_value)) return {FromDisplay::Problem::NotWhole, {}};
  const double si = display_value * f.scale;
  if (!f.range.contains(si)) return {FromDisplay::Problem::OutOfRange, {}};
  if (f.type == Type::Integer) return {FromDisplay::Problem::None, Value(static_cast<std::int64_t>(si))};
  if (f.type == Type::Unsigned) return {FromDisplay::Problem::None, Value(static_cast<std::uint64_t>(si))};
  return {FromDisplay::Problem::None, Value(si)};
}

}  // namespace dem::schema
