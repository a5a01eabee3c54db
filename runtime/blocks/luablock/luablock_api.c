/* luablock_api.c: the `ubx` Lua module of ubx/luablock: ports and configs of its own block added, removed, read and written from Lua, and its log.
 *
 * Every function takes the block as its first argument (the light userdata
 * the hooks get) and refuses any other pointer, so Lua code cannot hand the
 * core a stray one. Misuse (a wrong argument, a value that does not fit the
 * type) raises a Lua error, which the hook that ran the code logs; what the
 * core refuses (a port that exists already, removing while active) returns
 * nil and the core's message. */
#include "luablock_api.h"

#include <lauxlib.h>
#include <lualib.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

/* The registry key of the block the module belongs to. */
static const char block_key = 'b';

enum num_kind { NUM_SIGNED,
	NUM_UNSIGNED,
	NUM_FLOAT,
	NUM_BOOL };

/* How a basic type's element is a Lua number, from its registered name
 * (stdtypes' C names: "unsigned int", "uint16_t", "size_t", "double"). */
static enum num_kind num_kind(const ubx_type_t *t)
{
	if (strcmp(t->name, "bool") == 0)
		return NUM_BOOL;
	if (strcmp(t->name, "float") == 0 || strcmp(t->name, "double") == 0)
		return NUM_FLOAT;
	if (strncmp(t->name, "unsigned", 8) == 0 || strncmp(t->name, "uint", 4) == 0 ||
		strcmp(t->name, "size_t") == 0)
		return NUM_UNSIGNED;
	return NUM_SIGNED;
}

static ubx_block_t *check_block(lua_State *L)
{
	ubx_block_t *b;

	lua_pushlightuserdata(L, (void *)&block_key);
	lua_rawget(L, LUA_REGISTRYINDEX);
	b = lua_touserdata(L, -1);
	lua_pop(L, 1);
	if (lua_type(L, 1) != LUA_TLIGHTUSERDATA || lua_touserdata(L, 1) != b)
		luaL_argerror(L, 1, "the block the hook was called with expected");
	return b;
}

/* nil and the core's message for a failed call; true otherwise. */
static int core_result(lua_State *L, const ubx_block_t *b, int ret)
{
	if (ret == UBX_OK) {
		lua_pushboolean(L, 1);
		return 1;
	}
	lua_pushnil(L);
	lua_pushstring(L, *ubx_node_last_error(b->node) ? ubx_node_last_error(b->node) : ubx_strerror(ret));
	return 2;
}

static void push_number(lua_State *L, const ubx_type_t *t, const void *p)
{
	union {
		int8_t i8;
		int16_t i16;
		int32_t i32;
		int64_t i64;
		uint8_t u8;
		uint16_t u16;
		uint32_t u32;
		uint64_t u64;
		float f;
		double d;
		bool b;
	} u;
	lua_Number x = 0;
	enum num_kind k = num_kind(t);

	if (t->size > sizeof(u))
		luaL_error(L, "type %s: %zu bytes, not a number", t->name, t->size);
	memcpy(&u, p, t->size);
	if (k == NUM_BOOL) {
		lua_pushboolean(L, u.b);
		return;
	}
	if (k == NUM_FLOAT)
		x = t->size == sizeof(float) ? u.f : u.d;
	else if (k == NUM_SIGNED)
		x = t->size == 1 ? u.i8 : t->size == 2 ? u.i16
			: t->size == 4                 ? u.i32
						       : (lua_Number)u.i64;
	else
		x = t->size == 1 ? u.u8 : t->size == 2 ? u.u16
			: t->size == 4                 ? u.u32
						       : (lua_Number)u.u64;
	lua_pushnumber(L, x);
}

static void push_elem(lua_State *L, const ubx_node_t *nd, const ubx_type_t *t, const unsigned char *p)
{
	if (t->type_class != UBX_TYPE_STRUCT) {
		push_number(L, t, p);
		return;
	}
	lua_createtable(L, 0, (int)t->num_fields);
	for (size_t i = 0; i < t->num_fields; i++) {
		const ubx_field_t *f = &t->fields[i];
		const ubx_type_t *ft = ubx_type_get(nd, f->type_name);

		if (!ft)
			luaL_error(L, "type %s: field %s of unknown type %s", t->name, f->name, f->type_name);
		luablock_push_value(L, nd, ft, p + f->offset, f->len);
		lua_setfield(L, -2, f->name);
	}
}

