#!/usr/bin/env bash
# CI sanitizer job: builds the libraries, the CLI and the fast tests with AddressSanitizer and
# UndefinedBehaviorSanitizer (-O1, frame pointers, warnings as errors for demcal's own targets) into
# build-asan/, then runs those tests under the sanitizers. Any report fails the job
# (halt_on_error, -fno-sanitize-recover). The long DEM tests (genesis at normal resolution, the
# physics studies) are left to the Release suite: under ASan they would take most of the CI budget.
set -euo pipefail
cd "$(dirname "$0")/.."
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None "${launcher[@]}" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DDEMCAL_WERROR=ON -DDEMCAL_BUILD_BENCHMARKS=OFF >/dev/null
# The fast tests (label "fast", tests/CMakeLists.txt): readers, writers, estimator, executor and
# calibration loop (stand-in backend), CLI refusals, and the fuzz harness over the seed corpus.
# The estimator's numerical unit tests (model, fit, diagnostics, dataset, distributions, descriptors)
# are left to the Release suite to keep CI under 30 minutes: the same code runs here under
# estimator_cli_test and the fuzz harness. A fast test not built here is not run (ctest -L fast
# lists only the tests of the binaries that exist).
tests=(core_csv_test core_h5_test core_validation_test core_two_sphere_test core_integrate_batch_test core_simd_level_test core_neighbor_list_test core_plot_test core_measurement_test
       estimator_cli_test
       calib_search_test calib_calibrate_test calib_executor_test calib_cli_test
       cli_bad_inputs_cli_test fuzz_readers)
cmake --build build-asan -j"$(nproc)" --target demcal "${tests[@]}"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:exitcode=86"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -L fast
