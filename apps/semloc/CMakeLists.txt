file(GLOB SEMLOC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(semloc_cli ${SEMLOC_APP_SOURCES})
set_target_properties(semloc_cli PROPERTIES OUTPUT_NAME semloc
                                            RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(semloc_cli PRIVATE semloc semloc_warnings CLI11::CLI11 spdlog::spdlog)
install(TARGETS semloc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
