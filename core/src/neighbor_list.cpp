// SPDX-License-Identifier: MIT
#include "dem/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "dem/error.hpp"

namespace dem {
namespace {

// Largest grid: a few cells per particle (plus a floor for tiny systems). A wider spread (a particle
// far from the rest) coarsens the cells instead of allocating an unbounded grid; any cell edge at
// least the cutoff finds every pair, larger cells only test more candidates.
std::size_t max_cells(std::size_t n) { return std::max<std::size_t>(8 * n, std::size_t{1} << 16); }

}  // namespace

std::vector<Pair> find_pairs(const std::vector<Vec3>& x, const std::vector<double>& r, double skin, int threads) {
  const std::size_t n = x.size();
  std::vector<Pair> out;
  if (n < 2) return out;
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw RunError("neighbour grid: " + std::to_string(n) + " particles exceed the 32-bit particle index");
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi{-lo.x, -lo.y, -lo.z};
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    lo = {std::min(lo.x, x[i].x), std::min(lo.y, x[i].y), std::min(lo.z, x[i].z)};
    hi = {std::max(hi.x, x[i].x), std::max(hi.y, x[i].y), std::max(hi.z, x[i].z)};
    rmax = std::max(rmax, r[i]);
  }
  if (!std::isfinite(lo.x + lo.y + lo.z + hi.x + hi.y + hi.z) || !std::isfinite(rmax))
    throw RunError("neighbour grid: non-finite particle position or radius (the run blew up)");
  double cell = std::max(2.0 * rmax + skin, std::numeric_limits<double>::min());
  auto cells_along = [&](double a, double b) { return static_cast<std::int64_t>((b - a) / cell) + 1; };
  // Grow the cell edge (never shrink it below the cutoff) until the grid fits max_cells.
  for (;;) {
    const double total = static_cast<double>(cells_along(lo.x, hi.x)) * static_cast<double>(cells_along(lo.y, hi.y)) *
                         static_cast<double>(cells_along(lo.z, hi.z));
    if (total <= static_cast<double>(max_cells(n))) break;
    cell *= 1.05 * std::cbrt(total / static_cast<double>(max_cells(n)));
  }
  const std::int64_t nx = cells_along(lo.x, hi.x), ny = cells_along(lo.y, hi.y), nz = cells_along(lo.z, hi.z);
  auto coord = [&](double v, double l, std::int64_t nc) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((v - l) / cell), 0, nc - 1);
  };
  // Counting sort of the particles by cell (members of a cell in increasing index).
  const std::size_t ncell = static_cast<std::size_t>(nx * ny * nz);
  std::vector<std::uint32_t> cell_of(n), start(ncell + 1, 0), members(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t c = (coord(x[i].z, lo.z, nz) * ny + coord(x[i].y, lo.y, ny)) * nx + coord(x[i].x, lo.x, nx);
    cell_of[i] = static_cast<std::uint32_t>(c);
    ++start[c + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  // Positions and radii in cell order: the candidate scan below reads them in sequence.
  std::vector<Vec3> xs(n);
  std::vector<double> rs(n);
  for (std::size_t m = 0; m < n; ++m) {
    xs[m] = x[members[m]];
    rs[m] = r[members[m]];
  }
  // Each thread takes one contiguous block of i and appends, for i in order, every j > i within the
  // cutoff from the 27 surrounding cells, sorted by j, into one buffer of its own. The blocks are
  // concatenated in order, so the list is sorted by (i, j) whatever the thread count.
  const int nthreads = threads > 1 ? static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), n)) : 1;
  std::vector<std::vector<Pair>> part(static_cast<std::size_t>(nthreads));
#pragma omp parallel num_threads(nthreads) if (nthreads > 1)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
    auto& list = part[t];
    list.reserve((end - begin) * 8);
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t first = list.size();
      const std::int64_t c = cell_of[i];
      const std::int64_t cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
      const Vec3 xi = x[i];
      const double ri = r[i];
      for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= std::min(cz + 1, nz - 1); ++z)
        for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, ny - 1); ++y) {
          const std::size_t row = static_cast<std::size_t>((z * ny + y) * nx);
          const std::size_t c0 = row + static_cast<std::size_t>(std::max<std::int64_t>(cx - 1, 0));
          const std::size_t c1 = row + static_cast<std::size_t>(std::min(cx + 1, nx - 1));
          // Cells c0..c1 are adjacent in memory: one run over their members.
          for (std::uint32_t m = start[c0]; m < start[c1 + 1]; ++m) {
            const std::uint32_t j = members[m];
            if (j <= i) continue;
            const double cut = ri + rs[m] + skin;  // the same sum as before, bit for bit
            if (norm2(xs[m] - xi) < cut * cut) list.push_back({static_cast<std::uint32_t>(i), j});
          }
        }
      std::sort(list.begin() + static_cast<std::ptrdiff_t>(first), list.end());
    }
  }
  std::size_t total = 0;
  for (const auto& l : part) total += l.size();
  out.reserve(total);
  for (const auto& l : part) out.insert(out.end(), l.begin(), l.end());
  return out;
}

std::vector<Pair> merge_pairs(const std::vector<Pair>& a, const std::vector<Pair>& b) {
  std::vector<Pair> out;
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

}  // namespace dem
