# cmake -DBUILD_DIR=... -DWORK=... -P deb.cmake: `cpack -G DEB` builds the package and
# `dpkg-deb --info` lists the Debian packages of the libraries semloc links.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND cpack -G DEB --config ${BUILD_DIR}/CPackConfig.cmake -B ${WORK}
                WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cpack -G DEB failed (${rc}):\n${out}")
endif()
file(GLOB debs ${WORK}/semloc_*.deb)
list(LENGTH debs n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one semloc_*.deb in ${WORK}, found '${debs}':\n${out}")
endif()
execute_process(COMMAND dpkg-deb --info ${debs} RESULT_VARIABLE rc OUTPUT_VARIABLE info)
execute_process(COMMAND dpkg-deb --contents ${debs} OUTPUT_VARIABLE contents)
message(STATUS "${debs}:\n${info}")
string(REGEX MATCH "\n Depends: [^\n]*" depends "${info}")
foreach(p libopencv-core libopencv-imgproc libpng16-16 libjpeg62-turbo libopencv-features2d
          libopencv-calib3d libopencv-flann libtbb libprotobuf libyaml-cpp libgoogle-glog
          libstdc\\+\\+6)
  if(NOT depends MATCHES "[ ,]${p}")
    message(FATAL_ERROR "Depends lacks ${p}: ${depends}")
  endif()
endforeach()
# semloc decodes images with libpng and libjpeg (util/image_codec), not OpenCV's imgcodecs, whose
# Debian build would pull GDAL and about 80 more libraries into every semloc process.
if(depends MATCHES "libopencv-imgcodecs")
  message(FATAL_ERROR "Depends names libopencv-imgcodecs, which semloc must not link: ${depends}")
endif()
foreach(f ./usr/bin/semloc ./usr/share/semloc/data/iss-real/m0000182.jpg
          ./usr/share/semloc/models/xfeat_640x480.onnx ./usr/lib/cmake/semloc/semlocConfig.cmake)
  string(FIND "${contents}" " ${f}" at)
  if(at LESS 0)
    message(FATAL_ERROR "${debs} lacks ${f}")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
