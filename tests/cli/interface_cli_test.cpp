// SPDX-License-Identifier: MIT
// One consistent CLI (issue 15): --version, an unknown command named with the valid ones, --data on
// every command with the old spellings as hidden aliases giving the same result, --workers and
// --threads (and the deprecated old --threads), plurals, an undefined sdev with one seed.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using demcal::test::demcal;
using nlohmann::json;

const std::string kTable = std::string(" '") + DEMCAL_SOURCE_DIR + "/datasets/no_fines_concrete.csv'";

TEST(InterfaceCli, VersionPrintsVersionAndRevision) {
  const auto r = demcal("--version");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("demcal 0."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(git "), std::string::npos) << r.out;
}

TEST(InterfaceCli, UnknownCommandIsNamedWithTheValidOnes) {
  const auto r = demcal("simulat --mix 'Gravel A'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown command 'simulat'"), std::string::npos) << r.err;
  for (const char* c : {"simulate", "calibrate", "estimator", "savings", "sweep"})
    EXPECT_NE(r.err.find(c), std::string::npos) << c << " listed: " << r.err;
  const auto none = demcal("");
  EXPECT_EQ(none.exit_code, 2);
}

TEST(InterfaceCli, DataFlagAndItsOldSpellingsGiveTheSameCalibration) {
  const fs::path dir = demcal::test::temp_dir("iface_data");
  auto run = [&](const std::string& data_flag, const std::string& tag) {
    const auto r = demcal("calibrate --mix 'Crushed A' --backend standin --seeds 2 --workers 1 " + data_flag +
                          " --h5 '" + (dir / (tag + ".h5")).string() + "' --cache-dir '" + (dir / "cache").string() +
                          "' --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out);
  };
  const auto a = run("--data" + kTable, "data"), b = run("--csv" + kTable, "csv");
  EXPECT_EQ(a["pb_strength_mpa"], b["pb_strength_mpa"]);
  EXPECT_EQ(a["evaluations"], b["evaluations"]);
  // --csv is hidden: the help shows --data only.
  const auto help = demcal("calibrate --help");
  EXPECT_NE(help.out.find("--data"), std::string::npos);
  EXPECT_EQ(help.out.find("--csv"), std::string::npos) << help.out;
}

TEST(InterfaceCli, EstimatorFitTakesDataOrThePositionalFile) {
  const auto a = demcal("estimator fit --starts 2 --json --data" + kTable);
  const auto b = demcal("estimator fit --starts 2 --json" + kTable);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(json::parse(a.out)["params"], json::parse(b.out)["params"]);
}

TEST(InterfaceCli, OldThreadsAloneMeansWorkersWithAWarning) {
  const fs::path dir = demcal::test::temp_dir("iface_threads");
  const std::string base = "calibrate --mix 'Gravel A' --backend standin --seeds 2 --cache-dir '" + (dir / "c").string() + "'";
  const auto old = demcal(base + " --threads 2 --h5 '" + (dir / "a.h5").string() + "' --json");
  ASSERT_EQ(old.exit_code, 0) << old.err;
  EXPECT_NE(old.err.find("deprecated"), std::string::npos) << old.err;
  EXPECT_NE(old.err.find("--workers 2"), std::string::npos) << old.err;
  const auto now = demcal(base + " --workers 2 --threads 1 --h5 '" + (dir / "b.h5").string() + "' --json");
  ASSERT_EQ(now.exit_code, 0) << now.err;
  EXPECT_EQ(now.err.find("deprecated"), std::string::npos) << now.err;
  EXPECT_EQ(json::parse(old.out)["pb_strength_mpa"], json::parse(now.out)["pb_strength_mpa"]);
}

TEST(InterfaceCli, OneEvaluationIsSingular) {
  const fs::path dir = demcal::test::temp_dir("iface_plural");
  // Start at the stand-in's own answer: within tolerance at the first evaluation.
  const auto probe = demcal("calibrate --mix 'Gravel A' --backend standin --seeds 1 --workers 1 --json --h5 '" +
                            (dir / "p.h5").string() + "' --cache-dir '" + (dir / "c").string() + "'");
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  const double sigma = json::parse(probe.out)["pb_strength_mpa"].get<double>();
  const auto r = demcal("calibrate --mix 'Gravel A' --backend standin --seeds 1 --workers 1 --start " +
                        std::to_string(sigma) + " --h5 '" + (dir / "q.h5").string() + "' --cache-dir '" +
                        (dir / "c").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("after 1 evaluation ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(1 UCS run;"), std::string::npos) << r.out;
}

TEST(InterfaceCli, OneSeedHasNoStandardDeviation) {
  const fs::path dir = demcal::test::temp_dir("iface_sdev");
  const std::string args = "sweep --mix 'Light N' --param bond_strength_mpa --values 10 --seeds 1 --particles 250 "
                           "--size-mm 50 --workers 1 --quiet --out '" + dir.string() + "'";
  const auto j = demcal(args + " --json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto row = json::parse(j.out)["rows"][0];
  EXPECT_TRUE(row["sdev_peak_stress_mpa"].is_null()) << row.dump();
  EXPECT_GT(row["mean_peak_stress_mpa"].get<double>(), 0.0);
  const auto t = demcal(args);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("\u2013"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("0.000  "), std::string::npos) << t.out;
}

}  // namespace
