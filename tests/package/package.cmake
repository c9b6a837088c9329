# The install and the package (issue 20), as a new user gets them: `cmake --install` into a
# temporary prefix outside the source and build trees (fixture semloc_prefix), then
#   Package.BuildTreeDemoReference         the build tree's `semloc demo --quick` (fixture)
#   Package.InstalledDemoMatchesBuildTree  the installed `semloc demo --quick`, run from an
#                                          unrelated folder, writes the same results/*.json as
#                                          the build tree's (apart from times and paths)
#   Package.NoTreePathsInBinary            `strings` of the installed semloc names no path of the
#                                          source, build or shared-data trees
#   Package.FindPackageConsumer            tests/package/consumer: find_package(semloc), link,
#                                          one localization call
#   Package.Deb                            `cpack -G DEB` builds; `dpkg-deb --info` lists the
#                                          Debian packages semloc links
# The prefix: one per build tree (several checkouts may test at once).
string(MD5 SEMLOC_TREE_HASH "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${SEMLOC_TREE_HASH}" 0 10 SEMLOC_TREE_HASH)
set(SEMLOC_PACKAGE_TMP "/tmp/semloc_package_${SEMLOC_TREE_HASH}")
set(SEMLOC_PACKAGE_PREFIX "${SEMLOC_PACKAGE_TMP}/prefix")
set(pkg ${CMAKE_CURRENT_SOURCE_DIR}/package)

# Compares two JSON files apart from the named keys (times, paths).
add_executable(semloc_json_same ${pkg}/json_same.cpp)
target_link_libraries(semloc_json_same PRIVATE nlohmann_json::nlohmann_json semloc_warnings)

add_test(NAME Package.Install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${SEMLOC_PACKAGE_PREFIX}
          -P ${pkg}/install.cmake)
semloc_timeout(semloc_t1 120)
set_tests_properties(Package.Install PROPERTIES FIXTURES_SETUP semloc_prefix TIMEOUT ${semloc_t1})

foreach(run build-tree installed)
  if(run STREQUAL "build-tree")
    set(test Package.BuildTreeDemoReference)
  else()
    set(test Package.InstalledDemoMatchesBuildTree)
  endif()
  add_test(NAME ${test}
    COMMAND ${CMAKE_COMMAND} -DRUN=${run} -DBUILD_CLI=$<TARGET_FILE:semloc_cli>
            -DPREFIX=${SEMLOC_PACKAGE_PREFIX} -DWORK=${SEMLOC_PACKAGE_TMP}/demo
            -DJSON_SAME=$<TARGET_FILE:semloc_json_same> -P ${pkg}/demo_same.cmake)
  semloc_timeout(semloc_t2 600)
  set_tests_properties(${test} PROPERTIES TIMEOUT ${semloc_t2})
endforeach()
set_tests_properties(Package.BuildTreeDemoReference PROPERTIES FIXTURES_SETUP semloc_demo_ref)
set_tests_properties(Package.InstalledDemoMatchesBuildTree PROPERTIES
  FIXTURES_REQUIRED "semloc_prefix;semloc_demo_ref")

add_test(NAME Package.NoTreePathsInBinary
  COMMAND ${CMAKE_COMMAND} -DBINARY=${SEMLOC_PACKAGE_PREFIX}/bin/semloc
          "-DPATHS=${CMAKE_SOURCE_DIR}|${CMAKE_BINARY_DIR}|${SEMLOC_SHARED_DIR}"
          -P ${pkg}/no_paths.cmake)
semloc_timeout(semloc_t3 60)
set_tests_properties(Package.NoTreePathsInBinary PROPERTIES
  FIXTURES_REQUIRED semloc_prefix TIMEOUT ${semloc_t3})

add_test(NAME Package.FindPackageConsumer
  COMMAND ${CMAKE_COMMAND} -DPREFIX=${SEMLOC_PACKAGE_PREFIX} -DSOURCE=${pkg}/consumer
          -DWORK=${SEMLOC_PACKAGE_TMP}/consumer -DCXX=${CMAKE_CXX_COMPILER}
          -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -P ${pkg}/consumer.cmake)
semloc_timeout(semloc_t4 300)
set_tests_properties(Package.FindPackageConsumer PROPERTIES
  FIXTURES_REQUIRED semloc_prefix TIMEOUT ${semloc_t4})

# cpack runs the build's preinstall step: one build-tree job at a time (as the Layers tests).
add_test(NAME Package.Deb
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK=${SEMLOC_PACKAGE_TMP}/deb
          -P ${pkg}/deb.cmake)
semloc_timeout(semloc_t5 300)
set_tests_properties(Package.Deb PROPERTIES RESOURCE_LOCK semloc_build_tree TIMEOUT ${semloc_t5})
