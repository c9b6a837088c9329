# The library: one folder per pipeline stage, one static library per folder (semloc_<folder>),
# each linking only the folders below it (docs/ARCHITECTURE.md, "Layers"). `semloc` is the
# umbrella that apps, tests and benchmarks link.
#
# The build enforces the layers: a folder's headers are reachable only through its target's own
# include root, ${SEMLOC_INCLUDE_ROOT}/semloc_<folder>/semloc/<folder> (a symbolic link to the
# source folder), so a source sees the headers of its own folder and of the folders its target
# links (transitively), and an include of any other folder fails with "file not found"
# (tests/layers.cmake checks this). Sources are globbed by folder, so a new file pair in a folder
# needs no edit here; a new folder needs a semloc_layer() line.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/semloc/version.h @ONLY)

set(SEMLOC_INCLUDE_ROOT ${CMAKE_BINARY_DIR}/include)
add_library(semloc INTERFACE)
set(SEMLOC_LAYERS "")

# semloc_layer(<folder> [DEPS <folder>...] [PRIVATE_DEPS <folder>...]): the static library
# semloc_<folder> from <folder>/**.cpp. DEPS: folders its headers or sources include (PUBLIC);
# PRIVATE_DEPS: folders only its sources include.
function(semloc_layer folder)
  cmake_parse_arguments(arg "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  set(target semloc_${folder})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  add_library(${target} STATIC ${sources})
  set(root ${SEMLOC_INCLUDE_ROOT}/${target})
  file(MAKE_DIRECTORY ${root}/semloc)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder} ${root}/semloc/${folder} SYMBOLIC)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(${target} SYSTEM PUBLIC $<BUILD_INTERFACE:${OpenCV_INCLUDE_DIRS}>)
  list(TRANSFORM arg_DEPS PREPEND semloc_)
  list(TRANSFORM arg_PRIVATE_DEPS PREPEND semloc_)
  target_link_libraries(${target}
    PUBLIC ${arg_DEPS} ${SEMLOC_OPENCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json
    PRIVATE ${arg_PRIVATE_DEPS} $<BUILD_INTERFACE:semloc_warnings>)
  target_link_libraries(semloc INTERFACE ${target})
  # Installed as semloc::<folder> (lib/cmake/semloc), headers under include/semloc/<folder>/.
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${folder})
  install(DIRECTORY ${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/semloc/${folder}
          FILES_MATCHING PATTERN "*.h")
  set(SEMLOC_LAYERS ${SEMLOC_LAYERS} ${folder} PARENT_SCOPE)
endfunction()

# Bottom to top.
semloc_layer(util)
semloc_layer(geometry)
semloc_layer(camera DEPS util)
semloc_layer(semantic DEPS util)
semloc_layer(features DEPS util)
semloc_layer(retrieval DEPS util)
semloc_layer(estimators DEPS camera geometry util)
semloc_layer(matching DEPS features semantic util)
semloc_layer(detection DEPS semantic util)
semloc_layer(io DEPS camera features geometry semantic util)
semloc_layer(map DEPS camera estimators features geometry io matching retrieval semantic util)
semloc_layer(synth DEPS camera features geometry io semantic util)
semloc_layer(report DEPS io semantic util)
semloc_layer(bag DEPS camera geometry io synth util)
semloc_layer(evaluation DEPS camera estimators geometry io map util)
semloc_layer(localization
  DEPS camera estimators features geometry io map matching retrieval semantic util)
semloc_layer(pipeline
  DEPS camera detection estimators evaluation features geometry io localization map matching report
       retrieval semantic synth util)

# Every folder is a layer: a new folder without a semloc_layer() line would be left out of the
# build.
file(GLOB folders LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(folder ${folders})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${folder} AND NOT folder IN_LIST SEMLOC_LAYERS)
    message(FATAL_ERROR "src/semloc/${folder}/ has no semloc_layer() in ${CMAKE_CURRENT_LIST_FILE}")
  endif()
endforeach()

# semloc/version.h, for every layer.
target_include_directories(semloc_util PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/semloc/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/semloc)

# SURF's orientation computes its sample angles in a branch-free loop; without trapping math the
# compiler may vectorise its selects (no result changes: semloc never reads the FP exception flags).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/features/surf/descriptor.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
endif()

# TBB (required by the relocalizer) also serves SURF's optional multi-threading (off at run time
# unless SurfOptions::threads > 1).
target_compile_definitions(semloc_features PUBLIC SEMLOC_HAVE_TBB=1)
foreach(folder features map localization pipeline)
  target_link_libraries(semloc_${folder} PRIVATE TBB::tbb)
endforeach()
target_link_libraries(semloc_camera PRIVATE yaml-cpp)
# PNG and JPEG (util/image_codec) through libpng and libjpeg, not OpenCV's imgcodecs.
target_link_libraries(semloc_util PRIVATE PNG::PNG JPEG::JPEG)
target_link_libraries(semloc_estimators PRIVATE Ceres::ceres)

# ROS1 bags (semloc dataset from-bag): Debian's librosbag-storage-dev, libsensor-msgs-dev and
# libgeometry-msgs-dev. Without them bag/ builds and says so at run time (SEMLOC_HAVE_ROSBAG=0).
# The libraries are linked by name: Debian's rosbag_storage.pc requires pluginlib, which reading
# bags does not need.
find_path(SEMLOC_ROSBAG_INCLUDE rosbag/bag.h)
find_path(SEMLOC_SENSOR_MSGS_INCLUDE sensor_msgs/Image.h)
find_path(SEMLOC_GEOMETRY_MSGS_INCLUDE geometry_msgs/PoseStamped.h)
# rosbag/bag.h includes pluginlib (Debian ships ROS 2's, with its headers one folder deeper).
set(SEMLOC_ROSBAG_INCLUDES "")
foreach(dep pluginlib class_loader rcpputils rcutils ament_index_cpp)
  find_path(SEMLOC_${dep}_INCLUDE ${dep} PATH_SUFFIXES ${dep} NO_DEFAULT_PATH
            PATHS /usr/include/${dep} /usr/local/include/${dep})
  list(APPEND SEMLOC_ROSBAG_INCLUDES ${SEMLOC_${dep}_INCLUDE})
endforeach()
set(SEMLOC_ROSBAG_LIBS "")
foreach(lib rosbag_storage roslz4 roscpp_serialization rostime cpp_common console_bridge
            boost_filesystem)
  find_library(SEMLOC_LIB_${lib} ${lib})
  list(APPEND SEMLOC_ROSBAG_LIBS ${SEMLOC_LIB_${lib}})
endforeach()
if(SEMLOC_ROSBAG_INCLUDE AND SEMLOC_SENSOR_MSGS_INCLUDE AND SEMLOC_GEOMETRY_MSGS_INCLUDE
   AND NOT "${SEMLOC_ROSBAG_LIBS};${SEMLOC_ROSBAG_INCLUDES}" MATCHES "NOTFOUND")
  message(STATUS "semloc: ROS bag support on")
  target_compile_definitions(semloc_bag PUBLIC SEMLOC_HAVE_ROSBAG=1)
  target_link_libraries(semloc_bag PUBLIC ${SEMLOC_ROSBAG_LIBS})
  target_include_directories(semloc_bag SYSTEM PUBLIC ${SEMLOC_ROSBAG_INCLUDES})
  # ROS 1's generated message headers use std::allocator<void>::rebind, gone in C++20: the one
  # source that includes them is compiled as C++17 (its header is plain C++17 too).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bag/bag_reader.cpp
                              PROPERTIES COMPILE_OPTIONS -std=c++17)
