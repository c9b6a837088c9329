cmake_minimum_required(VERSION 3.22)
project(semloc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SEMLOC_WERROR "Treat compiler warnings as errors" OFF)
option(SEMLOC_BUILD_TESTS "Build the test suite" ON)
option(SEMLOC_BUILD_BENCH "Build the benchmarks" ON)

set(SEMLOC_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with the shared data (seeds/, data/, models/); tests skip what is absent")

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d flann calib3d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Protobuf REQUIRED)
find_package(Ceres REQUIRED)
find_package(TBB REQUIRED)

add_library(semloc_warnings INTERFACE)
target_compile_options(semloc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                 -Wnon-virtual-dtor -Wno-deprecated-enum-enum-conversion)
if(SEMLOC_WERROR)
  target_compile_options(semloc_warnings INTERFACE -Werror)
endif()

add_subdirectory(src/semloc)
add_subdirectory(apps/semloc)

if(SEMLOC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
if(SEMLOC_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
