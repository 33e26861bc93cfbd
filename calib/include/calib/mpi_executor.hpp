// SPDX-License-Identifier: MIT
#pragma once
/// The Executor over MPI ranks (Open MPI, C API): rank 0 owns the search loops, the history and
/// every file; ranks 1..N-1 are workers that run one DEM task at a time. Tasks travel as their
/// JSON text (task.hpp to_json, an exact round trip), outcomes come back the same way, so a task
/// run on a worker gives bit for bit the outcome it gives in the local thread pool.
///
/// Scheduling is dynamic: rank 0 keeps one queue of (batch, task) in submission order and hands
/// the next task to the first idle worker; several calibrations may submit batches at once (as
/// `savings` does) and share the workers. Packings are shared through the task's cache folder
/// (written atomically by whichever rank makes it first, task.hpp), which must therefore be a path
/// every rank can reach (a shared filesystem on a cluster, docs/cluster.md).
///
/// With one rank (`demcal ... --executor mpi` without mpirun, or `mpirun -n 1`) there is no worker:
/// rank 0 runs the tasks itself, one at a time, and says so on stderr.
///
/// Failures: a task that fails is an outcome with ok = false (as in the local executor), and rank 0
/// prints which task failed on which rank. A worker that dies (signal, out of memory) makes Open MPI
/// abort the whole job; rank 0 then prints, before it goes, every task that was in flight (batch
/// index, mix, seed, rank), so the user knows what was lost; finished evaluations are already in the
/// history file, so rerunning the same command resumes.
#include <memory>

#include "calib/executor.hpp"

namespace calib {

/// This process's place in the MPI job.
struct MpiWorld {
  int rank = 0;
  int size = 1;
};

/// Initialises MPI once per process (MPI_THREAD_SERIALIZED; MPI_Finalize runs at exit) and returns
/// the rank and size. Throws dem::InputError when demcal was built without MPI.
[[nodiscard]] MpiWorld mpi_init();

/// True when demcal was built with MPI.
[[nodiscard]] bool mpi_available();

/// Ranks >= 1: serves tasks from rank 0 until it says stop (or the job ends). `threads_per_run` DEM
/// threads per task (results do not depend on it).
void mpi_worker_loop(int threads_per_run = 1);

/// Rank 0 only (dem::InputError elsewhere). One per job: its destructor tells every worker to stop.
class MpiExecutor final : public Executor {
 public:
  explicit MpiExecutor(int threads_per_run = 1);
  ~MpiExecutor() override;
  MpiExecutor(const MpiExecutor&) = delete;
  MpiExecutor& operator=(const MpiExecutor&) = delete;
  [[nodiscard]] std::vector<UcsOutcome> run(const std::vector<UcsTask>& batch, const TaskDone& on_done = {}) override;
  /// Workers (ranks - 1), or 1 with a single rank.
  [[nodiscard]] int concurrency() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace calib
