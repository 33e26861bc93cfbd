// SPDX-License-Identifier: MIT
#include "calib/executor.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "batch.hpp"
#include "dem/error.hpp"

namespace calib {

using detail::Job;

struct LocalExecutor::Impl {
  int threads_per_run = 1;
  std::mutex mutex;
  std::condition_variable work_ready;
  std::deque<Job> queue;  // in submission order
  std::mutex callback_mutex;                         // serialises on_done calls
  bool stopping = false;
  std::vector<std::thread> workers;

  void work() {
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex);
        work_ready.wait(lock, [&] { return stopping || !queue.empty(); });
        if (queue.empty()) return;  // stopping and nothing left
        job = queue.front();
        queue.pop_front();
      }
      detail::deliver(job, run_ucs_task((*job.first->tasks)[job.second], threads_per_run), mutex, callback_mutex);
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
  return detail::submit_and_wait(batch, on_done, impl_->mutex, impl_->queue, &impl_->work_ready);
}

}  // namespace calib
