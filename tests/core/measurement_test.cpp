// SPDX-License-Identifier: MIT
// Measurement spheres (lab/measurement.hpp): the best-fit displacement gradient against imposed
// affine fields (exact), the lens volume of the porosity correction against closed forms, and the
// Love-Weber stress of a uniformly loaded bonded cube (elastic, at rest) against its platen stress.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "dem/error.hpp"
#include "dem/genesis.hpp"
#include "dem/lab/measurement.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/mix.hpp"
#include "dem/random.hpp"
#include "dem/units.hpp"

namespace {

using dem::Vec3;
using dem::lab::Mat3;

std::vector<Vec3> random_cloud(std::size_t n, std::uint64_t seed) {
  dem::Rng rng(seed, "cloud");
  std::vector<Vec3> x;
  for (std::size_t i = 0; i < n; ++i) x.push_back({rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02)});
  return x;
}

TEST(BestFitStrain, RecoversAnImposedAffineDisplacementExactly) {
  const auto ref = random_cloud(300, 3);
  // A general displacement gradient: stretch, shear and a rigid rotation part, plus a translation.
  const double g[3][3] = {{1.2e-3, -4.0e-4, 2.5e-4}, {3.0e-4, -7.0e-4, 1.0e-4}, {-2.0e-4, 6.0e-4, 2.0e-3}};
  const Vec3 t{1e-3, -2e-3, 5e-4};
  std::vector<Vec3> cur;
  for (const Vec3& x : ref)
    cur.push_back(x + t + Vec3{g[0][0] * x.x + g[0][1] * x.y + g[0][2] * x.z, g[1][0] * x.x + g[1][1] * x.y + g[1][2] * x.z,
                               g[2][0] * x.x + g[2][1] * x.y + g[2][2] * x.z});
  const auto m = dem::lab::measure_strain(ref, cur, {{0.001, 0.0, -0.002}, 0.015});
  EXPECT_GT(m.particles, 50u);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      EXPECT_NEAR(m.displacement_gradient(a, b), g[a][b], 1e-15) << a << b;  // exact up to round-off
      EXPECT_NEAR(m.strain(a, b), 0.5 * (g[a][b] + g[b][a]), 1e-15) << a << b;
    }
  EXPECT_LT(m.rms_residual_m, 1e-17);
}

TEST(BestFitStrain, NoiseLeavesAResidualAndAFewOrFlatParticlesAreRefused) {
  const auto ref = random_cloud(300, 4);
  dem::Rng rng(5, "noise");
  std::vector<Vec3> cur;
  for (const Vec3& x : ref) cur.push_back(x + Vec3{rng.normal(), rng.normal(), rng.normal()} * 1e-6);
  const auto m = dem::lab::measure_strain(ref, cur, {{0, 0, 0}, 0.02});
  EXPECT_GT(m.rms_residual_m, 5e-7);  // sqrt(3) * 1e-6 expected, minus the 12 fitted parameters
  EXPECT_THROW((void)dem::lab::measure_strain(ref, cur, {{0, 0, 0}, 0.002}), dem::InputError);  // < 4 inside
  std::vector<Vec3> flat = ref;
  for (Vec3& x : flat) x.z = 0.0;
  EXPECT_THROW((void)dem::lab::measure_strain(flat, flat, {{0, 0, 0}, 0.02}), dem::InputError);
}

TEST(LensVolume, MatchesTheClosedFormsOfTwoSpheres) {
  const double r = 2.0, pi = dem::units::kPi;
  EXPECT_DOUBLE_EQ(dem::lab::sphere_overlap_volume(r, r, 2 * r), 0.0);
  EXPECT_NEAR(dem::lab::sphere_overlap_volume(5.0, r, 1.0), 4.0 / 3.0 * pi * r * r * r, 1e-12);  // inside
  // Two equal spheres at distance d: V = pi/12 (4r + d)(2r - d)^2.
  for (double d : {0.3, 1.0, 2.0, 3.5})
    EXPECT_NEAR(dem::lab::sphere_overlap_volume(r, r, d), pi / 12.0 * (4 * r + d) * (2 * r - d) * (2 * r - d), 1e-12) << d;
  // A sphere centred on the surface of a much larger one is half inside.
  EXPECT_NEAR(dem::lab::sphere_overlap_volume(1e4, 1.0, 1e4) / (4.0 / 3.0 * pi), 0.5, 1e-3);
}

TEST(MeasurementSpheres, TileTheSectionLine) {
  const auto s = dem::lab::spheres_along({0, 0, 0}, {0.1, 0, 0}, 4, 1.0);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_DOUBLE_EQ(s[0].radius_m, 0.0125);
  EXPECT_DOUBLE_EQ(s[0].centre_m.x, 0.0125);
  EXPECT_DOUBLE_EQ(s[3].centre_m.x, 0.0875);
  EXPECT_DOUBLE_EQ(dem::lab::spheres_along({0, 0, 0}, {0.1, 0, 0}, 2, 0.01)[0].radius_m, 0.01);  // capped
  EXPECT_THROW((void)dem::lab::spheres_along({0, 0, 0}, {0.1, 0, 0}, 0, 1.0), dem::InputError);
}

