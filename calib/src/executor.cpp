// SPDX-License-Identifier: MIT
#include "calib/executor.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <system_error>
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

  void stop_and_join();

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
      UcsOutcome outcome;
      std::exception_ptr error;
      // A task that fails numerically returns ok = false; anything it throws (bad input, a bug, no
      // memory), and anything the callback throws, is kept and rethrown by run() for the caller.
      try {
        outcome = run_ucs_task((*job.first->tasks)[job.second], threads_per_run);
      } catch (...) {
        error = std::current_exception();
      }
      detail::deliver(job, std::move(outcome), mutex, callback_mutex, error);
    }
  }
};

LocalExecutor::LocalExecutor(int workers, int threads_per_run) : impl_(std::make_unique<Impl>()) {
  if (workers < 0) throw dem::InputError("executor: workers must be >= 0");
  if (threads_per_run < 1) throw dem::InputError("executor: threads per run must be >= 1");
  if (workers == 0) workers = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  impl_->threads_per_run = threads_per_run;
  impl_->workers.reserve(static_cast<std::size_t>(workers));
  for (int i = 0; i < workers; ++i) {
    try {
      impl_->workers.emplace_back([this] { impl_->work(); });
    } catch (const std::exception& e) {  // std::system_error (EAGAIN) or std::bad_alloc
      // No thread (memory or process limits): join the ones started, then say what ran out. A
      // joinable std::thread destroyed here would call std::terminate.
      impl_->stop_and_join();
      throw dem::ResourceError("executor: could not start worker thread " + std::to_string(i + 1) + " of " +
                               std::to_string(workers) + " (" + e.what() + "); use fewer --workers");
    }
  }
}

void LocalExecutor::Impl::stop_and_join() {
  {
    std::lock_guard lock(mutex);
    stopping = true;
  }
  work_ready.notify_all();
  for (auto& w : workers)
    if (w.joinable()) w.join();
}

LocalExecutor::~LocalExecutor() { impl_->stop_and_join(); }

int LocalExecutor::concurrency() const { return static_cast<int>(impl_->workers.size()); }

std::vector<UcsOutcome> LocalExecutor::run(const std::vector<UcsTask>& batch, const TaskDone& on_done) {
  return detail::submit_and_wait(batch, on_done, impl_->mutex, impl_->queue, &impl_->work_ready);
}

}  // namespace calib
