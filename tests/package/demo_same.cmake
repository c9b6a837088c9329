# cmake -DRUN=build-tree|installed -DBUILD_CLI=... -DPREFIX=... -DWORK=... -DJSON_SAME=...
#       -P demo_same.cmake
# `semloc demo --quick` from the build tree (RUN=build-tree, the reference) or from the install
# prefix (RUN=installed, then compared with the reference), each run in its own empty folder
# under WORK (no SEMLOC_DATA / SEMLOC_MODELS: the installed binary finds its data beside
# itself); every results/*.json must be the same apart from times and paths (the keys timing,
# *seconds, *_ms, dataset_dir, runs_dir, groundtruth, trajectory). Two tests (one run each) so
# that each has its own time limit.
file(REMOVE_RECURSE ${WORK}/${RUN})
file(MAKE_DIRECTORY ${WORK}/${RUN})
set(env ${CMAKE_COMMAND} -E env --unset=SEMLOC_DATA --unset=SEMLOC_MODELS)
if(RUN STREQUAL "build-tree")
  set(cli ${BUILD_CLI})
else()
  set(cli ${PREFIX}/bin/semloc)
endif()
execute_process(COMMAND ${env} ${cli} demo --quick --threads 2 WORKING_DIRECTORY ${WORK}/${RUN}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${cli} demo --quick (in ${WORK}/${RUN}) failed (${rc}):\n${out}")
endif()
# The dataset's textures: the shipped images.
file(READ ${WORK}/${RUN}/semloc-demo/dataset/scene.json scene)
string(JSON n LENGTH "${scene}" textures real_image_files)
if(NOT n EQUAL 7)
  message(FATAL_ERROR "${RUN}: scene.json lists ${n} texture images, not the 7 shipped ones")
endif()
if(RUN STREQUAL "build-tree")
  return()
endif()
file(GLOB built RELATIVE ${WORK}/build-tree/semloc-demo/results
     ${WORK}/build-tree/semloc-demo/results/*.json)
file(GLOB installed RELATIVE ${WORK}/installed/semloc-demo/results
     ${WORK}/installed/semloc-demo/results/*.json)
if(NOT built OR NOT built STREQUAL installed)
  message(FATAL_ERROR "results/*.json differ: build tree '${built}', installed '${installed}'")
endif()
foreach(f ${built})
  execute_process(COMMAND ${JSON_SAME} ${WORK}/build-tree/semloc-demo/results/${f}
                          ${WORK}/installed/semloc-demo/results/${f}
                          timing dataset_dir runs_dir groundtruth trajectory
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "results/${f}: build tree and installed semloc differ:\n${out}")
  endif()
  message(STATUS "results/${f}: ${out}")
endforeach()
file(REMOVE_RECURSE ${WORK})
