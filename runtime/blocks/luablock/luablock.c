/* luablock.c: ubx/luablock, a cblock whose hooks are Lua functions, loaded from lua_file and/or lua_str, with Lua run at run time through its exec_str port.
 *
 * Each block has a LuaJIT state of its own. The chunks define global
 * functions init, start, step, stop, cleanup (any may be missing), each
 * called with the block (a light userdata the `ubx` module of
 * luablock_api.c takes). Every call runs under lua_pcall: a Lua error
 * (raised, a runtime fault, out of memory, a stack overflow) is logged and
 * never leaves the block. A failing init or start fails that transition; a
 * failing step puts the block in its error state, where step no longer
 * calls the Lua step until the block is started again; exec_str code runs
 * there too, so it can inspect or redefine things.
 *
 * Not real-time: Lua allocates (its collector runs on the step path) and
 * the code may make system calls. The catalog says so in the block's doc. */
#include <lauxlib.h>
#include <stdlib.h>
#include <string.h>

#include <ubx/block.h>

#include "luablock_api.h"

/* The longest exec_str code, NUL included (fits a POSIX message queue's
 * default message size, so ubx-mq can write it). */
enum { EXEC_STR_LEN = 4096 };

struct luablock_info {
	lua_State *L;
	ubx_port_t *exec_str;
	int failed; /* the error state: step does not call the Lua step */
	char code[EXEC_STR_LEN + 1];
};

static const ubx_proto_config_t lb_configs[] = {
	{ .name = "lua_file", .doc = "Lua file run at init, before lua_str (relative to the usc file)", .type_name = "char", .attrs = UBX_CONFIG_FILE | UBX_CONFIG_CONST },
	{ .name = "lua_str", .doc = "Lua code run at init, after lua_file", .type_name = "char", .attrs = UBX_CONFIG_CONST },
	{ .name = "loglevel", .doc = "the block's log level (default: the node's)", .type_name = "int", .max = 1 },
	{ 0 },
};

static const ubx_proto_port_t lb_ports[] = {
	{ .name = "exec_str", .doc = "in: Lua code run before the next step; out: 0 when it ran, 1 when it failed (logged)", .in_type_name = "char", .in_len = EXEC_STR_LEN, .out_type_name = "int", .out_len = 1 },
	{ 0 },
};

/* The message handler of every call: the error as text. */
static int lb_message(lua_State *L)
{
	const char *msg = lua_tostring(L, 1);

	if (!msg)
		msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
	lua_pushstring(L, msg);
	return 1;
}

/* Calls the function below the n arguments on the stack top with the
 * message handler. Returns 0, or -1 with the message on the stack. */
static int lb_pcall(lua_State *L, int nargs, int nres)
{
	int base = lua_gettop(L) - nargs, ret;

	lua_pushcfunction(L, lb_message);
	lua_insert(L, base);
	ret = lua_pcall(L, nargs, nres, base);
	lua_remove(L, base);
	return ret == 0 ? 0 : -1;
}

/* Calls the global hook `name` (nothing when it is not defined). Returns 0,
 * 1 when it returned false (a refusal, with an optional message logged), or
 * -1 for an error (logged, followed by `then`: what happens next). */
static int lb_hook(ubx_block_t *b, const char *name, const char *then)
{
	struct luablock_info *inf = b->private_data;
	lua_State *L = inf->L;
	int top = lua_gettop(L), ret = 0;

	lua_getglobal(L, name);
	if (lua_isnil(L, -1)) {
		lua_settop(L, top);
		return 0;
	}
	lua_pushlightuserdata(L, b);
	if (lb_pcall(L, 1, 2) != 0) {
		ubx_err(b, "Lua %s: %s%s", name, lua_tostring(L, -1), then);
		ret = -1;
	} else if (lua_isboolean(L, -2) && !lua_toboolean(L, -2)) {
		ubx_err(b, "Lua %s returned false%s%s%s", name, lua_isstring(L, -1) ? ": " : "",
			lua_isstring(L, -1) ? lua_tostring(L, -1) : "", then);
		ret = 1;
	}
	lua_settop(L, top);
	return ret;
}

/* Runs the chunk in code (len bytes) named chunkname. Returns 0 or -1 with
 * the message on the stack. */
static int lb_run(lua_State *L, const char *code, size_t len, const char *chunkname)
{
	if (luaL_loadbuffer(L, code, len, chunkname) != 0)
		return -1;
	return lb_pcall(L, 0, 0);
}

