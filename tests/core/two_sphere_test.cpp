// SPDX-License-Identifier: MIT
// Two bonded spheres against the closed forms of the linear parallel bond (Potyondy & Cundall 2004):
// F_n = kn_bar A dn, F_s = ks_bar A ds, M_b = kn_bar I theta_b, M_t = ks_bar J theta_t, and failure at
// sigma = F_n/A + beta |M_b| R/I >= sigma_c, tau = |F_s|/A + beta |M_t| R/J >= c - sigma_n tan(phi).
#include <gtest/gtest.h>

#include <cmath>

#include "dem/bond/parallel_bond.hpp"
#include "dem/contact/linear_contact.hpp"
#include "dem/system.hpp"
#include "support/drive_pair.hpp"

namespace {

using dem::Vec3;
constexpr double kR = 1e-3;      // sphere radius, m
constexpr double kRho = 2650.0;  // kg/m3
constexpr double kRel = 1e-9;    // relative tolerance for the elastic closed forms (round-off level)

struct Pair {
  dem::System sys;
  double area, inertia, polar, kn_bar, ks_bar, rb;
};

Pair make_pair(dem::MaterialParams m = {}) {
  Pair p;
  m.local_damping = 0.0;
  p.sys.material = m;
  p.sys.particles.add({0, 0, 0}, kR, kRho);
  p.sys.particles.add({2 * kR, 0, 0}, kR, kRho);
  p.sys.particles.kinematic = {1, 1};
  p.sys.threads = 1;
  EXPECT_EQ(p.sys.install_bonds(1e-9, 7), 1u);
  p.sys.dt_s = p.sys.critical_time_step();
  const auto s = dem::bond::bond_section(m.bond, kR, kR);
  p.rb = s.radius_m;
  p.area = s.area_m2;
  p.inertia = s.inertia_m4;
  p.polar = s.polar_m4;
  p.kn_bar = dem::bond::bond_normal_stiffness_per_area(m.bond, kR, kR);
  p.ks_bar = p.kn_bar / m.bond.stiffness_ratio;
  return p;
}

// Moves with the given velocities for n steps, then evaluates the forces at rest.
void drive(Pair& p, Vec3 vj, Vec3 wi, Vec3 wj, int n) { demcal::test::drive_pair(p.sys, vj, wi, wj, n); }

TEST(TwoSphere, NormalTensionEqualsKnBarTimesAreaTimesStretch) {
  Pair p = make_pair();
  const int n = 100;
  const double v = 1e-4;
  drive(p, {v, 0, 0}, {}, {}, n);
  const double dn = p.sys.particles.position_m[1].x - 2 * kR;
  const Vec3 f = p.sys.last_force(0);
  EXPECT_NEAR(f.x, p.kn_bar * p.area * dn, kRel * p.kn_bar * p.area * dn);
  EXPECT_NEAR(p.sys.last_force(1).x, -f.x, 1e-12 * std::fabs(f.x));  // Newton's third law
}

TEST(TwoSphere, NormalCompressionAddsTheLinearContact) {
  Pair p = make_pair();
  drive(p, {-1e-4, 0, 0}, {}, {}, 100);
  const double overlap = 2 * kR - p.sys.particles.position_m[1].x;
  const double kn = dem::contact::linear_normal_stiffness(p.sys.material.contact, kR, kR);
  const double expected = -(p.kn_bar * p.area + kn) * overlap;
  EXPECT_NEAR(p.sys.last_force(0).x, expected, kRel * std::fabs(expected));
}

TEST(TwoSphere, ShearForceEqualsKsBarTimesAreaTimesSlip) {
  Pair p = make_pair();
  const double v = 1e-5;
  const int n = 100;
  drive(p, {0, v, 0}, {}, {}, n);
  const double ds = p.sys.particles.position_m[1].y;
  const Vec3 f = p.sys.last_force(0);
  // n tilts by ds/d; |F_s| is exact, its y component deviates by O((ds/d)^2).
  EXPECT_NEAR(f.y, p.ks_bar * p.area * ds, 1e-6 * p.ks_bar * p.area * ds);
  // Torque on i from the shear force at lever R: T_z = R * F_y.
  EXPECT_NEAR(p.sys.last_torque(0).z, kR * f.y, 1e-6 * kR * std::fabs(f.y));
}

TEST(TwoSphere, PureBendingMomentEqualsKnBarTimesInertiaTimesAngle) {
  Pair p = make_pair();
  const double w = 1e-3;
  const int n = 200;
  drive(p, {}, {0, 0, -0.5 * w}, {0, 0, 0.5 * w}, n);
  const double theta = w * n * p.sys.dt_s;
  const Vec3 t = p.sys.last_torque(0);
  EXPECT_NEAR(t.z, p.kn_bar * p.inertia * theta, kRel * p.kn_bar * p.inertia * theta);
  EXPECT_NEAR(p.sys.last_torque(1).z, -t.z, 1e-12 * t.z);
  EXPECT_NEAR(p.sys.last_force(0).y, 0.0, 1e-12 * p.kn_bar * p.area * kR * theta);
}

TEST(TwoSphere, OneEndRotationCouplesBendingAndShear) {
  Pair p = make_pair();
  const double w = 1e-3;
  const int n = 200;
  drive(p, {}, {}, {0, 0, w}, n);
  const double theta = w * n * p.sys.dt_s;
  // j's contact point moves by -R theta along y: F_s on i = -ks_bar A R theta; T_i = M_b + R x F_s.
  const double fs = -p.ks_bar * p.area * kR * theta;
  EXPECT_NEAR(p.sys.last_force(0).y, fs, 1e-6 * std::fabs(fs));
  const double tz = p.kn_bar * p.inertia * theta + kR * fs;
  EXPECT_NEAR(p.sys.last_torque(0).z, tz, 1e-6 * std::fabs(tz));
}

TEST(TwoSphere, TwistMomentEqualsKsBarTimesPolarTimesAngle) {
  Pair p = make_pair();
  const double w = 1e-3;
  const int n = 200;
  drive(p, {}, {}, {w, 0, 0}, n);
  const double theta = w * n * p.sys.dt_s;
  EXPECT_NEAR(p.sys.last_torque(0).x, p.ks_bar * p.polar * theta, kRel * p.ks_bar * p.polar * theta);
}

// Steps one at a time until the bond breaks; returns the number of steps.
int steps_to_break(Pair& p, int max_steps) {
  for (int s = 1; s <= max_steps; ++s) {
    p.sys.step();
    if (p.sys.bonds.status[0] != dem::BondStatus::Intact) return s;
  }
  return -1;
}

TEST(TwoSphere, TensileBreakAtSigmaCTimesArea) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 5e6;
  m.bond.cohesion_pa = 1e9;
  Pair p = make_pair(m);
  const double v = 1e-3;
  p.sys.particles.velocity_mps[1] = {v, 0, 0};
  const int s = steps_to_break(p, 1000000);
  ASSERT_GT(s, 0);
  ASSERT_EQ(p.sys.bonds.events.size(), 1u);
  EXPECT_EQ(p.sys.bonds.events[0].mode, dem::BondStatus::BrokenTension);
  // Forces are evaluated before the move of each step: stretch at failure = (s - 1) v dt.
  const double f_break = p.kn_bar * p.area * (s - 1) * v * p.sys.dt_s;
  const double f_strength = m.bond.tensile_strength_pa * p.area;
  EXPECT_GE(f_break, f_strength * (1 - 1e-9));
  EXPECT_LT(f_break - p.kn_bar * p.area * v * p.sys.dt_s, f_strength);
  EXPECT_EQ(p.sys.bonds.as<dem::bond::ParallelBondModel>().state[0].normal_force_n, 0.0);  // a broken bond carries nothing
}

