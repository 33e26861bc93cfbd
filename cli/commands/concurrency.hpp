// SPDX-License-Identifier: MIT
#pragma once
/// `--workers` (runs at once: executor workers) and `--threads` (OpenMP threads per run), the same
/// on every command that runs a batch. Before issue 15, `--threads` meant runs at once on these
/// commands; given alone it keeps that meaning, with a deprecation warning on stderr.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <string>
#include <thread>

#include "../validators.hpp"

namespace demcal::cli {

struct Concurrency {
  int workers = 0;   ///< 0: all cores
  int threads = 0;   ///< 0: 1 per run (with several runs in flight, one thread each is the efficient split)
  CLI::Option* workers_opt = nullptr;
  CLI::Option* threads_opt = nullptr;

  void add_to(CLI::App* cmd) {
    workers_opt = cmd->add_option("--workers", workers, "runs at once (executor workers; default: all cores)")
                      ->check(threads_check());
    threads_opt = cmd->add_option("--threads", threads,
                                  "OpenMP threads per run (default 1; results do not depend on it). Given "
                                  "without --workers: the old meaning, runs at once (deprecated)")
                      ->check(threads_check());
    const std::string name = cmd->get_name();
    cmd->parse_complete_callback([this, name] {
      if (legacy())
        std::cerr << "warning: demcal " << name << " --threads " << threads
                  << " alone means runs at once (the old meaning, deprecated): use --workers " << threads
                  << " for runs at once and --threads for OpenMP threads per run" << std::endl;
    });
  }

  /// --threads given without --workers: the pre-issue-15 meaning.
  [[nodiscard]] bool legacy() const {
    return threads_opt && workers_opt && threads_opt->count() > 0 && workers_opt->count() == 0;
  }
  [[nodiscard]] int worker_count() const {
    const int w = legacy() ? threads : workers;
    return w > 0 ? w : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  }
  [[nodiscard]] int threads_per_run() const { return legacy() || threads <= 0 ? 1 : threads; }
};

}  // namespace demcal::cli
