/* ubx-genblock.c: the host of ubx-genblock, a block skeleton generator (runtime/lua/ubx/genblock.lua, docs/genblock.md).
 *
 * Runs the Lua code with the LuaJIT it links (no luajit program needed),
 * found as ubx-launch finds its own: $UBX_LUA_DIR, else PREFIX/share/ubx/lua
 * beside PREFIX/bin/ubx-genblock (the build tree has the same layout). */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lauxlib.h>
#include <lua.h>
#include <lualib.h>

/* PREFIX of /proc/self/exe (PREFIX/bin/ubx-genblock) into buf; -1 when unknown. */
static int genblock_prefix(char *buf, size_t size)
{
	ssize_t n = readlink("/proc/self/exe", buf, size - 1);
	char *slash;

	if (n <= 0)
		return -1;
	buf[n] = '\0';
	for (int i = 0; i < 2; i++) {
		slash = strrchr(buf, '/');
		if (!slash)
			return -1;
		*slash = '\0';
	}
	return 0;
}

int main(int argc, char **argv)
{
	char prefix[PATH_MAX], lua_dir[PATH_MAX + 32], script[PATH_MAX + 64];
	const char *env = getenv("UBX_LUA_DIR");
	lua_State *L;
	int status;

	if (env && env[0]) {
		snprintf(lua_dir, sizeof(lua_dir), "%s", env);
	} else if (genblock_prefix(prefix, sizeof(prefix)) == 0) {
		snprintf(lua_dir, sizeof(lua_dir), "%s/share/ubx/lua", prefix);
	} else {
		fprintf(stderr, "ubx-genblock: cannot tell where it is installed (/proc/self/exe)\n");
		return 2;
	}
	snprintf(script, sizeof(script), "%s/ubx/genblock.lua", lua_dir);
	if (access(script, R_OK) != 0) {
		fprintf(stderr, "ubx-genblock: Lua code not found: %s (set UBX_LUA_DIR to the folder with ubx/genblock.lua)\n",
			script);
		return 2;
	}
	L = luaL_newstate();
	if (!L) {
		fprintf(stderr, "ubx-genblock: out of memory\n");
		return 2;
	}
	luaL_openlibs(L);
	lua_getglobal(L, "package");
	lua_pushfstring(L, "%s/?.lua;%s/?/init.lua", lua_dir, lua_dir);
	lua_setfield(L, -2, "path");
	lua_pop(L, 1);
	/* require("ubx.genblock").main({ argv[1..] }) */
	lua_getglobal(L, "require");
	lua_pushstring(L, "ubx.genblock");
	if (lua_pcall(L, 1, 1, 0) != 0) {
		fprintf(stderr, "ubx-genblock: %s\n", lua_tostring(L, -1));
		lua_close(L);
		return 2;
	}
	lua_getfield(L, -1, "main");
	lua_createtable(L, argc, 0);
	for (int i = 1; i < argc; i++) {
		lua_pushstring(L, argv[i]);
		lua_rawseti(L, -2, i);
	}
	if (lua_pcall(L, 1, 1, 0) != 0) {
		fprintf(stderr, "ubx-genblock: internal error: %s\n", lua_tostring(L, -1));
		lua_close(L);
		return 2;
	}
	status = (int)lua_tointeger(L, -1);
	lua_close(L);
	return status;
}
