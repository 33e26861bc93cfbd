// SPDX-License-Identifier: MIT
// `demcal ... --executor mpi` as a user runs it under mpirun (oversubscribed, loopback only): the
// calibration on tiny real DEM runs gives bit for bit the local executor's result for 1, 2 and 3
// ranks and without mpirun; a study command takes the flag too; a job killed by a signal resumes
// without repeating a finished evaluation; a worker killed by SIGKILL ends the job (no hang) with
// rank 0 naming the task that was lost.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/history.hpp"
#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("demcal_mpi_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kMpirun = std::string("'") + DEMCAL_MPIEXEC +
                            "' --oversubscribe --allow-run-as-root --mca btl self,vader,tcp --mca btl_tcp_if_include lo";

std::vector<std::string> mpirun_argv(int ranks) {
  return {DEMCAL_MPIEXEC, "--oversubscribe", "--allow-run-as-root", "--mca", "btl", "self,vader,tcp",
          "--mca", "btl_tcp_if_include", "lo", "-n", std::to_string(ranks), DEMCAL_BINARY};
}

// Runs `mpirun -n ranks demcal <args>` in `dir` (0 ranks: demcal without mpirun).
demcal::test::CliRun run_in(const fs::path& dir, int ranks, const std::string& args) {
  if (ranks == 0) return demcal::test::demcal_in(dir, args);
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && " + kMpirun + " -n " + std::to_string(ranks) + " '" +
                          DEMCAL_BINARY + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  demcal::test::CliRun r;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = demcal::test::slurp(out);
  r.err = demcal::test::slurp(err);
  return r;
}

pid_t spawn(const fs::path& dir, const std::vector<std::string>& argv) {
  const pid_t pid = demcal::test::spawn_in(dir, argv);
  EXPECT_GT(pid, 0);
  return pid;
}

// Waits for `pid` at most `seconds`; kills it (and fails) if it hangs. Returns the wait status.
int wait_bounded(pid_t pid, int seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "the MPI job hung; killed after " << seconds << " s";
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return status;
}

std::size_t recorded(const fs::path& h5) {
  std::error_code ec;
  if (!fs::exists(h5, ec)) return 0;
  try {
    return calib::load_history(h5).records.size();
  } catch (const std::exception&) {
    return 0;
  }
}

