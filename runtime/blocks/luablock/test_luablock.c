/* test_luablock.c: ubx/luablock's Lua hooks stepping under a ubx/trig, ports and configs added from Lua, exec_str changing a port's value, and Lua errors (in step, init, start, exec_str, the code itself, os.exit) logged without leaving the block. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../common/blocktest.h"
#include "../trig/trig_chain.h"

static const char *const modules[] = { "luablock", "trig", NULL };

/* Hooks that count, a port `out` and a config `gain` added in init; step
 * writes value * gain to out. */
static const char hooks[] = "local ubx = require('ubx')\n"
			    "calls, steps, value = '', 0, 1\n"
			    "function init(b)\n"
			    "  blk = b; calls = calls .. 'init,'\n"
			    "  assert(ubx.port_add(b, 'out', 'the value', nil, 1, 'double', 1))\n"
			    "  assert(ubx.port_add(b, 'ts', 'a struct', nil, 1, 'struct ubx_timespec', 1))\n"
			    "  assert(ubx.config_add(b, 'gain', 'a gain', 'double', 1))\n"
			    "  assert(ubx.port_add(b, 'x', 'an input', 'double', 2))\n"
			    "  assert(ubx.port_add(b, 'tsin', 'a struct input', 'struct ubx_timespec', 1))\n"
			    "  assert(ubx.port_add(b, 'i8', 'small integers', nil, 1, 'int8_t', 2))\n"
			    "  assert(ubx.port_add(b, 'u64', 'a large one', nil, 1, 'uint64_t', 1))\n"
			    "  assert(ubx.port_add(b, 'mx', 'as microblx calls it', 'int32_t', 5, nil, 0, 0))\n"
			    "  return true\n"
			    "end\n"
			    "function start(b) calls = calls .. 'start,'; gain = ubx.config_get(b, 'gain') or 1 end\n"
			    "function step(b)\n"
			    "  steps = steps + 1\n"
			    "  ubx.port_write(b, 'out', value * gain)\n"
			    "  ubx.port_write(b, 'ts', { sec = steps, nsec = -steps })\n"
			    "end\n"
			    "function stop(b) calls = calls .. 'stop,' end\n";

struct rig {
	ubx_block_t *lb, *trig, *out, *ts, *code, *res;
};

/* A char buffer taking strings shorter than the port. */
static ubx_block_t *code_buffer(ubx_node_t *nd, const char *name)
{
	ubx_block_t *b = bt_block(nd, "ubx/lfds_cyclic", name);

	bt_set_str(b, "type_name", "char");
	bt_set_int(b, "data_len", 4096);
	bt_set_int(b, "buffer_len", 4);
	bt_set_int(b, "allow_partial", 1);
	bt_run(b);
	return b;
}

static struct rig rig(ubx_node_t *nd, const char *name, const char *lua)
{
	struct rig r = { .lb = bt_block(nd, "ubx/luablock", name) };
	char n[64];
	double gain = 2.0;

	snprintf(n, sizeof(n), "%s_trig", name);
	r.trig = bt_block(nd, "ubx/trig", n);
	snprintf(n, sizeof(n), "%s_out", name);
	r.out = bt_buffer(nd, n, "double", 1, 8);
	snprintf(n, sizeof(n), "%s_ts", name);
	r.ts = bt_buffer(nd, n, "struct ubx_timespec", 1, 8);
	snprintf(n, sizeof(n), "%s_code", name);
	r.code = code_buffer(nd, n);
	snprintf(n, sizeof(n), "%s_res", name);
	r.res = bt_buffer(nd, n, "int", 1, 8);
	bt_set_str(r.lb, "lua_str", lua);
	BT_OK(ubx_block_init(r.lb));
	/* the port and config init added from Lua */
	BT_CHECK(ubx_port_get(r.lb, "out") && ubx_config_get(r.lb, "gain"));
	BT_CHECK(ubx_port_get(r.lb, "mx")->in_len == 5 && !ubx_port_get(r.lb, "mx")->out_type);
	BT_OK(ubx_config_set(r.lb, "gain", &gain, 1));
	bt_connect(r.lb, "out", r.out);
	bt_connect(r.lb, "ts", r.ts);
	BT_OK(ubx_port_connect_in(ubx_port_get(r.lb, "exec_str"), r.code));
	BT_OK(ubx_port_connect_out(ubx_port_get(r.lb, "exec_str"), r.res));
	BT_OK(ubx_block_start(r.lb));
	{
		struct ubx_triggee chain[] = { { r.lb, 1, 0 } };

		BT_OK(ubx_config_set(r.trig, "chain0", chain, 1));
	}
	bt_run(r.trig);
	return r;
}