// A bonded 50 mm cube (unbreakable bonds) squeezed by 0.02 % and brought to rest with the platens
// held: the Love-Weber average over every particle and the specimen volume is the platen stress
// (an identity in static equilibrium, measured within 3e-5); a measurement sphere in the middle
// sees it within 25 % (measured +17.6 %).
TEST(MeasurementSpheres, StressInAUniformlyLoadedCubeEqualsThePlatenStress) {
  dem::GenesisOptions o;
  o.geometry.width_m = o.geometry.height_m = 0.05;
  o.target_particles = 700;
  o.threads = 1;
  const auto table = dem::load_mix_table(dem::bundled_mix_table());
  const auto& mix = table.find("Light N");
  const dem::Packing packing = dem::generate_packing(mix.fractions, o);
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = m.bond.cohesion_pa = 1e12;  // elastic: nothing breaks
  dem::System s = dem::lab::make_bonded_specimen(packing, mix.density_kg_m3, m, 1, 1);
  s.dt_s = s.critical_time_step(0.5, 1);
  const double h0 = s.walls[1].point_m.z - s.walls[0].point_m.z;
  const double rate = 1.0, strain = 2e-4;
  s.walls[0].velocity_mps = {0, 0, 0.5 * rate * h0};
  s.walls[1].velocity_mps = {0, 0, -0.5 * rate * h0};
  ASSERT_TRUE(s.run(static_cast<std::uint64_t>(strain / rate / s.dt_s))) << s.health().message;
  const std::vector<Vec3> ref = s.particles.position_m;
  const double platen_strain_ref = (h0 - (s.walls[1].point_m.z - s.walls[0].point_m.z)) / h0;
  for (auto& w : s.walls) w.velocity_mps = {};
  for (int k = 0; k < 40 && s.unbalanced_force_ratio() > 2e-4; ++k) ASSERT_TRUE(s.run(100)) << s.health().message;
  const double h = s.walls[1].point_m.z - s.walls[0].point_m.z;
  const double area = (packing.box_max_m.x - packing.box_min_m.x) * (packing.box_max_m.y - packing.box_min_m.y);
  const double platen = -0.5 * (s.walls[0].normal_force_n + s.walls[1].normal_force_n) / area;  // tension positive
  ASSERT_LT(platen, -1e6);

  std::vector<std::uint32_t> all(s.particles.size());
  std::iota(all.begin(), all.end(), 0u);
  const Mat3 whole = dem::lab::average_stress(s, all, area * h).symmetric();
  std::printf("[ measured ] platen %.4f MPa, whole-specimen Love average zz %.4f xx %.4f yy %.4f MPa (ratio %.5f)\n",
              platen / 1e6, whole(2, 2) / 1e6, whole(0, 0) / 1e6, whole(1, 1) / 1e6, whole(2, 2) / platen);
  EXPECT_NEAR(whole(2, 2) / platen, 1.0, 0.005);
  EXPECT_LT(std::fabs(whole(0, 0) / platen), 0.01);  // free lateral faces
  EXPECT_LT(std::fabs(whole(1, 1) / platen), 0.01);

  const Vec3 centre = (packing.box_min_m + packing.box_max_m) * 0.5;
  const auto sphere = dem::lab::measure_stress(s, {centre, 0.35 * o.geometry.width_m});
  std::printf("[ measured ] central sphere: %zu particles, porosity %.3f, zz %.4f MPa (ratio %.4f), xx %.4f, yy %.4f MPa\n",
              sphere.particles, sphere.porosity, sphere.stress_pa(2, 2) / 1e6, sphere.stress_pa(2, 2) / platen,
              sphere.stress_pa(0, 0) / 1e6, sphere.stress_pa(1, 1) / 1e6);
  EXPECT_GT(sphere.particles, 60u);
  // Measured +17.6 % (seed 1, 700 particles): the layer along the free faces, looser because the
  // packing grew against rigid walls, carries less than the core, so the core carries more than the
  // mean; the tolerance is that excess plus the scatter of a ~125-particle sample.
  EXPECT_NEAR(sphere.stress_pa(2, 2) / platen, 1.0, 0.25);
  EXPECT_LT(std::fabs(sphere.stress_pa(0, 0) / platen), 0.10);
  EXPECT_LT(std::fabs(sphere.stress_pa(1, 1) / platen), 0.10);

  // Strain of the same sphere from the particle displacements of the loading stage (reference =
  // the start of loading is the packing): close to the platen strain.
  const auto eps = dem::lab::measure_strain(packing.position_m, ref, {centre, 0.35 * o.geometry.width_m});
  std::printf("[ measured ] central sphere strain zz %.3e (platen %.3e), xx %.3e, yy %.3e\n", eps.strain(2, 2),
              -platen_strain_ref, eps.strain(0, 0), eps.strain(1, 1));
  EXPECT_NEAR(eps.strain(2, 2) / -platen_strain_ref, 1.0, 0.25);
  EXPECT_GT(eps.strain(0, 0), 0.0);  // lateral expansion (Poisson)
}

}  // namespace
