/* ubx-launch.c: the launcher's C host: embeds LuaJIT, runs ubx/launcher.lua
 * and gives it what Lua cannot do safely itself (signals, sleeping, draining
 * the log ring).
 *
 * Everything about models, options and instantiation lives in Lua
 * (runtime/lua/ubx/); this file only finds that code and the FFI-clean
 * header, installs the signal handlers and offers a small `host` table:
 *   host.wait(seconds, node, drain) -> "signal" | "timeout"
 *   host.drain(node[, maxlevel])    -> number of log messages drained
 *                                      (those above maxlevel are dropped)
 *   host.signalled()                -> "SIGTERM" (the signal) once SIGINT,
 *                                      SIGTERM, SIGHUP or SIGPIPE arrived, else false
 *   host.loading(file[, node])       -> enters (leaves, file nil) the loading
 *                                      phase, where a signal exits at once
 *                                      (launch_signal.h)
 *   host.heap_limit(megabytes)      -> limits the Lua heap
 *   host.remove_stale()             -> {{name, pid}...}: log rings of nodes
 *                                      no longer running, removed
 * `node` is the node's address as a number (tonumber(ffi.cast("uintptr_t",
 * nd))) or nil; seconds < 0 waits for a signal only.
 * It finds its Lua code relative to its own location (PREFIX/bin ->
 * PREFIX/share/ubx/lua) and loads the precompiled copy of a module
 * (PREFIX/lib/ubx/lua-bc) when that is not older than the source (faster
 * to load). */
#include <errno.h>
#include <lauxlib.h>
#include <lua.h>
#include <lualib.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "ubx/ubx.h"

#include "launch_signal.h"

static const char *const launch_level_names[] = { "EMERG", "ALERT", "CRIT", "ERR",
	"WARN", "NOTICE", "INFO", "DEBUG" };

/* Writes s to f with its control bytes (0x00-0x1f, 0x7f) as \DDD. */
static void launch_print_escaped(FILE *f, const char *s)
{
	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;

		if (c < 0x20 || c == 0x7f)
			fprintf(f, "\\%03u", c);
		else
			fputc(c, f);
	}
}

/* Log sink: one line per message on stderr, unless the message's level is
 * above *ctx (an int, the highest level printed). Never fails. */
static void launch_log_sink(void *ctx, int level, const char *src, const char *msg,
	const struct ubx_timespec *ts)
{
	const char *lname = (level >= 0 && level <= UBX_LOGLEVEL_DEBUG) ? launch_level_names[level] : "?";

	if (level > *(const int *)ctx)
		return;
	fprintf(stderr, "[%lld.%06lld] %s ", (long long)ts->sec, (long long)(ts->nsec / 1000), lname);
	/* a block's message may quote a file's bytes: control bytes as \DDD */
	launch_print_escaped(stderr, src ? src : "");
	fputs(": ", stderr);
	launch_print_escaped(stderr, msg);
	fputc('\n', stderr);
}

/* The node argument of the host functions: NULL when nil or 0. */
static ubx_node_t *launch_node_arg(lua_State *L, int idx)
{
	if (lua_isnoneornil(L, idx))
		return NULL;
	return (ubx_node_t *)(uintptr_t)luaL_checknumber(L, idx);
}

static int launch_all_levels = UBX_LOGLEVEL_DEBUG;

/* host.drain(node[, maxlevel]): drains the node's log ring to stderr,
 * printing the messages up to maxlevel (default: all). */
static int launch_host_drain(lua_State *L)
{
	ubx_node_t *nd = launch_node_arg(L, 1);
	int maxlevel = (int)luaL_optinteger(L, 2, UBX_LOGLEVEL_DEBUG);
	size_t n = nd ? ubx_log_drain(nd, launch_log_sink, &maxlevel) : 0;

	lua_pushnumber(L, (lua_Number)n);
	return 1;
}

/* host.signalled(): the name of the signal that asked to stop ("SIGTERM",
 * launch_signal.h), or false. */
static int launch_host_signalled(lua_State *L)
{
	int sig = launch_signal_pending();

	if (sig)
		lua_pushstring(L, launch_signal_name(sig));
	else
		lua_pushboolean(L, 0);
	return 1;
}

/* host.loading(file[, node]): enters the loading phase (a signal ends the
 * process naming file, removing the node's log ring), or leaves it (nil). */
static int launch_host_loading(lua_State *L)
{
	ubx_node_t *nd = launch_node_arg(L, 2);

	launch_signal_loading(luaL_optstring(L, 1, NULL), nd ? ubx_node_log_shm(nd) : NULL);
	return 0;
}

/* The Lua heap's size and limit in bytes (launch_alloc; 0: no limit).
 * Once an allocation has failed at the limit, LAUNCH_HEAP_RESERVE more
 * are allowed until the heap is below the limit again: the error that
 * reports it (a message, its place, the unwinding) needs memory too. */