/* Runs code through exec_str in the next trig step; returns its result. */
static int exec(struct rig *r, const char *code)
{
	int res = -1;

	bt_buffer_write(r->code, "char", code, strlen(code) + 1);
	BT_OK(ubx_cblock_step(r->trig));
	BT_CHECK(bt_buffer_read(r->res, "int", &res, 1) == 1);
	return res;
}

/* Steps the trig once; returns what out got (NAN when nothing). */
static double step_out(struct rig *r)
{
	double y;

	BT_OK(ubx_cblock_step(r->trig));
	return bt_buffer_read(r->out, "double", &y, 1) == 1 ? y : -1e300;
}

static void test_hooks_and_exec_str(ubx_node_t *nd)
{
	struct rig r = rig(nd, "lb", hooks);
	struct ubx_timespec ts;
	double y;

	BT_CHECK(step_out(&r) == 2.0); /* value 1 * gain 2, set from C */
	BT_CHECK(step_out(&r) == 2.0);
	BT_CHECK(bt_buffer_read(r.ts, "struct ubx_timespec", &ts, 1) == 1);
	BT_CHECK(bt_buffer_read(r.ts, "struct ubx_timespec", &ts, 1) == 1 && ts.sec == 2 && ts.nsec == -2);
	/* exec_str runs before the step: the step already writes the new value */
	BT_CHECK(exec(&r, "value = 21") == 0);
	BT_CHECK(bt_buffer_read(r.out, "double", &y, 1) == 1 && y == 42.0);
	BT_CHECK(step_out(&r) == 42.0);
	/* exec_str sees the hooks' globals and the module */
	BT_CHECK(exec(&r, "assert(calls == 'init,start,' and steps == 4)") == 0);
	BT_CHECK(exec(&r, "local ubx = require('ubx'); assert(ubx.block_name(blk) == 'lb')") == 0);
	BT_CHECK(r.lb->stat_num_steps == 6);
	/* a restart runs stop and start */
	BT_OK(ubx_block_stop(r.lb));
	BT_OK(ubx_block_start(r.lb));
	while (bt_buffer_read(r.out, "double", &y, 1) > 0)
		;
	BT_CHECK(exec(&r, "assert(calls == 'init,start,stop,start,')") == 0);
}

/* port_read of numbers, arrays and structs; config_set; the log and its level. */
static void test_values_and_log(ubx_node_t *nd)
{
	struct rig r = rig(nd, "lb_val", hooks);
	ubx_block_t *x = bt_buffer(nd, "lb_val_x", "double", 2, 4);
	ubx_block_t *tsin = bt_buffer(nd, "lb_val_tsin", "struct ubx_timespec", 1, 4);
	static const double two[] = { 3.5, -1.0 };
	struct ubx_timespec ts = { 7, 8 };
	const double *gain;
	int level = UBX_LOGLEVEL_ERR;

	BT_OK(ubx_block_stop(r.lb));
	bt_connect(r.lb, "x", x);
	bt_connect(r.lb, "tsin", tsin);
	BT_OK(ubx_block_start(r.lb));
	BT_CHECK(exec(&r, "local ubx = require('ubx'); assert(ubx.port_read(blk, 'x') == nil)") == 0);
	bt_buffer_write(x, "double", two, 2);
	bt_buffer_write(tsin, "struct ubx_timespec", &ts, 1);
	BT_CHECK(exec(&r, "local ubx = require('ubx')\n"
			  "local v = ubx.port_read(blk, 'x'); assert(v[1] == 3.5 and v[2] == -1 and #v == 2)\n"
			  "local t = ubx.port_read(blk, 'tsin'); assert(t.sec == 7 and t.nsec == 8)\n"
			  "assert(not pcall(ubx.port_read, blk, 'out'))\n"
			  "assert(ubx.config_set(blk, 'gain', 4))\n"
			  "ubx.info(blk, 'an info line')") == 0);
	BT_CHECK(ubx_config_get_double(r.lb, "gain", &gain) == 1 && *gain == 4.0);
	/* integers of every width keep their value; out of range is refused */
	{
		ubx_block_t *i8 = bt_buffer(nd, "lb_val_i8", "int8_t", 2, 4);
		ubx_block_t *u64 = bt_buffer(nd, "lb_val_u64", "uint64_t", 1, 4);
		int8_t v[2];
		uint64_t w;

		BT_OK(ubx_block_stop(r.lb));
		bt_connect(r.lb, "i8", i8);
		bt_connect(r.lb, "u64", u64);
		BT_OK(ubx_block_start(r.lb));
		BT_CHECK(exec(&r, "local ubx = require('ubx')\n"
				  "ubx.port_write(blk, 'i8', { -128, 127 }); ubx.port_write(blk, 'u64', 2^53)\n"
				  "assert(not pcall(ubx.port_write, blk, 'i8', 128))\n"
				  "assert(not pcall(ubx.port_write, blk, 'i8', { 1, 2, 3 }))\n"
				  "assert(not pcall(ubx.port_write, blk, 'u64', -1))") == 0);
		BT_CHECK(bt_buffer_read(i8, "int8_t", v, 2) == 2 && v[0] == -128 && v[1] == 127);
		BT_CHECK(bt_buffer_read(u64, "uint64_t", &w, 1) == 1 && w == 9007199254740992ull);
	}
	BT_CHECK(bt_log_contains(nd, "an info line"));
	/* the block's loglevel drops what is above it */
	BT_OK(ubx_config_set(r.lb, "loglevel", &level, 1));
	BT_CHECK(exec(&r, "local ubx = require('ubx'); ubx.info(blk, 'dropped'); ubx.err(blk, 'kept')") == 0);
	BT_CHECK(!bt_log_contains(nd, "dropped"));
	BT_CHECK(exec(&r, "local ubx = require('ubx'); ubx.err(blk, 'kept')") == 0);
	BT_CHECK(bt_log_contains(nd, "kept"));
}