void luablock_push_value(lua_State *L, const ubx_node_t *nd, const ubx_type_t *type, const void *p,
	size_t n)
{
	const unsigned char *c = p;

	luaL_checkstack(L, 4, "value too deep");
	if (strcmp(type->name, "char") == 0) {
		lua_pushlstring(L, p, strnlen(p, n));
		return;
	}
	if (n == 1) {
		push_elem(L, nd, type, c);
		return;
	}
	lua_createtable(L, (int)n, 0);
	for (size_t i = 0; i < n; i++) {
		push_elem(L, nd, type, c + i * type->size);
		lua_rawseti(L, -2, (int)i + 1);
	}
}

/* Raises "WHAT: DETAIL" (what the caller named: "port 'out'"). */
static int value_error(lua_State *L, const char *what, const char *detail, const ubx_type_t *t)
{
	return luaL_error(L, "%s: %s (type %s)", what, detail, t->name);
}

static void check_number(lua_State *L, int idx, const ubx_type_t *t, void *p, const char *what)
{
	enum num_kind k = num_kind(t);
	lua_Number x;

	if (k == NUM_BOOL) {
		bool v;

		if (!lua_isboolean(L, idx))
			value_error(L, what, "a boolean expected", t);
		v = lua_toboolean(L, idx);
		memcpy(p, &v, sizeof(v));
		return;
	}
	if (lua_type(L, idx) != LUA_TNUMBER)
		value_error(L, what, "a number expected", t);
	x = lua_tonumber(L, idx);
	if (k == NUM_FLOAT) {
		float f = (float)x;

		if (t->size == sizeof(float))
			memcpy(p, &f, sizeof(f));
		else
			memcpy(p, &x, sizeof(x));
		return;
	}
	{
		/* the type's range as doubles: [lo, hi) */
		int width = 8 * (int)t->size;
		double lo = k == NUM_SIGNED ? -ldexp(1.0, width - 1) : 0.0;
		double hi = k == NUM_SIGNED ? ldexp(1.0, width - 1) : ldexp(1.0, width);
		uint64_t bits;
		uint8_t b8;
		uint16_t b16;
		uint32_t b32;

		if (x != floor(x) || x < lo || x >= hi)
			value_error(L, what, lua_pushfstring(L, "%f is not an integer in its range", x), t);
		/* two's complement bits of the value, narrowed to the size
		 * (modulo, which keeps the bits of a value in range) */
		bits = k == NUM_SIGNED ? (uint64_t)(int64_t)x : (uint64_t)x;
		b8 = (uint8_t)bits;
		b16 = (uint16_t)bits;
		b32 = (uint32_t)bits;

		memcpy(p, t->size == 1 ? (void *)&b8 : t->size == 2 ? (void *)&b16
				: t->size == 4                      ? (void *)&b32
								    : (void *)&bits,
			t->size);
	}
}

static void check_elem(lua_State *L, int idx, const ubx_node_t *nd, const ubx_type_t *t, unsigned char *p,
	const char *what)
{
	if (t->type_class != UBX_TYPE_STRUCT) {
		check_number(L, idx, t, p, what);
		return;
	}
	if (!lua_istable(L, idx))
		value_error(L, what, "a table of fields expected", t);
	memset(p, 0, t->size);
	for (size_t i = 0; i < t->num_fields; i++) {
		const ubx_field_t *f = &t->fields[i];
		const ubx_type_t *ft = ubx_type_get(nd, f->type_name);

		int fidx;

		lua_getfield(L, idx, f->name);
		fidx = lua_gettop(L);
		if (!lua_isnil(L, fidx)) { /* a field not given stays 0 */
			const char *fwhat = lua_pushfstring(L, "%s.%s", what, f->name);

			if (!ft)
				value_error(L, fwhat, "a field of an unknown type", t);
			luablock_check_value(L, fidx, nd, ft, p + f->offset, f->len, fwhat);
		}
		lua_settop(L, fidx - 1);
	}
}

/* Whether the value at idx is an array of elements: a table with [1] (a
 * struct's own table has names). */
static int is_array(lua_State *L, int idx)
{
	int yes;

	if (!lua_istable(L, idx))
		return 0;
	lua_rawgeti(L, idx, 1);
	yes = !lua_isnil(L, -1);
	lua_pop(L, 1);
	return yes;
}

