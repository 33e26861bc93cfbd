// SPDX-License-Identifier: MIT
#include "dem/io/schema_h5.hpp"

#include <chrono>
#include <ctime>

namespace dem::io {

void write_value_attr(hid_t loc, const std::string& name, const schema::Value& v) {
  if (const auto* d = std::get_if<double>(&v)) h5::write_attr(loc, name, *d);
  else if (const auto* i = std::get_if<std::int64_t>(&v)) h5::write_attr(loc, name, *i);
  else if (const auto* u = std::get_if<std::uint64_t>(&v)) h5::write_attr(loc, name, static_cast<std::int64_t>(*u));
  else if (const auto* b = std::get_if<bool>(&v)) h5::write_attr(loc, name, static_cast<std::int64_t>(*b));
  else if (const auto* s = std::get_if<std::string>(&v)) h5::write_attr(loc, name, *s);
  // nothing: an unset optional is not written
}

schema::Value read_value_attr(hid_t loc, const std::string& name, schema::Type t, std::string_view where) {
  if (!h5::has_attr(loc, name)) throw InputError(std::string(where) + ": missing attribute '" + name + "'");
  switch (t) {
    case schema::Type::Real: return h5::read_attr_double(loc, name);
    case schema::Type::Integer:
    case schema::Type::Unsigned: return h5::read_attr_int(loc, name);
    case schema::Type::Boolean: return h5::read_attr_int(loc, name) != 0;
    case schema::Type::Text: return h5::read_attr_string(loc, name);
  }
  return {};
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_root_attrs(hid_t f, const std::string& schema, const std::string& command_line) {
  h5::write_attr(f, "schema", schema);
  h5::write_attr(f, "demcal_version", DEMCAL_VERSION);
  h5::write_attr(f, "git_revision", DEMCAL_GIT_REV);
  h5::write_attr(f, "created_utc", utc_now());
  h5::write_attr(f, "command_line", command_line);
}

}  // namespace dem::io
