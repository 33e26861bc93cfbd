// SPDX-License-Identifier: MIT
#pragma once
/// Range checks at the edge (CLI flags, TOML keys, CSV cells), in physical units, shared by every
/// reader so that each value is refused the same way: an InputError naming where it came from (a
/// flag, or file:line: field) and the accepted range. Docs: docs/bad_inputs.md.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace dem::validate {

/// A closed physical range [lo, hi] with its unit as written at the edge ("kg/m^3", "MPa", "mm").
struct Range {
  double lo, hi;
  std::string_view unit;
};

/// Densities of real concretes and aggregates are 300 .. 5,000 kg/m^3; anything outside
/// [1, 30000] kg/m^3 is a typo or a unit slip (g/cm^3 given as kg/m^3 is caught too, at the low end).
inline constexpr Range kDensityKgM3{1.0, 30000.0, "kg/m^3"};
/// Strengths (compressive, bond, cohesion): 1 kPa .. 100 GPa, expressed in MPa.
inline constexpr Range kStrengthMpa{1e-3, 1e5, "MPa"};
/// Specimen dimensions: 0.01 mm .. 10 m (a particle-size specimen up to a wall panel).
inline constexpr Range kLengthMm{1e-2, 1e4, "mm"};
/// Particle counts of one packing (2 .. 1e8; the memory guard may refuse far fewer).
inline constexpr Range kParticles{2.0, 1e8, "particles"};

/// `v` when finite and in `r`, else InputError "<where>: value V outside [lo, hi] unit".
double in_range(double v, const Range& r, std::string_view where);

/// Whole-number check used by TOML readers: v integral, finite and in [lo, hi].
[[nodiscard]] bool is_whole(double v);

/// Parses a seed (unsigned 64-bit, [0, 18446744073709551615]) from text; InputError naming `where`
/// for a sign, a fraction, trailing text or overflow (nothing is clamped or wrapped).
std::uint64_t parse_seed(std::string_view text, std::string_view where);
/// Empty string when `text` is a valid seed, else the reason (for CLI11 validators).
[[nodiscard]] std::string seed_problem(std::string_view text);

/// InputError unless the seeds first .. first + count - 1 fit in 64 bits (no wrap to 0) and first >= 1.
void seed_span(std::uint64_t first, std::uint64_t count, std::string_view where);

/// Upper bound of a thread/worker count flag: 16 x hardware threads, at least 64.
[[nodiscard]] int max_threads();
/// InputError unless 0 <= v <= max_threads() (0 = all cores).
int thread_count(long long v, std::string_view flag);

/// InputError if `text` contains a NUL or another control character (names, paths in files).
void printable(std::string_view text, std::string_view where);

/// InputError unless `path` names an existing regular file (a directory or a device is refused
/// with that said; `what` is e.g. "configuration file").
void regular_file(const std::filesystem::path& path, std::string_view what);

/// Makes sure `dir` is a folder output can go to: creates it (and its parents) if missing;
/// InputError naming `flag` when it is an existing file or cannot be created.
void output_folder(const std::filesystem::path& dir, std::string_view flag);

}  // namespace dem::validate
