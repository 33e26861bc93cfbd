// SPDX-License-Identifier: MIT
// The step's batch kernels are compiled at every instruction-set level (core/src/simd_dispatch.hpp)
// and must give the same bits at each: genesis (loose pairs, integration) and a loaded, damaged
// bonded specimen (bonds breaking in the four-wide kernel and through the scalar path) run at every
// level this CPU has, against the baseline's particles, bond states and break records.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "dem/genesis.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/mix.hpp"
#include "dem/simd_level.hpp"

namespace {

// Every double of the final state, in a fixed order, as bits (so -0 and +0 differ).
std::vector<std::uint64_t> run_at(dem::SimdLevel level, std::size_t& breaks) {
  EXPECT_EQ(dem::set_simd_level(level), level);
  const auto table = dem::load_mix_table(dem::bundled_mix_table());
  const auto& mix = table.find("Gravel A");
  dem::GenesisOptions o;
  o.target_particles = 400;
  o.threads = 1;
  const dem::Packing packing = dem::generate_packing(mix.fractions, o);
  dem::MaterialParams m = dem::with_bond_strength(dem::MaterialParams{}, 4e6);  // weak: bonds break early
  dem::System s = dem::lab::make_bonded_specimen(packing, mix.density_kg_m3, m, 1, 1);
  for (std::size_t b = 0; b < s.bonds.size(); b += 10) {  // some pairs left as contacts or gaps
    s.bonds.status[b] = dem::BondStatus::BrokenTension;
    s.bonds.engaged[b] = 0;
  }
  s.invalidate_neighbors();
  s.dt_s = s.critical_time_step(0.5, 1);
  const double v = 5.0 * (packing.box_max_m.z - packing.box_min_m.z);  // platens closing at 10 /s
  s.walls[0].velocity_mps = {0, 0, v};
  s.walls[1].velocity_mps = {0, 0, -v};
  EXPECT_TRUE(s.run(1500)) << s.health().message;
  breaks = s.bonds.events.size();
  std::vector<std::uint64_t> bits;
  auto put = [&](double x) { bits.push_back(std::bit_cast<std::uint64_t>(x)); };
  auto put3 = [&](const dem::Vec3& a) { put(a.x), put(a.y), put(a.z); };
  const auto& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    put3(p.position_m[i]), put3(p.velocity_mps[i]), put3(p.angular_velocity_radps[i]);
    put3(s.last_force(i)), put3(s.last_torque(i));
  }
  for (const auto& e : s.bonds.events) put(e.time_s), put3(e.position_m), bits.push_back(e.bond);
  for (const auto st : s.bonds.status) bits.push_back(static_cast<std::uint64_t>(st));
  return bits;
}

TEST(SimdLevel, EveryLevelTheCpuHasGivesTheBaselineBits) {
  const dem::SimdLevel best = dem::cpu_simd_level();
  if (best == dem::SimdLevel::baseline) GTEST_SKIP() << "this CPU has only the baseline level";
  std::size_t base_breaks = 0;
  const auto base = run_at(dem::SimdLevel::baseline, base_breaks);
  EXPECT_GT(base_breaks, 10u);  // the break path ran
  for (int l = 1; l <= static_cast<int>(best); ++l) {
    const auto level = static_cast<dem::SimdLevel>(l);
    std::size_t breaks = 0;
    const auto bits = run_at(level, breaks);
    EXPECT_EQ(breaks, base_breaks) << dem::simd_level_name(level);
    ASSERT_EQ(bits.size(), base.size()) << dem::simd_level_name(level);
    std::size_t differ = 0;
    for (std::size_t k = 0; k < bits.size(); ++k) differ += bits[k] != base[k];
    EXPECT_EQ(differ, 0u) << "values differing from the baseline at level " << dem::simd_level_name(level);
  }
  dem::set_simd_level(best);
}

TEST(SimdLevel, NamesRoundTripAndTheCpuCapsTheLevel) {
  for (const auto l : {dem::SimdLevel::baseline, dem::SimdLevel::avx2, dem::SimdLevel::avx512})
    EXPECT_EQ(dem::parse_simd_level(dem::simd_level_name(l)), l);
  EXPECT_FALSE(dem::parse_simd_level("sse9").has_value());
  const dem::SimdLevel best = dem::cpu_simd_level();
  EXPECT_EQ(dem::set_simd_level(dem::SimdLevel::avx512), best);
  EXPECT_EQ(dem::simd_level(), best);
}

}  // namespace
