// SPDX-License-Identifier: MIT
#pragma once
/// Error channels (STYLE.md §7): InputError for bad input (CLI exit 2), RunError for a numerical
/// failure that stops a run (CLI exit 3), ResourceError for an exhausted or failing resource (disk
/// full, no memory, a thread that cannot start; CLI exit 1). Bugs are caught with DEM_ASSERT.
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dem {

/// Bad input: malformed file, unknown name, out-of-range value. The message names file, line, field.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Numerical failure of a simulation (NaN, runaway kinetic energy); the message names the likely cause.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The machine, not the input: a write that fails (disk full, quota), memory or threads exhausted.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "file:line: field 'name'" prefix for InputError messages. line 0 means "whole file".
[[nodiscard]] std::string location(const std::filesystem::path& file, std::size_t line,
                                   std::string_view field = {});

[[noreturn]] void assert_fail(const char* expr, const char* msg, const char* file, int line);

}  // namespace dem

#define DEM_ASSERT(cond, msg) \
  do {                        \
    if (!(cond)) ::dem::assert_fail(#cond, msg, __FILE__, __LINE__); \
  } while (0)
