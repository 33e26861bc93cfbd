// SPDX-License-Identifier: MIT
#include "calib/mpi_executor.hpp"

#include "batch.hpp"
#include "dem/error.hpp"

#ifdef DEMCAL_HAVE_MPI

// The C API only: keep Open MPI / MPICH from pulling in their deprecated C++ bindings.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <time.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <deque>
#include <exception>
#include <new>
#include <stdexcept>
#include <system_error>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace calib {
namespace {

constexpr int kTagTask = 1;    // rank 0 -> worker: one task's JSON
constexpr int kTagStop = 2;    // rank 0 -> worker: no more tasks
constexpr int kTagResult = 3;  // worker -> rank 0: the outcome's JSON
constexpr int kTagError = 4;   // worker -> rank 0: the task threw: {"channel", "message"} (the error is rethrown on rank 0)
// Both sides poll (MPI_Iprobe) and sleep this long when there is nothing to do: Open MPI's blocking
// calls spin, which would take a core from the DEM runs on an oversubscribed node. Tasks take
// seconds, so a millisecond of latency is nothing.
constexpr auto kPollInterval = std::chrono::milliseconds(1);

void finalize_at_exit() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) MPI_Finalize();
}

std::string task_label(const UcsTask& t) {
  return "mix \"" + t.mix + "\", seed " + std::to_string(t.genesis.seed) + ", " + std::string(to_string(t.test)) +
         ", sigma_pb " + std::to_string(t.material.bond.tensile_strength_pa / 1e6) + " MPa";
}

// Checks an MPI return code (the communicator returns errors instead of aborting).
void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw std::runtime_error(std::string("MPI ") + what + " failed: " + std::string(text, static_cast<std::size_t>(len)));
}

void send_text(const std::string& s, int dest, int tag) {
  check(MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD), "send");
}

// A task's exception as it travels to rank 0: its channel (input, resource, bug) and message.
std::string error_json(const char* channel, const std::string& message) {
  return nlohmann::json{{"channel", channel}, {"message", message}}.dump();
}

// The exception rank 0 rethrows for a worker's error message: the same channel as on the worker.
std::exception_ptr error_from_json(const std::string& text) {
  std::string channel = "bug", message = text;
  try {
    const auto j = nlohmann::json::parse(text);
    channel = j.at("channel").get<std::string>();
    message = j.at("message").get<std::string>();
  } catch (const std::exception&) {
    message = "unreadable error from a worker: " + text;
  }
  if (channel == "input") return std::make_exception_ptr(dem::InputError(message));
  if (channel == "resource") return std::make_exception_ptr(dem::ResourceError(message));
  return std::make_exception_ptr(std::runtime_error(message));
}

