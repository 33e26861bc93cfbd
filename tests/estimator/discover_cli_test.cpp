// SPDX-License-Identifier: MIT
// `demcal estimator discover|synthesize|study` as a user runs them: one JSON object with the
// required fields, the loop end to end on the project's own undeclared-effect data, plots, exit
// codes and messages for bad input.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using demcal::test::CliRun;
using demcal::test::slurp;

fs::path temp_dir() { return demcal::test::temp_dir("discover_cli"); }
CliRun demcal(const std::string& args) { return demcal::test::demcal(args, "discover_cli"); }

const std::string kBundled = std::string(DEMCAL_SOURCE_DIR) + "/datasets/no_fines_concrete.csv";

void expect_errors(const nlohmann::json& e) {
  for (const char* k : {"mean_abs_rel_error", "max_abs_rel_error", "loo_mean_abs_rel_error"})
    EXPECT_TRUE(e[k].is_number()) << k;
}

TEST(DiscoverCli, Table2JsonHasBeforeAfterAndNoEffect) {
  const CliRun r = demcal("estimator discover '" + kBundled + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // throws unless stdout is exactly one JSON value
  ASSERT_TRUE(j.is_object());
  expect_errors(j["before"]);
  expect_errors(j["after"]);
  ASSERT_TRUE(j["effects_added"].is_array());
  EXPECT_TRUE(j["effects_added"].empty());
  EXPECT_EQ(j["before"], j["after"]);
  EXPECT_EQ(j["residuals"].size(), 7u);
  EXPECT_EQ(j["steps"][0]["permutations"], 5040);
  EXPECT_NE(j["steps"][0]["decision"].get<std::string>().find("stop:"), std::string::npos);
}

TEST(DiscoverCli, TextOnTable2ExplainsTheRefusal) {
  const CliRun r = demcal("estimator discover");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"Residuals per row", "Step 1", "collinear with the model", "Effects added", "none:",
                        "Error before and after", "before (base model)", "after (nothing added)", "all 5040 orderings"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST(DiscoverCli, EndToEndOnSyntheticDataWithAHiddenEffect) {
  const fs::path csv = temp_dir() / "hidden.csv";
  const fs::path plots = temp_dir() / "plots";
  fs::remove_all(plots);
  CliRun r = demcal("estimator synthesize --out '" + csv.string() +
                    "' --rows 24 --seed 11 --noise 0.015 --hidden age_days:power:0.08");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = demcal("estimator discover '" + csv.string() + "' --json --plot-dir '" + plots.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["effects_added"].size(), 1u);
  const auto& e = j["effects_added"][0];
  EXPECT_EQ(e["column"], "age_days");
  EXPECT_EQ(e["form"], "power_law");
  EXPECT_LE(e["ci95"][0].get<double>(), 0.08);
  EXPECT_GE(e["ci95"][1].get<double>(), 0.08);
  EXPECT_LE(e["p_value"].get<double>(), 0.05);
  EXPECT_LT(j["after"]["loo_mean_abs_rel_error"].get<double>(), j["before"]["loo_mean_abs_rel_error"].get<double>());
  ASSERT_EQ(j["plots"].size(), 1u);
  const fs::path png = j["plots"][0].get<std::string>();
  ASSERT_TRUE(fs::exists(png));
  EXPECT_EQ(slurp(png).substr(1, 3), "PNG");

  r = demcal("estimator discover '" + csv.string() + "' --max-effects 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ADDED"), std::string::npos);
  EXPECT_NE(r.out.find("after (with effects)"), std::string::npos);
}

TEST(DiscoverCli, BadInputExitsWith2AndAClearMessage) {
  const fs::path bare = temp_dir() / "bare.csv";
  std::ofstream(bare) << "name,aggregate,grading,density_kg_m3,fc_mpa,pb_strength_mpa\n"
                         "a,gravel,A,2343,32.0,24.5\nb,gravel,C,2257,26.7,20.8\n";
  CliRun r = demcal("estimator discover '" + bare.string() + "' --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("no candidate columns"), std::string::npos) << r.err;

  r = demcal("estimator discover '" + kBundled + "' --max-effects 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("too few rows for --max-effects 2: 7 rows - 4 identifiable base parameters"), std::string::npos)
      << r.err;

  r = demcal("estimator discover '" + kBundled + "' --columns frac_9_99");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such column"), std::string::npos) << r.err;

  const fs::path ragged = temp_dir() / "ragged.csv";
  std::ofstream(ragged) << "name,aggregate,grading,density_kg_m3,fc_mpa,pb_strength_mpa,w_c_ratio\n"
                           "a,gravel,A,2343,32.0,24.5,0.5\nb,gravel,C,2257,26.7\n";
  r = demcal("estimator discover '" + ragged.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ragged.csv:3"), std::string::npos) << r.err;

  EXPECT_EQ(demcal("estimator discover --alpha 2").exit_code, 2);
  EXPECT_EQ(demcal("estimator synthesize --out /tmp/x.csv --hidden slump:power:1").exit_code, 2);
}

TEST(DiscoverCli, StudyJsonIsOneObjectWithRates) {
  const CliRun r = demcal("estimator study --draws 4 --json --scenarios power_law,null");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["scenarios"].size(), 2u);
  EXPECT_EQ(j["scenarios"][0]["name"], "power_law");
  EXPECT_TRUE(j["scenarios"][0]["detection_rate"].is_number());
  EXPECT_TRUE(j["scenarios"][1]["detection_rate"].is_null());
  EXPECT_TRUE(j["scenarios"][1]["any_added_rate"].is_number());
  EXPECT_EQ(demcal("estimator study --draws 2 --scenarios nonsense").exit_code, 2);
}

}  // namespace
