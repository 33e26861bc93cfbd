# The commands as a library: the `demcal` executable and the Python module (cli/python/) run the
# same code, so a Python call and the CLI give the same result for the same flags.
add_library(demcal_cli_commands STATIC
  output.cpp
  commands/simulate.cpp
  commands/estimator.cpp
  commands/discover.cpp
  commands/calibrate.cpp
  commands/savings.cpp
  commands/calibrate_properties.cpp
  commands/sweep.cpp
  commands/sensitivity.cpp
  commands/convergence.cpp
  app.cpp
  commands/validate.cpp
  commands/schema_docs.cpp
)
target_include_directories(demcal_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(demcal_cli_commands
  PUBLIC dem::util dem::core dem::io dem::estimator dem::plot dem::calib CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE demcal_warnings)
target_compile_definitions(demcal_cli_commands PRIVATE DEMCAL_VERSION="${PROJECT_VERSION}" DEMCAL_GIT_REV="${DEMCAL_GIT_REV}")

add_executable(demcal main.cpp heap_policy.cpp omp_wait.cpp)
target_link_libraries(demcal PRIVATE demcal_cli_commands demcal_warnings)
