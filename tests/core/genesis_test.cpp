// SPDX-License-Identifier: MIT
// Grading sampling and specimen genesis (Potyondy & Cundall 2004 procedure; seed 000 Table 1 gradings).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "dem/error.hpp"
#include "dem/genesis.hpp"
#include "dem/grading.hpp"
#include "dem/mix.hpp"
#include "dem/units.hpp"

namespace {

using dem::units::kMillimetre;

std::vector<dem::SieveFraction> gravel_c() {  // seed 000 Table 1, Gravel C
  return {{0.0, 0.5 * kMillimetre, 40}, {0.5 * kMillimetre, 4 * kMillimetre, 30},
          {4 * kMillimetre, 8 * kMillimetre, 15}, {8 * kMillimetre, 16 * kMillimetre, 15}};
}

TEST(Grading, FinesBelowTheCutOffAreLumpedIntoTheBinder) {
  const auto d = dem::size_distribution(gravel_c(), 2 * kMillimetre);
  // 0/0.5 (40 %) and 0.5..2 of the 0.5/4 fraction (30 % * 1.5/3.5) are not particles.
  EXPECT_NEAR(d.lumped_mass_percent, 40 + 30 * 1.5 / 3.5, 1e-9);
  ASSERT_EQ(d.bands.size(), 3u);
  EXPECT_DOUBLE_EQ(d.bands[0].lower_m, 2 * kMillimetre);
  double mass = 0.0;
  for (const auto& b : d.bands) mass += b.mass_share;
  EXPECT_NEAR(mass, 1.0, 1e-12);
}

TEST(Grading, SampledDiametersReproduceTheMassFractions) {
  const auto d = dem::size_distribution(gravel_c(), 2 * kMillimetre);
  dem::Rng rng(5, "test");
  std::vector<double> vol(d.bands.size(), 0.0);
  double total = 0.0;
  for (int k = 0; k < 400000; ++k) {
    const double x = d.sample_diameter(rng);
    const double v = x * x * x;
    for (std::size_t b = 0; b < d.bands.size(); ++b)
      if (x >= d.bands[b].lower_m && x <= d.bands[b].upper_m) vol[b] += v;
    total += v;
  }
  for (std::size_t b = 0; b < d.bands.size(); ++b)
    EXPECT_NEAR(vol[b] / total, d.bands[b].mass_share, 0.01) << "band " << b;
}

TEST(Grading, NothingAboveTheCutOffIsAnInputError) {
  EXPECT_THROW((void)dem::size_distribution({{0.0, 0.5 * kMillimetre, 100}}, 2 * kMillimetre), dem::InputError);
}

TEST(Genesis, SmallCubeReachesTheIsotropicStressAndTheBulkDensity) {
  dem::GenesisOptions o;
  o.geometry.width_m = o.geometry.height_m = 0.05;
  o.target_particles = 300;
  o.threads = 1;
  const auto table = dem::load_mix_table(dem::bundled_mix_table());
  const dem::Mix& mix = table.find("Light N");
  const dem::Packing p = dem::generate_packing(mix.fractions, o);
  EXPECT_GE(p.radius_m.size(), 270u);  // a few floaters may go
  EXPECT_LE(p.radius_m.size(), 300u);
  EXPECT_GT(p.porosity, 0.30);
  EXPECT_LT(p.porosity, 0.46);
  EXPECT_NEAR(p.isotropic_stress_pa, o.isotropic_stress_pa, o.isotropic_tolerance * o.isotropic_stress_pa);
  for (std::size_t i = 0; i < p.position_m.size(); ++i) {
    EXPECT_GT(p.position_m[i].x, p.box_min_m.x);
    EXPECT_LT(p.position_m[i].z, p.box_max_m.z);
  }
  // Mass of the particles equals the measured bulk density times the specimen volume.
  const double rho_p = dem::particle_density_for(p, mix.density_kg_m3);
  EXPECT_NEAR(rho_p * p.solid_volume_m3, mix.density_kg_m3 * 0.05 * 0.05 * 0.05, 1e-9);
  EXPECT_EQ(p.key, dem::packing_key(mix.fractions, o));
  o.seed = 2;
  EXPECT_NE(p.key, dem::packing_key(mix.fractions, o));
}

TEST(Genesis, CylinderParticlesStayInsideTheMantle) {
  dem::GenesisOptions o;
  o.geometry = {dem::Shape::Cylinder, 0.05, 0.1};
  o.target_particles = 300;
  o.threads = 1;
  const auto table = dem::load_mix_table(dem::bundled_mix_table());
  const dem::Packing p = dem::generate_packing(table.find("Light N").fractions, o);
  const double R = p.box_max_m.x;  // cylinder radius after genesis
  EXPECT_NEAR(R, 0.025, 1e-12);    // the vessel keeps its nominal size
  for (std::size_t i = 0; i < p.position_m.size(); ++i) {
    const double rr = std::hypot(p.position_m[i].x - p.box_min_m.x, p.position_m[i].y - p.box_min_m.y);
    EXPECT_LT(rr + p.radius_m[i], R + 0.05 * p.radius_m[i]) << i;  // overlap with the mantle stays small
  }
  EXPECT_NEAR(p.vessel_volume_m3, 3.14159265358979 * 0.025 * 0.025 * 0.1, 1e-12);
}

}  // namespace
