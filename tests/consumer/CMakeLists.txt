# A user's own program built against an installed demcal (scripts/ci_package.sh):
#   cmake -S tests/consumer -B <dir> -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.20)
project(demcal_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(demcal 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE demcal::core demcal::calib)
target_compile_definitions(consumer PRIVATE DEMCAL_DATASETS="${demcal_DATASETS_DIR}")