static void test_step_error(ubx_node_t *nd)
{
	struct rig r = rig(nd, "lb_err", hooks);
	double y;

	BT_CHECK(step_out(&r) == 2.0);
	/* the step raises: logged, the block goes to its error state */
	BT_CHECK(exec(&r, "function step(b) error('boom') end") == 0);
	BT_CHECK(bt_log_contains(nd, "Lua step: exec_str:1: boom; error state: the Lua step is not called"));
	BT_CHECK(r.lb->state == UBX_STATE_ACTIVE);
	/* steps go on; the Lua step is not called (it would log again) */
	BT_OK(ubx_cblock_step(r.trig));
	BT_CHECK(!bt_log_contains(nd, "boom"));
	/* exec_str still runs there: a step that works again */
	BT_CHECK(exec(&r, "function step(b) ubx_ok = true; require('ubx').port_write(b, 'out', 7) end") == 0);
	BT_CHECK(bt_buffer_read(r.out, "double", &y, 1) == 0);
	/* a restart leaves the error state */
	BT_OK(ubx_block_stop(r.lb));
	BT_OK(ubx_block_start(r.lb));
	BT_CHECK(step_out(&r) == 7.0);

	/* a runtime fault, a stack overflow, a misused API: the same */
	BT_CHECK(exec(&r, "function step(b) local t = nil; return t.x end") == 0);
	BT_CHECK(bt_log_contains(nd, "attempt to index"));
	BT_OK(ubx_block_stop(r.lb));
	BT_OK(ubx_block_start(r.lb));
	BT_CHECK(exec(&r, "function step(b) local function f(n) return 1 + f(n + 1) end return f(1) end") == 0);
	BT_CHECK(bt_log_contains(nd, "stack overflow"));
	BT_OK(ubx_block_stop(r.lb));
	BT_OK(ubx_block_start(r.lb));
	BT_CHECK(exec(&r, "function step(b) require('ubx').port_write(b, 'out', 'x') end") == 0);
	BT_CHECK(bt_log_contains(nd, "port 'out': a number expected (type double)"));
	BT_OK(ubx_block_stop(r.lb));
	BT_OK(ubx_block_start(r.lb));
	BT_CHECK(exec(&r, "function step(b) require('ubx').port_write(nil, 'out', 1) end") == 0);
	BT_CHECK(bt_log_contains(nd, "the block the hook was called with expected"));
}

