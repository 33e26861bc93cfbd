# dem::calib — per-mix bond-strength calibration (issue 4) and multi-property calibration
# (properties.cpp, issue 6: E_bar, kn/ks to E, nu; sigma_c, c to UCS, tensile strength): lab tasks and the executor, the search
# (the only target that links NLopt), history files, the savings campaign and its report; the
# virtual-laboratory studies (issue 6: sweep, one-at-a-time sensitivity, resolution convergence) in study/.
add_subdirectory(plot)
add_library(demcal_calib
  src/task.cpp
  src/task_fields.cpp
  src/calibration_fields.cpp
  src/executor.cpp
  src/mpi_executor.cpp
  src/search.cpp
  src/nlopt_driver.cpp
  src/calibrate.cpp
  src/history.cpp
  src/savings.cpp
  src/curve_plots.cpp
  src/properties.cpp
  src/properties_h5.cpp
  src/properties_report.cpp
  src/validate.cpp
  src/study/parameter.cpp
  src/study/runs.cpp
  src/study/stats_fields.cpp
  src/study/output.cpp
  src/study/sweep.cpp
  src/study/sensitivity.cpp
  src/study/convergence.cpp
)
add_library(dem::calib ALIAS demcal_calib)
target_include_directories(demcal_calib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(demcal_calib
  PUBLIC dem::core dem::io dem::estimator
  PRIVATE dem::plot NLopt::nlopt Eigen3::Eigen nlohmann_json::nlohmann_json demcal_warnings)
target_compile_definitions(demcal_calib PRIVATE DEMCAL_GIT_REV="${DEMCAL_GIT_REV}")
if(DEMCAL_MPI)
  target_link_libraries(demcal_calib PRIVATE MPI::MPI_C)
  target_compile_definitions(demcal_calib PRIVATE DEMCAL_HAVE_MPI)
endif()
