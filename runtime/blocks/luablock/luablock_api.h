/* luablock_api.h: the `ubx` Lua module a ubx/luablock's Lua code requires: its block's ports, configs and log. */
#ifndef UBX_LUABLOCK_API_H
#define UBX_LUABLOCK_API_H

#include <lua.h>

#include <ubx/block.h>

/* Opens the standard libraries in L (os.exit raising an error instead of
 * ending the process) and makes require("ubx") give the module for block
 * b (b is the only block its functions accept: the light userdata the
 * hooks are called with). Returns 0, or -1 when L is out of memory. */
int luablock_api_open(lua_State *L, ubx_block_t *b);

/* Pushes the value of n elements of type at p: a string for char, a number
 * (boolean for bool) or a table of fields for a struct when n is 1, an
 * array of those otherwise. Raises a Lua error for a type it cannot show. */
void luablock_push_value(lua_State *L, const ubx_node_t *nd, const ubx_type_t *type, const void *p,
	size_t n);

/* Writes the Lua value at idx as at most max elements of type into p (a
 * string for char, NUL included; a number, boolean or field table, or an
 * array of them) and returns how many it wrote. Raises a Lua error naming
 * `what` when the value does not fit the type. */
size_t luablock_check_value(lua_State *L, int idx, const ubx_node_t *nd, const ubx_type_t *type, void *p,
	size_t max, const char *what);

#endif
