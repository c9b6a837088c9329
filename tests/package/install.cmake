# cmake -DBUILD_DIR=... -DPREFIX=... -P install.cmake: a fresh `cmake --install` into PREFIX.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD_DIR} --prefix ${PREFIX} failed: ${rc}")
endif()
foreach(f bin/semloc share/semloc/data/iss-real/m0000182.jpg
          share/semloc/models/xfeat_640x480.onnx lib/cmake/semloc/semlocConfig.cmake
          include/semloc/localization/localizer.h include/semloc/version.h)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "not installed: ${PREFIX}/${f}")
  endif()
endforeach()
message(STATUS "installed into ${PREFIX}")
