file(GLOB SEMLOC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${SEMLOC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE semloc semloc_warnings benchmark::benchmark opencv_imgcodecs)
  target_compile_definitions(${name} PRIVATE SEMLOC_SHARED_DIR="${SEMLOC_SHARED_DIR}"
                                             SEMLOC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
