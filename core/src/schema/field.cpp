// SPDX-License-Identifier: MIT
#include "dem/schema/field.hpp"

#include <sstream>

#include "dem/text.hpp"

namespace dem::schema {
namespace {

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

std::string_view to_string(Type t) {
  switch (t) {
    case Type::Real: return "real";
    case Type::Integer: return "integer";
    case Type::Unsigned: return "integer >= 0";
    case Type::Boolean: return "boolean";
    case Type::Text: return "string";
  }
  return "?";
}

std::string Range::text(double scale) const {
  return std::string(lo_open || std::isinf(lo) ? "(" : "[") + number(lo / scale) + ", " + number(hi / scale) +
         (hi_open || std::isinf(hi) ? ")" : "]");
}

double as_double(const Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  if (const auto* u = std::get_if<std::uint64_t>(&v)) return static_cast<double>(*u);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? 1.0 : 0.0;
  return std::nan("");
}

std::string to_text(const Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return number(*d);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* u = std::get_if<std::uint64_t>(&v)) return std::to_string(*u);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* s = std::get_if<std::string>(&v)) return "\"" + *s + "\"";
  return "null";
}

std::string table_text(const Value& v, int digits) {
  if (const auto* d = std::get_if<double>(&v)) {
    if (!std::isfinite(*d)) return "\u2013";
    return digits >= 0 ? text::fixed(*d, digits) : text::sig(*d, 6);
  }
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "yes" : "no";
  if (const auto* s = std::get_if<std::string>(&v)) return s->empty() ? "-" : *s;
  return to_text(v);
}

}  // namespace dem::schema
