// SPDX-License-Identifier: MIT
// `--bond-model flat-joint` as a user runs it: a small run gives its JSON and records the model in the
// HDF5 /parameters; bad flat-joint input (negative strengths, fractions summing > 1, element counts < 1,
// lambda <= 0, --fj-* without the model, a bad [flat_joint] TOML line) is refused naming the flag or the
// file and line, exit 2, nothing written.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "dem/io/h5.hpp"
#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using demcal::test::demcal;

const std::string kSmall = " --width-mm 50 --height-mm 50 --target-particles 250 --quiet --threads 1";

TEST(FlatJointCli, SmallRunRecordsTheModelAndItsParameters) {
  const fs::path dir = demcal::test::temp_dir("fj_ok");
  const fs::path h5 = dir / "run.h5";
  fs::remove(h5);
  const auto r = demcal("simulate --mix 'Light N' --pb-strength-mpa 10 --bond-model flat-joint --fj-slit-fraction 0.1 "
                        "--fj-bonded-fraction 0.9 --json --h5 '" + h5.string() + "'" + kSmall);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("bond_model"), "flat-joint");
  EXPECT_GT(j.at("peak_stress_mpa").get<double>(), 0.5);
  auto f = dem::h5::open_file(h5);
  auto p = dem::h5::open_group(f.id(), "parameters");
  EXPECT_EQ(dem::h5::read_attr_string(p.id(), "bond_model"), "flat-joint");
  EXPECT_DOUBLE_EQ(dem::h5::read_attr_double(p.id(), "flat_joint_slit_fraction"), 0.1);
  EXPECT_DOUBLE_EQ(dem::h5::read_attr_double(p.id(), "flat_joint_tensile_strength_pa"), 10e6);
}

TEST(FlatJointCli, BadFlagsAreRefusedNamingTheFlagAndWriteNothing) {
  const fs::path dir = demcal::test::temp_dir("fj_bad");
  const fs::path h5 = dir / "never.h5";
  const struct {
    const char* args;
    const char* flag;
  } cases[] = {
      {"--bond-model flat-joint --fj-tensile-strength-mpa -3", "--fj-tensile-strength-mpa"},
      {"--bond-model flat-joint --fj-cohesion-mpa -1", "--fj-cohesion-mpa"},
      {"--bond-model flat-joint --fj-bonded-fraction 0.8 --fj-slit-fraction 0.3", "--fj-slit-fraction"},
      {"--bond-model flat-joint --fj-radial-elements 0", "--fj-radial-elements"},
      {"--bond-model flat-joint --fj-circumferential-elements -2", "--fj-circumferential-elements"},
      {"--bond-model flat-joint --fj-radius-multiplier 0", "--fj-radius-multiplier"},
      {"--fj-friction 0.3", "--bond-model flat-joint"},
      {"--bond-model flatjoint", "--bond-model"},
  };
  for (const auto& c : cases) {
    fs::remove(h5);
    const auto r = demcal(std::string("simulate --mix 'Light N' --h5 '") + h5.string() + "' " + c.args + kSmall);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(h5)) << c.args;
  }
}

TEST(FlatJointCli, BadTomlNamesFileLineAndKey) {
  const fs::path dir = demcal::test::temp_dir("fj_toml");
  const struct {
    const char* text;
    const char* where;
  } cases[] = {
      {"[bond]\nmodel = \"flat-joint\"\n[flat_joint]\nbonded_fraction = 0.7\ngapped_fraction = 0.5\n", "fj.toml:5"},
      {"[bond]\nmodel = \"flat-joint\"\n[flat_joint]\nradial_elements = 0\n", "fj.toml:4"},
      {"[bond]\nmodel = \"flat-joint\"\n[flat_joint]\ntensile_strength_mpa = -2\n", "fj.toml:4"},
      {"[bond]\nmodel = \"flat-joint\"\n[flat_joint]\nradius_multiplier = 0\n", "fj.toml:4"},
      {"[bond]\nmodel = \"flat\"\n", "fj.toml:2"},
      {"[flat_joint]\nfriction = 0.3\n", "fj.toml:1"},
  };
  for (const auto& c : cases) {
    const fs::path cfg = demcal::test::write_file(dir / "fj.toml", std::string("mix = \"Light N\"\n") + c.text);
    const auto r = demcal("simulate --config '" + cfg.string() + "'" + kSmall);
    EXPECT_EQ(r.exit_code, 2) << c.text;
    // +1: the mix line above the cases' text
    std::string where = c.where;
    const auto colon = where.find(':');
    where = where.substr(0, colon + 1) + std::to_string(std::stoi(where.substr(colon + 1)) + 1);
    EXPECT_NE(r.err.find(where), std::string::npos) << c.text << ": " << r.err;
  }
}

TEST(FlatJointCli, StudyAndCalibrationCommandsTakeTheModel) {
  for (const char* cmd : {"sweep --param bond_strength_mpa --values 5,6", "sensitivity", "convergence",
                          "calibrate --target-mpa 20", "calibrate-properties --target-ucs-mpa 20"}) {
    const auto r = demcal(std::string(cmd) + " --mix 'Light N' --bond-model flat-joint --fj-gapped-fraction 1.5 --json");
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("--fj-gapped-fraction"), std::string::npos) << cmd << ": " << r.err;
  }
}

}  // namespace
