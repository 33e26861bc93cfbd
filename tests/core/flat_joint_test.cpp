// SPDX-License-Identifier: MIT
// Two spheres joined by a flat joint (Potyondy 2012) against closed forms: interface normal, shear and
// bending stiffness (kn A, ks A, kn sum A_e y_e^2), the outermost element failing first in tension,
// partial moment capacity after it, a broken interface carrying no tension but resisting relative
// rotation under compression (a broken parallel bond does not), Coulomb sliding; an undamped flat-jointed
// cluster keeps its energy; 1 and 2 threads give bit-identical runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dem/bond/flat_joint.hpp"
#include "dem/random.hpp"
#include "dem/system.hpp"
#include "support/drive_pair.hpp"
#include "dem/units.hpp"

namespace {

using dem::Vec3;
constexpr double kR = 1e-3;
constexpr double kRho = 2650.0;
constexpr double kPi = dem::units::kPi;

dem::MaterialParams flat_joint_material() {
  dem::MaterialParams m;
  m.bond_model = dem::bond::BondModelKind::FlatJoint;
  m.local_damping = 0.0;
  m.flat_joint.tensile_strength_pa = 1e12;
  m.flat_joint.cohesion_pa = 1e12;
  return m;
}

struct Pair {
  dem::System sys;
  double kn = 0.0, ks = 0.0, area = 0.0, rfj = 0.0;
};

Pair make_pair(const dem::MaterialParams& m) {
  Pair p;
  p.sys.material = m;
  p.sys.particles.add({0, 0, 0}, kR, kRho);
  p.sys.particles.add({2 * kR, 0, 0}, kR, kRho);
  p.sys.particles.kinematic = {1, 1};
  p.sys.threads = 1;
  EXPECT_EQ(p.sys.install_bonds(1e-9, 5), 1u);
  p.sys.dt_s = p.sys.critical_time_step();
  p.rfj = m.flat_joint.radius_multiplier * kR;
  p.kn = m.flat_joint.effective_modulus_pa / (2 * kR);  // E* / (Ri + Rj)
  p.ks = p.kn / m.flat_joint.stiffness_ratio;
  p.area = kPi * p.rfj * p.rfj;
  return p;
}

// Drives for n steps, then evaluates the forces at rest.
void drive(Pair& p, Vec3 vj, Vec3 wi, Vec3 wj, int n) { demcal::test::drive_pair(p.sys, vj, wi, wj, n); }

// Bending by opposite spins about z (contact point at rest): relative rotation w n dt about z.
void bend(Pair& p, double w, int n) { drive(p, {}, {0, 0, -0.5 * w}, {0, 0, 0.5 * w}, n); }

// Centroid of an annular sector (closed form): 2/3 (r2^3 - r1^3)/(r2^2 - r1^2) sin(d/2)/(d/2).
double centroid(double r1, double r2, double d) {
  return 2.0 / 3.0 * (r2 * r2 * r2 - r1 * r1 * r1) / (r2 * r2 - r1 * r1) * std::sin(0.5 * d) / (0.5 * d);
}

// Bending stiffness kn sum A_e y_e^2 of N_r rings x N_alpha (>= 3) sectors: each ring gives A_ring rho^2 / 2.
double bending_stiffness(const Pair& p, int nr, int na) {
  double s = 0.0;
  for (int a = 0; a < nr; ++a) {
    const double r1 = p.rfj * a / nr, r2 = p.rfj * (a + 1) / nr;
    const double rho = centroid(r1, r2, 2 * kPi / na);
    s += kPi * (r2 * r2 - r1 * r1) * rho * rho / 2.0;
  }
  return p.kn * s;
}

TEST(FlatJoint, InterfaceNormalStiffnessIsKnTimesArea) {
  Pair p = make_pair(flat_joint_material());
  const int n = 100;
  const double v = 1e-4;
  drive(p, {v, 0, 0}, {}, {}, n);
  const double stretch = v * p.sys.dt_s * n;
  const double expect = p.kn * p.area * stretch;
  EXPECT_NEAR(p.sys.last_force(0).x, expect, 1e-9 * expect);
  EXPECT_NEAR(p.sys.last_force(1).x, -expect, 1e-9 * expect);
  EXPECT_NEAR(p.sys.energies().bond_strain_j, 0.5 * expect * stretch, 1e-8 * expect * stretch);
}

TEST(FlatJoint, InterfaceShearStiffnessIsKsTimesArea) {
  Pair p = make_pair(flat_joint_material());
  const int n = 100;
  const double v = 1e-4;
  drive(p, {0, v, 0}, {}, {}, n);
  const double expect = p.ks * p.area * v * p.sys.dt_s * n;
  EXPECT_NEAR(p.sys.last_force(0).y, expect, 1e-6 * expect);
}

TEST(FlatJoint, BendingStiffnessIsKnTimesSumOfElementAreaTimesLeverSquared) {
  for (auto [nr, na] : {std::pair{1, 3}, std::pair{2, 4}, std::pair{3, 8}}) {
    dem::MaterialParams m = flat_joint_material();
    m.flat_joint.radial_elements = nr;
    m.flat_joint.circumferential_elements = na;
    Pair p = make_pair(m);
    const int n = 100;
    const double w = 1.0;
    bend(p, w, n);
    const double theta = w * p.sys.dt_s * n;
    const double expect = bending_stiffness(p, nr, na) * theta;
    EXPECT_NEAR(p.sys.last_torque(0).z, expect, 1e-6 * expect) << nr << " x " << na;
    EXPECT_NEAR(p.sys.last_torque(1).z, -expect, 1e-6 * expect);
    EXPECT_NEAR(dem::norm(p.sys.last_force(0)), 0.0, 1e-9 * expect / kR);
  }
  // One central element (N_r = N_alpha = 1) carries no moment: the moment comes from element lever arms.
  dem::MaterialParams m = flat_joint_material();
  m.flat_joint.circumferential_elements = 1;
  Pair p = make_pair(m);
  bend(p, 1.0, 100);
  EXPECT_EQ(p.sys.last_torque(0).z, 0.0);
}

TEST(FlatJoint, OutermostTensileElementBreaksFirstAndTheRestKeepsAThirdOfTheMoment) {
  dem::MaterialParams m = flat_joint_material();  // PFC default 1 x 3 elements
  m.flat_joint.tensile_strength_pa = 5e6;
  Pair p = make_pair(m);
  const auto& fj = p.sys.bonds.as<dem::bond::FlatJointModel>();
  // The element at the most negative y opens under a positive rotation about z (u = -theta y).
  std::size_t outer = 0;
  for (std::size_t e = 0; e < fj.ne; ++e)
    if (fj.element_offset(0, e, {1, 0, 0}).y < fj.element_offset(0, outer, {1, 0, 0}).y) outer = e;
  p.sys.step();
  double before = 0.0;
  int steps = 0;
  while (p.sys.bonds.events.empty() && steps < 100000) {
    before = p.sys.last_torque(0).z;
    bend(p, 1.0, 1);
    steps += 2;
  }
  ASSERT_EQ(p.sys.bonds.events.size(), 1u);
  EXPECT_EQ(p.sys.bonds.events[0].element, outer);
  EXPECT_EQ(p.sys.bonds.events[0].mode, dem::BondStatus::BrokenTension);
  EXPECT_EQ(p.sys.bonds.status[0], dem::BondStatus::Intact);  // two elements still bonded
  EXPECT_TRUE(p.sys.bonds.engaged[0]);
  // Before: kn theta (3/2) A_e rho^2; after, the two compressed elements: kn theta 2 A_e (rho/2)^2.
  const double after = p.sys.last_torque(0).z;
  EXPECT_GT(before, 0.0);
  EXPECT_NEAR(after / before, 1.0 / 3.0, 0.01);
}

TEST(FlatJoint, BrokenInterfaceCarriesNoTensionButResistsRotationUnderCompression) {
  dem::MaterialParams m = flat_joint_material();
  m.flat_joint.bonded_fraction = 0.0;  // a slit interface: every element unbonded, closed
  m.flat_joint.slit_fraction = 1.0;
  {
    Pair p = make_pair(m);
    EXPECT_EQ(p.sys.bonds.status[0], dem::BondStatus::Unbonded);
    drive(p, {1e-4, 0, 0}, {}, {}, 100);  // pulled apart
    EXPECT_EQ(p.sys.last_force(0).x, 0.0);
  }
  Pair p = make_pair(m);
  const int n = 100;
  drive(p, {-1e-3, 0, 0}, {}, {}, n);  // pressed by delta
  const double delta = 1e-3 * p.sys.dt_s * n;
  EXPECT_NEAR(p.sys.last_force(0).x, -p.kn * p.area * delta, 1e-6 * p.kn * p.area * delta);
  // Rotation small enough that every element stays closed: the interface is as stiff as a bonded one.
  const double w = 0.2 * delta / (p.rfj * p.sys.dt_s * n);
  bend(p, w, n);
  const double theta = w * p.sys.dt_s * n;
  const double kb = bending_stiffness(p, 1, 3);
  EXPECT_NEAR(p.sys.last_torque(0).z, kb * theta, 1e-3 * kb * theta);

  // The parallel bond, broken, leaves a linear contact: the same compression and rotation meet no moment.
  dem::MaterialParams pm;
  pm.local_damping = 0.0;
  pm.bond.tensile_strength_pa = 1.0;  // breaks at the first stretch
  dem::System s;
  s.material = pm;
  s.particles.add({0, 0, 0}, kR, kRho);
  s.particles.add({2 * kR, 0, 0}, kR, kRho);
  s.particles.kinematic = {1, 1};
  s.threads = 1;
  ASSERT_EQ(s.install_bonds(1e-9, 5), 1u);
  s.dt_s = p.sys.dt_s;
  s.particles.velocity_mps[1] = {1e-4, 0, 0};
  s.run(10);
  ASSERT_EQ(s.bonds.status[0], dem::BondStatus::BrokenTension);
  s.particles.velocity_mps[1] = {-1e-3 * (n + 1) / n, 0, 0};  // back and pressed by about delta
  s.run(static_cast<std::uint64_t>(n));
  s.particles.velocity_mps[1] = {};
  s.particles.angular_velocity_radps = {{0, 0, -0.5 * w}, {0, 0, 0.5 * w}};
  s.run(static_cast<std::uint64_t>(n));
  s.particles.angular_velocity_radps = {{}, {}};
  s.step();
  ASSERT_LT(s.last_force(0).x, 0.0);  // in compression
  EXPECT_LT(std::fabs(s.last_torque(0).z), 1e-9 * kb * theta);
}

TEST(FlatJoint, BrokenInterfaceSlidesAtMuTimesNormalForce) {
  dem::MaterialParams m = flat_joint_material();
  m.flat_joint.bonded_fraction = 0.0;
  m.flat_joint.slit_fraction = 1.0;
  m.flat_joint.friction = 0.4;
  Pair p = make_pair(m);
  drive(p, {-1e-3, 0, 0}, {}, {}, 100);
  const double normal = -p.sys.last_force(0).x;
  ASSERT_GT(normal, 0.0);
  drive(p, {0, 0.05, 0}, {}, {}, 200);  // slides far beyond the elastic shear limit
  // In the current contact frame (the slide tilts the normal slightly and opens the joint a little).
  const auto& x = p.sys.particles.position_m;
  const Vec3 n = (x[1] - x[0]) * (1.0 / dem::norm(x[1] - x[0]));
  const Vec3 f = p.sys.last_force(0);
  const double fn = -dem::dot(f, n), ft = dem::norm(f + n * fn);
  EXPECT_GT(fn, 0.9 * normal);
  EXPECT_NEAR(ft, 0.4 * fn, 1e-9 * fn);
}

TEST(FlatJoint, BondedElementBreaksInShearAtCohesion) {
  dem::MaterialParams m = flat_joint_material();
  m.flat_joint.cohesion_pa = 2e6;
  Pair p = make_pair(m);
  int steps = 0;
  while (p.sys.bonds.events.empty() && steps < 100000) {
    drive(p, {0, 1e-3, 0}, {}, {}, 1);
    steps += 2;
  }
  ASSERT_FALSE(p.sys.bonds.events.empty());
  EXPECT_EQ(p.sys.bonds.events[0].mode, dem::BondStatus::BrokenShear);
  // Uniform shear: every element reaches tau = c in the same step; the interface is then fully broken.
  EXPECT_EQ(p.sys.bonds.events.size(), 3u);
  EXPECT_EQ(p.sys.bonds.status[0], dem::BondStatus::BrokenShear);
}

dem::System flat_jointed_cluster(int threads, double strength_pa, double slit_fraction = 0.1) {
  dem::System s;
  s.threads = threads;
  s.material = flat_joint_material();
  s.material.flat_joint.tensile_strength_pa = strength_pa;
  s.material.flat_joint.cohesion_pa = strength_pa;
  s.material.flat_joint.tensile_sdev_fraction = 0.3;
  s.material.flat_joint.slit_fraction = slit_fraction;
  s.material.flat_joint.bonded_fraction = 1.0 - slit_fraction;
  s.material.contact.friction = 0.0;
  dem::Rng rng(11, "cluster");
  const double r = 1e-3;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        const auto id = s.particles.add({2 * r * i, 2 * r * j, 2 * r * k}, r * (0.97 + 0.03 * rng.uniform()), 2650);
        s.particles.velocity_mps[id] = {rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)};
        s.particles.angular_velocity_radps[id] = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
      }
  s.install_bonds(0.1 * r, 3);
  s.dt_s = s.critical_time_step(0.1, 6);
  return s;
}

