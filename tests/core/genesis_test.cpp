// SPDX-License-Identifier: MIT
// Grading sampling and specimen genesis (Potyondy & Cundall 2004 procedure; [GyurkoNemes2018] Table 1 gradings).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
#include <numeric>
#include <string>

#include "dem/config.hpp"
#include "dem/error.hpp"
#include "dem/genesis.hpp"
#include "dem/grading.hpp"
#include "dem/mix.hpp"
#include "dem/units.hpp"

namespace {

using dem::units::kMillimetre;

std::vector<dem::SieveFraction> gravel_c() {  // [GyurkoNemes2018] Table 1, Gravel C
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

// The fine level (Gravel A, ~100,000 particles) ran out of steps in the isotropic stage: after 40,000
// steps its mean wall stress was 0.047 MPa against the band 0.05-0.15 MPa (the affine servo creeps up to
// the stress of a large, widely graded packing near jamming). A step budget this small packing cannot
// meet stands in for it: before the extension it failed with "no equilibrium at the isotropic stress";
// now the secant servo's extension installs the stress and brings the packing to rest.
TEST(Genesis, APackingNotAtRestAtTheStepLimitGetsTheSecantExtension) {
  dem::GenesisOptions o;
  o.geometry.width_m = o.geometry.height_m = 0.05;
  o.target_particles = 300;
  o.threads = 1;
  o.max_relax_steps = 250;
  const auto table = dem::load_mix_table(dem::bundled_mix_table());
  const dem::Packing p = dem::generate_packing(table.find("Light N").fractions, o);
  EXPECT_NEAR(p.isotropic_stress_pa, o.isotropic_stress_pa, o.isotropic_tolerance * o.isotropic_stress_pa);
  EXPECT_LT(p.unbalanced_force_ratio, 1.5 * o.equilibrium_ratio);
  EXPECT_GE(p.radius_m.size(), 270u);
  dem::GenesisOptions d = o;
  d.max_relax_steps = 40000;
  EXPECT_NE(p.key, dem::packing_key(table.find("Light N").fractions, d)) << "the budget is in the key";
  o.max_relax_steps = 100;
  EXPECT_THROW((void)dem::generate_packing(table.find("Light N").fractions, o), dem::InputError);
}

// Before the fix this packing stopped at step 105 of the radius expansion ("runaway kinetic energy"):
// a 30 mm cube of 2,000 Gravel A particles (size ratio 8) holds a few large particles drawn late,
// which found no free place in 200 tries and were put down overlapping their neighbours. The same
// failure as the 50 mm, 10,000-particle cube (seed 1) and the fine level, at a size a test can run.
TEST(Genesis, LargeParticlesDrawnLateFindAFreePlaceAndTheExpansionStaysCalm) {
  dem::GenesisOptions o;
  o.geometry.width_m = o.geometry.height_m = 0.03;
  o.target_particles = 2000;
  o.seed = 8;
  o.threads = 1;
  const auto table = dem::load_mix_table(dem::bundled_mix_table());
  const dem::Packing p = dem::generate_packing(table.find("Gravel A").fractions, o);
  double rmin = 1.0, rmax = 0.0;
  for (double r : p.radius_m) rmin = std::min(rmin, r), rmax = std::max(rmax, r);
  EXPECT_GT(rmax / rmin, 6.0) << "the wide size range that made placement hard";
  EXPECT_GE(p.radius_m.size(), 1900u);
  EXPECT_NEAR(p.isotropic_stress_pa, o.isotropic_stress_pa, o.isotropic_tolerance * o.isotropic_stress_pa);
  EXPECT_GT(p.porosity, 0.30);
  EXPECT_LT(p.porosity, 0.46);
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

// Floater treatment (Potyondy & Cundall 2004, floater elimination). One 300-particle cube per policy
// and thread count, shared by the cases below.
class Floaters : public ::testing::Test {
 protected:
  static dem::GenesisOptions options(dem::FloaterPolicy policy, int threads, std::uint64_t seed = 1) {
    dem::GenesisOptions o;
    o.seed = seed;
    o.geometry.width_m = o.geometry.height_m = 0.05;
    o.target_particles = 300;
    o.floaters = policy;
    o.threads = threads;
    return o;
  }
  static const dem::Packing& packing(dem::FloaterPolicy policy, int threads, std::uint64_t seed = 1) {
    static const auto table = dem::load_mix_table(dem::bundled_mix_table());
    static std::map<std::tuple<int, int, std::uint64_t>, dem::Packing> cache;
    const std::tuple<int, int, std::uint64_t> key{static_cast<int>(policy), threads, seed};
    auto it = cache.find(key);
    if (it == cache.end())
      it = cache.emplace(key, dem::generate_packing(table.find("Light N").fractions, options(policy, threads, seed))).first;
    return it->second;
  }
  // Neighbours within the bond gap, by brute force and in the arithmetic of System::install_bonds.
  static std::vector<int> bond_neighbours(const dem::Packing& p) {
    std::vector<int> n(p.radius_m.size(), 0);
    for (std::size_t i = 0; i < p.radius_m.size(); ++i)
      for (std::size_t j = i + 1; j < p.radius_m.size(); ++j)
        if (dem::norm(p.position_m[j] - p.position_m[i]) - p.radius_m[i] - p.radius_m[j] <= p.bond_gap_m) {
          ++n[i];
          ++n[j];
        }
    return n;
  }
};

TEST_F(Floaters, EveryParticleLeftHasItsBondNeighboursAndEveryFloaterIsCounted) {
  for (const auto policy : {dem::FloaterPolicy::Enlarge, dem::FloaterPolicy::Remove}) {
    const dem::Packing& p = packing(policy, 1);
    const std::vector<int> n = bond_neighbours(p);
    for (std::size_t i = 0; i < n.size(); ++i)
      ASSERT_GE(n[i], options(policy, 1).min_coordination) << dem::to_string(policy) << " particle " << i;
    EXPECT_EQ(p.radius_m.size() + p.floaters_removed, 300u) << dem::to_string(policy);
  }
  EXPECT_EQ(packing(dem::FloaterPolicy::Remove, 1).floaters_enlarged, 0u);
  EXPECT_EQ(packing(dem::FloaterPolicy::Remove, 1).floaters_moved, 0u);
  std::printf("[ measured ] enlarge: %zu moved, %zu enlarged, %zu removed; remove: %zu removed\n",
              packing(dem::FloaterPolicy::Enlarge, 1).floaters_moved,
              packing(dem::FloaterPolicy::Enlarge, 1).floaters_enlarged,
              packing(dem::FloaterPolicy::Enlarge, 1).floaters_removed,
              packing(dem::FloaterPolicy::Remove, 1).floaters_removed);
}

TEST_F(Floaters, EnlargingKeepsMoreParticlesThanRemovingWithinTheCap) {
  // The first of seeds 1-5 whose packing has a floater that moving or enlarging fixes (seed 1 has
  // none in the realisation of genesis v6: all 11 of its floaters are removed under either policy).
  std::uint64_t seed = 1;
  while (seed < 5 && packing(dem::FloaterPolicy::Enlarge, 1, seed).floaters_moved +
                             packing(dem::FloaterPolicy::Enlarge, 1, seed).floaters_enlarged == 0)
    ++seed;
  const dem::Packing& e = packing(dem::FloaterPolicy::Enlarge, 1, seed);
  const dem::Packing& r = packing(dem::FloaterPolicy::Remove, 1, seed);
  ASSERT_GT(e.floaters_moved + e.floaters_enlarged, 0u) << "no fixable floater in seeds 1-5";
  EXPECT_GT(e.radius_m.size(), r.radius_m.size());
  EXPECT_LT(e.floaters_removed, r.floaters_removed);
  EXPECT_NE(e.key, r.key);  // the policy is part of the cache key
  // The enlargement cap: no particle above the largest particle of the remove packing (same sizes
  // before the floater step, and the largest is never a floater that needs more than rmax).
  const double rmax_e = *std::max_element(e.radius_m.begin(), e.radius_m.end());
  const double rmax_r = *std::max_element(r.radius_m.begin(), r.radius_m.end());
  EXPECT_LE(rmax_e, rmax_r * (1.0 + 1e-12));
  EXPECT_GT(e.solid_volume_m3, r.solid_volume_m3);
  // Nothing overlaps more than the 0.1 MPa packing did (moves and enlargements make no overlap).
  auto max_overlap = [](const dem::Packing& p) {
    double m = 0.0;
    for (std::size_t i = 0; i < p.radius_m.size(); ++i)
      for (std::size_t j = i + 1; j < p.radius_m.size(); ++j)
        m = std::max(m, p.radius_m[i] + p.radius_m[j] - dem::norm(p.position_m[j] - p.position_m[i]));
    return m;
  };
  EXPECT_LE(max_overlap(e), max_overlap(r) * (1.0 + 1e-12));
}

TEST_F(Floaters, GenesisIsBitIdenticalWithOneAndTwoThreads) {
  const dem::Packing& a = packing(dem::FloaterPolicy::Enlarge, 1);
  const dem::Packing& b = packing(dem::FloaterPolicy::Enlarge, 2);
  EXPECT_EQ(a.floaters_enlarged, b.floaters_enlarged);
  EXPECT_EQ(a.floaters_moved, b.floaters_moved);
  EXPECT_EQ(a.floaters_removed, b.floaters_removed);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.radius_m.size(), b.radius_m.size());
  for (std::size_t i = 0; i < a.radius_m.size(); ++i) {
    ASSERT_EQ(a.radius_m[i], b.radius_m[i]) << i;  // bit-identical, not approximately equal
    ASSERT_EQ(a.position_m[i].x, b.position_m[i].x) << i;
    ASSERT_EQ(a.position_m[i].y, b.position_m[i].y) << i;
    ASSERT_EQ(a.position_m[i].z, b.position_m[i].z) << i;
  }
}

TEST(GenesisConfig, FloaterPolicyIsAConfigKeyDefaultingToEnlarge) {
  EXPECT_EQ(dem::default_simulation_config().genesis.floaters, dem::FloaterPolicy::Enlarge);
  EXPECT_EQ(dem::parse_simulation_config("[genesis]\nfloaters = \"remove\"\n", "t.toml").genesis.floaters,
            dem::FloaterPolicy::Remove);
  EXPECT_THROW((void)dem::parse_simulation_config("[genesis]\nfloaters = \"shrink\"\n", "t.toml"), dem::InputError);
  EXPECT_EQ(dem::parse_floater_policy(dem::to_string(dem::FloaterPolicy::Remove)), dem::FloaterPolicy::Remove);
  EXPECT_FALSE(dem::parse_floater_policy("keep").has_value());
}

}  // namespace
