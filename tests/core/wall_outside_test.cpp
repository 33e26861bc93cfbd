// SPDX-License-Identifier: MIT
// A sphere against the outside of a cylinder (the void of a hollow block, a bending roller), against
// the PFC wall contact: F = kn * overlap along the radial direction away from the axis, kn = E_w pi R
// (PFC3D linear wall contact, L = R), and friction limited at mu * F_n (Coulomb).
#include <gtest/gtest.h>

#include <cmath>

#include "dem/system.hpp"
#include "dem/units.hpp"

namespace {

using dem::Vec3;
constexpr double kR = 2e-3;          // sphere radius, m
constexpr double kRho = 2650.0;      // kg/m3
constexpr double kRoller = 10e-3;    // cylinder radius, m
constexpr double kRel = 1e-12;       // relative tolerance: the closed form is evaluated exactly

dem::System one_sphere_and_roller(const Vec3& sphere, const Vec3& axis) {
  dem::System s;
  s.threads = 1;
  s.material.local_damping = 0.0;
  s.material.wall.friction = 0.0;
  s.particles.add(sphere, kR, kRho);
  s.particles.kinematic = {1};
  dem::Wall w;
  w.shape = dem::WallShape::CylinderOutside;
  w.point_m = {0, 0, 0};
  w.normal = axis;
  w.radius_m = kRoller;
  s.walls = {w};
  s.dt_s = s.critical_time_step();
  return s;
}

TEST(WallOutside, DistanceIsRadialMinusRadiusAndNormalPointsAwayFromTheAxis) {
  dem::Wall w;
  w.shape = dem::WallShape::CylinderOutside;
  w.point_m = {1, 2, 3};
  w.normal = {0, 1, 0};
  w.radius_m = 0.5;
  Vec3 n;
  const double d = dem::wall_distance(w, {1.6, 7.0, 3.8}, n);  // radial offset (0.6, 0, 0.8), |r| = 1
  EXPECT_NEAR(d, 0.5, 1e-15);
  EXPECT_NEAR(n.x, 0.6, 1e-15);
  EXPECT_NEAR(n.y, 0.0, 1e-15);
  EXPECT_NEAR(n.z, 0.8, 1e-15);
}

TEST(WallOutside, OverlapForceEqualsWallStiffnessTimesOverlapAlongTheRadius) {
  const double overlap = 1e-5;
  const double dir = 1.0 / std::sqrt(2.0);
  const double r = kRoller + kR - overlap;  // centre distance from the axis
  dem::System s = one_sphere_and_roller({r * dir, 0.37, r * dir}, {0, 1, 0});
  ASSERT_TRUE(s.step());
  const double kn = s.material.wall.modulus_pa * dem::units::kPi * kR;
  const Vec3 f = s.last_force(0);
  EXPECT_NEAR(f.x, kn * overlap * dir, kRel * kn * overlap);
  EXPECT_NEAR(f.y, 0.0, kRel * kn * overlap);
  EXPECT_NEAR(f.z, kn * overlap * dir, kRel * kn * overlap);
  // The wall feels the opposite force and reports its normal component.
  EXPECT_NEAR(s.walls[0].normal_force_n, kn * overlap, kRel * kn * overlap);
  EXPECT_NEAR(s.walls[0].force_n.x, -kn * overlap * dir, kRel * kn * overlap);
  EXPECT_EQ(s.walls[0].contacts, 1u);
}

TEST(WallOutside, NoForceWhenTheSphereDoesNotTouch) {
  dem::System s = one_sphere_and_roller({kRoller + kR + 1e-6, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.last_force(0).x, 0.0);
  EXPECT_EQ(s.walls[0].contacts, 0u);
}

TEST(WallOutside, FrictionFollowsTheMovingAxisAndIsLimitedByCoulomb) {
  // The roller translates along its own axis (y) under a sphere pressed against it along x: the
  // tangential spring builds up against the relative sliding and saturates at mu * F_n.
  const double overlap = 1e-5;
  dem::System s = one_sphere_and_roller({kRoller + kR - overlap, 0, 0}, {0, 1, 0});
  s.material.wall.friction = 0.3;
  s.walls[0].velocity_mps = {0, 0.1, 0};
  s.dt_s = s.critical_time_step();
  s.run(2000);  // 0.1 m/s over 2000 steps of ~1.6e-7 s: 32 um, beyond the elastic 0.6 * overlap = 6 um
  const double kn = s.material.wall.modulus_pa * dem::units::kPi * kR;
  // The axis moved along itself, so the overlap is unchanged; friction drags the sphere along +y.
  const Vec3 f = s.last_force(0);
  EXPECT_NEAR(f.x, kn * overlap, 1e-9 * kn * overlap);
  EXPECT_NEAR(f.y, 0.3 * kn * overlap, 1e-9 * kn * overlap);
  EXPECT_NEAR(f.z, 0.0, 1e-9 * kn * overlap);
}

}  // namespace
