// SPDX-License-Identifier: MIT
#pragma once
// What the local and the MPI executors share (executor.cpp, mpi_executor.cpp): one submitted batch,
// the queue of (batch, task index) in submission order, delivering an outcome, and submitting a
// batch and waiting for all its outcomes.
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <utility>
#include <vector>

#include "calib/executor.hpp"

namespace calib::detail {

struct Batch {
  const std::vector<UcsTask>* tasks = nullptr;
  std::vector<UcsOutcome> outcomes;
  const TaskDone* on_done = nullptr;
  std::size_t remaining = 0;
  std::condition_variable finished;
  std::exception_ptr error;  ///< the first task or callback exception, rethrown by submit_and_wait()
};

using Job = std::pair<Batch*, std::size_t>;  // (batch, task index)

/// Calls the batch's on_done (serialised by `callback_mutex`), then stores the outcome under `mutex`
/// and wakes the submitter when it was the batch's last. A task's exception (`error`) or one thrown
/// by on_done is kept (the first of the batch) and rethrown by submit_and_wait(): the executor never
/// swallows an input error, a bug or an exhausted resource.
inline void deliver(const Job& job, UcsOutcome outcome, std::mutex& mutex, std::mutex& callback_mutex,
                    std::exception_ptr error = nullptr) {
  Batch& b = *job.first;
  if (!error && b.on_done && *b.on_done) {
    std::lock_guard cb(callback_mutex);
    try {
      (*b.on_done)(job.second, outcome);
    } catch (...) {
      error = std::current_exception();
    }
  }
  std::lock_guard lock(mutex);
  b.outcomes[job.second] = std::move(outcome);
  if (error && !b.error) b.error = error;
  if (--b.remaining == 0) b.finished.notify_all();
}

/// Appends every task of `batch` to `queue` (under `mutex`), wakes `work_ready` if given, and waits
/// until all outcomes are in; returns them in task order.
inline std::vector<UcsOutcome> submit_and_wait(const std::vector<UcsTask>& batch, const TaskDone& on_done,
                                               std::mutex& mutex, std::deque<Job>& queue,
                                               std::condition_variable* work_ready) {
  if (batch.empty()) return {};
  Batch b;
  b.tasks = &batch;
  b.outcomes.resize(batch.size());
  b.on_done = &on_done;
  b.remaining = batch.size();
  std::unique_lock lock(mutex);
  for (std::size_t i = 0; i < batch.size(); ++i) queue.emplace_back(&b, i);
  if (work_ready) work_ready->notify_all();
  b.finished.wait(lock, [&] { return b.remaining == 0; });
  if (b.error) std::rethrow_exception(b.error);
  return std::move(b.outcomes);
}

}  // namespace calib::detail
