// SPDX-License-Identifier: MIT
#include "dem/validate.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>

#include "dem/error.hpp"

namespace dem::validate {

double in_range(double v, const Range& r, std::string_view where) {
  if (std::isfinite(v) && v >= r.lo && v <= r.hi) return v;
  std::ostringstream s;
  s << where << ": value " << v << " outside [" << r.lo << ", " << r.hi << "] " << r.unit;
  throw InputError(s.str());
}

bool is_whole(double v) { return std::isfinite(v) && std::floor(v) == v; }

std::string seed_problem(std::string_view text) {
  if (text.empty()) return "empty seed";
  if (text.front() == '-') return "'" + std::string(text) + "' is negative; a seed is a whole number in [0, 18446744073709551615]";
  if (text.front() == '+') text.remove_prefix(1);
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc::result_out_of_range)
    return "'" + std::string(text) + "' exceeds 18446744073709551615 (a seed is an unsigned 64-bit number)";
  if (ec != std::errc() || ptr != text.data() + text.size())
    return "'" + std::string(text) + "' is not a whole number in [0, 18446744073709551615]";
  return {};
}

std::uint64_t parse_seed(std::string_view text, std::string_view where) {
  if (const auto why = seed_problem(text); !why.empty()) throw InputError(std::string(where) + ": " + why);
  if (text.front() == '+') text.remove_prefix(1);
  std::uint64_t v = 0;
  std::from_chars(text.data(), text.data() + text.size(), v);
  return v;
}

void seed_span(std::uint64_t first, std::uint64_t count, std::string_view where) {
  if (first < 1) throw InputError(std::string(where) + ": must be >= 1");
  if (count > 0 && first > std::numeric_limits<std::uint64_t>::max() - (count - 1))
    throw InputError(std::string(where) + ": " + std::to_string(first) + " + " + std::to_string(count) +
                     " seeds would pass 18446744073709551615 (the seeds would wrap to 0); at most " +
                     std::to_string(std::numeric_limits<std::uint64_t>::max() - (count - 1)));
}

int max_threads() {
  const int hw = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(64, 16 * hw);
}

int thread_count(long long v, std::string_view flag) {
  if (v < 0 || v > max_threads())
    throw InputError(std::string(flag) + ": " + std::to_string(v) + " outside [0, " + std::to_string(max_threads()) +
                     "] (0 = all " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads)");
  return static_cast<int>(v);
}

void printable(std::string_view text, std::string_view where) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\t') {
      std::ostringstream s;
      s << where << ": control character 0x" << std::hex << static_cast<int>(c) << std::dec << " at position " << i + 1
        << (c == 0 ? " (a NUL byte)" : "") << " is not allowed";
      throw InputError(s.str());
    }
  }
}

void regular_file(const std::filesystem::path& path, std::string_view what) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st))
    throw InputError(location(path, 0) + ": cannot open " + std::string(what) + " (no such file)");
  if (std::filesystem::is_directory(st))
    throw InputError(location(path, 0) + ": is a directory, expected a " + std::string(what));
  if (!std::filesystem::is_regular_file(st))
    throw InputError(location(path, 0) + ": is not a regular file, expected a " + std::string(what));
}

void output_folder(const std::filesystem::path& dir, std::string_view flag) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw InputError(std::string(flag) + ": '" + dir.string() + "' is a file, expected a folder");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(std::string(flag) + ": cannot create folder '" + dir.string() + "': " + ec.message());
}

}  // namespace dem::validate