size_t luablock_check_value(lua_State *L, int idx, const ubx_node_t *nd, const ubx_type_t *type, void *p,
	size_t max, const char *what)
{
	unsigned char *c = p;
	size_t n;

	luaL_checkstack(L, 4, "value too deep");
	if (strcmp(type->name, "char") == 0) {
		const char *s;
		size_t len;

		if (lua_type(L, idx) != LUA_TSTRING)
			value_error(L, what, "a string expected", type);
		s = lua_tolstring(L, idx, &len);
		if (len + 1 > max)
			value_error(L, what, lua_pushfstring(L, "%d characters, at most %d fit", (int)len, (int)max - 1),
				type);
		memcpy(p, s, len + 1);
		return len + 1;
	}
	if (!is_array(L, idx)) {
		if (max < 1)
			value_error(L, what, "no room", type);
		check_elem(L, idx, nd, type, c, what);
		return 1;
	}
	n = lua_objlen(L, idx);
	if (n > max)
		value_error(L, what, lua_pushfstring(L, "%d values, at most %d fit", (int)n, (int)max), type);
	for (size_t i = 0; i < n; i++) {
		lua_rawgeti(L, idx, (int)i + 1);
		check_elem(L, lua_gettop(L), nd, type, c + i * type->size, what);
		lua_pop(L, 1);
	}
	return n;
}

/* An optional type name argument: NULL for nil. */
static const char *opt_type(lua_State *L, int idx)
{
	return lua_isnoneornil(L, idx) ? NULL : luaL_checkstring(L, idx);
}

/* ubx.port_add(b, name, doc, in_type, in_len, out_type, out_len): as
 * microblx's (which passes a trailing state, ignored here); a nil type
 * leaves that direction out (its length is then not looked at), a length
 * defaults to 1. */
static int api_port_add(lua_State *L)
{
	ubx_block_t *b = check_block(L);
	const char *name = luaL_checkstring(L, 2), *doc = luaL_optstring(L, 3, "");
	const char *in_type = opt_type(L, 4), *out_type = opt_type(L, 6);
	lua_Number in_len = in_type ? luaL_optnumber(L, 5, 1) : 1;
	lua_Number out_len = out_type ? luaL_optnumber(L, 7, 1) : 1;

	luaL_argcheck(L, in_len >= 1 && in_len <= UINT32_MAX, 5, "a length >= 1 expected");
	luaL_argcheck(L, out_len >= 1 && out_len <= UINT32_MAX, 7, "a length >= 1 expected");
	luaL_argcheck(L, in_type || out_type, 4, "an input or an output type expected");
	return core_result(L, b, ubx_port_add(b, name, doc, in_type, (size_t)in_len, out_type, (size_t)out_len));
}

static int api_port_rm(lua_State *L)
{
	ubx_block_t *b = check_block(L);

	return core_result(L, b, ubx_port_rm(b, luaL_checkstring(L, 2)));
}

/* ubx.config_add(b, name, doc, type, len): a config of at most len values
 * (0 or nil: unbounded), as microblx's. */
static int api_config_add(lua_State *L)
{
	ubx_block_t *b = check_block(L);
	const char *name = luaL_checkstring(L, 2), *doc = luaL_optstring(L, 3, "");
	const char *type = luaL_checkstring(L, 4);
	lua_Number len = luaL_optnumber(L, 5, 0);

	luaL_argcheck(L, len >= 0 && len <= UINT32_MAX, 5, "a length >= 0 expected");
	return core_result(L, b, ubx_config_add(b, name, doc, type, 0, (uint32_t)len, 0));
}

static int api_config_rm(lua_State *L)
{
	ubx_block_t *b = check_block(L);

	return core_result(L, b, ubx_config_rm(b, luaL_checkstring(L, 2)));
}

static ubx_config_t *check_config(lua_State *L, const ubx_block_t *b)
{
	const char *name = luaL_checkstring(L, 2);
	ubx_config_t *c = ubx_config_get(b, name);

	if (!c)
		luaL_error(L, "block %s has no config '%s'", b->name, name);
	return c;
}

/* ubx.config_get(b, name): the value (luablock_push_value), nil when unset. */
static int api_config_get(lua_State *L)
{
	ubx_block_t *b = check_block(L);
	const ubx_config_t *c = check_config(L, b);

	if (c->value.len == 0)
		lua_pushnil(L);
	else
		luablock_push_value(L, b->node, c->type, c->value.ptr, c->value.len);
	return 1;
}

/* ubx.config_set(b, name, value): true, or nil and the core's refusal. */
static int api_config_set(lua_State *L)
{
	ubx_block_t *b = check_block(L);
	const ubx_config_t *c = check_config(L, b);
	size_t max = c->max ? c->max : 4096;
	void *buf;
	size_t n;

	if (strcmp(c->type->name, "char") == 0 && lua_type(L, 3) == LUA_TSTRING)
		max = lua_objlen(L, 3) + 1;
	else if (lua_istable(L, 3) && lua_objlen(L, 3) > max)
		max = lua_objlen(L, 3); /* the core gives the bound's message */
	buf = lua_newuserdata(L, max * c->type->size);
	n = luablock_check_value(L, 3, b->node, c->type, buf,
		max, lua_pushfstring(L, "config '%s'", c->name));
	return core_result(L, b, ubx_config_set(b, c->name, buf, n));
}

