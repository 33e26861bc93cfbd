// SPDX-License-Identifier: MIT
/// demcal: a thin shell over the libraries (the app and its exit codes: cli/app.hpp).
#include "app.hpp"
#include "heap_policy.hpp"
#include "omp_wait.hpp"

int main(int argc, char** argv) {
  demcal::cli::prefer_passive_omp_wait_when_loaded(argv);
  demcal::cli::keep_freed_heap_memory();
  return demcal::cli::run_main(argc, argv);
}
