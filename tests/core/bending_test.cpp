// SPDX-License-Identifier: MIT
// Three- and four-point bending of a tiny bonded beam against beam theory: the elastic midspan
// deflection against Euler-Bernoulli + Timoshenko shear with the E and nu that a UCS test measures on
// the same material, the peak load against the bond strength, and the test's own bookkeeping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include "dem/error.hpp"
#include "dem/genesis.hpp"
#include "dem/io/lab_h5.hpp"
#include "dem/io/h5.hpp"
#include "dem/lab/bending.hpp"
#include "dem/lab/uniaxial.hpp"
#include "dem/mix.hpp"
#include "dem/units.hpp"

namespace {

using dem::units::kMillimetre;

// Beam 120 x 30 x 30 mm (span 90 mm = 3 h), about 450 particles of Light N (4/8 mm, scaled to the
// count); the UCS cube (40 mm) has the same particles per volume, so the same size distribution.
constexpr double kLength = 120 * kMillimetre, kSide = 30 * kMillimetre, kCube = 40 * kMillimetre;
constexpr double kBeamParticles = 450;
// The small beam's first flexural period is ~3x shorter than the 100 x 100 x 400 mm beam's, so a
// faster rate than the default 0.02 /s keeps a comparable number of periods to the peak.
constexpr double kFibreRate = 0.15;
// Measurement spheres up the midspan: three of radius 5 mm, so each holds about two particles (the
// beam's mean diameter is about 6.5 mm); five of 3 mm held at most one centre each and read zero once
// that particle's bonds had broken (seen on the packing of genesis v5, issue 13).
constexpr int kSpheres = 3;
constexpr double kSigma = 4e6;  // bond tensile strength of the base case, Pa (c = 0.85 sigma)

class Bending : public ::testing::Test {
 public:
  static void SetUpTestSuite() {
    const auto table = dem::load_mix_table(dem::bundled_mix_table());
    const dem::Mix& mix = table.find("Light N");
    density_ = mix.density_kg_m3;
    dem::GenesisOptions o;
    o.geometry.shape = dem::Shape::Prism;
    o.geometry.width_m = kLength;
    o.geometry.depth_m = o.geometry.height_m = kSide;
    o.target_particles = kBeamParticles;
    o.threads = 1;
    beam_ = new dem::Packing(dem::generate_packing(mix.fractions, o));
    dem::GenesisOptions c;
    c.geometry.width_m = c.geometry.height_m = kCube;
    c.target_particles = kBeamParticles * kCube * kCube * kCube / (kLength * kSide * kSide);
    c.threads = 1;
    cube_ = new dem::Packing(dem::generate_packing(mix.fractions, c));
    base_ = new dem::lab::BendingResult(bend(material(kSigma), true));
    strong_ = new dem::lab::BendingResult(bend(material(2.0 * kSigma)));
    two_threads_ = new dem::lab::BendingResult(bend(material(kSigma), false, 2));
  }
  static void TearDownTestSuite() {
    delete beam_;
    delete cube_;
    delete base_;
    delete strong_;
    delete two_threads_;
  }

  static dem::MaterialParams material(double sigma_pa) {
    dem::MaterialParams m;
    m.bond.tensile_strength_pa = sigma_pa;
    m.bond.cohesion_pa = 0.85 * sigma_pa;
    return m;
  }

  static dem::lab::BendingResult bend(const dem::MaterialParams& m, bool keep_state = false, int threads = 1) {
    dem::lab::BendingOptions b;
    b.measure_spheres = kSpheres;  // reads only: the run is the same with or without them
    b.layout = dem::lab::BendingLayout::ThreePoint;
    b.fibre_strain_rate_per_s = kFibreRate;
    b.threads = threads;
    b.keep_final_state = keep_state;
    auto r = dem::lab::run_bending(*beam_, density_, m, b);
    EXPECT_TRUE(r.ok) << r.message;
    EXPECT_TRUE(r.peak_found) << r.message;
    return r;
  }

