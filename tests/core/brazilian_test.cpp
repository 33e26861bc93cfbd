// SPDX-License-Identifier: MIT
// Brazilian test of a small bonded disc (50 mm x 25 mm, ~800 particles): the elastic stress at the
// centre seen by a measurement sphere against the Hertz disc solution, the splitting failure with
// its strength from 2F/(pi D t), and bit-identical results with 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem/error.hpp"
#include "dem/genesis.hpp"
#include "dem/lab/brazilian.hpp"
#include "dem/mix.hpp"
#include "dem/units.hpp"

namespace {

class Brazilian : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dem::GenesisOptions o;
    o.geometry.shape = dem::Shape::Cylinder;
    o.geometry.width_m = 0.05;
    o.geometry.height_m = 0.025;
    o.target_particles = 800;
    o.threads = 1;
    const auto table = dem::load_mix_table(dem::bundled_mix_table());
    density_ = table.find("Light N").density_kg_m3;
    packing_ = new dem::Packing(dem::generate_packing(table.find("Light N").fractions, o));
  }
  static void TearDownTestSuite() { delete packing_; }

  static inline dem::Packing* packing_ = nullptr;
  static inline double density_ = 0.0;
};

TEST(BrazilianClosedForm, HertzDiscSolutionAtTheCentreAndOnTheLoadedDiameter) {
  const double f = 1000.0, d = 0.05, t = 0.025, k = f / (dem::units::kPi * d * t);
  const auto c = dem::lab::brazilian_elastic_stress(f, d, t, 0.0, 0.0);
  EXPECT_NEAR(c.yy, 2.0 * k, 1e-9 * k);   // tension across the loaded diameter
  EXPECT_NEAR(c.xx, -6.0 * k, 1e-9 * k);  // compression along it
  for (double x : {-0.02, -0.01, 0.005, 0.015}) EXPECT_NEAR(dem::lab::brazilian_elastic_stress(f, d, t, x, 0.0).yy, 2.0 * k, 1e-9 * k);
  // Traction-free rim away from the load points: sigma . n = 0.
  for (double th : {0.4, 1.2, 2.0}) {
    const double x = 0.5 * d * std::cos(th), y = 0.5 * d * std::sin(th);
    const auto s = dem::lab::brazilian_elastic_stress(f, d, t, x, y);
    EXPECT_NEAR(s.xx * std::cos(th) + s.xy * std::sin(th), 0.0, 1e-9 * k);
    EXPECT_NEAR(s.xy * std::cos(th) + s.yy * std::sin(th), 0.0, 1e-9 * k);
  }
  // Averaged over a small sphere the field tends to the point value.
  const auto small = dem::lab::brazilian_elastic_stress_in_sphere(f, d, t, 0.0, 0.0, 1e-4);
  EXPECT_NEAR(small.yy / c.yy, 1.0, 1e-4);
}

