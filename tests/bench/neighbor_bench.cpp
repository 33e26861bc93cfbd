// SPDX-License-Identifier: MIT
// The neighbour search (find_pairs) on a polydisperse cloud like a normal-resolution packing:
// 20,000 spheres, radii uniform in [1, 4] mm, centres uniform in a cube sized for a solid fraction
// of 0.6, skin 0.3 of the smallest radius. Genesis rebuilt its list every 7-16 steps at normal
// resolution (248 rebuilds of 4,212 steps at a 0.3 rmin skin, 126 at its 0.6 rmin), so this is a
// share of every run (issue 13).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "dem/neighbor_list.hpp"
#include "dem/random.hpp"
#include "dem/units.hpp"

namespace {

struct Cloud {
  std::vector<dem::Vec3> x;
  std::vector<double> r;
};

const Cloud& cloud() {
  static const Cloud c = [] {
    Cloud out;
    dem::Rng rng(1, "neighbor_bench");
    const std::size_t n = 20000;
    double volume = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      out.r.push_back(rng.uniform(1e-3, 4e-3));
      volume += 4.0 / 3.0 * dem::units::kPi * std::pow(out.r.back(), 3);
    }
    const double side = std::cbrt(volume / 0.6);
    for (std::size_t i = 0; i < n; ++i) out.x.push_back({rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0, side)});
    return out;
  }();
  return c;
}

void BM_FindPairs(benchmark::State& state) {
  const Cloud& c = cloud();
  std::size_t pairs = 0;
  for (auto _ : state) {
    auto p = dem::find_pairs(c.x, c.r, 0.3e-3, static_cast<int>(state.range(0)));
    pairs = p.size();
    benchmark::DoNotOptimize(p.data());
  }
  state.counters["pairs"] = static_cast<double>(pairs);
}

}  // namespace

BENCHMARK(BM_FindPairs)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
