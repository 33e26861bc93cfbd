add_executable(demcal
  main.cpp
  output.cpp
  commands/simulate.cpp
  commands/bending.cpp
  commands/estimator.cpp
  commands/discover.cpp
  commands/calibrate.cpp
  commands/savings.cpp
  commands/calibrate_properties.cpp
  commands/sweep.cpp
  commands/sensitivity.cpp
  commands/convergence.cpp
  commands/validate.cpp
)
target_link_libraries(demcal PRIVATE dem::util dem::core dem::io dem::estimator dem::plot dem::calib CLI11::CLI11 nlohmann_json::nlohmann_json demcal_warnings)
