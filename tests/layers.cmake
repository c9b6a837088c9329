# The layers are enforced by the build (src/semloc/CMakeLists.txt): a source compiled with a
# folder's include path finds the headers of the folders its target links and no others. Each
# check compiles a one-line source `#include "<header>"` with the include path and definitions of
# semloc_<folder>'s own sources, as an object library outside ALL that its test builds: a visible
# header must compile, a hidden one must fail with "file not found".
set(SEMLOC_LAYER_CHECK_DIR ${CMAKE_CURRENT_BINARY_DIR}/layer_checks)

# semloc_layer_check(<folder> <header> VISIBLE|HIDDEN)
function(semloc_layer_check folder header visibility)
  string(REGEX REPLACE "^semloc/([a-z_]+)/.*" "\\1" other ${header})
  set(name ${folder}_includes_${other})
  set(target semloc_layer_check_${name})
  set(src ${SEMLOC_LAYER_CHECK_DIR}/${name}.cpp)
  file(CONFIGURE OUTPUT ${src} CONTENT "#include \"${header}\"\n")
  add_library(${target} OBJECT EXCLUDE_FROM_ALL ${src})
  target_include_directories(${target} PRIVATE
    $<TARGET_PROPERTY:semloc_${folder},INCLUDE_DIRECTORIES>)
  target_compile_definitions(${target} PRIVATE
    $<TARGET_PROPERTY:semloc_${folder},COMPILE_DEFINITIONS>)
  set(test Layers.${name}_${visibility})
  add_test(NAME ${test} COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${target})
  # One build at a time in the build tree.
  semloc_timeout(semloc_t 60)
  set_tests_properties(${test} PROPERTIES RESOURCE_LOCK semloc_build_tree TIMEOUT ${semloc_t})
  if(visibility STREQUAL "HIDDEN")
    set_tests_properties(${test} PROPERTIES PASS_REGULAR_EXPRESSION
      "${header}: No such file or directory|'${header}' file not found")
  endif()
endfunction()

# The control: a folder sees what it links, directly and transitively.
semloc_layer_check(map semloc/retrieval/vocab_tree.h VISIBLE)
semloc_layer_check(pipeline semloc/util/error.h VISIBLE)
# Upward and sideways includes fail.
semloc_layer_check(map semloc/localization/localizer.h HIDDEN)
semloc_layer_check(localization semloc/pipeline/demo.h HIDDEN)
semloc_layer_check(evaluation semloc/pipeline/run_tables.h HIDDEN)
semloc_layer_check(geometry semloc/evaluation/two_view_metrics.h HIDDEN)
semloc_layer_check(io semloc/map/sparse_map.h HIDDEN)
semloc_layer_check(util semloc/geometry/pose.h HIDDEN)
semloc_layer_check(features semloc/semantic/classes.h HIDDEN)
# The detector stage (issue 16) sees the semantic types it produces, not the map or the
# relocalizer; the semantic layer does not see the detector.
semloc_layer_check(detection semloc/semantic/detections.h VISIBLE)
semloc_layer_check(detection semloc/map/sparse_map.h HIDDEN)
semloc_layer_check(semantic semloc/detection/detector.h HIDDEN)
# The ROS bag importer (issue 17) writes datasets as synth does and sees io and synth; it does
# not see the map or the relocalizer, and the layers below it do not see it.
semloc_layer_check(bag semloc/synth/renderer.h VISIBLE)
semloc_layer_check(bag semloc/map/sparse_map.h HIDDEN)
semloc_layer_check(bag semloc/localization/localizer.h HIDDEN)
semloc_layer_check(synth semloc/bag/bag_reader.h HIDDEN)
semloc_layer_check(io semloc/bag/bag_dataset.h HIDDEN)
