// SPDX-License-Identifier: MIT
// Error channels of a batch (issue 11): a numerically failed run is a penalised outcome; an input
// error, a bug or an exhausted resource propagates out of run(); callback exceptions are not
// swallowed; a worker thread that cannot start is a ResourceError, not std::terminate.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include "calib/calibrate.hpp"
#include "calib/executor.hpp"
#include "calib/task.hpp"
#include "dem/error.hpp"
#include "dem/mix.hpp"

namespace {

std::vector<calib::UcsTask> standin_tasks(std::size_t seeds) {
  static const dem::MixTable table = dem::load_mix_table(dem::bundled_mix_table());
  calib::EvaluationSpec spec;
  spec.mix = table.find("Gravel A");
  spec.backend = calib::Backend::StandIn;
  spec.standin = calib::standin_for_mix(spec.mix, 30e6);
  spec.seeds = seeds;
  return spec.tasks(25e6);
}

}  // namespace

TEST(ErrorChannels, NumericalFailureIsAPenalisedOutcome) {
  auto tasks = standin_tasks(3);
  tasks[1].standin.fail_below_pa = 1e9;  // "simulated divergence"
  calib::LocalExecutor ex(2);
  const auto out = ex.run(tasks);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_TRUE(out[0].ok);
  EXPECT_FALSE(out[1].ok);
  EXPECT_TRUE(out[2].ok);
}

TEST(ErrorChannels, InputErrorOfATaskPropagates) {
  auto tasks = standin_tasks(3);
  tasks[2].backend = calib::Backend::Dem;
  tasks[2].genesis.geometry.width_m = -1.0;  // genesis: InputError, not a property of the trial
  EXPECT_THROW((void)calib::run_ucs_task(tasks[2]), dem::InputError);
  calib::LocalExecutor ex(2);
  EXPECT_THROW((void)ex.run(tasks), dem::InputError);
  // The pool survives and runs the next batch.
  EXPECT_EQ(ex.run(standin_tasks(2)).size(), 2u);
}

TEST(ErrorChannels, CallbackExceptionIsNotSwallowed) {
  calib::LocalExecutor ex(2);
  std::size_t calls = 0;
  const calib::TaskDone throws = [&](std::size_t i, const calib::UcsOutcome&) {
    ++calls;
    if (i == 1) throw std::runtime_error("callback failed");
  };
  EXPECT_THROW((void)ex.run(standin_tasks(4), throws), std::runtime_error);
  EXPECT_EQ(calls, 4u);  // the other tasks still finished and reported
}

TEST(ErrorChannels, ThreadThatCannotStartIsAResourceError) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: RLIMIT_AS cannot be used";
#else
  // In a child: cap the address space so that thread stacks (8 MiB each) run out after a few.
  const pid_t child = ::fork();
  if (child == 0) {
    std::size_t vm_kb = 0;
    std::ifstream status("/proc/self/status");
    for (std::string key; status >> key;)
      if (key == "VmSize:") status >> vm_kb;
    const rlim_t cap = (vm_kb + 64 * 1024) * 1024;
    const rlimit rl{cap, cap};
    if (::setrlimit(RLIMIT_AS, &rl) != 0) ::_exit(3);
    try {
      calib::LocalExecutor ex(2000);
      ::_exit(2);  // every thread started: the cap did not bite
    } catch (const dem::ResourceError& e) {
      ::_exit(std::string(e.what()).find("could not start worker thread") != std::string::npos ? 0 : 4);
    } catch (...) {
      ::_exit(5);
    }
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the child died of signal " << WTERMSIG(status) << " (std::terminate?)";
  EXPECT_EQ(WEXITSTATUS(status), 0);
#endif
}