// The pid of MPI rank `rank` among the children of `parent` (mpirun starts the ranks itself on one
// host), from OMPI_COMM_WORLD_RANK in each process's environment; -1 if not (yet) there.
pid_t rank_pid(pid_t parent, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string pid_s, comm, state;
    long ppid = 0;
    if (!(stat >> pid_s >> comm >> state >> ppid) || ppid != parent) continue;
    std::ifstream env(e.path() / "environ", std::ios::binary);
    std::string var;
    while (std::getline(env, var, '\0'))
      if (var == want) return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

const std::string kTiny = "calibrate --mix 'Crushed N' --seeds 3 --size-mm 50 --particles 60 --max-evals 6 --json ";

TEST(MpiCli, CalibrationIsBitIdenticalToTheLocalExecutorForOneTwoAndThreeRanks) {
  const fs::path dir = fresh_dir("identical");
  const auto local = run_in(dir, 0, kTiny + "--h5 local.h5 --cache-dir cache_local");
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const json ref = json::parse(local.out);
  ASSERT_GE(ref["evaluations"].get<int>(), 2);
  for (const int ranks : {0, 1, 2, 3}) {
    SCOPED_TRACE("ranks " + std::to_string(ranks));
    const std::string tag = "mpi" + std::to_string(ranks);
    const auto r = run_in(dir, ranks, kTiny + "--executor mpi --h5 " + tag + ".h5 --cache-dir cache_" + tag);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json j = json::parse(r.out);  // exactly one object: workers print nothing
    if (ranks <= 1) {
      EXPECT_NE(r.err.find("one rank, no worker"), std::string::npos) << r.err;
    }
    EXPECT_EQ(j["pb_strength_mpa"], ref["pb_strength_mpa"]);
    EXPECT_EQ(j["simulated_mpa"], ref["simulated_mpa"]);
    EXPECT_EQ(j["evaluations"], ref["evaluations"]);
    ASSERT_EQ(j["history_evaluations"].size(), ref["history_evaluations"].size());
    for (std::size_t e = 0; e < ref["history_evaluations"].size(); ++e) {
      EXPECT_EQ(j["history_evaluations"][e]["sigma_pb_mpa"], ref["history_evaluations"][e]["sigma_pb_mpa"]);
      EXPECT_EQ(j["history_evaluations"][e]["simulated_mpa"], ref["history_evaluations"][e]["simulated_mpa"]);
    }
    EXPECT_EQ(j["packings_generated"].get<int>(), 3) << "each packing made once, by whichever rank ran it first";
  }
}

TEST(MpiCli, AStudyCommandRunsDistributedWithTheSameResult) {
  const fs::path dir = fresh_dir("sweep");
  const std::string args = "sweep --mix 'Crushed N' --seeds 2 --size-mm 50 --particles 60 --param bond_strength_mpa "
                           "--values 25,35 --quiet --json ";
  const auto local = run_in(dir, 0, args + "--out local");
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const auto mpi = run_in(dir, 3, args + "--out mpi --executor mpi");
  ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
  const json a = json::parse(local.out), b = json::parse(mpi.out);
  ASSERT_EQ(a["rows"].size(), 2u) << local.out;
  EXPECT_EQ(a["rows"], b["rows"]);
  EXPECT_EQ(b["ucs_runs"].get<int>(), 4);
}

TEST(MpiCli, AJobKilledMidwayResumesWithoutRepeatingAFinishedEvaluation) {
  const fs::path dir = fresh_dir("resume");
  const std::string common = "--mix 'Gravel C' --start cold --cold-seed 3 --method bobyqa --backend standin ";
  const auto ref_run = run_in(dir, 0, "calibrate " + common + "--h5 ref.h5 --json");
  ASSERT_EQ(ref_run.exit_code, 0) << ref_run.err;
  const json ref = json::parse(ref_run.out);
  ASSERT_GE(ref["evaluations"].get<int>(), 3);

  auto argv = mpirun_argv(3);
  for (const char* a : {"calibrate", "--mix", "Gravel C", "--start", "cold", "--cold-seed", "3", "--method", "bobyqa",
                        "--backend", "standin", "--standin-delay-s", "1", "--executor", "mpi", "--h5", "run.h5",
                        "--cache-dir", "cache"})
    argv.emplace_back(a);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  const pid_t pid = spawn(dir, argv);
  fs::current_path(cwd);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (recorded(dir / "run.h5") < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGTERM);  // what Slurm's scancel / a time limit sends
  const int status = wait_bounded(pid, 60);
  ASSERT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the run finished before it could be interrupted";
  const std::size_t done = recorded(dir / "run.h5");
  ASSERT_GE(done, 1u);
  ASSERT_LT(done, ref["evaluations"].get<std::size_t>());

  const auto again = run_in(dir, 3, "calibrate " + common + "--executor mpi --h5 run.h5 --cache-dir cache --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const json j = json::parse(again.out);
  EXPECT_EQ(j["replayed_evaluations"].get<std::size_t>(), done);
  EXPECT_EQ(j["new_evaluations"].get<std::size_t>(), ref["evaluations"].get<std::size_t>() - done);
  EXPECT_EQ(j["pb_strength_mpa"], ref["pb_strength_mpa"]);
}

TEST(MpiCli, AWorkerKilledBySignalEndsTheJobAndRankZeroNamesTheLostTask) {
  const fs::path dir = fresh_dir("dead_worker");
  auto argv = mpirun_argv(3);
  for (const char* a : {"calibrate", "--mix", "Gravel A", "--backend", "standin", "--standin-delay-s", "3", "--seeds",
                        "2", "--executor", "mpi", "--h5", "dead.h5", "--cache-dir", "cache"})
    argv.emplace_back(a);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  ::setenv("DEMCAL_MPI_TRACE", "1", 1);  // rank 0 says when it has sent rank 1 its task
  const pid_t pid = spawn(dir, argv);
  ::unsetenv("DEMCAL_MPI_TRACE");
  fs::current_path(cwd);
  pid_t worker = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while ((worker = rank_pid(pid, 1)) < 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_GT(worker, 0) << "rank 1 not found";
  // Rank 1 holds its task (a 3 s stand-in run) from the moment rank 0 has sent it: no guess of how
  // long the start takes on a loaded machine.
  const std::string err_file = (dir / "bg_stderr.txt").string();
  while (demcal::test::slurp(err_file).find("[mpi] sent rank 1:") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_NE(demcal::test::slurp(err_file).find("[mpi] sent rank 1:"), std::string::npos) << demcal::test::slurp(err_file);
  ::kill(worker, SIGKILL);
  const int status = wait_bounded(pid, 60);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const std::string err = demcal::test::slurp(err_file);
  EXPECT_NE(err.find("they are lost"), std::string::npos) << err;
  EXPECT_NE(err.find("rank 1: task 1/2 of a batch (mix \"Gravel A\", seed 1"), std::string::npos) << err;
  EXPECT_NE(err.find("run the same command again to resume"), std::string::npos) << err;
}

}  // namespace
