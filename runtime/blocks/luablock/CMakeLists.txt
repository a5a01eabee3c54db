# ubx/luablock (module luablock): hooks in Lua, a LuaJIT state per block.
ubx_add_module(luablock SOURCES luablock.c luablock_api.c LIBS PkgConfig::LUAJIT m)
ubx_add_c_test(test_luablock SOURCES test_luablock.c ../common/blocktest.c)
