# cmake -DPREFIX=... -DSOURCE=... -DWORK=... -DCXX=... [-DLAUNCHER=...] -P consumer.cmake
# Configures, builds and runs tests/package/consumer against the semloc installed in PREFIX.
file(REMOVE_RECURSE ${WORK})
set(args -S ${SOURCE} -B ${WORK}/build -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${PREFIX}
         -DCMAKE_CXX_COMPILER=${CXX})
if(LAUNCHER)
  list(APPEND args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
foreach(step configure build run)
  if(step STREQUAL "configure")
    set(cmd ${CMAKE_COMMAND} ${args})
  elseif(step STREQUAL "build")
    set(cmd ${CMAKE_COMMAND} --build ${WORK}/build)
  else()
    set(cmd ${CMAKE_COMMAND} -E env SEMLOC_DATA=${PREFIX}/share/semloc/data
            ${WORK}/build/locate_one ${WORK}/data)
  endif()
  execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer ${step} failed (${rc}):\n${out}")
  endif()
endforeach()
message(STATUS "${out}")
file(REMOVE_RECURSE ${WORK})