static ubx_port_t *check_port(lua_State *L, const ubx_block_t *b, int dir_in)
{
	const char *name = luaL_checkstring(L, 2);
	ubx_port_t *p = ubx_port_get(b, name);

	if (!p)
		luaL_error(L, "block %s has no port '%s'", b->name, name);
	if (dir_in ? !p->in_type : !p->out_type)
		luaL_error(L, "port '%s' is not an %s", name, dir_in ? "input" : "output");
	return p;
}

/* ubx.port_read(b, name): the value read (luablock_push_value), nil when no
 * new data; raises the core's error of a failed read. */
static int api_port_read(lua_State *L)
{
	ubx_block_t *b = check_block(L);
	ubx_port_t *p = check_port(L, b, 1);
	void *buf = lua_newuserdata(L, p->in_len * p->in_type->size);
	long n = ubx_port_read(p, buf, p->in_len);

	if (n < 0)
		return luaL_error(L, "port '%s': %s", p->name, ubx_strerror((int)n));
	if (n == 0)
		lua_pushnil(L);
	else
		luablock_push_value(L, b->node, p->in_type, buf, (size_t)n);
	return 1;
}

/* ubx.port_write(b, name, value). */
static int api_port_write(lua_State *L)
{
	ubx_block_t *b = check_block(L);
	ubx_port_t *p = check_port(L, b, 0);
	void *buf = lua_newuserdata(L, p->out_len * p->out_type->size);
	size_t n = luablock_check_value(L, 3, b->node, p->out_type, buf, p->out_len,
		lua_pushfstring(L, "port '%s'", p->name));

	ubx_port_write(p, buf, n);
	return 0;
}

static int api_block_name(lua_State *L)
{
	lua_pushstring(L, check_block(L)->name);
	return 1;
}

/* ubx.err / warn / notice / info / debug (b, message): the block's log. */
static int api_log(lua_State *L)
{
	ubx_block_t *b = check_block(L);

	ubx_block_log(b, (int)lua_tointeger(L, lua_upvalueindex(1)), "%s", luaL_checkstring(L, 2));
	return 0;
}

static const luaL_Reg api_functions[] = {
	{ "port_add", api_port_add },
	{ "port_rm", api_port_rm },
	{ "config_add", api_config_add },
	{ "config_rm", api_config_rm },
	{ "config_get", api_config_get },
	{ "config_set", api_config_set },
	{ "port_read", api_port_read },
	{ "port_write", api_port_write },
	{ "block_name", api_block_name },
	{ NULL, NULL },
};

static const struct {
	const char *name;
	int level;
} api_levels[] = {
	{ "err", UBX_LOGLEVEL_ERR },
	{ "warn", UBX_LOGLEVEL_WARN },
	{ "notice", UBX_LOGLEVEL_NOTICE },
	{ "info", UBX_LOGLEVEL_INFO },
	{ "debug", UBX_LOGLEVEL_DEBUG },
};

/* package.preload.ubx: builds the module table. */
static int api_module(lua_State *L)
{
	lua_newtable(L);
	luaL_register(L, NULL, api_functions);
	for (size_t i = 0; i < UBX_ARRAY_LEN(api_levels); i++) {
		lua_pushinteger(L, api_levels[i].level);
		lua_pushcclosure(L, api_log, 1);
		lua_setfield(L, -2, api_levels[i].name);
	}
	return 1;
}

/* os.exit would end the whole process, the node and every other block
 * with it: in a luablock it is an error. */
static int api_no_exit(lua_State *L)
{
	return luaL_error(L, "os.exit is not available in a luablock (it would end the whole process)");
}

static int api_open(lua_State *L)
{
	ubx_block_t *b = lua_touserdata(L, 1);

	luaL_openlibs(L);
	lua_getglobal(L, "os");
	lua_pushcfunction(L, api_no_exit);
	lua_setfield(L, -2, "exit");
	lua_pop(L, 1);

	lua_pushlightuserdata(L, (void *)&block_key);
	lua_pushlightuserdata(L, b);
	lua_rawset(L, LUA_REGISTRYINDEX);
	lua_getglobal(L, "package");
	lua_getfield(L, -1, "preload");
	lua_pushcfunction(L, api_module);
	lua_setfield(L, -2, "ubx");
	return 0;
}

int luablock_api_open(lua_State *L, ubx_block_t *b)
{
	/* in a protected call: opening the libraries may run out of memory */
	lua_pushcfunction(L, api_open);
	lua_pushlightuserdata(L, b);
	return lua_pcall(L, 1, 0, 0) == 0 ? 0 : -1;
}