/* The char config `name` as a C string, NULL when unset. */
static const char *lb_config_str(const ubx_block_t *b, const char *name)
{
	const char *s;

	return ubx_config_get_char(b, name, &s) > 0 && *s ? s : NULL;
}

/* A new state with the standard libraries and the `ubx` module
 * (luablock_api_open), then lua_file and lua_str run in it. Fails with UBX_ENOMEM, or
 * UBX_ECONFIG_VALUE for code that does not load or run (logged naming the
 * config). */
static int lb_state(ubx_block_t *b, struct luablock_info *inf)
{
	const char *file = lb_config_str(b, "lua_file"), *str = lb_config_str(b, "lua_str");
	lua_State *L = luaL_newstate();

	if (!L)
		return UBX_ENOMEM;
	inf->L = L;
	if (luablock_api_open(L, b) != 0)
		return UBX_ENOMEM;
	if (file && (luaL_loadfile(L, file) != 0 || lb_pcall(L, 0, 0) != 0)) {
		ubx_err(b, "config lua_file: %s", lua_tostring(L, -1));
		return UBX_ECONFIG_VALUE;
	}
	if (str && lb_run(L, str, strlen(str), "=lua_str") != 0) {
		ubx_err(b, "config lua_str: %s", lua_tostring(L, -1));
		return UBX_ECONFIG_VALUE;
	}
	return UBX_OK;
}

static void lb_free(ubx_block_t *b)
{
	struct luablock_info *inf = b->private_data;

	if (inf->L)
		lua_close(inf->L);
	free(inf);
	b->private_data = NULL;
}

/* Fails with the errors of lb_state, or UBX_EBLOCK_INIT when the Lua init
 * fails; the state is closed then. */
static int lb_init(ubx_block_t *b)
{
	struct luablock_info *inf = calloc(1, sizeof(*inf));
	int ret;

	if (!inf)
		return UBX_ENOMEM;
	b->private_data = inf;
	inf->exec_str = ubx_port_get(b, "exec_str");
	ret = lb_state(b, inf);
	if (!ret && lb_hook(b, "init", "") != 0)
		ret = UBX_EBLOCK_INIT;
	if (ret)
		lb_free(b);
	return ret;
}

/* Leaves the error state. UBX_EBLOCK_START when the Lua start fails. */
static int lb_start(ubx_block_t *b)
{
	struct luablock_info *inf = b->private_data;

	inf->failed = 0;
	return lb_hook(b, "start", "") == 0 ? UBX_OK : UBX_EBLOCK_START;
}

/* Runs exec_str code that arrived, writing its result, then the Lua step
 * unless in the error state. */
static void lb_step(ubx_block_t *b)
{
	struct luablock_info *inf = b->private_data;
	long n = ubx_port_read(inf->exec_str, inf->code, EXEC_STR_LEN);

	if (n > 0) {
		int top = lua_gettop(inf->L), res = 0;

		inf->code[n] = '\0';
		if (lb_run(inf->L, inf->code, strlen(inf->code), "=exec_str") != 0) {
			ubx_err(b, "exec_str: %s", lua_tostring(inf->L, -1));
			res = 1;
		}
		lua_settop(inf->L, top);
		ubx_port_write(inf->exec_str, &res, 1);
	}
	if (!inf->failed &&
		lb_hook(b, "step", "; error state: the Lua step is not called until the block is started again") != 0)
		inf->failed = 1;
}

/* The Lua stop runs with the block already inactive, so that it may
 * remove the ports and configs start added (as in microblx). */
static void lb_stop(ubx_block_t *b)
{
	b->state = UBX_STATE_INACTIVE;
	lb_hook(b, "stop", "");
}

static void lb_cleanup(ubx_block_t *b)
{
	lb_hook(b, "cleanup", "");
	lb_free(b);
}

static const ubx_proto_t lb_proto = {
	.name = "ubx/luablock",
	.doc = "a block whose hooks are the Lua functions init, start, step, stop, cleanup of lua_file and lua_str; "
	       "exec_str runs Lua in it at run time. Not real-time: Lua allocates and may make system calls on the step path",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = lb_ports,
	.configs = lb_configs,
	.init = lb_init,
	.start = lb_start,
	.step = lb_step,
	.stop = lb_stop,
	.cleanup = lb_cleanup,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &lb_proto);
}
