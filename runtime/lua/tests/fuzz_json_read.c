/* fuzz_json_read.c: libFuzzer harness of the runtime's JSON reader
 * (blockdiagram/json_read.lua, through LuaJIT): decode of any bytes returns
 * a value or (nil, message), never raises; a nesting error carries its JSON
 * path. LuaJIT's own code is not instrumented, so the line hook feeds the
 * lines run of the Lua code to libFuzzer as extra counters (interpreted:
 * the JIT is off), which guides it through the reader's branches. */
#include <lauxlib.h>
#include <lua.h>
#include <lualib.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_LINES 4096
__attribute__((section("__libfuzzer_extra_counters"))) static uint8_t fuzz_line_counters[FUZZ_LINES];

static void fuzz_line_hook(lua_State *L, lua_Debug *ar)
{
	(void)L;
	fuzz_line_counters[ar->currentline % FUZZ_LINES]++;
}

static const char fuzz_check[] =
	"local decode, s = ...\n"
	"local ok, v, err, where = pcall(decode, s)\n"
	"if not ok then error('decode raised: ' .. tostring(v), 0) end\n"
	"if v == nil and type(err) ~= 'string' then error('nil without a message', 0) end\n"
	"if where ~= nil and (type(where) ~= 'string' or where:sub(1, 1) ~= '$') then\n"
	"  error('a nesting error without its JSON path', 0)\n"
	"end\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static lua_State *L;
	static int check_ref, decode_ref;

	if (!L) {
		L = luaL_newstate();
		if (!L)
			abort();
		luaL_openlibs(L);
		if (luaL_dostring(L, "package.path = '" UBX_FUZZ_LUA_DIR "/?.lua;' .. package.path; jit.off()") ||
			luaL_dostring(L, "return require('blockdiagram.json_read').decode") ||
			!lua_isfunction(L, -1)) {
			fprintf(stderr, "fuzz_json_read: %s\n", lua_tostring(L, -1));
			abort();
		}
		decode_ref = luaL_ref(L, LUA_REGISTRYINDEX);
		if (luaL_loadstring(L, fuzz_check))
			abort();
		check_ref = luaL_ref(L, LUA_REGISTRYINDEX);
		lua_sethook(L, fuzz_line_hook, LUA_MASKLINE, 0);
	}
	lua_rawgeti(L, LUA_REGISTRYINDEX, check_ref);
	lua_rawgeti(L, LUA_REGISTRYINDEX, decode_ref);
	lua_pushlstring(L, (const char *)data, size);
	if (lua_pcall(L, 2, 0, 0)) {
		fprintf(stderr, "fuzz_json_read: %s\n", lua_tostring(L, -1));
		abort();
	}
	lua_gc(L, LUA_GCSTEP, 0);
	return 0;
}
