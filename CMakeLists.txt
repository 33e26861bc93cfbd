# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
# FindHDF5 needs the C language enabled.
project(demcal VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# No -ffast-math and no -march=native: results must be bit-identical across runs, thread counts
# and machines of the same kind.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# Nor any contraction of a * b + c into one FMA rounding: GCC contracts by default in C++ wherever the
# instruction set has FMA (the AVX-512 copies of the step's kernels, core/src/simd_dispatch.hpp, or a
# user's -march), and the kernels' lanes must round as the scalar code does.
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>)

option(DEMCAL_BUILD_BENCHMARKS "Build Google Benchmark targets" ON)
option(DEMCAL_BUILD_PYTHON "Build the Python module demcal (pybind11, system Python)" ON)
# Position-independent code everywhere: the static libraries are linked into the Python module
# (a shared object) and into a user's own programs (cmake --install, find_package(demcal)).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(CTest)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PNG REQUIRED)
# The MPI executor (calib/src/mpi_executor.cpp, docs/cluster.md). Without it `--executor mpi` says so.
option(DEMCAL_MPI "Build the MPI executor (Open MPI, C API)" ON)
if(DEMCAL_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
endif()

add_library(demcal_warnings INTERFACE)
target_compile_options(demcal_warnings INTERFACE -Wall -Wextra -Wshadow -Wnon-virtual-dtor -Wpedantic)
# The sanitizer job (scripts/ci_sanitize.sh) builds with warnings as errors for the project's own targets.
option(DEMCAL_WERROR "Treat warnings as errors in demcal's own targets" OFF)
if(DEMCAL_WERROR)
  target_compile_options(demcal_warnings INTERFACE -Werror)
endif()

# Git revision stored as an attribute in every HDF5 result.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE DEMCAL_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DEMCAL_GIT_REV)
  set(DEMCAL_GIT_REV "unknown")
endif()

add_subdirectory(core)
add_subdirectory(estimator)
add_subdirectory(calib)
add_subdirectory(cli)
if(DEMCAL_BUILD_PYTHON)
  add_subdirectory(cli/python)
endif()
include(cmake/install.cmake)
if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
