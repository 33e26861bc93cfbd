// SPDX-License-Identifier: MIT
#pragma once
/// `--executor local|mpi`, shared by every batch command through CalibArgs and StudyArgs (and
/// calibrate-properties): which calib::Executor runs the DEM tasks. `mpi` needs the job started with
/// mpirun/srun; rank 0 runs the command and writes every file, the other ranks only run tasks
/// (calib/mpi_executor.hpp, docs/cluster.md).
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <memory>
#include <string>

#include "calib/executor.hpp"
#include "calib/mpi_executor.hpp"

namespace demcal::cli {

struct ExecutorArgs {
  std::string kind = "local";

  void add_to(CLI::App* cmd) {
    cmd->add_option("--executor", kind,
                    "local (default: a thread pool, --workers runs at once) or mpi (under mpirun -n N: rank 0 runs "
                    "the search, N - 1 ranks run one DEM task each; --threads is then ignored)")
        ->check(CLI::IsMember({"local", "mpi"}));
  }

  /// The executor of this command. With `mpi` on a rank other than 0 this never returns: the rank
  /// serves tasks until rank 0 is done, then the process ends (exit 0) without running the command.
  [[nodiscard]] std::unique_ptr<calib::Executor> make(int local_workers, int threads_per_run = 1) const {
    if (kind != "mpi") return std::make_unique<calib::LocalExecutor>(local_workers, threads_per_run);
    if (calib::mpi_init().rank != 0) {
      calib::mpi_worker_loop();
      std::exit(0);
    }
    return std::make_unique<calib::MpiExecutor>();
  }
};

}  // namespace demcal::cli
