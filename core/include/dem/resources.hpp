// SPDX-License-Identifier: MIT
#pragma once
/// Up-front size guards: what a run will need (particles, memory, time) against what the machine
/// has, so an absurd size is refused before any work with the figure, instead of ending in
/// std::bad_alloc minutes later. Docs: docs/bad_inputs.md "Size guards".
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "dem/genesis.hpp"

namespace dem::resources {

/// Memory this process may still use: the smallest of MemAvailable (/proc/meminfo), the cgroup
/// limit (memory.max) less its current use, and RLIMIT_AS. 0 when none can be read.
[[nodiscard]] std::uint64_t available_memory_bytes();

/// Particles genesis will make for these options (the target count, or the resolution's count scaled
/// by the specimen volume, as generate_packing does). Inline: dem::util holds this file, dem::core
/// the genesis.
// GCC 12 at -O1 with the sanitizers reports the engaged optional's payload as maybe-uninitialized
// (a known false positive of -Wmaybe-uninitialized on std::optional); the sanitizer job builds -Werror.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
[[nodiscard]] inline double expected_particles(const GenesisOptions& g) {
  if (g.target_particles) return *g.target_particles;
  return target_particles_150mm_cube(g.resolution) * g.geometry.volume_m3() / (0.15 * 0.15 * 0.15);
}
#pragma GCC diagnostic pop

struct RunEstimate {
  double particles = 0.0;   ///< per run
  int concurrent = 1;       ///< runs in memory at the same time
  double bytes = 0.0;       ///< peak resident memory of all of them
  double seconds = 0.0;     ///< genesis + one lab test, one thread, this machine class (rough)
};

/// Peak memory and time of `concurrent` DEM runs (genesis + a lab test) of this genesis. The
/// per-particle figures were measured with /usr/bin/time on coarse and normal cubes (docs/bad_inputs.md).
[[nodiscard]] RunEstimate estimate_run(double particles, int concurrent = 1);
[[nodiscard]] inline RunEstimate estimate_run(const GenesisOptions& g, int concurrent = 1) {
  return estimate_run(expected_particles(g), concurrent);
}

/// "1.2 GiB" style.
[[nodiscard]] std::string bytes_text(double bytes);

/// InputError when the estimate exceeds the available memory (unless `force`), naming the particle
/// count, the memory needed, the memory available and `--force`. `what` names the command.
void require_fits(const RunEstimate& e, bool force, std::string_view what);

/// InputError when a text file of this size would not fit in memory once parsed (about 8x its size
/// as rows of strings), unless the machine's figure cannot be read.
void require_file_fits(const std::filesystem::path& path, std::string_view what);

}  // namespace dem::resources
