# What an install adds to the programs, libraries, modules and Lua code the
# other parts install: the catalog, the examples, the systemd service, and
# for building blocks against it (the dev package) ubx.pc and the CMake
# package. Then `make package`: Debian packages of both (CPack).
# Every path here is relative to the prefix (docs/install.md, "Layout").
get_filename_component(UBX_REPO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

# The block catalog the editor opens, and the examples to start from.
install(FILES "${UBX_REPO_ROOT}/examples/catalog.json" DESTINATION share/ubx)
install(DIRECTORY "${UBX_REPO_ROOT}/examples/" DESTINATION share/doc/ubx/examples)
install(FILES "${UBX_REPO_ROOT}/docs/install.md" DESTINATION share/doc/ubx)

# The service: ubx@NAME runs /etc/ubx/NAME (ubx-service). The unit names
# programs by absolute path, so it is written at install time for the
# prefix installed to (the package's /usr, or cmake --install --prefix).
install(PROGRAMS ubx-service DESTINATION lib/ubx)
install(CODE "
  set(UBX_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  configure_file(\"${CMAKE_CURRENT_SOURCE_DIR}/ubx@.service.in\" \"${CMAKE_CURRENT_BINARY_DIR}/ubx@.service\" @ONLY)
  file(INSTALL \"${CMAKE_CURRENT_BINARY_DIR}/ubx@.service\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/lib/systemd/system\")
" COMPONENT runtime)

# Building blocks out of tree: pkg-config and find_package(ubx).
configure_file(ubx.pc.in "${CMAKE_CURRENT_BINARY_DIR}/ubx.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ubx.pc" DESTINATION lib/pkgconfig COMPONENT dev)
include(CMakePackageConfigHelpers)
configure_file(ubxConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/ubxConfig.cmake" @ONLY)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/ubxConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ubxConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/ubxConfigVersion.cmake"
  "${CMAKE_CURRENT_SOURCE_DIR}/../cmake/UbxModule.cmake"
  DESTINATION lib/cmake/ubx COMPONENT dev)
install(EXPORT ubxTargets NAMESPACE ubx:: DESTINATION lib/cmake/ubx COMPONENT dev)

include(cpack.cmake)
include(tests.cmake)
