// SPDX-License-Identifier: MIT
// System::integrate() advances the particles four at a time (core/src/integrate_batch.cpp) and the
// last n % 4 of a block one by one. Far-apart copies of a pair of overlapping spheres (a linear
// contact), each with its own velocities and spins, under gravity, local and background damping, one
// copy kinematic, must move exactly as the same pair stepped alone in a System of two particles (where
// every particle takes the one-by-one path), to the bit. A lone particle first shifts the pairs so
// that one of them straddles the 256-particle force blocks: its second sphere takes its force from a
// cross-block slot, inside a group of four.
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "dem/system.hpp"
#include "support/same_bits.hpp"

namespace {

using dem::Vec3;
using demcal::test::expect_same;
constexpr double kR = 1e-3;      // sphere radius, m
constexpr double kRho = 2650.0;  // kg/m3
constexpr double kSpacing = 10 * kR;

struct Start {
  Vec3 vi, vj, wi, wj;
  bool kinematic = false;
};

// The copies' starting motions: copy c varies with c, so the damping signs differ from lane to lane.
Start start_of(std::size_t c) {
  const double s = static_cast<double>(c % 7) - 3.0, t = static_cast<double>(c % 5) - 2.0;
  return {{1e-3 * s, -2e-3 * t, 5e-4}, {-1e-3 * t, 1e-3 * s, -5e-4 * s}, {0.3 * t, -0.2, 0.1 * s},
          {-0.1 * s, 0.4 * t, 0.2}, c == 3};
}

dem::System make(const dem::MaterialParams& m, double dt) {
  dem::System s;
  s.material = m;
  s.material.local_damping = 0.7;
  s.background_damping_per_step = 1e-3;
  s.gravity_mps2 = {0.0, 0.0, -9.81};
  s.threads = 1;
  s.dt_s = dt;
  return s;
}

// Pair c: particles first + 2c (end i) and first + 2c + 1 (end j), overlapping by 2 % of a radius.
void add_pair(dem::System& s, std::size_t c, const Start& st) {
  const double z = kSpacing * static_cast<double>(c);
  const std::size_t i = s.particles.add({0, 0, z}, kR, kRho);
  const std::size_t j = s.particles.add({1.98 * kR, 0, z}, kR, kRho);
  auto& q = s.particles;
  q.velocity_mps[i] = st.vi, q.velocity_mps[j] = st.vj;
  q.angular_velocity_radps[i] = st.wi, q.angular_velocity_radps[j] = st.wj;
  q.kinematic[i] = q.kinematic[j] = st.kinematic ? 1 : 0;
}

TEST(IntegrateBatch, EveryCopyMovesAsThePairSteppedAlone) {
  const dem::MaterialParams m;
  dem::System probe = make(m, 0.0);
  add_pair(probe, 0, start_of(0));
  const double dt = probe.critical_time_step();
  constexpr std::size_t kCopies = 150;  // 301 particles: two blocks, pair 127 = (255, 256) straddles
  constexpr int kSteps = 8;  // the contact pushes the spheres apart in about 12
  dem::System all = make(m, dt);
  all.particles.add({-kSpacing, -kSpacing, -kSpacing}, kR, kRho);  // the lone particle, index 0
  for (std::size_t c = 0; c < kCopies; ++c) add_pair(all, c, start_of(c));
  ASSERT_TRUE(all.run(kSteps)) << all.health().message;
  for (std::size_t c = 0; c < kCopies; ++c) {
    dem::System alone = make(m, dt);
    add_pair(alone, c, start_of(c));
    ASSERT_TRUE(alone.run(kSteps)) << alone.health().message;
    for (std::size_t e = 0; e < 2; ++e) {
      const std::size_t k = 1 + 2 * c + e;
      expect_same(all.particles.position_m[k], alone.particles.position_m[e], "position", c);
      expect_same(all.particles.velocity_mps[k], alone.particles.velocity_mps[e], "velocity", c);
      expect_same(all.particles.angular_velocity_radps[k], alone.particles.angular_velocity_radps[e], "spin", c);
      expect_same(all.last_force(k), alone.last_force(e), "force", c);
    }
  }
  // The pairs did interact, and the kinematic copy kept its velocities.
  EXPECT_NE(all.last_force(1).x, 0.0);
  EXPECT_EQ(all.particles.velocity_mps[8].x, start_of(3).vj.x);
  EXPECT_NE(start_of(3).vj.x, 0.0);
}

}  // namespace
