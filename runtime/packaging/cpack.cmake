# make package: two Debian packages, built by CPack from the install
# components: ubx (component runtime: programs, libubx.so.0, modules, Lua
# code, catalog, service, examples) and ubx-dev (component dev: headers,
# libubx.so, ubx.pc, the CMake package). Installed under /usr.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ubx)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "usc-compose developers <usc-compose@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "usc runtime: composable function-block systems for robots")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_PREFIX /usr)
# The unit file is written for CMAKE_INSTALL_PREFIX at install time: CPack
# must install with DESTDIR and the real prefix, not into its staging path.
set(CPACK_SET_DESTDIR ON)
set(CPACK_PACKAGE_DIRECTORY "${CMAKE_BINARY_DIR}/packages")
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME ubx)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME ubx-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
# The runtime's Depends come from its ELF files (dpkg-shlibdeps: libc6,
# libluajit-5.1-2, libexpat1, ...); libubx.so.0 is the package's own.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS "${UBX_OUTPUT_DIR}/lib")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "ubx (= ${PROJECT_VERSION})")
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION "usc runtime: ubx-launch, tools, libubx, standard blocks, service
 Runs .usc systems of function blocks headless (ubx-launch), with the tools
 ubx-mq, ubx-log and ubx-modinfo, the standard block modules, the systemd
 unit ubx@.service and the examples (/usr/share/doc/ubx/examples).")
set(CPACK_DEBIAN_DEV_DESCRIPTION "usc runtime: headers, pkg-config and CMake package for blocks
 Builds block modules outside the usc source tree: ubx.pc and
 find_package(ubx) with ubx_add_module.")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "${CPACK_DEBIAN_RUNTIME_DESCRIPTION}")
set(CPACK_COMPONENT_DEV_DESCRIPTION "${CPACK_DEBIAN_DEV_DESCRIPTION}")
include(CPack)
