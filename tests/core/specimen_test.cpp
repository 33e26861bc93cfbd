// SPDX-License-Identifier: MIT
// Bulk behaviour of a small bonded specimen under uniaxial compression: scaling laws of a linear
// bonded-particle model and determinism across thread counts. One packing serves all cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem/genesis.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/mix.hpp"

namespace {

class Specimen : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dem::GenesisOptions o;
    o.geometry.width_m = o.geometry.height_m = 0.05;
    o.target_particles = 300;
    o.threads = 1;
    const auto table = dem::load_mix_table(dem::bundled_mix_table());
    density_ = table.find("Light N").density_kg_m3;
    packing_ = new dem::Packing(dem::generate_packing(table.find("Light N").fractions, o));
  }
  static void TearDownTestSuite() { delete packing_; }

  static dem::lab::UniaxialResult run(const dem::MaterialParams& m, int threads = 1, std::uint64_t seed = 1) {
    dem::lab::UniaxialOptions u;
    u.threads = threads;
    u.bond_seed = seed;
    u.keep_final_state = false;
    auto r = dem::lab::run_uniaxial(*packing_, density_, m, u);
    EXPECT_TRUE(r.ok) << r.message;
    EXPECT_TRUE(r.peak_found) << r.message;
    return r;
  }

  static inline dem::Packing* packing_ = nullptr;
  static inline double density_ = 0.0;
};

// The elastic response of a linear model is homogeneous of degree one in the stiffnesses.
TEST_F(Specimen, ModulusScalesLinearlyWithTheContactAndBondModuli) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 10e6;
  m.bond.cohesion_pa = 8.5e6;
  const auto base = run(m);
  m.contact.effective_modulus_pa *= 2.0;
  m.bond.effective_modulus_pa *= 2.0;
  m.wall.modulus_pa *= 2.0;
  const auto stiff = run(m);
  const double ratio = stiff.young_modulus_pa / base.young_modulus_pa;
  std::printf("[ measured ] E(2 E_c, 2 E_bar) / E = %.4f (base E = %.2f GPa)\n", ratio, base.young_modulus_pa / 1e9);
  EXPECT_NEAR(ratio, 2.0, 0.04);
}

// Scaling sigma_c and c together scales every bond failure stress; with linear springs and
// Coulomb friction the peak should follow almost proportionally (inertia and the locked-in
// isotropic stress are the only non-homogeneous terms).
TEST_F(Specimen, PeakStressScalesCloseToLinearlyWithTheBondStrengths) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 10e6;
  m.bond.cohesion_pa = 8.5e6;
  const auto base = run(m);
  m.bond.tensile_strength_pa *= 2.0;
  m.bond.cohesion_pa *= 2.0;
  const auto strong = run(m);
  const double ratio = strong.peak_stress_pa / base.peak_stress_pa;
  std::printf("[ measured ] peak(2 sigma_c, 2 c) / peak = %.4f (base peak = %.2f MPa)\n", ratio,
              base.peak_stress_pa / 1e6);
  EXPECT_NEAR(ratio, 2.0, 0.1);
}

TEST_F(Specimen, SameSeedIsBitIdenticalWithOneAndTwoThreads) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 10e6;
  m.bond.cohesion_pa = 8.5e6;
  m.bond.tensile_sdev_fraction = m.bond.cohesion_sdev_fraction = 0.2;
  const auto a = run(m, 1, 7);
  const auto b = run(m, 2, 7);
  EXPECT_EQ(a.peak_stress_pa, b.peak_stress_pa);  // bit-identical, not approximately equal
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.broken_tension, b.broken_tension);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t i = 0; i < a.curve.size(); ++i) ASSERT_EQ(a.curve[i].stress_pa, b.curve[i].stress_pa) << i;
  const auto c = run(m, 1, 8);
  EXPECT_NE(a.peak_stress_pa, c.peak_stress_pa);
}

TEST_F(Specimen, BrittleCurveWithAClearPeakAndQuasiStaticLoading) {
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 10e6;
  m.bond.cohesion_pa = 8.5e6;
  const auto r = run(m);
  EXPECT_GT(r.peak_stress_pa, 3e6);
  EXPECT_LT(r.platen_imbalance_at_peak, 0.05);
  EXPECT_GT(r.poisson_ratio, 0.0);
  EXPECT_LT(r.poisson_ratio, 0.5);
  EXPECT_GT(r.broken_tension + r.broken_shear, 0u);
  EXPECT_LT(r.curve.back().stress_pa, 0.7 * r.peak_stress_pa + 1.0);
}

}  // namespace
