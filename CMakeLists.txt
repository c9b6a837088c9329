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

# Test-only reference data (tests and benchmarks; the library and semloc never use it).
set(SEMLOC_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with the shared test data (seeds/, data/, models/); tests skip what is absent")
include(GNUInstallDirs)

# The library and semloc use no OpenCV image codecs (src/semloc/util/image_codec.h): Debian's
# libopencv-imgcodecs pulls in GDAL and about 80 other libraries. Tests and benchmarks compare
# against it and link it themselves (opencv_imgcodecs).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d flann calib3d dnn)
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
set(SEMLOC_OPENCV_LIBS opencv_core opencv_imgproc opencv_features2d opencv_flann opencv_calib3d
    opencv_dnn)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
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

# Shipped data and models (data/, models/; src/semloc/util/resource_paths.h): found at run time
# beside the executable as <bin>/../share/semloc/{data,models}. In the build tree these are links
# to the source folders (bin/, tests/ and bench/ sit beside share/); installed, copies.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/semloc)
foreach(resource data models)
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${resource} ${CMAKE_BINARY_DIR}/share/semloc/${resource}
       SYMBOLIC)
  install(DIRECTORY ${resource}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/semloc/${resource})
endforeach()
install(FILES README.md NOTICE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY LICENSES DESTINATION ${CMAKE_INSTALL_DOCDIR})
include(cmake/package.cmake)

# Every test's timeout is multiplied by this (scripts/dev sanitize sets 4: ASan and TSan run the
# suite several times slower).
set(SEMLOC_TEST_TIMEOUT_SCALE 1 CACHE STRING "Factor on every test's timeout")
function(semloc_timeout var seconds)
  math(EXPR scaled "${seconds} * ${SEMLOC_TEST_TIMEOUT_SCALE}")
  set(${var} ${scaled} PARENT_SCOPE)
endfunction()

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
