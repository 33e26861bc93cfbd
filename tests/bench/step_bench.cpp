// SPDX-License-Identifier: MIT
// Google Benchmark of the DEM step on a bonded 150 mm cube (Gravel A grading, seed 1): reports
// ns per interaction-step (interactions = intact bonds + overlapping contacts, as YADE counts them)
// and ns per particle-step, for 1 and 2 threads, with the parallel bond (BM_BondedSpecimenStep) and
// the flat joint (BM_FlatJointSpecimenStep, PFC default 1 x 3 elements, same packing). Run: build/tests/bench_step [--benchmark_filter=...]
// Particle count: DEMCAL_BENCH_PARTICLES (default 2000; 20000 is the normal resolution). Kernels'
// instruction set: DEMCAL_BENCH_SIMD=baseline|avx2|avx512 (default: the CPU's best; dem/simd_level.hpp).
// BM_DamagedSpecimenStep/1: the issue-13 figure, ns of core (CPU) time per bond-step at 1 thread on a
// realistic state: platens loading, every 10th bond broken (its pair left as a contact or a gap).
// Every benchmark steps a fixed window (kWindowSteps iterations) from the same prepared state, so two
// binaries (or thread counts) time the same steps on the same damage, not as many steps as fit in
// a time budget (a faster kernel would otherwise load the specimen further and break more bonds).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "dem/genesis.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/mix.hpp"
#include "dem/simd_level.hpp"

namespace {

constexpr benchmark::IterationCount kWindowSteps = 4000;

struct Fixture {
  dem::Packing packing;
  double density = 0.0;
};

const Fixture& fixture() {
  static std::unique_ptr<Fixture> f;
  if (!f) {
    f = std::make_unique<Fixture>();
    const auto table = dem::load_mix_table(dem::bundled_mix_table());
    const auto& mix = table.find("Gravel A");
    dem::GenesisOptions o;
    const char* n = std::getenv("DEMCAL_BENCH_PARTICLES");
    o.target_particles = n ? std::atof(n) : 2000.0;
    o.threads = 2;
    f->packing = dem::generate_packing(mix.fractions, o);
    f->density = mix.density_kg_m3;
    if (const char* l = std::getenv("DEMCAL_BENCH_SIMD")) {
      const auto level = dem::parse_simd_level(l);
      if (!level) throw std::invalid_argument(std::string("DEMCAL_BENCH_SIMD: unknown level ") + l);
      dem::set_simd_level(*level);
    }
  }
  return *f;
}

void bonded_step(benchmark::State& state, dem::bond::BondModelKind model) {
  const Fixture& fx = fixture();
  dem::MaterialParams m;
  m.bond_model = model;
  m = dem::with_bond_strength(m, 24.5e6);
  dem::System s = dem::lab::make_bonded_specimen(fx.packing, fx.density, m, 1, static_cast<int>(state.range(0)));
  s.dt_s = s.critical_time_step(0.5, 1);
  const double v = 0.5 * 0.5 * 0.15;  // platens closing at 0.5 /s, as in the UCS test
  s.walls[0].velocity_mps = {0, 0, v};
  s.walls[1].velocity_mps = {0, 0, -v};
  s.run(50);  // neighbour list built, caches warm
  for (auto _ : state) {
    if (!s.step()) state.SkipWithError(s.health().message.c_str());
  }
  const double interactions = static_cast<double>(s.active_interaction_count());
  const double particles = static_cast<double>(s.particles.size());
  state.counters["particles"] = particles;
  state.counters["interactions"] = interactions;
  state.counters["pairs_in_list"] = static_cast<double>(s.interaction_count());
  state.counters["threads"] = static_cast<double>(s.threads_used());
  state.counters["ns_per_interaction_step"] =
      benchmark::Counter(interactions, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(particles, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
// Core time per bond-step at 1 thread: CPU time, so another process on the core does not count.
void BM_DamagedSpecimenStep(benchmark::State& state) {
  const Fixture& fx = fixture();
  const dem::MaterialParams m = dem::with_bond_strength(dem::MaterialParams{}, 24.5e6);
  dem::System s = dem::lab::make_bonded_specimen(fx.packing, fx.density, m, 1, static_cast<int>(state.range(0)));
  for (std::size_t b = 0; b < s.bonds.size(); b += 10) {
    s.bonds.status[b] = dem::BondStatus::BrokenTension;
    s.bonds.engaged[b] = 0;
  }
  s.invalidate_neighbors();
  s.dt_s = s.critical_time_step(0.5, 1);
  const double v = 0.5 * 0.5 * 0.15;
  s.walls[0].velocity_mps = {0, 0, v};
  s.walls[1].velocity_mps = {0, 0, -v};
  s.run(50);
  for (auto _ : state) {
    if (!s.step()) state.SkipWithError(s.health().message.c_str());
  }
  std::size_t intact = 0;
  for (std::size_t b = 0; b < s.bonds.size(); ++b) intact += s.bonds.engaged[b];
  state.counters["particles"] = static_cast<double>(s.particles.size());
  state.counters["simd_level"] = static_cast<double>(dem::simd_level());  // 0 baseline, 1 avx2, 2 avx512
  state.counters["intact_bonds"] = static_cast<double>(intact);
  state.counters["interactions"] = static_cast<double>(s.active_interaction_count());
  state.counters["pairs_in_list"] = static_cast<double>(s.interaction_count());
  state.counters["ns_per_bond_step"] = benchmark::Counter(
      static_cast<double>(intact), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DamagedSpecimenStep)->Arg(1)->Unit(benchmark::kMicrosecond)->Iterations(kWindowSteps);

void BM_BondedSpecimenStep(benchmark::State& state) { bonded_step(state, dem::bond::BondModelKind::Parallel); }
void BM_FlatJointSpecimenStep(benchmark::State& state) { bonded_step(state, dem::bond::BondModelKind::FlatJoint); }
BENCHMARK(BM_FlatJointSpecimenStep)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime()->Iterations(kWindowSteps);
BENCHMARK(BM_BondedSpecimenStep)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime()->Iterations(kWindowSteps);

}  // namespace

BENCHMARK_MAIN();