// Elastic disc (unbreakable bonds) loaded to a small closure: the stress in a sphere of radius t/2
// at the centre against the Hertz solution averaged over the same sphere at the same platen force.
TEST_F(Brazilian, CentreStressOfAnElasticDiscMatchesTheHertzSolution) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = m.bond.cohesion_pa = 1e11;  // elastic: the largest valid strength, never reached
  dem::lab::BrazilianOptions opt;
  opt.threads = 1;
  opt.loading_rate_per_s = 0.5;
  opt.max_strain = 1.5e-4;
  opt.measure_spheres = 1;
  opt.keep_final_state = false;
  const auto r = dem::lab::run_brazilian(*packing_, density_, m, opt);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_FALSE(r.peak_found);
  EXPECT_EQ(r.broken_tension + r.broken_shear, 0u);
  ASSERT_EQ(r.profile.spheres.size(), 1u);
  const auto& sp = r.profile.spheres[0];
  const auto& st = r.profile.stress[0];
  const double cx = packing_->box_min_m.x, cy = packing_->box_min_m.y;
  const auto el = dem::lab::brazilian_elastic_stress_in_sphere(r.profile.load_n, r.diameter_m, r.thickness_m,
                                                              sp.centre_m.x - cx, sp.centre_m.y - cy, sp.radius_m);
  const double k = r.profile.load_n / (dem::units::kPi * r.diameter_m * r.thickness_m);
  std::printf("[ measured ] F = %.1f N, sphere r = %.1f mm (%zu particles): yy %.3f MPa (Hertz %.3f, point %.3f), "
              "xx %.3f MPa (Hertz %.3f, point %.3f), zz %.3f MPa; ratios yy %.3f xx %.3f\n",
              r.profile.load_n, sp.radius_m * 1e3, st.particles, st.stress_pa(1, 1) / 1e6, el.yy / 1e6, 2 * k / 1e6,
              st.stress_pa(0, 0) / 1e6, el.xx / 1e6, -6 * k / 1e6, st.stress_pa(2, 2) / 1e6,
              st.stress_pa(1, 1) / el.yy, st.stress_pa(0, 0) / el.xx);
  EXPECT_GT(st.particles, 60u);
  EXPECT_GT(st.stress_pa(1, 1), 0.0);  // tension across the loaded diameter
  // Measured (seed 1, 0.5 /s): yy +8.2 %, xx +15.4 % (the packing of genesis v6 and the step's force
  // blocks; the realisation before them gave +1.1 % and +10.3 %: one sphere of ~140 particles scatters
  // by that much from packing to packing).
  EXPECT_NEAR(st.stress_pa(1, 1) / el.yy, 1.0, 0.12);
  EXPECT_NEAR(st.stress_pa(0, 0) / el.xx, 1.0, 0.20);
  EXPECT_LT(r.platen_imbalance_at_peak, 0.05);
}

// One run gives the failure checks; a second with 2 threads must be bit-identical to it.
TEST_F(Brazilian, DiscSplitsAtAClearPeakAndIsBitIdenticalWithOneAndTwoThreads) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 10e6;
  m.bond.cohesion_pa = 8.5e6;
  m.bond.tensile_sdev_fraction = m.bond.cohesion_sdev_fraction = 0.2;
  dem::lab::BrazilianOptions opt;
  opt.loading_rate_per_s = 0.5;  // 1 /s gives a platen imbalance of 5.6 % on this disc
  opt.keep_final_state = false;
  opt.measure_spheres = 3;
  opt.threads = 1;
  const auto r = dem::lab::run_brazilian(*packing_, density_, m, opt);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(r.peak_found) << r.message;
  std::printf("[ measured ] sigma_t %.3f MPa (bond sigma_c 10 MPa), F %.1f N, closure at peak %.4f mm, imbalance %.2f %%, "
              "broken %zu tension / %zu shear, %llu steps\n",
              r.tensile_strength_pa / 1e6, r.peak_force_n, r.displacement_at_peak_m * 1e3,
              100 * r.platen_imbalance_at_peak, r.broken_tension, r.broken_shear, static_cast<unsigned long long>(r.steps));
  EXPECT_DOUBLE_EQ(r.tensile_strength_pa, 2.0 * r.peak_force_n / (dem::units::kPi * r.diameter_m * r.thickness_m));
  EXPECT_NEAR(r.diameter_m, 0.05, 0.005);
  EXPECT_NEAR(r.thickness_m, 0.025, 0.0025);
  EXPECT_GT(r.tensile_strength_pa, 0.02 * m.bond.tensile_strength_pa);
  EXPECT_LT(r.tensile_strength_pa, m.bond.tensile_strength_pa);
  EXPECT_LT(r.platen_imbalance_at_peak, 0.05);
  EXPECT_GT(r.broken_tension + r.broken_shear, 0u);
  EXPECT_LT(r.curve.back().force_n, 0.7 * r.peak_force_n + 1e-9);
  ASSERT_EQ(r.profile.stress.size(), 3u);
  EXPECT_GT(r.profile.stress[1].stress_pa(1, 1), 0.0);  // tension across the loaded diameter at the centre

  opt.threads = 2;
  const auto b = dem::lab::run_brazilian(*packing_, density_, m, opt);
  ASSERT_TRUE(b.ok) << b.message;
  EXPECT_EQ(r.peak_force_n, b.peak_force_n);  // bit-identical, not approximately equal
  EXPECT_EQ(r.steps, b.steps);
  EXPECT_EQ(r.broken_tension, b.broken_tension);
  ASSERT_EQ(r.curve.size(), b.curve.size());
  for (std::size_t i = 0; i < r.curve.size(); ++i) ASSERT_EQ(r.curve[i].force_n, b.curve[i].force_n) << i;
  ASSERT_EQ(b.profile.stress.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(r.profile.stress[k].stress_pa.v, b.profile.stress[k].stress_pa.v);
}

