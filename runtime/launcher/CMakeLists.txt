# ubx-launch: the C host that embeds LuaJIT and runs the Lua launcher
# (runtime/lua/ubx/launcher.lua). It links libubx so that the FFI binding
# resolves the core's symbols in the process (ffi.C).
add_executable(ubx-launch ubx-launch.c launch_signal.c)
target_link_libraries(ubx-launch PRIVATE ubx PkgConfig::LUAJIT Threads::Threads)
# ubx-launch finds the Lua code and the FFI-clean header relative to its
# own location at run time (PREFIX/bin -> PREFIX/share/ubx/lua,
# PREFIX/lib/ubx/ubx_cdef.h): the build tree has the same layout, its
# share/ubx/lua a link to the sources, so that an edit runs at once.
target_compile_definitions(ubx-launch PRIVATE UBX_LAUNCH_VERSION="${PROJECT_VERSION}")
file(MAKE_DIRECTORY "${UBX_OUTPUT_DIR}/share/ubx")
file(CREATE_LINK "${UBX_LUA_DIR}" "${UBX_OUTPUT_DIR}/share/ubx/lua" SYMBOLIC)
# The Lua code precompiled (luajit -b -g: line numbers and chunk names kept,
# so messages are the same) into the build tree: loading the sources of
# blockdiagram took ~2.3 ms of a launch, the bytecode ~0.3 ms. ubx-launch
# takes a file from there only while it is newer than its source (see
# ubx-launch.c), so an edited source is never shadowed by a stale file.
find_program(UBX_LUAJIT luajit)
set(UBX_LAUNCH_BC_DIR "${UBX_OUTPUT_DIR}/lib/ubx/lua-bc")
if(UBX_LUAJIT)
  file(GLOB_RECURSE ubx_launch_lua RELATIVE "${UBX_LUA_DIR}" CONFIGURE_DEPENDS "${UBX_LUA_DIR}/*.lua")
  set(ubx_launch_bc "")
  foreach(rel IN LISTS ubx_launch_lua)
    if(rel MATCHES "^tests/")
      continue()
    endif()
    get_filename_component(reldir "${rel}" DIRECTORY)
    add_custom_command(OUTPUT "${UBX_LAUNCH_BC_DIR}/${rel}"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${UBX_LAUNCH_BC_DIR}/${reldir}"
      COMMAND ${UBX_LUAJIT} -b -g "${UBX_LUA_DIR}/${rel}" "${UBX_LAUNCH_BC_DIR}/${rel}"
      DEPENDS "${UBX_LUA_DIR}/${rel}" VERBATIM)
    list(APPEND ubx_launch_bc "${UBX_LAUNCH_BC_DIR}/${rel}")
  endforeach()
  add_custom_target(ubx_launch_bytecode ALL DEPENDS ${ubx_launch_bc})
  add_dependencies(ubx-launch ubx_launch_bytecode)
endif()
# The generated cdef must exist before the launcher can run.
if(TARGET ubx_cdef)
  add_dependencies(ubx-launch ubx_cdef)
endif()
# The precompiled copy stays in the build tree: its chunk names are the
# build machine's source paths.
install(TARGETS ubx-launch RUNTIME DESTINATION bin)
install(DIRECTORY "${UBX_LUA_DIR}/" DESTINATION share/ubx/lua FILES_MATCHING PATTERN "*.lua" PATTERN tests EXCLUDE)
