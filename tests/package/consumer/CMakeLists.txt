# A project that uses the installed semloc library, as the README says:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<semloc prefix> && cmake --build build
cmake_minimum_required(VERSION 3.22)
project(semloc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(semloc 0.1 REQUIRED)
add_executable(locate_one locate_one.cpp)
target_link_libraries(locate_one PRIVATE semloc::semloc)
# Where the installed package keeps its data (the program reads it from SEMLOC_DATA).
message(STATUS "semloc data: ${semloc_DATA_DIR}, models: ${semloc_MODELS_DIR}")
