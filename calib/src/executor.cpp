// SPDX-License-Identifier: MIT
#include "calib/executor.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "dem/error.hpp"

namespace calib {

// One submitted batch: its tasks, where the outcomes go, and how many are still running.
struct Batch {
  const std::vector<UcsTask>* tasks = nullptr;
  std::vector<UcsOutcome> outcomes;
  const TaskDone* on_done = nullptr;
  std::size_t remaining = 0;
  std::condition_variable finished;
};

struct LocalExecutor::Impl {
  int threads_per_run = 1;
  std::mutex mutex;
  std::condition_variable work_ready;
  std::deque<std::pair<Batch*, std::size_t>> queue;  // (batch, task index), in submission order
  std::mutex callback_mutex;                         // serialises on_done calls
  bool stopping = false;
  std::vector<std::thread> workers;

  void work() {
    for (;;) {
      std::pair<Batch*, std::size_t> job;
      {
        std::unique_lock lock(mutex);
        work_ready.wait(lock, [&] { return stopping || !queue.empty(); });
        if (queue.empty()) return;  // stopping and nothing left
        job = queue.front();
        queue.pop_front();
      }
      Batch& b = *job.first;
      UcsOutcome outcome = run_ucs_task((*b.tasks)[job.second], threads_per_run);
      if (b.on_done && *b.on_done) {
        std::lock_guard cb(callback_mutex);
        try {
          (*b.on_done)(job.second, outcome);
        } catch (...) {
          // A progress callback must not take a worker down; the outcome is still delivered.
        }
      }
      std::lock_guard lock(mutex);
      b.outcomes[job.second] = std::move(outcome);
      if (--b.remaining == 0) b.finished.notify_all();
    }
  }
};

LocalExecutor::LocalExecutor(int workers, int threads_per_run) : impl_(std::make_unique<Impl>()) {
  if (workers < 0) throw dem::InputError("executor: workers must be >= 0");
  if (threads_per_run < 1) throw dem::InputError("executor: threads per run must be >= 1");
  if (workers == 0) workers = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  impl_->threads_per_run = threads_per_run;
  for (int i = 0; i < workers; ++i) impl_->workers.emplace_back([this] { impl_->work(); });
}

LocalExecutor::~LocalExecutor() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->work_ready.notify_all();
  for (auto& w : impl_->workers) w.join();
}

int LocalExecutor::concurrency() const { return static_cast<int>(impl_->workers.size()); }

std::vector<UcsOutcome> LocalExecutor::run(const std::vector<UcsTask>& batch, const TaskDone& on_done) {
  if (batch.empty()) return {};
  Batch b;
  b.tasks = &batch;
  b.outcomes.resize(batch.size());
  b.on_done = &on_done;
  b.remaining = batch.size();
  std::unique_lock lock(impl_->mutex);
  for (std::size_t i = 0; i < batch.size(); ++i) impl_->queue.emplace_back(&b, i);
  impl_->work_ready.notify_all();
  b.finished.wait(lock, [&] { return b.remaining == 0; });
  return std::move(b.outcomes);
}

}  // namespace calib
