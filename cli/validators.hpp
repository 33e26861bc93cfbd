// SPDX-License-Identifier: MIT
#pragma once
/// CLI11 checks over dem/validate.hpp, so every command refuses a bad seed or thread count the same
/// way (exit 2, the flag and the accepted range named) before the value is converted.
#include <CLI/CLI.hpp>

#include <charconv>
#include <string>

#include "dem/validate.hpp"

namespace demcal::cli {

/// A seed: a whole number in [0, 2^64 - 1]; "-1", "1.5" and "99999999999999999999" are refused.
inline CLI::Validator seed_check() {
  return CLI::Validator([](std::string& s) { return dem::validate::seed_problem(s); }, "UINT64", "seed");
}

/// A thread/worker count in [0, dem::validate::max_threads()] (0 = all cores).
inline CLI::Validator threads_check() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        long long v = 0;
        const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        const std::string range = "[0, " + std::to_string(dem::validate::max_threads()) + "] (0 = all cores)";
        if (ec != std::errc() || ptr != s.data() + s.size()) return "'" + s + "' is not a whole number in " + range;
        if (v < 0 || v > dem::validate::max_threads()) return s + " outside " + range;
        return {};
      },
      "0..N", "threads");
}

}  // namespace demcal::cli