else()
  message(STATUS "semloc: ROS bag support off (librosbag-storage-dev, libsensor-msgs-dev, "
                 "libgeometry-msgs-dev not found)")
  target_compile_definitions(semloc_bag PUBLIC SEMLOC_HAVE_ROSBAG=0)
endif()

# hloc's features.h5 / matches.h5 (io/hloc_h5): Debian's libhdf5-dev, the C API only. Without it
# io/ builds and the readers say what to install (SEMLOC_HAVE_HDF5=0).
# Found by its header and library (Debian's serial build keeps both in an hdf5/serial folder).
find_path(SEMLOC_HDF5_INCLUDE hdf5.h PATH_SUFFIXES hdf5/serial)
find_library(SEMLOC_HDF5_LIB NAMES hdf5_serial hdf5 PATH_SUFFIXES hdf5/serial)
if(SEMLOC_HDF5_INCLUDE AND SEMLOC_HDF5_LIB)
  message(STATUS "semloc: HDF5 (hloc files) support on")
  target_compile_definitions(semloc_io PUBLIC SEMLOC_HAVE_HDF5=1)
  target_include_directories(semloc_io SYSTEM PUBLIC ${SEMLOC_HDF5_INCLUDE})
  target_link_libraries(semloc_io PUBLIC ${SEMLOC_HDF5_LIB})
