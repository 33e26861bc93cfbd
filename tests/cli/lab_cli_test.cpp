// SPDX-License-Identifier: MIT
// `demcal simulate --test brazilian|tension` and `--measure-spheres` as a user runs them: the JSON
// figures, the HDF5 records (schemas demcal/brazilian/1, demcal/tension/1, the /profile group), and
// bad input refused with exit code 2 before any genesis.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "dem/io/h5.hpp"
#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using demcal::test::demcal;

TEST(LabCli, BrazilianJsonHdf5AndStressProfile) {
  const fs::path dir = demcal::test::temp_dir("lab_braz");
  const fs::path h5 = dir / "braz.h5";
  fs::remove(h5);
  const auto r = demcal("simulate --mix 'Light N' --pb-strength-mpa 10 --test brazilian --width-mm 50 --target-particles 300 "
                        "--strain-rate-per-s 1 --test-option platen_friction=0.45 --measure-spheres 3 --quiet --threads 1 --json --h5 '" +
                        h5.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["test"], "brazilian");
  for (const char* k : {"tensile_strength_mpa", "peak_force_kn", "displacement_at_peak_mm", "platen_imbalance_at_peak",
                        "diameter_mm", "thickness_mm", "bonds_broken_tension", "bonds_broken_shear", "steps", "seed"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["thickness_mm"].get<double>() / j["diameter_mm"].get<double>(), 0.5, 0.05);  // default t = D/2
  EXPECT_GT(j["tensile_strength_mpa"].get<double>(), 0.05);
  ASSERT_EQ(j["profile"]["spheres"].size(), 3u);
  EXPECT_TRUE(j["profile"]["spheres"][1].contains("elastic_syy_mpa"));
  auto f = dem::h5::open_file(h5);
  EXPECT_EQ(dem::h5::read_attr_string(f.id(), "schema"), "demcal/brazilian/1");
  auto summary = dem::h5::open_group(f.id(), "summary");
  EXPECT_DOUBLE_EQ(dem::h5::read_attr_double(summary.id(), "tensile_strength_pa") / 1e6, j["tensile_strength_mpa"].get<double>());
  // --test-option sets the option field by its key: in the JSON, and in /parameters as the run used it.
  EXPECT_EQ(j["platen_friction"].get<double>(), 0.45);
  EXPECT_EQ(j["loading_rate_per_s"].get<double>(), 1.0);  // --strain-rate-per-s is the Brazilian's loading rate
  auto parameters = dem::h5::open_group(f.id(), "parameters");
  EXPECT_EQ(dem::h5::read_attr_double(parameters.id(), "platen_friction"), 0.45);
  auto curve = dem::h5::open_group(f.id(), "curve");
  EXPECT_GT(dem::h5::read_vector(curve.id(), "force_n").size(), 10u);
  auto profile = dem::h5::open_group(f.id(), "profile");
  std::size_t rows = 0, cols = 0;
  (void)dem::h5::read_matrix(profile.id(), "stress_pa", rows, cols);
  EXPECT_EQ(rows, 3u);
  EXPECT_EQ(cols, 9u);
  (void)dem::h5::read_matrix(profile.id(), "elastic_stress_pa", rows, cols);
  EXPECT_EQ(cols, 3u);
}

TEST(LabCli, TensionJsonAndUniaxialProfile) {
  const auto t = demcal("simulate --mix 'Light N' --pb-strength-mpa 10 --test tension --width-mm 25 --height-mm 50 "
                        "--target-particles 300 --strain-rate-per-s 0.5 --quiet --threads 1 --json");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto j = nlohmann::json::parse(t.out);
  EXPECT_EQ(j["test"], "tension");
  for (const char* k : {"tensile_strength_mpa", "peak_force_kn", "strain_at_peak", "young_modulus_gpa",
                        "grip_imbalance_at_peak", "fracture_position", "gauge_length_mm", "cross_section_mm2"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_GT(j["tensile_strength_mpa"].get<double>(), 0.1);
  EXPECT_NEAR(j["cross_section_mm2"].get<double>(), 625.0, 1.0);

  const auto u = demcal("simulate --mix 'Light N' --pb-strength-mpa 10 --width-mm 50 --height-mm 50 --target-particles 250 "
                        "--measure-spheres 2 --quiet --threads 1 --json");
  ASSERT_EQ(u.exit_code, 0) << u.err;
  const auto ju = nlohmann::json::parse(u.out);
  EXPECT_TRUE(ju.contains("peak_stress_mpa"));  // the uniaxial fields are unchanged
  ASSERT_EQ(ju["profile"]["spheres"].size(), 2u);
  EXPECT_LT(ju["profile"]["spheres"][0]["szz_mpa"].get<double>(), 0.0);  // compression, tension positive
}

TEST(LabCli, UnknownTestWrongShapeAndBadSphereCountAreRefused) {
  const std::string base = " --mix 'Light N' --width-mm 50 --target-particles 250 --quiet";
  const auto a = demcal("simulate --test shear" + base);
  EXPECT_EQ(a.exit_code, 2);
  EXPECT_NE(a.err.find("--test"), std::string::npos) << a.err;
  const auto b = demcal("simulate --test brazilian --shape cube" + base);
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("--shape"), std::string::npos) << b.err;
  const auto c = demcal("simulate --measure-spheres -2" + base);
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("--measure-spheres"), std::string::npos) << c.err;
  const auto d = demcal("simulate --test brazilian --jaw-radius-ratio 0.9" + base);  // narrower than the disc
  EXPECT_EQ(d.exit_code, 2);
  EXPECT_NE(d.err.find("--jaw-radius-ratio"), std::string::npos) << d.err;
  const auto e = demcal("simulate --test uniaxial --jaw-radius-ratio 1.5" + base);  // jaws are a Brazilian option
  EXPECT_EQ(e.exit_code, 2);
  // --test-option: a key of another test names that test; a value outside the field's range is refused.
  const auto g = demcal("simulate --test uniaxial --test-option platen_friction=0.3" + base);
  EXPECT_EQ(g.exit_code, 2);
  EXPECT_NE(g.err.find("--test brazilian"), std::string::npos) << g.err;
  const auto h = demcal("simulate --test brazilian --test-option platen_friction=20" + base);
  EXPECT_EQ(h.exit_code, 2);
  EXPECT_NE(h.err.find("outside [0, 10]"), std::string::npos) << h.err;
  for (const auto* run : {&a, &b, &c, &d, &e, &g, &h}) EXPECT_LT(run->seconds, 5.0);  // refused before the genesis
}

}  // namespace