// Checked before any particle is touched, so an empty packing serves.
TEST(BrazilianInput, ACubeOrANegativeRateIsRefused) {
  dem::MaterialParams m;
  dem::lab::BrazilianOptions opt;
  dem::Packing p;
  p.geometry.shape = dem::Shape::Cube;
  EXPECT_THROW((void)dem::lab::run_brazilian(p, 2000.0, m, opt), dem::InputError);
  p.geometry.shape = dem::Shape::Cylinder;
  opt.loading_rate_per_s = -1.0;
  EXPECT_THROW((void)dem::lab::run_brazilian(p, 2000.0, m, opt), dem::InputError);
  opt.loading_rate_per_s = 0.05;
  EXPECT_THROW((void)dem::lab::run_brazilian(p, -1.0, m, opt), dem::InputError);
  opt.jaw_radius_ratio = 0.8;  // a jaw narrower than the disc
  EXPECT_FALSE(opt.validate().empty());
  EXPECT_THROW((void)dem::lab::run_brazilian(p, 2000.0, m, opt), dem::InputError);
}

// Curved ISRM jaws (radius 1.5 R): placed so that no particle pierces them, so the load starts from
// zero; the load spreads over an arc instead of entering through the one or two particles a flat
// platen touches, so the disc carries more before it fails (ISRM 1978's reason for the jaws). Same
// disc, bonds and rate as the flat case; the stress is still 2F / (pi D t) with F along the load.
TEST_F(Brazilian, CurvedJawsStartUnloadedAndCarryMoreThanFlatPlatens) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 10e6;
  m.bond.cohesion_pa = 8.5e6;
  dem::lab::BrazilianOptions opt;
  opt.loading_rate_per_s = 0.5;
  opt.keep_final_state = false;
  opt.threads = 1;
  const auto flat = dem::lab::run_brazilian(*packing_, density_, m, opt);
  opt.jaw_radius_ratio = 1.5;
  const auto jaws = dem::lab::run_brazilian(*packing_, density_, m, opt);
  ASSERT_TRUE(flat.ok && jaws.ok) << flat.message << jaws.message;
  ASSERT_TRUE(jaws.peak_found) << jaws.message;
  std::printf("[ measured ] sigma_t flat %.3f MPa, curved jaws %.3f MPa; break distance / R %.2f vs %.2f; imbalance %.2f %%\n",
              flat.tensile_strength_pa / 1e6, jaws.tensile_strength_pa / 1e6, flat.break_distance_along_load,
              jaws.break_distance_along_load, 100 * jaws.platen_imbalance_at_peak);
  ASSERT_FALSE(jaws.curve.empty());
  EXPECT_LT(jaws.curve.front().force_n, 0.01 * jaws.peak_force_n) << "a jaw pierced a particle at the start";
  EXPECT_GT(jaws.tensile_strength_pa, flat.tensile_strength_pa);
  EXPECT_LT(jaws.platen_imbalance_at_peak, 0.05);
  // Breaks lie inside the disc: |x - centre| / R within [0, 1] plus a particle radius; the peak's median
  // (breaks up to the peak only) is NaN only when none broke by then.
  EXPECT_GE(jaws.break_distance_along_load, 0.0);
  EXPECT_LE(jaws.break_distance_along_load, 1.1);
  if (!std::isnan(jaws.break_distance_at_peak)) {
    EXPECT_GE(jaws.break_distance_at_peak, 0.0);
    EXPECT_LE(jaws.break_distance_at_peak, 1.1);
  }
  EXPECT_DOUBLE_EQ(jaws.tensile_strength_pa, 2.0 * jaws.peak_force_n / (dem::units::kPi * jaws.diameter_m * jaws.thickness_m));
}

}  // namespace
