// SPDX-License-Identifier: MIT
#include "dem/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace dem {

std::string location(const std::filesystem::path& file, std::size_t line, std::string_view field) {
  std::string s = file.string();
  if (line > 0) s.append(":").append(std::to_string(line));
  if (!field.empty()) s.append(": field '").append(field).append("'");
  return s;
}

void assert_fail(const char* expr, const char* msg, const char* file, int line) {
  std::fprintf(stderr, "internal error: %s:%d: assertion '%s' failed: %s\n", file, line, expr, msg);
  std::abort();
}

}  // namespace dem
