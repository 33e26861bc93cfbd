// SPDX-License-Identifier: MIT
// Genesis of the prism (three different sides) and of the hollow block (prism with vertical cylindrical
// voids): the Potyondy & Cundall (2004) procedure reaches its porosity and isotropic stress in the new
// vessels, no particle enters a void, and the net volume and areas follow the geometry.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/error.hpp"
#include "dem/genesis.hpp"
#include "dem/mix.hpp"
#include "dem/units.hpp"

namespace {

using dem::units::kMillimetre;
using dem::units::kPi;

// Porosity band of the existing genesis tests: the target 0.36 of the expansion, then the isotropic
// stress and floater removal move it by a few per cent (a small vessel has a loose wall layer).
constexpr double kMinPorosity = 0.30, kMaxPorosity = 0.46;

const dem::Mix& light_n() {
  static const auto table = dem::load_mix_table(dem::bundled_mix_table());
  return table.find("Light N");
}

dem::GenesisOptions block_options() {
  dem::GenesisOptions o;
  o.geometry.shape = dem::Shape::HollowBlock;
  o.geometry.width_m = 100 * kMillimetre;  // two 20 mm voids: webs and end walls 20 mm, face shells 15 mm
  o.geometry.depth_m = 50 * kMillimetre;
  o.geometry.height_m = 50 * kMillimetre;
  o.geometry.void_count = 2;
  o.geometry.void_diameter_m = 20 * kMillimetre;
  o.target_particles = 500;
  o.threads = 1;
  return o;
}

TEST(GenesisShapes, HollowBlockGeometryHasEqualWebsAndNetArea) {
  const dem::SpecimenGeometry g = block_options().geometry;
  const auto v = g.voids();
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0].x_m, 0.030, 1e-15);  // web 20 + radius 10
  EXPECT_NEAR(v[1].x_m, 0.070, 1e-15);
  EXPECT_NEAR(v[0].y_m, 0.025, 1e-15);
  EXPECT_NEAR(g.thinnest_wall_m(), 0.015, 1e-15);  // face shell (50 - 20) / 2
  EXPECT_NEAR(g.gross_cross_section_m2(), 0.1 * 0.05, 1e-15);
  EXPECT_NEAR(g.cross_section_m2(), 0.1 * 0.05 - 2 * kPi * 0.01 * 0.01, 1e-15);
  EXPECT_NEAR(g.volume_m3(), g.cross_section_m2() * 0.05, 1e-15);
}

TEST(GenesisShapes, BadHollowBlockIsAnInputErrorNamingTheField) {
  dem::GenesisOptions o = block_options();
  o.geometry.void_count = 4;
  try {
    (void)dem::generate_packing(light_n().fractions, o);
    FAIL() << "no error";
  } catch (const dem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("void_count"), std::string::npos) << e.what();
  }
  o = block_options();
  o.geometry.void_diameter_m = 0.050;  // as deep as the block: no face shell left
  EXPECT_THROW((void)dem::generate_packing(light_n().fractions, o), dem::InputError);
}

TEST(GenesisShapes, CubeKeyIgnoresTheNewFieldsAndPrismKeyIncludesDepth) {
  dem::GenesisOptions cube;
  const std::string k = dem::packing_key(light_n().fractions, cube);
  cube.geometry.depth_m = 0.3;
  cube.geometry.void_count = 3;
  EXPECT_EQ(dem::packing_key(light_n().fractions, cube), k);  // cached cube packings keep their keys
  dem::GenesisOptions prism = cube;
  prism.geometry.shape = dem::Shape::Prism;
  const std::string kp = dem::packing_key(light_n().fractions, prism);
  EXPECT_NE(kp, k);
  prism.geometry.depth_m = 0.2;
  EXPECT_NE(dem::packing_key(light_n().fractions, prism), kp);
}

TEST(GenesisShapes, PrismReachesPorosityAndStressInsideItsThreeSides) {
  dem::GenesisOptions o;
  o.geometry.shape = dem::Shape::Prism;
  o.geometry.width_m = 90 * kMillimetre;
  o.geometry.depth_m = 40 * kMillimetre;
  o.geometry.height_m = 30 * kMillimetre;
  o.target_particles = 350;
  o.threads = 1;
  const dem::Packing p = dem::generate_packing(light_n().fractions, o);
  EXPECT_GT(p.porosity, kMinPorosity);
  EXPECT_LT(p.porosity, kMaxPorosity);
  EXPECT_NEAR(p.isotropic_stress_pa, o.isotropic_stress_pa, o.isotropic_tolerance * o.isotropic_stress_pa);
  EXPECT_NEAR(p.vessel_volume_m3, 0.09 * 0.04 * 0.03, 1e-12);
  EXPECT_NEAR(p.box_max_m.y - p.box_min_m.y, 0.04, 1e-12);
  const double tol = 0.05;  // wall overlap stays below 5 % of a radius at 0.1 MPa
  for (std::size_t i = 0; i < p.position_m.size(); ++i) {
    const auto& x = p.position_m[i];
    const double r = p.radius_m[i];
    EXPECT_GT(x.x - r, -tol * r);
    EXPECT_LT(x.x + r, 0.09 + tol * r);
    EXPECT_GT(x.y - r, -tol * r);
    EXPECT_LT(x.y + r, 0.04 + tol * r);
    EXPECT_GT(x.z - r, -tol * r);
    EXPECT_LT(x.z + r, 0.03 + tol * r);
  }
}

TEST(GenesisShapes, HollowBlockReachesPorosityWithNoParticleInAVoid) {
  const dem::GenesisOptions o = block_options();
  const dem::Packing p = dem::generate_packing(light_n().fractions, o);
  // The void mantles add wall surface, and porosity rises next to a wall: 500 particles, seeds 1-4,
  // 0.443-0.458 with the genesis before issue 13 and 0.451-0.462 after (demcal simulate --shape hollow-block).
  constexpr double kMaxBlockPorosity = 0.47;
  EXPECT_GT(p.porosity, kMinPorosity);
  EXPECT_LT(p.porosity, kMaxBlockPorosity);
  EXPECT_NEAR(p.isotropic_stress_pa, o.isotropic_stress_pa, o.isotropic_tolerance * o.isotropic_stress_pa);
  EXPECT_NEAR(p.vessel_volume_m3, o.geometry.volume_m3(), 1e-12);  // net: the voids are not specimen
  std::size_t near_void = 0;
  for (std::size_t i = 0; i < p.position_m.size(); ++i) {
    const auto& x = p.position_m[i];
    const double r = p.radius_m[i];
    for (const dem::VoidCylinder& v : o.geometry.voids()) {
      const double gap = std::hypot(x.x - v.x_m, x.y - v.y_m) - v.radius_m - r;  // < 0: overlaps the void
      EXPECT_GT(gap, -0.05 * r) << "particle " << i << " enters the void at x = " << v.x_m;
      if (gap < 0.1 * r) ++near_void;
    }
  }
  EXPECT_GT(near_void, 20u);  // the voids' mantles are lined with particles, i.e. the walls did act
}

}  // namespace
