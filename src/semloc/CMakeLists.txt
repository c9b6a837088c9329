# The library: one folder per pipeline stage. Sources are listed by folder so that a new
# file pair in a stage needs no edit here.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/semloc/version.h @ONLY)

file(GLOB_RECURSE SEMLOC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(semloc STATIC ${SEMLOC_SOURCES})
# SURF's orientation computes its sample angles in a branch-free loop; without trapping math the
# compiler may vectorise its selects (no result changes: semloc never reads the FP exception flags).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/features/surf/descriptor.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
endif()

# Map file schema: generated code built as its own object library, without semloc's warnings.
set(SEMLOC_PROTO_DIR ${CMAKE_CURRENT_BINARY_DIR}/proto)
file(MAKE_DIRECTORY ${SEMLOC_PROTO_DIR}/semloc/map)
add_custom_command(
  OUTPUT ${SEMLOC_PROTO_DIR}/semloc/map/map.pb.cc ${SEMLOC_PROTO_DIR}/semloc/map/map.pb.h
  COMMAND protobuf::protoc --cpp_out=${SEMLOC_PROTO_DIR} -I ${CMAKE_SOURCE_DIR}/src
          ${CMAKE_CURRENT_SOURCE_DIR}/map/map.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/map/map.proto protobuf::protoc
  COMMENT "protoc semloc/map/map.proto")
add_library(semloc_proto OBJECT ${SEMLOC_PROTO_DIR}/semloc/map/map.pb.cc)
target_include_directories(semloc_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/proto)
target_link_libraries(semloc_proto PUBLIC protobuf::libprotobuf)
set_target_properties(semloc_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_sources(semloc PRIVATE $<TARGET_OBJECTS:semloc_proto>)
add_dependencies(semloc semloc_proto)
target_include_directories(semloc SYSTEM PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/proto)
target_include_directories(semloc PUBLIC ${CMAKE_SOURCE_DIR}/src
                                         ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(semloc
  PUBLIC ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE semloc_warnings yaml-cpp protobuf::libprotobuf Ceres::ceres TBB::tbb)
target_include_directories(semloc SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# Real ISS images for the synthetic benchmark's wall textures (procedural when absent).
target_compile_definitions(semloc PRIVATE
  SEMLOC_DEFAULT_TEXTURE_DIR="${SEMLOC_SHARED_DIR}/data/iss-real")

# TBB (required by the relocalizer) also serves SURF's optional multi-threading (off at run time
# unless SurfOptions::threads > 1).
target_compile_definitions(semloc PUBLIC SEMLOC_HAVE_TBB=1)
