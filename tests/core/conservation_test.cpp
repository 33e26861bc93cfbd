// SPDX-License-Identifier: MIT
// Conservation laws of the explicit integrator with damping switched off: total energy of a bonded
// cluster (kinetic + contact + bond strain) stays bounded, linear momentum is conserved to round-off,
// and a particle resting on a wall under gravity stays where it is.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/random.hpp"
#include "dem/system.hpp"
#include "dem/units.hpp"

namespace {

dem::System bonded_cluster(double damping, int side = 4) {
  dem::System s;
  s.threads = 1;
  s.material.local_damping = damping;
  s.material.contact.friction = 0.0;  // Coulomb slip dissipates; test the conservative part
  dem::Rng rng(11, "cluster");
  const double r = 1e-3;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) {
        const auto id = s.particles.add({2 * r * i, 2 * r * j, 2 * r * k}, r * (0.97 + 0.03 * rng.uniform()), 2650);
        s.particles.velocity_mps[id] = {rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)};
        s.particles.angular_velocity_radps[id] = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
      }
  s.material.bond.tensile_strength_pa = s.material.bond.cohesion_pa = 1e12;  // never breaks
  s.install_bonds(0.1 * r, 3);
  // Small dt: energies() pairs half-step velocities with full-step positions, an O(dt) mismatch.
  s.dt_s = s.critical_time_step(0.1, 6);
  return s;
}

dem::Vec3 momentum(const dem::System& s) {
  dem::Vec3 p{};
  for (std::size_t i = 0; i < s.particles.size(); ++i) p += s.particles.velocity_mps[i] * s.particles.mass_kg[i];
  return p;
}

// Total angular momentum about the origin: sum of m x cross v + I w (leapfrog conserves it exactly
// when every pair's forces and torques cancel about any point).
dem::Vec3 angular_momentum(const dem::System& s) {
  const auto& p = s.particles;
  dem::Vec3 l{};
  for (std::size_t i = 0; i < p.size(); ++i)
    l += dem::cross(p.position_m[i], p.velocity_mps[i] * p.mass_kg[i]) + p.angular_velocity_radps[i] * (1.0 / p.inv_inertia_per_kgm2[i]);
  return l;
}

TEST(Conservation, EnergyOfUndampedBondedClusterStaysWithinOnePercent) {
  dem::System s = bonded_cluster(0.0);
  ASSERT_GT(s.bonds.size(), 100u);
  s.step();
  const double e0 = s.energies().total();
  double emin = e0, emax = e0;
  for (int k = 0; k < 100; ++k) {
    s.run(200);
    const double e = s.energies().total();
    emin = std::min(emin, e);
    emax = std::max(emax, e);
  }
  ASSERT_TRUE(s.health().ok) << s.health().message;
  // Leapfrog conserves a shadow energy: the measured one oscillates by O(dt^2) and does not drift.
  EXPECT_LT((emax - emin) / e0, 1e-2) << "min " << emin << " max " << emax << " J";
  EXPECT_GT(s.energies().bond_strain_j, 0.0);
}

TEST(Conservation, LinearMomentumIsConservedToRoundOff) {
  dem::System s = bonded_cluster(0.0);
  const dem::Vec3 p0 = momentum(s);
  double scale = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    scale += s.particles.mass_kg[i] * dem::norm(s.particles.velocity_mps[i]);
  s.run(5000);
  const dem::Vec3 p = momentum(s);
  EXPECT_LT(dem::norm(p - p0), 1e-12 * scale);
}

// 729 particles: three blocks of System's force accumulation (256 particles each), so the pairs
// across a block face reach their second particle through the cross-block slots. Both momenta stay
// put to round-off, with two threads, and the state is bit-identical to one thread's.
TEST(Conservation, MomentaAreConservedAcrossForceBlocksWithTwoThreads) {
  dem::System one = bonded_cluster(0.0, 9), two = bonded_cluster(0.0, 9);
  two.threads = 2;
  const dem::Vec3 p0 = momentum(two), l0 = angular_momentum(two);
  double scale = 0.0, lscale = 0.0;
  for (std::size_t i = 0; i < two.particles.size(); ++i) {
    const double m = two.particles.mass_kg[i];
    scale += m * dem::norm(two.particles.velocity_mps[i]);
    lscale += m * dem::norm(dem::cross(two.particles.position_m[i], two.particles.velocity_mps[i])) +
              dem::norm(two.particles.angular_velocity_radps[i]) / two.particles.inv_inertia_per_kgm2[i];
  }
  ASSERT_TRUE(one.run(2000));
  ASSERT_TRUE(two.run(2000));
  EXPECT_GT(two.bonds.size(), 1500u);
  EXPECT_LT(dem::norm(momentum(two) - p0), 1e-12 * scale);
  EXPECT_LT(dem::norm(angular_momentum(two) - l0), 1e-10 * lscale);
  for (std::size_t i = 0; i < one.particles.size(); ++i) {
    ASSERT_EQ(one.particles.position_m[i].x, two.particles.position_m[i].x) << i;
    ASSERT_EQ(one.particles.angular_velocity_radps[i].z, two.particles.angular_velocity_radps[i].z) << i;
  }
}

TEST(Conservation, LocalDampingDissipates) {
  dem::System s = bonded_cluster(0.7);
  s.step();
  const double e0 = s.energies().total();
  s.run(50000);
  EXPECT_LT(s.energies().kinetic_j, 1e-3 * e0);
}

TEST(Conservation, ParticleAtRestOnAWallStaysThere) {
  dem::System s;
  s.threads = 1;
  s.gravity_mps2 = {0, 0, -9.81};
  const double r = 2e-3;
  s.particles.add({0, 0, 0}, r, 2650);
  const double kn = s.material.wall.modulus_pa * dem::units::kPi * r;  // wall contact stiffness
  const double overlap = s.particles.mass_kg[0] * 9.81 / kn;         // static equilibrium
  s.particles.position_m[0].z = r - overlap;
  dem::Wall floor;
  floor.normal = {0, 0, 1};
  s.walls.push_back(floor);
  s.dt_s = s.critical_time_step();
  s.run(20000);
  EXPECT_NEAR(s.particles.position_m[0].z, r - overlap, 1e-6 * overlap);
  EXPECT_LT(dem::norm(s.particles.velocity_mps[0]), 1e-12);
  EXPECT_NEAR(s.walls[0].force_n.z, -s.particles.mass_kg[0] * 9.81, 1e-9);
}

TEST(Conservation, NonFiniteStateStopsTheRunWithACause) {
  dem::System s = bonded_cluster(0.0);
  s.dt_s *= 50.0;  // far above the critical time step
  bool ok = true;
  for (int k = 0; k < 20000 && ok; ++k) ok = s.step();
  ASSERT_FALSE(ok);
  EXPECT_NE(s.health().message.find("time step"), std::string::npos) << s.health().message;
}

}  // namespace
