# The library: one folder per pipeline stage. Sources are listed by folder so that a new
# file pair in a stage needs no edit here.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/semloc/version.h @ONLY)

file(GLOB_RECURSE SEMLOC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(semloc STATIC ${SEMLOC_SOURCES})
target_include_directories(semloc PUBLIC ${CMAKE_SOURCE_DIR}/src
                                         ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(semloc
  PUBLIC ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE semloc_warnings yaml-cpp)
target_include_directories(semloc SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Optional TBB multi-threading of SURF (off at run time unless SurfOptions::threads > 1).
find_package(TBB QUIET)
if(TBB_FOUND)
  target_link_libraries(semloc PRIVATE TBB::tbb)
  target_compile_definitions(semloc PUBLIC SEMLOC_HAVE_TBB=1)
endif()