#define LAUNCH_HEAP_RESERVE ((size_t)32 * 1024 * 1024)
static size_t launch_heap_used, launch_heap_limit = (size_t)1024 * 1024 * 1024;
static int launch_heap_over;

/* host.heap_limit(megabytes): the most the Lua heap may grow to; beyond
 * it an allocation fails and Lua raises "not enough memory". */
static int launch_host_heap_limit(lua_State *L)
{
	launch_heap_limit = (size_t)luaL_checknumber(L, 1) * 1024 * 1024;
	return 0;
}

/* Adds one {name, pid} of a log ring removed to the table on top. */
static void launch_stale_add(void *ctx, const char *shm_name, int pid)
{
	lua_State *L = ctx;

	lua_createtable(L, 0, 2);
	lua_pushstring(L, shm_name);
	lua_setfield(L, -2, "name");
	lua_pushinteger(L, pid);
	lua_setfield(L, -2, "pid");
	lua_rawseti(L, -2, (int)lua_objlen(L, -2) + 1);
}

/* host.remove_stale(): removes the log rings of nodes no longer running
 * (ubx_log_remove_stale) and returns them as a list of {name, pid}. */
static int launch_host_remove_stale(lua_State *L)
{
	lua_newtable(L);
	ubx_log_remove_stale(launch_stale_add, L);
	return 1;
}

/* host.wait(seconds, node, drain): sleeps in short slices until a signal
 * arrives or `seconds` have passed (never, when negative), draining the log
 * ring between slices when `drain` is true. A timeout of 0 returns at once. */
static int launch_host_wait(lua_State *L)
{
	double seconds = luaL_checknumber(L, 1);
	ubx_node_t *nd = launch_node_arg(L, 2);
	int drain = lua_toboolean(L, 3);
	struct timespec now, end;

	clock_gettime(CLOCK_MONOTONIC, &now);
	end = now;
	if (seconds > 0) {
		end.tv_sec += (time_t)seconds;
		end.tv_nsec += (long)((seconds - (double)(time_t)seconds) * 1e9);
		if (end.tv_nsec >= 1000000000L) {
			end.tv_sec++;
			end.tv_nsec -= 1000000000L;
		}
	}
	for (;;) {
		struct timespec slice = { 0, 20 * 1000 * 1000 };

		if (drain && nd)
			ubx_log_drain(nd, launch_log_sink, &launch_all_levels);
		if (launch_signal_pending()) {
			lua_pushstring(L, "signal");
			return 1;
		}
		clock_gettime(CLOCK_MONOTONIC, &now);
		if (seconds >= 0 && (now.tv_sec > end.tv_sec || (now.tv_sec == end.tv_sec && now.tv_nsec >= end.tv_nsec))) {
			lua_pushstring(L, "timeout");
			return 1;
		}
		/* EINTR (a signal) just ends this slice early. */
		nanosleep(&slice, NULL);
	}
}

static const luaL_Reg launch_host_funcs[] = {
	{ "wait", launch_host_wait },
	{ "drain", launch_host_drain },
	{ "signalled", launch_host_signalled },
	{ "loading", launch_host_loading },
	{ "heap_limit", launch_host_heap_limit },
	{ "remove_stale", launch_host_remove_stale },
	{ NULL, NULL },
};

/* The install prefix this program runs from: the parent of the directory
 * of /proc/self/exe (PREFIX/bin/ubx-launch), found at run time so that an
 * installed tree works wherever it was copied to; the build tree has the
 * same layout (build/bin, build/lib/ubx, build/share/ubx/lua). Writes it to
 * buf; -1 when it cannot be told. */