TEST(FlatJoint, EnergyOfUndampedClusterStaysWithinOnePercent) {
  dem::System s = flat_jointed_cluster(1, 1e12, 0.0);  // all bonded: no friction to dissipate
  ASSERT_GT(s.bonds.size(), 200u);
  s.step();
  const double e0 = s.energies().total();
  double emin = e0, emax = e0;
  for (int k = 0; k < 50; ++k) {
    s.run(200);
    const double e = s.energies().total();
    emin = std::min(emin, e);
    emax = std::max(emax, e);
  }
  ASSERT_TRUE(s.health().ok) << s.health().message;
  EXPECT_LT((emax - emin) / e0, 1e-2) << "min " << emin << " max " << emax << " J";
  EXPECT_GT(s.energies().bond_strain_j, 0.0);
}

TEST(FlatJoint, OneAndTwoThreadsGiveBitIdenticalRuns) {
  // Weak enough that elements break during the run.
  dem::System a = flat_jointed_cluster(1, 2e5), b = flat_jointed_cluster(2, 2e5);
  for (auto* s : {&a, &b}) {
    for (auto& v : s->particles.velocity_mps) v *= 30.0;
    s->run(800);
  }
  ASSERT_GT(a.bonds.events.size(), 0u);
  ASSERT_EQ(a.bonds.events.size(), b.bonds.events.size());
  for (std::size_t k = 0; k < a.bonds.events.size(); ++k) {
    EXPECT_EQ(a.bonds.events[k].bond, b.bonds.events[k].bond);
    EXPECT_EQ(a.bonds.events[k].element, b.bonds.events[k].element);
  }
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    EXPECT_EQ(a.particles.position_m[i].x, b.particles.position_m[i].x);
    EXPECT_EQ(a.particles.position_m[i].y, b.particles.position_m[i].y);
    EXPECT_EQ(a.particles.position_m[i].z, b.particles.position_m[i].z);
  }
}

TEST(FlatJoint, FractionsChooseTheContactTypesAndStrengthsAreDeterministic) {
  dem::System a = flat_jointed_cluster(1, 1e7), b = flat_jointed_cluster(1, 1e7);
  const auto& fa = a.bonds.as<dem::bond::FlatJointModel>();
  const auto& fb = b.bonds.as<dem::bond::FlatJointModel>();
  ASSERT_EQ(fa.tensile_pa.size(), fb.tensile_pa.size());
  for (std::size_t k = 0; k < fa.tensile_pa.size(); ++k) EXPECT_EQ(fa.tensile_pa[k], fb.tensile_pa[k]);
  const double slit = static_cast<double>(a.bonds.count(dem::BondStatus::Unbonded)) / a.bonds.size();
  EXPECT_NEAR(slit, 0.1, 0.05);  // 300 contacts: 3 sigma of a binomial
}

}  // namespace
