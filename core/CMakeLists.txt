# dem::util — errors, CSV, mix tables (no physics, no HDF5): used by every library.
add_library(demcal_util
  src/error.cpp
  src/validate.cpp
  src/resources.cpp
  src/file_lock.cpp
  src/csv.cpp
  src/mix.cpp
  src/text.cpp
)
add_library(dem::util ALIAS demcal_util)
target_include_directories(demcal_util PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_definitions(demcal_util PRIVATE DEMCAL_DATA_DIR="${CMAKE_SOURCE_DIR}/datasets")
target_link_libraries(demcal_util PRIVATE demcal_warnings)

# dem::io — the only target that links HDF5.
add_library(demcal_io
  src/io/h5.cpp
  src/io/packing_io.cpp
  src/io/record_h5.cpp
  src/io/xdmf.cpp
  src/io/schema_h5.cpp
)
add_library(dem::io ALIAS demcal_io)
target_include_directories(demcal_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(demcal_io PUBLIC demcal_util demcal_core HDF5::HDF5 PRIVATE demcal_warnings)
target_compile_definitions(demcal_io PRIVATE DEMCAL_VERSION="${PROJECT_VERSION}" DEMCAL_GIT_REV="${DEMCAL_GIT_REV}")
target_compile_definitions(demcal_io PUBLIC ${HDF5_DEFINITIONS})

# dem::core — the DEM physics: particles, contacts, parallel bonds, walls, genesis, virtual tests.
add_library(demcal_core
  src/particles.cpp
  src/material.cpp
  src/bonds.cpp
  src/neighbor_list.cpp
  src/system.cpp
  src/parallel_bond_batch.cpp
  src/contact_batch.cpp
  src/integrate_batch.cpp
  src/simd_level.cpp
  src/system_views.cpp
  src/grading.cpp
  src/genesis.cpp
  src/config.cpp
  src/schema/field.cpp
  src/schema/material_schema.cpp
  src/schema/genesis_schema.cpp
  src/schema/lab_schema.cpp
  src/schema/simulate_schema.cpp
  src/schema/docs.cpp
)
# The virtual lab tests: every source in src/lab (a new test adds its files there, and its line to
# include/dem/lab/registry.hpp: docs/dev/adding_a_lab_test.md).
file(GLOB DEMCAL_LAB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/lab/*.cpp)
target_sources(demcal_core PRIVATE ${DEMCAL_LAB_SOURCES})
add_library(dem::core ALIAS demcal_core)
target_include_directories(demcal_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(demcal_core PUBLIC demcal_util OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus demcal_warnings)
# The batch kernels' 4-wide vectors stay inside their files: GCC's note on their ABI does not apply.
# Without errno from sqrt, GCC takes a lane vector's four square roots in one instruction (vsqrtpd in
# the AVX2 and AVX-512 copies) instead of four with a branch each; the roots are the same correctly
# rounded values. (-ffp-contract=off, which the kernels need, is set for every file: CMakeLists.txt.)
set_source_files_properties(src/parallel_bond_batch.cpp src/contact_batch.cpp src/integrate_batch.cpp PROPERTIES COMPILE_OPTIONS "-Wno-psabi;-fno-math-errno")