else()
  message(STATUS "semloc: HDF5 (hloc files) support off (libhdf5-dev not found)")
  target_compile_definitions(semloc_io PUBLIC SEMLOC_HAVE_HDF5=0)
endif()

# COLMAP databases (io/colmap_database, `map from-colmap --database`): Debian's libsqlite3-dev.
# Without it io/ builds and the reader says what to install (SEMLOC_HAVE_SQLITE3=0).
find_path(SEMLOC_SQLITE3_INCLUDE sqlite3.h)
find_library(SEMLOC_SQLITE3_LIB sqlite3)
if(SEMLOC_SQLITE3_INCLUDE AND SEMLOC_SQLITE3_LIB)
  message(STATUS "semloc: SQLite (COLMAP database) support on")
  target_compile_definitions(semloc_io PUBLIC SEMLOC_HAVE_SQLITE3=1)
  target_include_directories(semloc_io SYSTEM PUBLIC ${SEMLOC_SQLITE3_INCLUDE})
  target_link_libraries(semloc_io PUBLIC ${SEMLOC_SQLITE3_LIB})
else()
  message(STATUS "semloc: SQLite (COLMAP database) support off (libsqlite3-dev not found)")
  target_compile_definitions(semloc_io PUBLIC SEMLOC_HAVE_SQLITE3=0)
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
target_include_directories(semloc_proto SYSTEM PUBLIC ${SEMLOC_PROTO_DIR})
target_link_libraries(semloc_proto PUBLIC protobuf::libprotobuf)
set_target_properties(semloc_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_sources(semloc_map PRIVATE $<TARGET_OBJECTS:semloc_proto>)
add_dependencies(semloc_map semloc_proto)
target_include_directories(semloc_map SYSTEM PRIVATE ${SEMLOC_PROTO_DIR})
target_link_libraries(semloc_map PRIVATE protobuf::libprotobuf)
install(FILES ${SEMLOC_PROTO_DIR}/semloc/map/map.pb.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/semloc/map)

# Astrobee's sparse map schema (io/astrobee_map.proto), for io/astrobee_map_file: the same kind
# of object library, its header reachable by the io layer's sources (and the tests, which write
# Astrobee maps with it).
file(MAKE_DIRECTORY ${SEMLOC_PROTO_DIR}/semloc/io)
add_custom_command(
  OUTPUT ${SEMLOC_PROTO_DIR}/semloc/io/astrobee_map.pb.cc
         ${SEMLOC_PROTO_DIR}/semloc/io/astrobee_map.pb.h
  COMMAND protobuf::protoc --cpp_out=${SEMLOC_PROTO_DIR} -I ${CMAKE_SOURCE_DIR}/src
          ${CMAKE_CURRENT_SOURCE_DIR}/io/astrobee_map.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/astrobee_map.proto protobuf::protoc
  COMMENT "protoc semloc/io/astrobee_map.proto")
add_library(semloc_astrobee_proto OBJECT ${SEMLOC_PROTO_DIR}/semloc/io/astrobee_map.pb.cc)
target_include_directories(semloc_astrobee_proto SYSTEM PUBLIC ${SEMLOC_PROTO_DIR})
target_link_libraries(semloc_astrobee_proto PUBLIC protobuf::libprotobuf)
set_target_properties(semloc_astrobee_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_sources(semloc_io PRIVATE $<TARGET_OBJECTS:semloc_astrobee_proto>)
add_dependencies(semloc_io semloc_astrobee_proto)
target_include_directories(semloc_io SYSTEM PRIVATE ${SEMLOC_PROTO_DIR})
target_link_libraries(semloc_io PRIVATE protobuf::libprotobuf)

# The installed library: every layer and the umbrella semloc::semloc, with a package config
# (cmake/semlocConfig.cmake.in) that finds their dependencies.
set_target_properties(semloc PROPERTIES EXPORT_NAME semloc)
list(TRANSFORM SEMLOC_LAYERS PREPEND semloc_ OUTPUT_VARIABLE SEMLOC_LAYER_TARGETS)
install(TARGETS semloc ${SEMLOC_LAYER_TARGETS} EXPORT semlocTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(SEMLOC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/semloc)
install(EXPORT semlocTargets NAMESPACE semloc:: DESTINATION ${SEMLOC_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/semlocConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/semlocConfig.cmake INSTALL_DESTINATION ${SEMLOC_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/semlocConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/semlocConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/semlocConfigVersion.cmake
        DESTINATION ${SEMLOC_CMAKE_DIR})