  static inline dem::Packing* beam_ = nullptr;
  static inline dem::Packing* cube_ = nullptr;
  static inline dem::lab::BendingResult* base_ = nullptr;
  static inline dem::lab::BendingResult* strong_ = nullptr;
  static inline dem::lab::BendingResult* two_threads_ = nullptr;
  static inline double density_ = 0.0;
};

TEST(BeamTheory, ComplianceIsEulerBernoulliPlusTimoshenkoShear) {
  // 3-point, L = 0.3, b = h = 0.1, E = 30 GPa, nu = 0.2: L^3/(48 E I) = 2.25e-9, shear L/(4 k G A) = 2.4e-10 m/N.
  const double c3 = dem::lab::beam_compliance_m_per_n(dem::lab::BendingLayout::ThreePoint, 0.3, 0.1, 0.1, 30e9, 0.2);
  EXPECT_NEAR(c3, 2.25e-9 + 0.3 / (4.0 * 5.0 / 6.0 * 12.5e9 * 0.01), 1e-21);
  // 4-point at the third points: 23 L^3 / (1296 E I) + L / (6 k G A).
  const double c4 = dem::lab::beam_compliance_m_per_n(dem::lab::BendingLayout::FourPoint, 0.3, 0.1, 0.1, 30e9, 0.2);
  EXPECT_NEAR(c4, 23.0 * 0.027 / (1296.0 * 30e9 * 1e-4 / 12.0) + 0.3 / (6.0 * 5.0 / 6.0 * 12.5e9 * 0.01), 1e-21);
}

// The elastic slope of load on net deflection against Euler-Bernoulli + Timoshenko shear with the E
// and nu of a UCS test on the same material. Tolerance 25 %: measured ratio 0.92-1.05 on this beam;
// a bonded assembly is softer in tension (bonds only) than in compression (bonds + contacts), and a
// 5-particle-deep beam is far from a continuum, so a closer match would be luck.
void elastic_deflection_matches_beam_theory_with_the_ucs_modulus(const dem::lab::BendingResult& r,
                                                                  const dem::Packing& cube, double density) {
  dem::lab::UniaxialOptions u;
  u.threads = 1;
  u.keep_final_state = false;
  const auto ucs = dem::lab::run_uniaxial(cube, density, Bending::material(kSigma), u);
  ASSERT_TRUE(ucs.ok) << ucs.message;
  const double theory = 1.0 / dem::lab::beam_compliance_m_per_n(dem::lab::BendingLayout::ThreePoint, r.span_m, r.width_m,
                                                                  r.height_m, ucs.young_modulus_pa, ucs.poisson_ratio);
  const double euler = 48.0 * ucs.young_modulus_pa * r.width_m * std::pow(r.height_m, 3) / 12.0 / std::pow(r.span_m, 3);
  const double ratio = r.stiffness_n_per_m / theory;
  std::printf("[ measured ] 3-point stiffness %.4g N/m; UCS E = %.2f GPa, nu = %.3f: Timoshenko %.4g N/m (ratio %.3f), "
              "Euler-Bernoulli alone %.4g N/m (ratio %.3f)\n",
              r.stiffness_n_per_m, ucs.young_modulus_pa / 1e9, ucs.poisson_ratio, theory, ratio, euler,
              r.stiffness_n_per_m / euler);
  EXPECT_NEAR(ratio, 1.0, 0.25);
}

// Every failure stress of the bonds doubles, the elastic response is unchanged: a brittle beam's peak
// load doubles too, up to inertia and the locked-in genesis stress (as for the UCS, specimen_test).
void peak_load_scales_with_the_bond_strength(const dem::lab::BendingResult* base_,
                                             const dem::lab::BendingResult* strong_) {
  const double ratio = strong_->peak_force_n / base_->peak_force_n;
  std::printf("[ measured ] peak(2 sigma) / peak(sigma) = %.3f (peaks %.1f / %.1f N, f_fl %.2f / %.2f MPa)\n", ratio,
              strong_->peak_force_n, base_->peak_force_n, strong_->flexural_strength_pa / 1e6,
              base_->flexural_strength_pa / 1e6);
  EXPECT_NEAR(ratio, 2.0, 0.3);
}

// Modulus of rupture from its definition, the crack where the moment is largest, and the test's own
// quasi-static check (loading-roller force against the support reactions at the peak).
void flexural_strength_failure_location_and_balance(const dem::lab::BendingResult& r) {
  EXPECT_NEAR(r.flexural_strength_pa, 3.0 * r.peak_force_n * r.span_m / (2.0 * r.width_m * r.height_m * r.height_m),
              1e-9 * r.flexural_strength_pa);
  std::printf("[ measured ] failure offset %.1f mm from midspan (span %.0f mm), breaks tension/shear %zu/%zu, "
              "imbalance %.2f %%\n",
              1e3 * r.failure_offset_m, 1e3 * r.span_m, r.broken_tension, r.broken_shear,
              100.0 * r.force_imbalance_at_peak);
  EXPECT_LT(std::fabs(r.failure_offset_m), 0.25 * r.span_m);  // middle half of the span
  EXPECT_GT(r.broken_tension + r.broken_shear, 0u);
  EXPECT_LT(r.force_imbalance_at_peak, 0.1);
}

// Measurement spheres at midspan (bottom to top) at the peak: tension below, compression above, a
// small stress near mid-height, and the moment they carry, b * sum(sigma_xx z dz) about mid-height,
// close to the statics' M = F L / 4 of the 3-point beam.
void midspan_spheres_show_the_bending_profile(const dem::lab::BendingResult& r) {
  ASSERT_EQ(r.profile.stress.size(), static_cast<std::size_t>(kSpheres));
  const auto& st = r.profile.stress;
  const double bottom = st.front().stress_pa(0, 0), top = st.back().stress_pa(0, 0), middle = st[kSpheres / 2].stress_pa(0, 0);
  const double zc = r.profile.spheres[kSpheres / 2].centre_m.z, dz = r.height_m / kSpheres;
  double moment = 0.0;
  for (std::size_t k = 0; k < st.size(); ++k) moment -= r.width_m * st[k].stress_pa(0, 0) * (r.profile.spheres[k].centre_m.z - zc) * dz;
  const double statics = r.profile.load_n * r.span_m / 4.0;
  std::printf("[ measured ] midspan sxx bottom %.3f, middle %.3f, top %.3f MPa (beam theory +-%.3f at the fibres); "
              "moment from the spheres %.2f N m vs F L / 4 = %.2f N m\n",
              bottom / 1e6, middle / 1e6, top / 1e6, r.flexural_strength_pa / 1e6, moment, statics);
  EXPECT_GT(bottom, 0.0);
  EXPECT_LT(top, 0.0);
  EXPECT_LT(std::fabs(middle), 0.5 * std::max(bottom, -top));
  EXPECT_NEAR(moment / statics, 1.0, 0.4);
}

// The HDF5 record (schema demcal/bending/1, README) holds what the run returned.
void hdf5_record_holds_the_summary_and_the_curve(const dem::lab::BendingResult* base_, const dem::Packing* beam_,
                                                 double density_) {
  const auto path = std::filesystem::temp_directory_path() / ("demcal_bending_" + std::to_string(::getpid()) + ".h5");
  const dem::GenesisOptions genesis;
  const dem::MaterialParams m = Bending::material(kSigma);
  const dem::lab::BendingOptions options;
  dem::io::write_lab_h5<dem::lab::BendingTraits>(path, {"Light N", "test", 1, density_, &genesis, beam_, &m}, options,
                                                  *base_);
  {
    dem::h5::Handle f = dem::h5::open_file(path);
    EXPECT_EQ(dem::h5::read_attr_string(f.id(), "schema"), "demcal/bending/1");
    dem::h5::Handle sum = dem::h5::open_group(f.id(), "summary");
    EXPECT_EQ(dem::h5::read_attr_double(sum.id(), "peak_force_n"), base_->peak_force_n);
    EXPECT_EQ(dem::h5::read_attr_double(sum.id(), "flexural_strength_pa"), base_->flexural_strength_pa);
    dem::h5::Handle curve = dem::h5::open_group(f.id(), "curve");
    EXPECT_EQ(dem::h5::read_vector(curve.id(), "force_n").size(), base_->curve.size());
    dem::h5::Handle parts = dem::h5::open_group(f.id(), "particles");
    EXPECT_EQ(dem::h5::read_vector(parts.id(), "radius_m").size(), base_->particles);
    dem::h5::Handle prof = dem::h5::open_group(f.id(), "profile");
    EXPECT_EQ(dem::h5::read_vector(prof.id(), "radius_m").size(), base_->profile.spheres.size());
  }
  std::filesystem::remove(path);
}

// One case, so that the packings and runs of the fixture are made once (ctest runs each case alone).
TEST_F(Bending, ThreePointBeamAgainstBeamTheoryBondStrengthAndItsRecord) {
  {
    SCOPED_TRACE("elastic deflection vs Euler-Bernoulli + Timoshenko with the UCS modulus");
    elastic_deflection_matches_beam_theory_with_the_ucs_modulus(*base_, *cube_, density_);
  }
  {
    SCOPED_TRACE("peak load vs bond strength");
    peak_load_scales_with_the_bond_strength(base_, strong_);
  }
  {
    SCOPED_TRACE("modulus of rupture, failure location, balance");
    flexural_strength_failure_location_and_balance(*base_);
  }
  {
    SCOPED_TRACE("HDF5 record");
    hdf5_record_holds_the_summary_and_the_curve(base_, beam_, density_);
  }
  {
    SCOPED_TRACE("measurement spheres at midspan");
    midspan_spheres_show_the_bending_profile(*base_);
  }
  {
    SCOPED_TRACE("1 and 2 threads give the bit-identical run");
    EXPECT_EQ(two_threads_->peak_force_n, base_->peak_force_n);
    EXPECT_EQ(two_threads_->flexural_strength_pa, base_->flexural_strength_pa);
    EXPECT_EQ(two_threads_->broken_tension, base_->broken_tension);
    EXPECT_EQ(two_threads_->broken_shear, base_->broken_shear);
    EXPECT_EQ(two_threads_->steps, base_->steps);
  }
}

TEST(BendingInput, ShapeOtherThanPrismIsAnInputError) {
  dem::Packing cube;  // the shape is checked before anything is built
  cube.geometry.shape = dem::Shape::Cube;
  EXPECT_THROW((void)dem::lab::run_bending(cube, 2000.0, Bending::material(kSigma), {}), dem::InputError);
}

}  // namespace
