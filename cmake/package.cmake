# `cpack -G DEB` (from the build folder): a Debian package of what `cmake --install` puts under
# the prefix (/usr): bin/semloc, the static libraries, headers and CMake package config,
# share/semloc/{data,models}. Depends: the shared libraries semloc links, by dpkg-shlibdeps
# (libopencv-*, libceres, libtbb, libprotobuf, libyaml-cpp, libspdlog, ...); Recommends: the
# development packages that find_package(semloc) needs to link the library.
set(CPACK_PACKAGE_NAME semloc)
set(CPACK_PACKAGE_VENDOR "semloc")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Semantic masking for robust visual localization in changing environments")
set(CPACK_PACKAGE_CONTACT "semloc maintainers <semloc@localhost>")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "libopencv-dev, libeigen3-dev, libceres-dev, libtbb-dev, nlohmann-json3-dev, libprotobuf-dev, libyaml-cpp-dev, libpng-dev, libjpeg62-turbo-dev")
include(CPack)