static int launch_prefix(char *buf, size_t size)
{
	ssize_t n = readlink("/proc/self/exe", buf, size - 1);
	char *slash;

	if (n <= 0 || (size_t)n >= size - 1)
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

/* `$env` when set and non-empty, else PREFIX/rel, in buf. */
static const char *launch_path(char *buf, size_t size, const char *env, const char *prefix, const char *rel)
{
	const char *v = getenv(env);

	if (v && v[0])
		snprintf(buf, size, "%s", v);
	else
		snprintf(buf, size, "%s/%s", prefix, rel);
	return buf;
}

/* Whether file a was modified at or after file b (nanoseconds). */
static int launch_not_older(const struct stat *a, const struct stat *b)
{
	if (a->st_mtim.tv_sec != b->st_mtim.tv_sec)
		return a->st_mtim.tv_sec > b->st_mtim.tv_sec;
	return a->st_mtim.tv_nsec >= b->st_mtim.tv_nsec;
}

/* A package searcher (package.loaders, before the Lua path): the build's
 * precompiled copy (upvalue 2: its directory) of module `name`'s source
 * under upvalue 1, when it is not older than the source. Returns the loaded
 * chunk, or nothing (never an error, and no text for "module not found"),
 * so that the Lua path searcher loads the source: no copy, a stale copy, or
 * one this LuaJIT cannot load. */
static int launch_bytecode_searcher(lua_State *L)
{
	const char *name = luaL_checkstring(L, 1);
	const char *src_dir = lua_tostring(L, lua_upvalueindex(1));
	const char *bc_dir = lua_tostring(L, lua_upvalueindex(2));
	char rel[1024], src[4096], bc[4096];
	struct stat ss, bs;
	size_t n = strlen(name);

	if (n >= sizeof(rel))
		return 0;
	for (size_t i = 0; i <= n; i++)
		rel[i] = name[i] == '.' ? '/' : name[i];
	if ((size_t)snprintf(src, sizeof(src), "%s/%s.lua", src_dir, rel) >= sizeof(src) ||
		(size_t)snprintf(bc, sizeof(bc), "%s/%s.lua", bc_dir, rel) >= sizeof(bc))
		return 0;
	if (stat(src, &ss) != 0 || stat(bc, &bs) != 0 || !launch_not_older(&bs, &ss))
		return 0;
	if (luaL_loadfile(L, bc) != 0) {
		lua_pop(L, 1);
		return 0;
	}
	return 1;
}

/* Puts launch_bytecode_searcher second in package.loaders (after the
 * preload one) when the precompiled copy bc_dir (PREFIX/lib/ubx/lua-bc)
 * exists; otherwise leaves the searchers as they are. */
static void launch_bytecode_install(lua_State *L, const char *lua_dir, const char *bc_dir)
{
	struct stat st;
	size_t n;

	if (stat(bc_dir, &st) != 0)
		return;
	lua_getglobal(L, "package");
	lua_getfield(L, -1, "loaders");
	n = lua_objlen(L, -1);
	for (size_t i = n; i >= 2; i--) {
		lua_rawgeti(L, -1, (int)i);
		lua_rawseti(L, -2, (int)i + 1);
	}
	lua_pushstring(L, lua_dir);
	lua_pushstring(L, bc_dir);
	lua_pushcclosure(L, launch_bytecode_searcher, 2);
	lua_rawseti(L, -2, 2);
	lua_pop(L, 2);
}

/* Puts the host table, with paths and functions, in the global `ubx_launch_host`. */
static void launch_host_push(lua_State *L, const char *lua_dir, const char *cdef)
{
	lua_newtable(L);
	lua_pushstring(L, lua_dir);
	lua_setfield(L, -2, "lua_dir");
	lua_pushstring(L, cdef);
	lua_setfield(L, -2, "cdef");
	lua_pushstring(L, UBX_LAUNCH_VERSION);
	lua_setfield(L, -2, "version");
	luaL_register(L, NULL, launch_host_funcs);
	lua_setglobal(L, "ubx_launch_host");
}

/* Error handler of the protected call: appends a traceback to the message. */
static int launch_traceback(lua_State *L)
{
	const char *msg = lua_tostring(L, 1);

	luaL_traceback(L, L, msg ? msg : "(error object is not a string)", 1);
	return 1;
}

/* Runs require("ubx.launcher").main(arg) and returns its exit code; any
 * uncaught Lua error is printed and gives 1. */
static int launch_run(lua_State *L, int argc, char **argv)
{
	int status;

	lua_pushcfunction(L, launch_traceback);
	lua_getglobal(L, "require");
	lua_pushstring(L, "ubx.launcher");
	if (lua_pcall(L, 1, 1, 1) != 0) {
		fprintf(stderr, "ubx-launch: %s\n", lua_tostring(L, -1));
		return 1;
	}
	lua_getfield(L, -1, "main");
	lua_newtable(L);
	for (int i = 1; i < argc; i++) {
		lua_pushstring(L, argv[i]);
		lua_rawseti(L, -2, i);
	}
	if (lua_pcall(L, 1, 1, 1) != 0) {
		fprintf(stderr, "ubx-launch: internal error: %s\n", lua_tostring(L, -1));
		return 1;
	}
	status = lua_isnumber(L, -1) ? (int)lua_tointeger(L, -1) : 1;
	return status;
}

/* Whether this is a sanitizer build (gcc says so one way, clang another). */
#if defined(__SANITIZE_ADDRESS__)
#define LAUNCH_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LAUNCH_SANITIZED 1
#endif
#endif

/* An error outside any pcall (none is expected: launch_run calls into Lua
 * protected) ends the process with its message rather than silently. */
static int launch_panic(lua_State *L)
{
	fprintf(stderr, "ubx-launch: internal error: %s\n", lua_tostring(L, -1) ? lua_tostring(L, -1) : "?");
	return 0;
}

/* The Lua state's allocator: the process's malloc, not LuaJIT's own
 * (which keeps every page it once took for its own objects). A launch
 * flattens first (mostly garbage) and instantiates after: on one heap the
 * core's blocks and buffers reuse what the collector freed, so the peak RSS
 * is not the Lua heap's peak plus the core's. LuaJIT allows a custom
 * allocator in its GC64 mode (the 64-bit default); a build without it
 * refuses one, and the launcher falls back to LuaJIT's allocator there.
 * Failure: NULL (LuaJIT raises "not enough memory"). */
static void *launch_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
	void *p;

	(void)ud;
	if (!ptr)
		osize = 0;
	if (nsize == 0) {
		free(ptr);
		launch_heap_used -= osize;
		return NULL;
	}
	/* The limit (host.heap_limit, docs/launcher.md "Limits"): a usc file
	 * that allocates without end fails with "not enough memory" at its
	 * line instead of taking the machine's memory. Shrinking never fails. */
	if (nsize > osize && launch_heap_limit &&
		launch_heap_used - osize + nsize > launch_heap_limit + (launch_heap_over ? LAUNCH_HEAP_RESERVE : 0)) {
		launch_heap_over = 1;
		return NULL;
	}
	p = realloc(ptr, nsize);
	if (p) {
		launch_heap_used = launch_heap_used - osize + nsize;
		if (launch_heap_used < launch_heap_limit)
			launch_heap_over = 0;
	}
	return p;
}

