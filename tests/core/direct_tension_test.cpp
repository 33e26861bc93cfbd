// SPDX-License-Identifier: MIT
// Direct tension of a small bonded prism (25 x 25 x 50 mm, ~600 particles) pulled by kinematic grip
// layers: a brittle peak, tension-dominated breaks between the grips, the strength from F/A, and the
// measurement-sphere stress across the mid-section against the grip stress.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem/error.hpp"
#include "dem/genesis.hpp"
#include "dem/lab/direct_tension.hpp"
#include "dem/lab/loading.hpp"
#include "dem/mix.hpp"

namespace {

TEST(DirectTension, PrismBreaksInTensionBetweenTheGripsAtFOverA) {
  dem::GenesisOptions o;
  o.geometry.width_m = 0.025;
  o.geometry.height_m = 0.05;
  o.target_particles = 600;
  o.seed = 2;  // seed 1 of this tall box does not reach the isotropic stress in genesis
  o.threads = 1;
  const auto table = dem::load_mix_table(dem::bundled_mix_table());
  const auto& mix = table.find("Light N");
  const dem::Packing packing = dem::generate_packing(mix.fractions, o);
  dem::MaterialParams m;
  m.bond.tensile_strength_pa = 10e6;
  m.bond.cohesion_pa = 8.5e6;
  dem::lab::DirectTensionOptions opt;
  opt.threads = 1;
  opt.strain_rate_per_s = 0.5;
  opt.keep_final_state = false;
  opt.measure_spheres = 2;
  const auto r = dem::lab::run_direct_tension(packing, mix.density_kg_m3, m, opt);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(r.peak_found) << r.message;
  std::printf("[ measured ] sigma_t %.3f MPa (bond sigma_c 10 MPa), E %.2f GPa, strain at peak %.2e, grip imbalance "
              "%.2f %%, fracture at %.2f of the gauge, broken %zu tension / %zu shear, grips %zu + %zu particles, %llu steps\n",
              r.tensile_strength_pa / 1e6, r.young_modulus_pa / 1e9, r.strain_at_peak, 100 * r.grip_imbalance_at_peak,
              r.fracture_position, r.broken_tension, r.broken_shear, r.grip_particles_bottom, r.grip_particles_top,
              static_cast<unsigned long long>(r.steps));
  EXPECT_DOUBLE_EQ(r.tensile_strength_pa, r.peak_force_n / r.cross_section_m2);
  EXPECT_GT(r.tensile_strength_pa, 0.05 * m.bond.tensile_strength_pa);
  EXPECT_LT(r.tensile_strength_pa, m.bond.tensile_strength_pa);
  EXPECT_LT(r.grip_imbalance_at_peak, 0.05);
  EXPECT_GT(r.broken_tension, r.broken_shear);
  EXPECT_GT(r.fracture_position, -0.1);
  EXPECT_LT(r.fracture_position, 1.1);
  EXPECT_GT(r.young_modulus_pa, 1e9);
  EXPECT_LT(r.curve.back().force_n, 0.7 * r.peak_force_n + 1e-9);
  // The two spheres cover the mid-section line; their mean zz stress is the mean stress F/A.
  ASSERT_EQ(r.profile.stress.size(), 2u);
  const double mean_zz = 0.5 * (r.profile.stress[0].stress_pa(2, 2) + r.profile.stress[1].stress_pa(2, 2));
  const double grip = r.profile.load_n / r.cross_section_m2;
  std::printf("[ measured ] mid-section spheres zz %.3f and %.3f MPa, grip stress %.3f MPa at the same sample (ratio %.3f)\n",
              r.profile.stress[0].stress_pa(2, 2) / 1e6, r.profile.stress[1].stress_pa(2, 2) / 1e6, grip / 1e6,
              mean_zz / grip);
  EXPECT_NEAR(mean_zz / grip, 1.0, 0.25);

  dem::Packing flat = packing;
  flat.box_max_m.z = flat.box_min_m.z + 0.01;  // too short for two grips and a gauge length
  EXPECT_THROW((void)dem::lab::run_direct_tension(flat, mix.density_kg_m3, m, opt), dem::InputError);
}

}  // namespace

// The stop rule of every load-point test. A coarse flat-jointed Gravel N cube starts its tension test
// at -4,080 N on the grips (genesis' isotropic stress locked in by the bonds) and peaks at 40,320 N:
// "ten times the first reading" was 40,805 N, so the rule never fired and the run went on to the
// strain limit (750 s instead of 20 s, same peak). A first reading of the other sign is overcome, not scaled.
TEST(StopRule, APreCompressedSpecimenStopsAfterItsTensilePeak) {
  const dem::lab::PeakDropRule rule{0.7, 1.0, true};
  EXPECT_TRUE(rule(40320.0, -4080.0, 1500.0, true));
  EXPECT_FALSE(rule(40320.0, -4080.0, 1500.0, false)) << "no bond broken: a grip losing contact";
  EXPECT_FALSE(rule(40320.0, -4080.0, 30000.0, true)) << "still above 0.7 x peak";
  EXPECT_FALSE(rule(3000.0, -4080.0, 1000.0, true)) << "the initial compression is not yet overcome";
  EXPECT_FALSE(rule(40320.0, 4080.0, 1500.0, true)) << "a positive first reading still needs ten times itself";
  EXPECT_TRUE(rule(40900.0, 4080.0, 1500.0, true));
  EXPECT_FALSE(rule(5.0, 0.0, 1.0, true)) << "below ten times the floor";
}