static void test_exec_str_errors(ubx_node_t *nd)
{
	struct rig r = rig(nd, "lb_exec", hooks);

	BT_CHECK(exec(&r, "this is not Lua") == 1);
	BT_CHECK(bt_log_contains(nd, "exec_str: exec_str:1:"));
	BT_CHECK(exec(&r, "error({})") == 1);
	BT_CHECK(bt_log_contains(nd, "(error object is a table value)"));
	/* os.exit would end the process: refused */
	BT_CHECK(exec(&r, "os.exit(3)") == 1);
	BT_CHECK(bt_log_contains(nd, "os.exit is not available in a luablock"));
	/* what the core refuses comes back as nil and its message */
	BT_CHECK(exec(&r, "local ok, err = require('ubx').port_add(blk, 'out', '', 'int', 1)\n"
			  "assert(ok == nil and err:find('cannot add while active'), err)") == 0);
	BT_CHECK(exec(&r, "local ok, err = require('ubx').config_rm(blk, 'lua_str')\n"
			  "assert(ok == nil and err:find('prototype'), err)") == 0);
	BT_CHECK(exec(&r, "assert(require('ubx').config_get(blk, 'lua_str'):find('function init'))") == 0);
	BT_CHECK(exec(&r, "assert(not pcall(require('ubx').config_get, blk, 'nope'))") == 0);
	/* an integer out of its type's range is refused */
	BT_CHECK(exec(&r, "local ubx = require('ubx')\n"
			  "assert(not pcall(ubx.port_write, blk, 'exec_str', 2^31))\n"
			  "assert(not pcall(ubx.port_write, blk, 'exec_str', 1.5))") == 0);
	BT_CHECK(r.lb->state == UBX_STATE_ACTIVE);
}

static void test_init_errors(ubx_node_t *nd)
{
	static const struct {
		const char *lua, *log;
		int ret;
	} cases[] = {
		{ "function init(b) return", "config lua_str: lua_str:1:", UBX_ECONFIG_VALUE },
		{ "error('at load')", "config lua_str: lua_str:1: at load", UBX_ECONFIG_VALUE },
		{ "function init(b) error('in init') end", "Lua init: lua_str:1: in init", UBX_EBLOCK_INIT },
		{ "function init(b) return false, 'no' end", "Lua init returned false: no", UBX_EBLOCK_INIT },
	};

	for (size_t i = 0; i < UBX_ARRAY_LEN(cases); i++) {
		char name[32];
		ubx_block_t *b;

		snprintf(name, sizeof(name), "lb_init%zu", i);
		b = bt_block(nd, "ubx/luablock", name);
		bt_set_str(b, "lua_str", cases[i].lua);
		BT_ERR(ubx_block_init(b), cases[i].ret);
		BT_CHECK(bt_log_contains(nd, cases[i].log));
		BT_CHECK(b->state == UBX_STATE_PREINIT && b->private_data == NULL);
	}
	{
		ubx_block_t *b = bt_block(nd, "ubx/luablock", "lb_start");

		bt_set_str(b, "lua_str", "function start(b) error('in start') end");
		BT_OK(ubx_block_init(b));
		BT_ERR(ubx_block_start(b), UBX_EBLOCK_START);
		BT_CHECK(bt_log_contains(nd, "Lua start: lua_str:1: in start"));
		BT_CHECK(b->state == UBX_STATE_INACTIVE);
		BT_OK(ubx_block_cleanup(b));
	}
}

/* lua_file runs first, then lua_str; no code at all is a block doing nothing. */
static void test_lua_file(ubx_node_t *nd)
{
	char path[] = "/tmp/test_luablock_XXXXXX";
	int fd = mkstemp(path);
	static const char code[] = "order = 'file'\nfunction init(b) assert(order == 'file,str') end\n";
	ubx_block_t *b = bt_block(nd, "ubx/luablock", "lb_file");
	ubx_block_t *none = bt_block(nd, "ubx/luablock", "lb_none");

	BT_CHECK(fd >= 0 && write(fd, code, sizeof(code) - 1) == (ssize_t)sizeof(code) - 1);
	close(fd);
	bt_set_str(b, "lua_file", path);
	bt_set_str(b, "lua_str", "order = order .. ',str'");
	bt_run(b);
	BT_OK(ubx_cblock_step(b));
	BT_OK(ubx_block_stop(b));
	BT_OK(ubx_block_cleanup(b));
	unlink(path);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE); /* the file is gone */
	BT_CHECK(bt_log_contains(nd, "config lua_file: cannot open"));
	bt_run(none);
	BT_OK(ubx_cblock_step(none));
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_hooks_and_exec_str(nd);
	test_values_and_log(nd);
	test_step_error(nd);
	test_exec_str_errors(nd);
	test_init_errors(nd);
	test_lua_file(nd);
	ubx_node_destroy(nd);
	return 0;
}