int main(int argc, char **argv)
{
	char prefix[4096], lua_dir[4160], cdef[4160], bc_dir[4160], path[16384];
	lua_State *L;
	int status;

	if (launch_prefix(prefix, sizeof(prefix)) < 0) {
		fprintf(stderr, "ubx-launch: cannot tell where it is installed (/proc/self/exe)\n");
		return 1;
	}
	/* The Lua code and the FFI-clean header: $UBX_LUA_DIR and $UBX_CDEF,
	 * else beside this program. The precompiled Lua is used only for the
	 * prefix's own Lua code. */
	launch_path(lua_dir, sizeof(lua_dir), "UBX_LUA_DIR", prefix, "share/ubx/lua");
	launch_path(cdef, sizeof(cdef), "UBX_CDEF", prefix, "lib/ubx/ubx_cdef.h");
	snprintf(bc_dir, sizeof(bc_dir), "%s/lib/ubx/lua-bc", prefix);
	snprintf(path, sizeof(path), "%s/ubx/launcher.lua", lua_dir);
	if (access(path, R_OK) != 0) {
		fprintf(stderr, "ubx-launch: Lua code not found: %s (set UBX_LUA_DIR to the folder with ubx/launcher.lua)\n",
			path);
		return 1;
	}
	if (access(cdef, R_OK) != 0) {
		fprintf(stderr, "ubx-launch: ubx_cdef.h not found: %s (set UBX_CDEF to the file)\n", cdef);
		return 1;
	}
	if (launch_signals_install() < 0) {
		perror("ubx-launch: sigaction");
		return 1;
	}
	L = lua_newstate(launch_alloc, NULL);
	if (!L)
		L = luaL_newstate();
	if (L)
		lua_atpanic(L, launch_panic);
	if (!L) {
		fprintf(stderr, "ubx-launch: cannot create the Lua state (out of memory)\n");
		return 1;
	}
	luaL_openlibs(L);
	/* Our directory first, so that `require "blockdiagram"` is ours. */
	lua_getglobal(L, "package");
	lua_getfield(L, -1, "path");
	snprintf(path, sizeof(path), "%s/?.lua;%s/?/init.lua;%s", lua_dir, lua_dir, lua_tostring(L, -1));
	lua_pop(L, 1);
	lua_pushstring(L, path);
	lua_setfield(L, -2, "path");
	lua_pop(L, 1);
	snprintf(path, sizeof(path), "%s/share/ubx/lua", prefix);
	if (strcmp(lua_dir, path) == 0)
		launch_bytecode_install(L, lua_dir, bc_dir);
	launch_host_push(L, lua_dir, cdef);
	status = launch_run(L, argc, argv);
	/* No lua_close: the process ends here, the Lua side has destroyed the
	 * node (its blocks, threads and queues), and freeing every Lua object
	 * one by one only costs time (about 2 ms of a 35 ms launch at 1,000
	 * blocks, 25 ms at 10,000; docs/launcher.md, "Performance"). The Lua
	 * code sets no finalizers; its files are C streams, which exit flushes.
	 * A sanitizer build closes it: its leak checker cannot follow every
	 * pointer LuaJIT keeps (the JIT's IR buffer is addressed from outside
	 * its block), and closing shows that the state frees all it holds. */
#ifdef LAUNCH_SANITIZED
	lua_close(L);
#endif
	fflush(NULL);
	return status;
}
