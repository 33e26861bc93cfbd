// SPDX-License-Identifier: MIT
#include "dem/resources.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "dem/error.hpp"

namespace dem::resources {
namespace {

// Peak resident memory of `demcal simulate` (genesis + uniaxial test: particles, neighbour list, ~6
// bonds each, the load curve). Measured: 21 MB at 2,000 particles, of which ~15 MB is the process
// itself; 6 kB per particle is a deliberately high bound (about twice what that run implies), so a
// refusal is never for a run that would have fitted. docs/bad_inputs.md.
constexpr double kBytesPerParticle = 6.0e3;
constexpr double kFixedBytes = 64.0e6;
// CPU time of one thread: steps grow as N^(1/3) (dt ~ particle size), work per step as N; 12 s of
// CPU measured for the 2,000-particle Gravel A cube (4e-4 x 2000^(4/3) = 10 s).
constexpr double kSecondsPerParticle43 = 4.0e-4;

std::uint64_t read_u64(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string s;
  if (!(in >> s) || s == "max") return 0;
  try {
    return std::stoull(s);
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace

std::uint64_t available_memory_bytes() {
  std::uint64_t best = std::numeric_limits<std::uint64_t>::max();
  {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kb = 0;
    std::string unit;
    while (in >> key >> kb) {
      std::getline(in, unit);
      if (key == "MemAvailable:") best = std::min(best, kb * 1024);
    }
  }
  if (const auto limit = read_u64("/sys/fs/cgroup/memory.max"); limit > 0) {
    const auto used = read_u64("/sys/fs/cgroup/memory.current");
    best = std::min(best, limit > used ? limit - used : 0);
  }
  rlimit rl{};
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) best = std::min<std::uint64_t>(best, rl.rlim_cur);
  return best == std::numeric_limits<std::uint64_t>::max() ? 0 : best;
}

RunEstimate estimate_run(double particles, int concurrent) {
  RunEstimate e;
  e.particles = particles;
  e.concurrent = std::max(1, concurrent);
  e.bytes = kFixedBytes + kBytesPerParticle * e.particles * e.concurrent;
  e.seconds = kSecondsPerParticle43 * std::pow(std::max(e.particles, 1.0), 4.0 / 3.0);
  return e;
}

std::string bytes_text(double bytes) {
  char buf[64];
  if (bytes >= 1024.0 * 1024.0 * 1024.0) std::snprintf(buf, sizeof(buf), "%.1f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  else std::snprintf(buf, sizeof(buf), "%.0f MiB", bytes / (1024.0 * 1024.0));
  return buf;
}

void require_fits(const RunEstimate& e, bool force, std::string_view what) {
  const double avail = static_cast<double>(available_memory_bytes());
  if (force || avail <= 0.0 || e.bytes <= avail) return;
  std::ostringstream s;
  s.precision(3);
  s << what << ": " << e.particles << " particles per run";
  if (e.concurrent > 1) s << " x " << e.concurrent << " runs at once";
  s << " need about " << bytes_text(e.bytes) << " of memory, but " << bytes_text(avail)
    << " is available (and about " << std::lround(e.seconds / 3600.0) << " h per run); use fewer particles"
    << (e.concurrent > 1 ? " or fewer --threads" : "") << ", or --force to try anyway";
  throw InputError(s.str());
}

void require_file_fits(const std::filesystem::path& path, std::string_view what) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return;
  const double need = 8.0 * static_cast<double>(size);
  const double avail = static_cast<double>(available_memory_bytes());
  if (avail <= 0.0 || need <= avail) return;
  throw InputError(location(path, 0) + ": " + std::string(what) + " of " + bytes_text(static_cast<double>(size)) +
                   " would need about " + bytes_text(need) + " of memory once read; " + bytes_text(avail) + " is available");
}

}  // namespace dem::resources
