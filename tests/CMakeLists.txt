find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE SEMLOC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# package/: the install and package checks, with their own programs (package/package.cmake).
list(FILTER SEMLOC_TEST_SOURCES EXCLUDE REGEX "/tests/package/")
add_executable(semloc_tests ${SEMLOC_TEST_SOURCES})
target_link_libraries(semloc_tests PRIVATE semloc semloc_warnings GTest::gtest GTest::gtest_main
                                           opencv_imgcodecs)
target_include_directories(semloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The generated Astrobee map classes (tests write Astrobee maps with them).
target_include_directories(semloc_tests SYSTEM PRIVATE
  $<TARGET_PROPERTY:semloc_astrobee_proto,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(semloc_tests PRIVATE
  SEMLOC_SHARED_DIR="${SEMLOC_SHARED_DIR}"
  SEMLOC_CLI="$<TARGET_FILE:semloc_cli>")
add_dependencies(semloc_tests semloc_cli)
semloc_timeout(semloc_test_timeout 600)
gtest_discover_tests(semloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${semloc_test_timeout})

include(layers.cmake)
include(package/package.cmake)

# The bag writer includes ROS 1's message headers, which need C++17 (see src/semloc/CMakeLists.txt).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/support/bag_writer.cpp
                            PROPERTIES COMPILE_OPTIONS -std=c++17)
