// SPDX-License-Identifier: MIT
// The engaged parallel bonds of a System are stepped four at a time (core/src/parallel_bond_batch.cpp)
// and the rest one by one. Five far-apart copies of the two-sphere bond (Potyondy & Cundall 2004),
// each driven differently (stretch, compression into contact, shear, bending, twist; one stretched
// to failure), must give the forces, torques and breaks of the same pair stepped alone, to the bit,
// whether a copy falls in a group of four or in the remainder; the stretched copy also matches the
// closed form F_n = kn_bar A dn.
#include <gtest/gtest.h>

#include <array>
#include <cstddef>

#include "dem/bond/parallel_bond.hpp"
#include "dem/system.hpp"
#include "support/same_bits.hpp"

namespace {

using dem::Vec3;
using demcal::test::expect_same;
constexpr double kR = 1e-3;      // sphere radius, m
constexpr double kRho = 2650.0;  // kg/m3
constexpr double kSpacing = 10 * kR;

struct Motion {
  Vec3 vj, wi, wj;
};

// Copies of the pair along z; particle 2c is end i of copy c, 2c + 1 end j.
dem::System make_copies(std::size_t copies, const dem::MaterialParams& m, double dt) {
  dem::System s;
  s.material = m;
  s.material.local_damping = 0.0;
  s.threads = 1;
  for (std::size_t c = 0; c < copies; ++c) {
    const double z = kSpacing * static_cast<double>(c);
    s.particles.add({0, 0, z}, kR, kRho);
    s.particles.add({2 * kR, 0, z}, kR, kRho);
  }
  s.particles.kinematic.assign(2 * copies, 1);
  EXPECT_EQ(s.install_bonds(1e-9, 7), copies);
  s.dt_s = dt;
  return s;
}

// Drives every copy with its motion for n steps, stops them and takes one step at rest.
void drive(dem::System& s, const std::vector<Motion>& motion, int n) {
  auto& q = s.particles;
  for (std::size_t c = 0; c < motion.size(); ++c) {
    q.velocity_mps[2 * c + 1] = motion[c].vj;
    q.angular_velocity_radps[2 * c] = motion[c].wi;
    q.angular_velocity_radps[2 * c + 1] = motion[c].wj;
  }
  s.run(static_cast<std::uint64_t>(n));
  for (std::size_t i = 0; i < q.size(); ++i) q.velocity_mps[i] = q.angular_velocity_radps[i] = {};
  s.step();
}

TEST(BondBatch, EveryCopyOfABondedPairMatchesThePairSteppedAlone) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 5e6;  // the fast stretch (copy 5) breaks the bond; the others hold
  const std::vector<Motion> motion = {
      {{1e-4, 0, 0}, {}, {}},           // stretch
      {{-1e-4, 0, 0}, {}, {}},          // compression: the linear contact of the bonded pair
      {{0, 1e-5, 0}, {}, {}},           // shear
      {{}, {0, 0, -5e-4}, {0, 0, 5e-4}}, // bending
      {{}, {}, {1e-3, 0, 0}},           // twist (this copy is the remainder of 5 = 4 + 1)
  };
  dem::System one = make_copies(1, m, 0.0);
  const double dt = one.critical_time_step();
  const int n = 200;
  dem::System all = make_copies(motion.size(), m, dt);
  drive(all, motion, n);
  for (std::size_t c = 0; c < motion.size(); ++c) {
    dem::System alone = make_copies(1, m, dt);
    drive(alone, {motion[c]}, n);
    for (std::size_t e = 0; e < 2; ++e) {
      expect_same(all.last_force(2 * c + e), alone.last_force(e), "force", c);
      expect_same(all.last_torque(2 * c + e), alone.last_torque(e), "torque", c);
    }
    EXPECT_EQ(all.bonds.status[c], alone.bonds.status[0]) << "copy " << c;
  }
  EXPECT_TRUE(all.bonds.status[0] == dem::BondStatus::Intact);
  const double kn_area = dem::bond::bond_normal_stiffness_per_area(m.bond, kR, kR) *
                         dem::bond::bond_section(m.bond, kR, kR).area_m2;
  const double dn = all.particles.position_m[1].x - 2 * kR;
  EXPECT_NEAR(all.last_force(0).x, kn_area * dn, 1e-9 * kn_area * dn);

  // A fast stretch breaks copy 0 in tension at the step the pair alone breaks, in a group of four.
  dem::System fast_all = make_copies(motion.size(), m, dt);
  dem::System fast_alone = make_copies(1, m, dt);
  std::vector<Motion> fast = motion;
  fast[0].vj = {5e-2, 0, 0};
  drive(fast_all, fast, n);
  drive(fast_alone, {fast[0]}, n);
  ASSERT_EQ(fast_alone.bonds.events.size(), 1u);
  ASSERT_EQ(fast_all.bonds.events.size(), 1u);
  EXPECT_EQ(fast_all.bonds.events[0].mode, dem::BondStatus::BrokenTension);
  EXPECT_EQ(fast_all.bonds.events[0].bond, 0u);
  EXPECT_EQ(fast_all.bonds.events[0].time_s, fast_alone.bonds.events[0].time_s);
  expect_same(fast_all.bonds.events[0].position_m, fast_alone.bonds.events[0].position_m, "break point", 0);
  for (std::size_t c = 1; c < motion.size(); ++c) EXPECT_EQ(fast_all.bonds.status[c], dem::BondStatus::Intact);
}

// A bond broken in the middle of the table leaves the four engaged ones around it non-consecutive
// (bonds 0, 2, 3, 4): that group is loaded lane by lane, the usual one (0-3 before the break) as
// blocks; both must still give every intact copy the forces and torques of the pair stepped alone.
TEST(BondBatch, AGroupAroundABrokenBondMatchesThePairsSteppedAlone) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 5e6;
  std::vector<Motion> motion = {
      {{1e-4, 0, 0}, {}, {}},
      {{5e-2, 0, 0}, {}, {}},  // fast stretch: breaks bond 1 early
      {{0, 1e-5, 0}, {}, {}},
      {{}, {0, 0, -5e-4}, {0, 0, 5e-4}},
      {{}, {}, {1e-3, 0, 0}},
  };
  dem::System one = make_copies(1, m, 0.0);
  const double dt = one.critical_time_step();
  const int n = 200;
  dem::System all = make_copies(motion.size(), m, dt);
  drive(all, motion, n);
  ASSERT_EQ(all.bonds.events.size(), 1u);
  EXPECT_EQ(all.bonds.events[0].bond, 1u);
  for (std::size_t c = 0; c < motion.size(); ++c) {
    if (c == 1) continue;
    dem::System alone = make_copies(1, m, dt);
    drive(alone, {motion[c]}, n);
    for (std::size_t e = 0; e < 2; ++e) {
      expect_same(all.last_force(2 * c + e), alone.last_force(e), "force", c);
      expect_same(all.last_torque(2 * c + e), alone.last_torque(e), "torque", c);
    }
    EXPECT_EQ(all.bonds.status[c], dem::BondStatus::Intact) << "copy " << c;
  }
}

}  // namespace
