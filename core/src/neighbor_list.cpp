// SPDX-License-Identifier: MIT
#include "dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace dem {

std::vector<Pair> find_pairs(const std::vector<Vec3>& x, const std::vector<double>& r, double skin, int threads) {
  const std::size_t n = x.size();
  std::vector<Pair> out;
  if (n < 2) return out;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi{-lo.x, -lo.y, -lo.z};
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    lo = {std::min(lo.x, x[i].x), std::min(lo.y, x[i].y), std::min(lo.z, x[i].z)};
    hi = {std::max(hi.x, x[i].x), std::max(hi.y, x[i].y), std::max(hi.z, x[i].z)};
    rmax = std::max(rmax, r[i]);
  }
  const double cell = 2.0 * rmax + skin;
  auto cells_along = [&](double a, double b) {
    return std::max<std::int64_t>(1, std::min<std::int64_t>(1024, static_cast<std::int64_t>((b - a) / cell) + 1));
  };
  const std::int64_t nx = cells_along(lo.x, hi.x), ny = cells_along(lo.y, hi.y), nz = cells_along(lo.z, hi.z);
  auto coord = [&](double v, double l, std::int64_t nc) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((v - l) / cell), 0, nc - 1);
  };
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
  // Per particle i: every j > i within the cutoff, from the 27 surrounding cells, sorted by j.
  std::vector<std::vector<std::uint32_t>> partner(n);
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads > 0 ? threads : 1) if (threads > 1)
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t c = cell_of[i];
    const std::int64_t cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
    auto& list = partner[i];
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
      const std::int64_t z = cz + dz;
      if (z < 0 || z >= nz) continue;
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t y = cy + dy;
        if (y < 0 || y >= ny) continue;
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::int64_t xx = cx + dx;
          if (xx < 0 || xx >= nx) continue;
          const std::size_t cc = static_cast<std::size_t>((z * ny + y) * nx + xx);
          for (std::uint32_t m = start[cc]; m < start[cc + 1]; ++m) {
            const std::uint32_t j = members[m];
            if (j <= i) continue;
            const double cut = r[i] + r[j] + skin;
            if (norm2(x[j] - x[i]) < cut * cut) list.push_back(j);
          }
        }
      }
    }
    std::sort(list.begin(), list.end());
  }
  std::size_t total = 0;
  for (const auto& l : partner) total += l.size();
  out.reserve(total);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t j : partner[i]) out.push_back({static_cast<std::uint32_t>(i), j});
  return out;
}

std::vector<Pair> merge_pairs(const std::vector<Pair>& a, const std::vector<Pair>& b) {
  std::vector<Pair> out;
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

}  // namespace dem
