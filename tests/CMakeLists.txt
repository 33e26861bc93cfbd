include(GoogleTest)
# Tests that run in seconds (no DEM run beyond a few hundred particles): labelled "fast", the set
# scripts/ci_sanitize.sh runs (all but the estimator's numerical tests) under AddressSanitizer/UBSan.
set(DEMCAL_FAST_TESTS core/csv core/h5 core/validation core/two_sphere core/bond_batch core/integrate_batch core/simd_level core/neighbor_list core/plot core/measurement estimator/model
    estimator/fit estimator/diagnostics estimator/dataset estimator/distributions estimator/descriptors estimator/cli
    calib/search calib/calibrate calib/executor calib/cli cli/bad_inputs_cli core/schema)
# dem_test(<folder>/<name> LIBS...) builds tests/<folder>/<name>_test.cpp and registers its cases.
function(dem_test path)
  string(REPLACE "/" "_" name "${path}")
  add_executable(${name}_test ${path}_test.cpp)
  target_link_libraries(${name}_test PRIVATE ${ARGN} GTest::gtest_main demcal_warnings)
  target_include_directories(${name}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/
  target_compile_definitions(${name}_test PRIVATE DEMCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                  DEMCAL_BINARY="$<TARGET_FILE:demcal>")
  add_dependencies(${name}_test demcal)
  if(path IN_LIST DEMCAL_FAST_TESTS)
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fast)
  else()
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

dem_test(core/csv dem::util)
dem_test(core/h5 dem::io)
dem_test(core/two_sphere dem::core)
dem_test(core/bond_batch dem::core)
dem_test(core/integrate_batch dem::core)
dem_test(core/simd_level dem::core)
dem_test(core/neighbor_list dem::core)
dem_test(core/flat_joint dem::core)
dem_test(core/plot dem::plot PNG::PNG)
dem_test(estimator/model dem::estimator)
dem_test(estimator/fit dem::estimator)
dem_test(estimator/diagnostics dem::estimator)
dem_test(estimator/dataset dem::estimator)
dem_test(estimator/cli dem::estimator nlohmann_json::nlohmann_json)
dem_test(estimator/distributions dem::estimator)
dem_test(estimator/descriptors dem::estimator)
dem_test(estimator/discover dem::estimator)
dem_test(estimator/class_effect dem::estimator)
dem_test(estimator/ambiguity dem::estimator)
dem_test(estimator/discover_cli dem::estimator nlohmann_json::nlohmann_json)
dem_test(estimator/undeclared_dem dem::estimator)
dem_test(calib/search dem::calib)
dem_test(calib/calibrate dem::calib dem::io nlohmann_json::nlohmann_json)
dem_test(calib/cli dem::calib nlohmann_json::nlohmann_json)
dem_test(calib/dem dem::calib)
dem_test(calib/study dem::calib)
dem_test(calib/validate dem::calib)
dem_test(calib/properties dem::calib nlohmann_json::nlohmann_json)
dem_test(core/conservation dem::core)
dem_test(core/genesis dem::core)
dem_test(core/specimen dem::core)
dem_test(core/wall_outside dem::core)
dem_test(core/genesis_shapes dem::core)
dem_test(core/measurement dem::core)
dem_test(core/brazilian dem::core)
dem_test(core/direct_tension dem::core)
dem_test(core/bending dem::io)
dem_test(cli/simulate_cli dem::io nlohmann_json::nlohmann_json)
dem_test(cli/lab_cli dem::io nlohmann_json::nlohmann_json)
dem_test(cli/study_cli dem::io nlohmann_json::nlohmann_json)
dem_test(core/validation dem::io)
dem_test(calib/executor dem::calib)
dem_test(cli/bad_inputs_cli dem::io nlohmann_json::nlohmann_json)
dem_test(cli/flat_joint_cli dem::io nlohmann_json::nlohmann_json)
dem_test(cli/xdmf_cli dem::io nlohmann_json::nlohmann_json)
dem_test(core/schema dem::io nlohmann_json::nlohmann_json)

# docs/configuration.md and docs/hdf5_schema.md are generated from the field tables (`demcal
# schema-docs`): regenerated here and compared with the committed pages, so a stale page fails.
add_test(NAME generated_docs_fresh
         COMMAND ${CMAKE_COMMAND} -DDEMCAL=$<TARGET_FILE:demcal> -DDOCS=${CMAKE_SOURCE_DIR}/docs
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated_docs -P ${CMAKE_CURRENT_SOURCE_DIR}/generated_docs.cmake)
set_tests_properties(generated_docs_fresh PROPERTIES LABELS fast)

if(DEMCAL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_step bench/step_bench.cpp bench/neighbor_bench.cpp)
  target_link_libraries(bench_step PRIVATE dem::core benchmark::benchmark demcal_warnings)
endif()

# Deterministic mutation fuzzing of the readers over the seed corpus (tests/fuzz/readers_fuzz.cpp);
# bounded: a fixed number of mutations per seed and at most 45 s.
add_executable(fuzz_readers fuzz/readers_fuzz.cpp)
target_link_libraries(fuzz_readers PRIVATE dem::calib dem::estimator demcal_warnings)
add_test(NAME fuzz.readers COMMAND fuzz_readers ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus --iterations 600 --seconds 45)
set_tests_properties(fuzz.readers PROPERTIES LABELS fast TIMEOUT 120)
dem_test(cli/interface_cli dem::io nlohmann_json::nlohmann_json)

# The Python module with the system Python (issue 15): unittest, no pytest.
if(TARGET demcal_python)
  add_test(NAME python_module COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_demcal.py)
  add_test(NAME python_grainlearning_example
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/python/grainlearning_style.py --mix "Light N"
                   --particles 250 --size-mm 50 --seeds 1 --batch 3 --iterations 2 --workers 2
                   --cache-dir ${CMAKE_CURRENT_BINARY_DIR}/python_example_cache)
  set_tests_properties(python_module python_grainlearning_example PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;DEMCAL_BINARY=$<TARGET_FILE:demcal>")
  set_tests_properties(python_grainlearning_example PROPERTIES PASS_REGULAR_EXPRESSION "Light N: sigma_pb = [0-9.]+ MPa")
endif()
dem_test(cli/quickstart_cli dem::io nlohmann_json::nlohmann_json)
# The MPI executor (docs/cluster.md): the library test runs under mpirun with 1, 2 and 3 ranks
# (oversubscribed, loopback only); the CLI test starts mpirun itself. scripts/ci_mpi.sh runs both.
if(DEMCAL_MPI)
  add_executable(calib_mpi_executor_test calib/mpi_executor_test.cpp)
  target_link_libraries(calib_mpi_executor_test PRIVATE dem::calib GTest::gtest demcal_warnings)
  foreach(n 1 2 3)
    add_test(NAME MpiExecutor.ranks${n}
             COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root --mca btl self,vader,tcp
                     --mca btl_tcp_if_include lo ${MPIEXEC_NUMPROC_FLAG} ${n} $<TARGET_FILE:calib_mpi_executor_test>)
    set_tests_properties(MpiExecutor.ranks${n} PROPERTIES TIMEOUT 300 PROCESSORS ${n})
  endforeach()
  dem_test(calib/mpi_cli dem::calib nlohmann_json::nlohmann_json)
  target_compile_definitions(calib_mpi_cli_test PRIVATE DEMCAL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
