# ubx-launch: the C host that embeds LuaJIT and runs the Lua launcher
# (runtime/lua/ubx/launcher.lua). It links libubx so that the FFI binding
# resolves the core's symbols in the process (ffi.C).
add_executable(ubx-launch ubx-launch.c)
target_link_libraries(ubx-launch PRIVATE ubx PkgConfig::LUAJIT Threads::Threads)
# The Lua code and the FFI-clean header are looked up in the build tree first
# (so the build tree runs without installing), then in the install prefix.
target_compile_definitions(ubx-launch PRIVATE
  UBX_LAUNCH_VERSION="${PROJECT_VERSION}"
  UBX_LAUNCH_BUILD_LUA_DIR="${UBX_LUA_DIR}"
  UBX_LAUNCH_BUILD_CDEF="${UBX_OUTPUT_DIR}/lib/ubx/ubx_cdef.h"
  UBX_LAUNCH_INSTALL_LUA_DIR="${CMAKE_INSTALL_PREFIX}/share/ubx/lua"
  UBX_LAUNCH_INSTALL_CDEF="${CMAKE_INSTALL_PREFIX}/lib/ubx/ubx_cdef.h")
# The generated cdef must exist before the launcher can run.
if(TARGET ubx_cdef)
  add_dependencies(ubx-launch ubx_cdef)
endif()
install(TARGETS ubx-launch RUNTIME DESTINATION bin)
install(DIRECTORY "${UBX_LUA_DIR}/" DESTINATION share/ubx/lua FILES_MATCHING PATTERN "*.lua" PATTERN tests EXCLUDE)
