// SPDX-License-Identifier: MIT
// `demcal calibrate` and `demcal savings` as a user runs them, on the stand-in backend: one JSON
// object on stdout and progress on stderr, exit codes and messages for bad input, resumption after
// kill -9 and Ctrl-C without repeating a finished evaluation, the default history name, and the
// savings report files (Table 2 as our DEM sees it feeds `demcal estimator fit` and `--estimator-params`).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "calib/history.hpp"
#include "support/cli_run.hpp"
#include "dem/mix.hpp"
#include "estimator/dataset.hpp"
#include "estimator/params_io.hpp"


namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using demcal::test::CliRun;
using demcal::test::slurp;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("demcal_calib_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs demcal in `dir` with `args` (shell syntax).
CliRun demcal(const fs::path& dir, const std::string& args) { return demcal::test::demcal_in(dir, args); }

json parse_one_object(const std::string& text) {
  json j = json::parse(text);  // throws on anything but exactly one JSON value
  EXPECT_TRUE(j.is_object());
  return j;
}

const std::string kStandin = "--backend standin ";

TEST(CalibrateCli, JsonIsOneObjectWithTheIssueFieldsAndProgressGoesToStderr) {
  const fs::path dir = fresh_dir("json");
  const CliRun r = demcal(dir, "calibrate --mix 'Crushed A' --target-mpa 40.6 " + kStandin + "--json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = parse_one_object(r.out);
  for (const char* key : {"mix", "target_mpa", "pb_strength_mpa", "simulated_mpa", "rel_error", "evaluations", "ucs_runs",
                          "start", "start_pb_strength_mpa", "converged", "wall_seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["mix"], "Crushed A");
  EXPECT_EQ(j["target_mpa"], 40.6);
  EXPECT_EQ(j["start"], "estimator");
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_LE(std::abs(j["rel_error"].get<double>()), 0.02);
  EXPECT_EQ(j["ucs_runs"].get<int>(), 5 * j["evaluations"].get<int>());
  EXPECT_NE(r.err.find("evaluation 1: sigma_pb"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("within tolerance"), std::string::npos) << r.err;
}

TEST(CalibrateCli, TheSameCommandAgainResumesFromTheDefaultHistory) {
  const fs::path dir = fresh_dir("default_history");
  const std::string args = "calibrate --mix 'Gravel N' --start cold --cold-seed 2 " + kStandin + "--json";
  const CliRun first = demcal(dir, args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const json a = parse_one_object(first.out);
  EXPECT_TRUE(fs::exists(dir / a["history"].get<std::string>()));
  EXPECT_EQ(a["history"].get<std::string>().rfind("calibration_gravel_n_", 0), 0u);
  EXPECT_TRUE(fs::is_directory(dir / ".demcal_cache"));
  const json b = parse_one_object(demcal(dir, args).out);
  EXPECT_EQ(b["history"], a["history"]);
  EXPECT_EQ(b["new_evaluations"], 0);
  EXPECT_EQ(b["replayed_evaluations"], a["evaluations"]);
  EXPECT_EQ(b["pb_strength_mpa"], a["pb_strength_mpa"]);
  // Another target is another calibration: its own file, the same cached packings.
  const json c = parse_one_object(demcal(dir, "calibrate --mix 'Gravel N' --target-mpa 25 " + kStandin + "--json").out);
  EXPECT_NE(c["history"], a["history"]);
  EXPECT_EQ(c["packings_generated"], 0);
}

// Starts demcal in the background (stdout/stderr to files) and returns its pid.
pid_t spawn_demcal(const fs::path& dir, const std::vector<std::string>& args) {
  std::vector<std::string> argv{DEMCAL_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = demcal::test::spawn_in(dir, argv);
  EXPECT_GT(pid, 0);
  return pid;
}

std::size_t recorded(const fs::path& h5) {
  std::error_code ec;
  if (!fs::exists(h5, ec)) return 0;
  try {
    return calib::load_history(h5).records.size();
  } catch (const std::exception&) {
    ADD_FAILURE() << "history unreadable while being written: " << h5;
    return 0;
  }
}

TEST(CalibrateCli, ResumesAfterKillNineAndCtrlCWithoutRepeatingFinishedEvaluations) {
  for (const int sig : {SIGKILL, SIGINT}) {
    const fs::path dir = fresh_dir("kill_" + std::to_string(sig));
    const std::string common = "--mix 'Gravel C' --start cold --cold-seed 3 --method bobyqa " + kStandin;
    // Reference: the same calibration uninterrupted.
    const json ref = parse_one_object(demcal(dir, "calibrate " + common + "--h5 ref.h5 --json").out);
    ASSERT_GE(ref["evaluations"].get<int>(), 3);

    const pid_t pid = spawn_demcal(dir, {"calibrate", "--mix", "Gravel C", "--start", "cold", "--cold-seed", "3",
                                         "--method", "bobyqa", "--backend", "standin", "--standin-delay-s", "0.1",
                                         "--h5", (dir / "run.h5").string(), "--cache-dir", (dir / "cache").string()});
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (recorded(dir / "run.h5") < 2 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be interrupted";
    const std::size_t done = recorded(dir / "run.h5");
    ASSERT_GE(done, 2u);
    ASSERT_LT(done, ref["evaluations"].get<std::size_t>());

    const CliRun again = demcal(dir, "calibrate " + common + "--h5 run.h5 --cache-dir cache --json");
    ASSERT_EQ(again.exit_code, 0) << again.err;
    const json j = parse_one_object(again.out);
    EXPECT_EQ(j["replayed_evaluations"].get<std::size_t>(), done);
    EXPECT_EQ(j["new_evaluations"].get<std::size_t>(), ref["evaluations"].get<std::size_t>() - done);
    EXPECT_EQ(j["evaluations"], ref["evaluations"]);
    EXPECT_EQ(j["pb_strength_mpa"], ref["pb_strength_mpa"]);
    EXPECT_EQ(again.err.find("generated in"), std::string::npos) << "the interrupted run's packings were cached";
    EXPECT_NE(again.err.find("packing from cache"), std::string::npos);
    EXPECT_NE(again.err.find("from the history file"), std::string::npos);
    for (const auto& e : fs::directory_iterator(dir))  // a temporary the kill left is cleaned up
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST(CalibrateCli, RefusesAHistoryWithOtherInputsUnlessRestart) {
  const fs::path dir = fresh_dir("mismatch");
  ASSERT_EQ(demcal(dir, "calibrate --mix 'Light N' " + kStandin + "--h5 h.h5").exit_code, 0);
  const CliRun r = demcal(dir, "calibrate --mix 'Light N' --tol 0.01 " + kStandin + "--h5 h.h5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("tolerance"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--restart"), std::string::npos) << r.err;
  EXPECT_EQ(demcal(dir, "calibrate --mix 'Light N' --tol 0.01 " + kStandin + "--h5 h.h5 --restart").exit_code, 0);
}

TEST(CalibrateCli, BadInputExitsWithTwoAndLeavesNoFiles) {
  const fs::path dir = fresh_dir("bad");
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {"--mix 'Crushed Z'", "Crushed A"},  // the message lists the known mixes
      {"--mix 'Crushed A' --target-mpa -5", "target"},
      {"--mix 'Crushed A' --target-mpa nan", "target"},
      {"--mix 'Crushed A' --tol -0.1", "tol"},
      {"--mix 'Crushed A' --tol nan", "tol"},
      {"--mix 'Crushed A' --start warm", "--start"},
      {"--mix 'Crushed A' --start -20", "--start"},
      {"--mix 'Crushed A' --h5 missing/folder/h.h5", "does not exist"},
      {"--mix 'Crushed A' --seeds 0", "seeds"},
      {"--mix 'Crushed A' --resolution ultra", "resolution"},
      {"--mix 'Crushed A' --estimator-params nothere.json", "nothere.json"},
  };
  for (const auto& c : cases) {
    const CliRun r = demcal(dir, "calibrate " + c.args + " " + kStandin + "--json");
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "stdout.txt" || name == "stderr.txt") << "left behind: " << name;
  }
}

TEST(SavingsCli, WritesTheReportAndTableTwoAsOurModelSeesIt) {
  const fs::path dir = fresh_dir("savings");
  const CliRun r = demcal(dir, "savings " + kStandin + "--cold-starts 3 --out report --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = parse_one_object(r.out);
  EXPECT_EQ(j["warm"]["calibrations"], 7);
  EXPECT_EQ(j["warm"]["converged"], 7);
  EXPECT_EQ(j["cold"]["calibrations"], 21);
  EXPECT_LE(j["warm"]["evaluations_mean"].get<double>(), 2.0);
  EXPECT_LE(j["warm"]["evaluations_max"].get<int>(), 3);
  EXPECT_GT(j["cold"]["evaluations_mean"].get<double>(), j["warm"]["evaluations_mean"].get<double>());
  EXPECT_EQ(j["packings_generated"], 35) << "one genesis per mix and seed for all 49 calibrations";
  EXPECT_EQ(j["paper"]["cold_iterations_at_least"], 12);
  for (const char* f : {"report.md", "savings.csv", "table2_dem.csv", "estimator_dem.json", "convergence.png"})
    EXPECT_GT(fs::file_size(dir / "report" / f), 100u) << f;
  const std::string md = slurp(dir / "report" / "report.md");
  EXPECT_NE(md.find("at least 12 iterations"), std::string::npos);
  EXPECT_NE(md.find("Table 2 as our DEM sees it"), std::string::npos);

  // Table 2 in the bundled format: a mix table and an estimator data set.
  const auto table = dem::load_mix_table(dir / "report" / "table2_dem.csv");
  EXPECT_EQ(table.mixes.size(), 7u);
  const auto data = estimator::load_dataset(dir / "report" / "table2_dem.csv");
  for (std::size_t i = 0; i < data.size(); ++i)
    EXPECT_NEAR(data.rows[i].pb_strength_pa / 1e6, j["mixes"][i]["pb_strength_mpa"].get<double>(), 1e-3);
  EXPECT_EQ(demcal(dir, "estimator fit report/table2_dem.csv --json").exit_code, 0);

  // The refitted parameters as a warm start: a start within a few per cent of the answer.
  const auto saved = estimator::load_params(dir / "report" / "estimator_dem.json");
  EXPECT_GT(saved.params.c_density_kg_m3, 0.0);
  const json w = parse_one_object(
      demcal(dir, "calibrate --mix 'Gravel A' " + kStandin + "--estimator-params report/estimator_dem.json --json").out);
  EXPECT_LE(w["evaluations"].get<int>(), 2);
  EXPECT_TRUE(w["converged"].get<bool>());

  // Run again: every calibration is answered from its history.
  const json again = parse_one_object(demcal(dir, "savings " + kStandin + "--cold-starts 3 --out report --json").out);
  EXPECT_EQ(again["packings_generated"], 35) << "counts come from the histories, nothing new is generated";
  EXPECT_EQ(again["warm"]["evaluations_mean"], j["warm"]["evaluations_mean"]);

  const CliRun bad = demcal(dir, "savings " + kStandin + "--mix 'Nope' --out report2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("Crushed A"), std::string::npos);
}

}  // namespace
