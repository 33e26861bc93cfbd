// SPDX-License-Identifier: MIT
#pragma once
/// The one interface through which every batch of independent DEM runs goes: the K seeds of one
/// calibration evaluation, the mixes of a campaign, the points of a sweep. A batch is a list of
/// plain-data UcsTasks; the executor returns their outcomes in task order. Today's implementation
/// runs them on a local thread pool; an MPI executor can implement the same interface (tasks and
/// outcomes serialise to JSON, task.hpp) without touching the loops.
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "calib/task.hpp"

namespace calib {

/// Called once per finished task with its index in the batch; calls are serialised.
using TaskDone = std::function<void(std::size_t index, const UcsOutcome& outcome)>;

class Executor {
 public:
  virtual ~Executor() = default;
  /// Runs every task and returns the outcomes in task order. Thread-safe: several calibrations
  /// may submit batches at once and share the workers. A numerically failed run is an outcome with
  /// ok = false; an exception thrown by a task (input error, resource exhaustion, bug) or by
  /// `on_done` is rethrown here once the whole batch has finished (the first one, in finishing order).
  [[nodiscard]] virtual std::vector<UcsOutcome> run(const std::vector<UcsTask>& batch,
                                                    const TaskDone& on_done = {}) = 0;
  /// How many tasks run at the same time.
  [[nodiscard]] virtual int concurrency() const = 0;
};

/// A pool of `workers` threads (0: std::thread::hardware_concurrency()). Each run gets
/// `threads_per_run` DEM threads (default 1: with several runs in flight, one thread each is the
/// efficient split, and results do not depend on the thread count). Tasks are taken in batch
/// order, first come first served across concurrent batches. The constructor throws
/// dem::ResourceError (after joining the threads it started) when a worker thread cannot start.
class LocalExecutor final : public Executor {
 public:
  explicit LocalExecutor(int workers = 0, int threads_per_run = 1);
  ~LocalExecutor() override;
  LocalExecutor(const LocalExecutor&) = delete;
  LocalExecutor& operator=(const LocalExecutor&) = delete;
  [[nodiscard]] std::vector<UcsOutcome> run(const std::vector<UcsTask>& batch, const TaskDone& on_done = {}) override;
  [[nodiscard]] int concurrency() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace calib
