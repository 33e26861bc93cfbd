# dem::plot — PNG charts for reports (x-y charts, tornado bar charts), drawn with cairo. Outside
# the DEM core: the core, io and estimator libraries never draw. docs/visualisation.md says why cairo.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(demcal_plot
  src/annotations.cpp
  src/chart.cpp
  src/layout.cpp
  src/marks.cpp
  src/png_writer.cpp
  src/raster.cpp
  src/ticks.cpp
)
add_library(dem::plot ALIAS demcal_plot)
target_include_directories(demcal_plot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(demcal_plot PUBLIC demcal_util PRIVATE PkgConfig::CAIRO demcal_warnings)