TEST(TwoSphere, BendingBreakScalesWithMomentFactorBeta) {
  for (double beta : {1.0, 0.5}) {
    dem::MaterialParams m;
    m.bond.moment_factor = beta;
    m.bond.tensile_strength_pa = 5e6;
    m.bond.cohesion_pa = 1e9;
    Pair p = make_pair(m);
    const double w = 1e-1;
    p.sys.particles.angular_velocity_radps = {{0, 0, -0.5 * w}, {0, 0, 0.5 * w}};
    const int s = steps_to_break(p, 1000000);
    ASSERT_GT(s, 0);
    EXPECT_EQ(p.sys.bonds.events.at(0).mode, dem::BondStatus::BrokenTension);
    // beta * kn_bar * I * theta * Rb / I = sigma_c  =>  theta = sigma_c / (beta kn_bar Rb).
    const double theta_expected = m.bond.tensile_strength_pa / (beta * p.kn_bar * p.rb);
    const double theta = s * w * p.sys.dt_s;
    EXPECT_NEAR(theta, theta_expected, 1.01 * w * p.sys.dt_s) << "beta " << beta;
  }
}

TEST(TwoSphere, ShearBreakAtMohrCoulombLimit) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 1e9;
  m.bond.cohesion_pa = 4e6;
  m.bond.friction_angle_rad = 30.0 * 3.14159265358979323846 / 180.0;
  Pair p = make_pair(m);
  // Pre-compress the bond to sigma_n = -2 MPa, then slide.
  const double dn = 2e6 / p.kn_bar;
  const int n = 100;
  drive(p, {-dn / (n * p.sys.dt_s), 0, 0}, {}, {}, n);
  const double sigma_n = p.sys.bonds.as<dem::bond::ParallelBondModel>().state[0].normal_force_n / p.area;
  ASSERT_NEAR(sigma_n, -2e6, 1e-6 * 2e6);
  const double v = 1e-3;
  p.sys.particles.velocity_mps[1] = {0, v, 0};
  const int s = steps_to_break(p, 1000000);
  ASSERT_GT(s, 0);
  EXPECT_EQ(p.sys.bonds.events.at(0).mode, dem::BondStatus::BrokenShear);
  const double tau_c = m.bond.cohesion_pa - sigma_n * std::tan(m.bond.friction_angle_rad);
  const double slip_expected = tau_c / p.ks_bar;
  const double slip = (s - 1) * v * p.sys.dt_s;  // forces use the slip before the step's move
  EXPECT_NEAR(slip, slip_expected, 1.01 * v * p.sys.dt_s + 1e-3 * slip_expected);
}

}  // namespace
