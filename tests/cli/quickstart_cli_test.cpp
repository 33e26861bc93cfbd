// SPDX-License-Identifier: MIT
// docs/quickstart.md on a tiny case: a lab table without sigma_pb (one recycled 0/16 mix, a class
// the estimator has no factor for) -> `demcal savings --cold-starts 0 --no-refit` calibrates every
// mix -> table2_dem.csv and estimator_dem.json -> `estimator fit` / `predict` on them.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using demcal::test::demcal;
using nlohmann::json;

TEST(QuickstartCli, LabTableToCalibratedSigmaAndAFittedEstimator) {
  const fs::path dir = demcal::test::temp_dir("quickstart");
  fs::remove_all(dir / "out");
  const fs::path lab = demcal::test::write_file(
      dir / "lab.csv",
      "name,aggregate,grading,frac_8_16,frac_4_8,frac_0.5_4,frac_0_0.5,density_kg_m3,fc_mpa\n"
      "Gravel A,gravel,A,30,30,25,15,2343,32.0\n"
      "Crushed C,crushed,C,15,15,30,40,2364,53.3\n"
      "Recycled 0/16,recycled,0/16,30,30,25,15,2200,25.0\n");
  const auto r = demcal("savings --data '" + lab.string() + "' --cold-starts 0 --no-refit --seeds 1 --particles 250 "
                        "--size-mm 50 --tol 0.05 --workers 2 --out '" + (dir / "out").string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = json::parse(r.out);
  ASSERT_EQ(j["mixes"].size(), 3u);
  for (const auto& m : j["mixes"]) {
    EXPECT_TRUE(m["converged"].get<bool>()) << m.dump();
    EXPECT_LT(std::abs(m["rel_error"].get<double>()), 0.05) << m.dump();
  }
  // Strength ranking is kept by the calibrated bond strengths: Crushed C (53.3 MPa) needs the
  // strongest bonds, Recycled (25.0 MPa, same grading as Gravel A) weaker ones than Gravel A (32.0).
  auto sigma = [&](const std::string& name) {
    for (const auto& m : j["mixes"])
      if (m["mix"] == name) return m["pb_strength_mpa"].get<double>();
    return -1.0;
  };
  EXPECT_GT(sigma("Crushed C"), sigma("Gravel A"));
  EXPECT_GT(sigma("Gravel A"), sigma("Recycled 0/16"));
  // The report is about the user's data, and lists the files it wrote.
  const std::string report = demcal::test::slurp(dir / "out" / "report.md");
  EXPECT_EQ(report.find("paper, PFC3D"), std::string::npos);
  EXPECT_NE(report.find("given in your data"), std::string::npos);
  for (const auto& f : j["files"]) EXPECT_TRUE(fs::exists(f.get<std::string>())) << f;
  ASSERT_TRUE(fs::exists(dir / "out" / "estimator_dem.json"));

  const fs::path table = dir / "out" / "table2_dem.csv";
  const auto fit = demcal("estimator fit --data '" + table.string() + "' --starts 2 --json --save '" +
                          (dir / "est.json").string() + "'");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  EXPECT_EQ(json::parse(fit.out)["rows"], 3);
  const auto pred = demcal("estimator predict --aggregate recycled --grading 0/16 --density-kg-m3 2200 --fc-mpa 25 "
                           "--params '" + (dir / "est.json").string() + "' --json");
  ASSERT_EQ(pred.exit_code, 0) << pred.err;
  const auto p = json::parse(pred.out);
  EXPECT_GT(p["pb_strength_mpa"].get<double>(), 0.0);
  bool stated = false;
  for (const auto& w : p["warnings"]) stated = stated || w.get<std::string>().find("no aggregate factor") != std::string::npos;
  EXPECT_TRUE(stated) << p.dump();
}

TEST(QuickstartCli, UnknownClassesAreStillRefusedWithTheChoices) {
  const auto r = demcal("estimator predict --aggregate granite --grading A --density-kg-m3 2300 --fc-mpa 30");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("recycled|other"), std::string::npos) << r.err;
  const auto g = demcal("estimator predict --aggregate gravel --grading 32/0 --density-kg-m3 2300 --fc-mpa 30");
  EXPECT_EQ(g.exit_code, 2) << "a sieve range needs d < D";
}

}  // namespace
