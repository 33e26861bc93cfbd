include(GoogleTest)
# dem_test(<folder>/<name> LIBS...) builds tests/<folder>/<name>_test.cpp and registers its cases.
function(dem_test path)
  string(REPLACE "/" "_" name "${path}")
  add_executable(${name}_test ${path}_test.cpp)
  target_link_libraries(${name}_test PRIVATE ${ARGN} GTest::gtest_main demcal_warnings)
  target_compile_definitions(${name}_test PRIVATE DEMCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                  DEMCAL_BINARY="$<TARGET_FILE:demcal>")
  add_dependencies(${name}_test demcal)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60)
endfunction()

dem_test(core/csv dem::util)
dem_test(core/h5 dem::io)
dem_test(core/two_sphere dem::core)