std::string recv_text(const MPI_Status& probed) {
  int n = 0;
  check(MPI_Get_count(&probed, MPI_CHAR, &n), "get_count");
  std::string s(static_cast<std::size_t>(n), '\0');
  check(MPI_Recv(s.data(), n, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "recv");
  return s;
}

// What rank 0 prints when the job is stopped under it (a dead worker makes mpirun terminate every
// rank): one fixed line per rank, written by the dispatcher and read by the signal handler, which
// may only use write(2). The handler composes the whole report in a buffer sized up front and writes
// it with one write(2), as fast as it can: mpirun's SIGKILL may follow its SIGTERM within
// milliseconds (see on_worker_stop_signal), and a report written line by line was once cut after its
// first line (CI, 25 Dec 2026).
constexpr std::size_t kLineBytes = 400;
constexpr std::size_t kFrameBytes = 512;  // the header and the closing line
struct InFlight {
  std::vector<std::array<char, kLineBytes>> line;
  std::unique_ptr<std::atomic<int>[]> busy;
  std::vector<char> report;  // kFrameBytes + ranks * kLineBytes, filled by report_in_flight
  int ranks = 0;
};
InFlight* g_in_flight = nullptr;

void write_all(const char* s, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Appends the NUL-terminated s to buf at *used, never past cap (strlen and memcpy are
// async-signal-safe, POSIX.1-2016).
void append(char* buf, std::size_t cap, std::size_t* used, const char* s) {
  const std::size_t n = std::strlen(s);
  const std::size_t room = cap - *used;
  const std::size_t k = n < room ? n : room;
  std::memcpy(buf + *used, s, k);
  *used += k;
}

void report_in_flight(const char* why) {
  if (!g_in_flight) return;
  char* buf = g_in_flight->report.data();
  const std::size_t cap = g_in_flight->report.size();
  std::size_t used = 0;
  append(buf, cap, &used, why);
  bool any = false;
  for (int r = 1; r < g_in_flight->ranks; ++r) {
    if (!g_in_flight->busy[r].load()) continue;
    any = true;
    append(buf, cap, &used, g_in_flight->line[static_cast<std::size_t>(r)].data());
  }
  if (!any) append(buf, cap, &used, "  no task was in flight\n");
  append(buf, cap, &used, "demcal: finished evaluations are in the history file; run the same command again to resume\n");
  write_all(buf, used);
}

extern "C" void on_stop_signal(int sig) {
  report_in_flight(sig == SIGTERM ? "demcal: MPI job terminated (SIGTERM; a rank died or the job was cancelled) "
                                    "while these tasks ran; they are lost:\n"
                                  : "demcal: MPI job interrupted while these tasks ran; they are lost:\n");
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// A worker told to stop dies a moment later than told. Open MPI 4.1's mpirun sends SIGTERM to every
// rank and SIGKILL as soon as one of them has died of it (the SIGCHLD cuts its 1 s sleep between the
// two short; seen with strace: 7 ms under load), so a worker dying at once could take rank 0 down
// before its handler had written which tasks are lost. The grace gives rank 0 that head start; a
// scancel waits longer than that before its own SIGKILL.
constexpr long kWorkerGraceNs = 300'000'000;
extern "C" void on_worker_stop_signal(int sig) {
  timespec grace{0, kWorkerGraceNs};
  while (::nanosleep(&grace, &grace) != 0) {
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

bool mpi_available() { return true; }

MpiWorld mpi_init() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
      throw std::runtime_error("MPI_Init_thread failed");
    // Rank 0 talks to MPI from its dispatcher thread only (serialised); anything less is not enough.
    if (provided < MPI_THREAD_SERIALIZED) throw std::runtime_error("the MPI library does not provide MPI_THREAD_SERIALIZED");
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    std::atexit(finalize_at_exit);
  }
  MpiWorld w;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  return w;
}

void mpi_worker_loop(int threads_per_run) {
  const MpiWorld w = mpi_init();
  if (w.rank == 0) throw dem::InputError("mpi_worker_loop: rank 0 is the master, not a worker");
  std::signal(SIGTERM, on_worker_stop_signal);
  for (;;) {
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "iprobe");
    if (!flag) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    const std::string text = recv_text(st);
    if (st.MPI_TAG == kTagStop) return;
    const std::string who = "rank " + std::to_string(w.rank) + ": ";
    std::string error;  // run_ucs_task turns a numerical failure into a failed outcome; anything else is an error
    try {
      send_text(to_json(run_ucs_task(task_from_json(text), threads_per_run)), 0, kTagResult);
      continue;
    } catch (const dem::InputError& e) {
      error = error_json("input", who + e.what());
    } catch (const dem::ResourceError& e) {
      error = error_json("resource", who + e.what());
    } catch (const std::bad_alloc&) {
      error = error_json("resource", who + "out of memory");
    } catch (const std::system_error& e) {
      error = error_json("resource", who + e.what());
    } catch (const std::exception& e) {
      error = error_json("bug", who + e.what());
    }
    send_text(error, 0, kTagError);
  }
}

using detail::Job;

struct MpiExecutor::Impl {
  int size = 1;
  std::unique_ptr<LocalExecutor> local;  // one rank: tasks run here
  std::mutex mutex;
  std::deque<Job> queue;
  bool stopping = false;
  std::vector<std::optional<Job>> running;  // per rank (0 unused)
  std::mutex callback_mutex;
  InFlight in_flight;
  // DEMCAL_MPI_TRACE set: a line on stderr per task sent ("[mpi] sent rank R: task ..."), for tests
  // that must act while a worker holds a task and for following a job by hand (docs/cluster.md).
  const bool trace = std::getenv("DEMCAL_MPI_TRACE") != nullptr;
  std::thread dispatcher;

  void deliver(int rank, UcsOutcome outcome, std::exception_ptr error = nullptr) {
    Job job;
    {
      std::lock_guard lock(mutex);
      job = *running[static_cast<std::size_t>(rank)];
      running[static_cast<std::size_t>(rank)].reset();
    }
    in_flight.busy[rank].store(0);
    if (!outcome.ok && !error) {
      std::lock_guard cb(callback_mutex);
      std::cerr << "[mpi] task " << job.second + 1 << "/" << job.first->tasks->size() << " of a batch ("
                << task_label((*job.first->tasks)[job.second]) << ") failed on rank " << rank << ": " << outcome.message
                << std::endl;
    }
    detail::deliver(job, std::move(outcome), mutex, callback_mutex, error);
  }

  void dispatch() {
    for (;;) {
      std::vector<std::pair<int, std::string>> sends;
      {
        std::lock_guard lock(mutex);
        for (int r = 1; r < size && !queue.empty(); ++r) {
          if (running[static_cast<std::size_t>(r)]) continue;
          const Job job = queue.front();
          queue.pop_front();
          running[static_cast<std::size_t>(r)] = job;
          const UcsTask& t = (*job.first->tasks)[job.second];
          std::snprintf(in_flight.line[static_cast<std::size_t>(r)].data(), kLineBytes,
                        "  rank %d: task %zu/%zu of a batch (%s)\n", r, job.second + 1, job.first->tasks->size(),
                        task_label(t).c_str());
          in_flight.busy[r].store(1);
          sends.emplace_back(r, to_json(t));
        }
        if (stopping && queue.empty()) {
          bool idle = true;
          for (const auto& j : running) idle = idle && !j;
          if (idle) break;
        }
      }
      for (const auto& [r, text] : sends) {
        send_text(text, r, kTagTask);
        if (trace) {
          std::lock_guard cb(callback_mutex);
          std::cerr << "[mpi] sent" << (in_flight.line[static_cast<std::size_t>(r)].data() + 1) << std::flush;
        }
      }
      int flag = 0;
      MPI_Status st;
      check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "iprobe");
      if (!flag) {
        std::this_thread::sleep_for(kPollInterval);
        continue;
      }
      const std::string text = recv_text(st);
      if (st.MPI_TAG == kTagError) {
        UcsOutcome failed;
        failed.message = text;
        deliver(st.MPI_SOURCE, std::move(failed), error_from_json(text));
        continue;
      }
      UcsOutcome out;
      try {
        out = outcome_from_json(text);
      } catch (const std::exception& e) {
        out.ok = false;
        out.message = "rank " + std::to_string(st.MPI_SOURCE) + " sent an unreadable outcome: " + e.what();
      }
      deliver(st.MPI_SOURCE, std::move(out));
    }
    for (int r = 1; r < size; ++r) send_text({}, r, kTagStop);
  }

  void dispatch_or_abort() {
    try {
      dispatch();
    } catch (const std::exception& e) {
      const std::string why = std::string("demcal: ") + e.what() + "; these tasks were in flight and are lost:\n";
      report_in_flight(why.c_str());
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
};

MpiExecutor::MpiExecutor(int threads_per_run) : impl_(std::make_unique<Impl>()) {
  if (threads_per_run < 1) throw dem::InputError("executor: threads per run must be >= 1");
  const MpiWorld w = mpi_init();
  if (w.rank != 0) throw dem::InputError("MpiExecutor: only rank 0 submits tasks; other ranks run mpi_worker_loop()");
  impl_->size = w.size;
  if (w.size == 1) {
    std::cerr << "[mpi] one rank, no worker: the tasks run on rank 0, one at a time (start the job with "
                 "mpirun -n N, N >= 2, for N - 1 workers)"
              << std::endl;
    impl_->local = std::make_unique<LocalExecutor>(1, threads_per_run);
    return;
  }
  impl_->running.resize(static_cast<std::size_t>(w.size));
  impl_->in_flight.ranks = w.size;
  impl_->in_flight.line.resize(static_cast<std::size_t>(w.size));
  impl_->in_flight.busy = std::make_unique<std::atomic<int>[]>(static_cast<std::size_t>(w.size));
  impl_->in_flight.report.resize(kFrameBytes + static_cast<std::size_t>(w.size) * kLineBytes);
  for (int r = 0; r < w.size; ++r) impl_->in_flight.busy[r].store(0);
  g_in_flight = &impl_->in_flight;
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGINT, on_stop_signal);
  impl_->dispatcher = std::thread([this] { impl_->dispatch_or_abort(); });
}

MpiExecutor::~MpiExecutor() {
  if (impl_->local) return;
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->dispatcher.join();
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
  g_in_flight = nullptr;
}

int MpiExecutor::concurrency() const { return impl_->local ? 1 : impl_->size - 1; }

std::vector<UcsOutcome> MpiExecutor::run(const std::vector<UcsTask>& batch, const TaskDone& on_done) {
  if (impl_->local) return impl_->local->run(batch, on_done);
  return detail::submit_and_wait(batch, on_done, impl_->mutex, impl_->queue, nullptr);
}

}  // namespace calib

#else  // built without MPI

namespace calib {

namespace {
[[noreturn]] void no_mpi() {
  throw dem::InputError("--executor mpi: this demcal was built without MPI (install libopenmpi-dev and rebuild)");
}
}  // namespace

bool mpi_available() { return false; }
MpiWorld mpi_init() { no_mpi(); }
void mpi_worker_loop(int) { no_mpi(); }
struct MpiExecutor::Impl {};
MpiExecutor::MpiExecutor(int) { no_mpi(); }
MpiExecutor::~MpiExecutor() = default;
int MpiExecutor::concurrency() const { return 0; }
std::vector<UcsOutcome> MpiExecutor::run(const std::vector<UcsTask>&, const TaskDone&) { no_mpi(); }

}  // namespace calib

#endif
