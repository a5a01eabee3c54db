# ubx-genblock: block skeletons (docs/genblock.md). A small C host of the
# Lua generator (runtime/lua/ubx/genblock.lua), so that no luajit program is
# needed where the runtime is installed.
add_executable(ubx-genblock ubx-genblock.c)
target_link_libraries(ubx-genblock PRIVATE PkgConfig::LUAJIT)
install(TARGETS ubx-genblock RUNTIME DESTINATION bin)
# Its test is runtime/packaging/test/test_genblock.sh (packaging_genblock):
# the output for two specifications built against an install.
