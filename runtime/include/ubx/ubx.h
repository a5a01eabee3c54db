/* ubx.h: the public API of the runtime core (libubx).
 *
 * This header is the contract between the core, the block modules and the
 * LuaJIT language layer. It is FFI-clean: the build runs it through the C
 * preprocessor with UBX_FFI defined (system headers skipped) and hands the
 * result to ffi.cdef, so the Lua layer binds the real declarations. Keep it
 * that way: system #includes and function bodies only inside
 * `#ifndef UBX_FFI`, no bit-fields, no variadic macros in declarations.
 *
 * Conventions:
 *  - functions returning int return 0 (UBX_OK) or a negative ubx_err;
 *  - functions returning a pointer return NULL on failure and, where they
 *    take `int *err`, store the reason there (err may be NULL);
 *  - on failure no operation is performed (nothing is half-created);
 *  - lengths of ports and configs count elements of their type, not bytes.
 *  - Only ubx_port_read/ubx_port_write, ubx_cblock_step, ubx_log and
 *    ubx_gettime may be called on the step path: they never allocate, lock
 *    or make a system call.
 */
#ifndef UBX_UBX_H
#define UBX_UBX_H

#ifndef UBX_FFI
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#endif

#include "errors.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- errors ------------------------------------------------------------ */

#define UBX_ERR_ENUM_ENTRY(sym, msg) UBX_##sym,
enum ubx_err {
	UBX_OK = 0,
	UBX__ERR_FIRST = -1000, /* codes count up from -999 */
	UBX_ERROR_TABLE(UBX_ERR_ENUM_ENTRY)
		UBX__ERR_END
};
#undef UBX_ERR_ENUM_ENTRY

/* Message of an error code ("invalid state for this operation"); never NULL,
 * "unknown error" for a code that is not in the table. */
const char *ubx_strerror(int err);

/* ---- forward declarations ---------------------------------------------- */

typedef struct ubx_node ubx_node_t;     /* opaque */
typedef struct ubx_module ubx_module_t; /* opaque */
typedef struct ubx_block ubx_block_t;
typedef struct ubx_type ubx_type_t;
typedef struct ubx_port ubx_port_t;
typedef struct ubx_config ubx_config_t;

/* ---- types --------------------------------------------------------------- */

enum ubx_type_class {
	UBX_TYPE_BASIC = 1,  /* int, double, uint32_t, char, ... */
	UBX_TYPE_STRUCT = 2, /* a C struct with field reflection */
};

/* One field of a struct type: enough for the Lua layer to check a table
 * against the struct and write it in, and to read a value back. */
typedef struct ubx_field {
	const char *name;
	const char *type_name; /* a registered type: "double", "struct foo" */
	size_t offset;         /* offsetof() in the struct */
	size_t len;            /* array length; 1 for a scalar field */
} ubx_field_t;

/* A type as a module declares it (static storage, never copied). */
struct ubx_type {
	const char *name; /* "double", "struct random_config" */
	int type_class;   /* enum ubx_type_class */
	size_t size;      /* sizeof */
	const char *doc;
	const ubx_field_t *fields; /* struct: num_fields entries; basic: NULL */
	size_t num_fields;
};

/* ---- blocks: prototypes (what a module registers) ------------------------ */

enum ubx_block_kind {
	UBX_BLOCK_CBLOCK = 1, /* computation: init/start/step/stop/cleanup */
	UBX_BLOCK_IBLOCK = 2, /* interaction: a connection's buffer, read/write */
};

enum ubx_block_attr {
	UBX_BLOCK_ATTR_TRIGGER = 1 << 0, /* steps other blocks (trig, ptrig) */
	UBX_BLOCK_ATTR_ACTIVE = 1 << 1,  /* owns a thread (ptrig) */
};

enum ubx_block_state {
	UBX_STATE_PREINIT = 0,
	UBX_STATE_INACTIVE = 1,
	UBX_STATE_ACTIVE = 2,
};

enum ubx_config_attr {
	UBX_CONFIG_CONST = 1 << 0, /* refused while the block is active */
	/* The value names an input file: a relative path is taken from the
	 * folder of the usc file that set it (composition-rules section 4.9),
	 * and -validate checks that it can be read. */
	UBX_CONFIG_FILE = 1 << 1,
};

enum ubx_port_flag {
	/* The port exists only once its type_config (or, without one, its
	 * len_config) is set: cconst's `out` after `type_name`. */
	UBX_PORT_DYN = 1 << 0,
};

/* A port of a prototype. A port with in_type_name is an input, with
 * out_type_name an output; both makes it in/out.
 *
 * Ports whose shape depends on configs say so declaratively, so that the
 * core applies it and the block catalog (ubx-modinfo) can tell the editor
 * and `-validate` without running the block:
 *   type_config: a config of type char whose value names the port's type
 *                (the *_type_name fields are then the default, may be NULL);
 *   len_config:  a config of an integer type whose value is the port's
 *                array length (in_len/out_len are then the default).
 * The core resolves both when such a config is set in preinit. */
typedef struct ubx_proto_port {
	const char *name;
	const char *doc;
	const char *in_type_name;
	size_t in_len;
	const char *out_type_name;
	size_t out_len;
	const char *type_config;
	const char *len_config;
	uint32_t flags; /* enum ubx_port_flag */
} ubx_proto_port_t;

/* Constraints on a config's value (docs/catalog.md, CHECK), declared next
 * to the config and checked alike by the core in ubx_block_init, by
 * `ubx-launch -validate`, by shared-schema's check() and by the editor,
 * each with the same message. An unset value is checked as its `def`
 * (ubx_proto_config_t) when it has one, else not at all. */
enum ubx_check_kind {
	UBX_CHECK_RANGE = 1,  /* each number within min/max (flags say which) */
	UBX_CHECK_ONE_OF = 2, /* the string is one of `values` */
	UBX_CHECK_LENGTH = 3, /* the number of values: `of`, `like`, `multiple_of` */
	UBX_CHECK_ORDER = 4,  /* each number <= `not_above` / >= `not_below` */
	UBX_CHECK_UNIQUE = 5, /* no number twice */
};

enum ubx_check_flag {
	UBX_CHECK_MIN = 1 << 0,      /* RANGE: min applies */
	UBX_CHECK_MAX = 1 << 1,      /* RANGE: max applies */
	UBX_CHECK_MIN_OPEN = 1 << 2, /* RANGE: > min instead of >= */
	UBX_CHECK_MAX_OPEN = 1 << 3, /* RANGE: < max instead of <= */
	UBX_CHECK_OR_ZERO = 1 << 4,  /* RANGE: 0 is accepted too (a "use the default" 0) */
	UBX_CHECK_NONZERO = 1 << 5,  /* RANGE: 0 is refused */
	UBX_CHECK_OR_ONE = 1 << 6,   /* LENGTH: one value (for every element) is accepted too */
};

/* One constraint. `field` applies it to that field of each (struct)
 * element instead of the element; `when_config`/`when_in` (a NULL-ended
 * list of strings) make it apply only while that char config's value (or
 * default) is one of them. ORDER's `not_above`/`not_below` name another
 * config of the block, or with `field` another field of the same element;
 * LENGTH's `of` names an integer config whose value the length must be,
 * `like` a config whose length it must be. A list ends with kind 0. */
typedef struct ubx_proto_check {
	int kind;       /* enum ubx_check_kind */
	uint32_t flags; /* enum ubx_check_flag */
	const char *field;
	double min;
	double max;
	const char *const *values; /* ONE_OF: NULL-ended */
	const char *of;
	const char *like;
	uint32_t multiple_of;
	const char *not_above;
	const char *not_below;
	const char *when_config;
	const char *const *when_in; /* NULL-ended */
} ubx_proto_check_t;

/* A config of a prototype. min/max bound the array length of the value:
 * min 1 makes it required (init fails while unset), max 0 is unbounded.
 *
 * Declarative dynamics, applied by the core and exported in the catalog:
 *   type_config:  the value's type is named by that (char) config; the
 *                 config exists only once it is set (cconst's `value`);
 *   len_config:   the value's max length is that integer config's value;
 *   count_config: the config is repeated as NAME0..NAME(n-1), n being that
 *                 integer config's value (default 1); `name` is then the stem
 *                 ("chain" gives trig's chain0, chain1, ...). */
typedef struct ubx_proto_config {
	const char *name;
	const char *doc;
	const char *type_name;
	uint32_t min;
	uint32_t max;
	uint32_t attrs; /* enum ubx_config_attr */
	const char *type_config;
	const char *len_config;
	const char *count_config;
	/* What init takes when the config is unset, as text ("SCHED_OTHER",
	 * "0", "0.001"; a scalar number or a string), for the catalog and the
	 * checks; NULL: none declared. */
	const char *def;
	const ubx_proto_check_t *checks; /* NULL or a list ending with kind 0 */
} ubx_proto_config_t;

/* The data a port carries or an iblock buffers: `len` elements of `type`. */
typedef struct ubx_data {
	const ubx_type_t *type;
	size_t len;
	void *ptr;
} ubx_data_t;

/* A block prototype, registered by a module (static storage).
 * Hooks may be NULL. `ports` and `configs` end with an entry whose name is
 * NULL. on_config runs after every successful ubx_config_set while the
 * block is preinit (after the core has applied the declarative dynamics
 * above): for anything those cannot express; an error there makes the
 * config set fail and restores the previous value. */
typedef struct ubx_proto {
	const char *name; /* the block type: "ubx/trig" */
	const char *doc;
	const char *license;
	int kind;       /* enum ubx_block_kind */
	uint32_t attrs; /* enum ubx_block_attr */
	const ubx_proto_port_t *ports;
	const ubx_proto_config_t *configs;

	int (*on_config)(ubx_block_t *b, const char *config_name);
	int (*init)(ubx_block_t *b);
	int (*start)(ubx_block_t *b);
	void (*stop)(ubx_block_t *b);
	void (*cleanup)(ubx_block_t *b);

	/* cblocks */
	void (*step)(ubx_block_t *b);

	/* iblocks: read fills at most d->len elements into d->ptr and returns
	 * how many it filled (> 0), 0 when there is no new data, or a negative
	 * ubx_err; write copies d->len elements from d->ptr. */
	long (*read)(ubx_block_t *i, ubx_data_t *d);
	void (*write)(ubx_block_t *i, const ubx_data_t *d);
} ubx_proto_t;

/* ---- blocks: instances ---------------------------------------------------- */

/* The fields a step touches come first, a write's then a read's, so
 * that a step of a block with an unconnected output reads one cache line
 * of the port (at 3,000 blocks a step's lines no longer fit in L2). */
struct ubx_port {
	const ubx_type_t *out_type; /* NULL: not an output */
	size_t out_len;
	/* connections: the iblocks a write copies into and the iblocks a read
	 * takes from (first with data wins). Arrays change only while the
	 * owning block is not active. */
	ubx_block_t **out_iblocks;
	size_t num_out_iblocks;
	unsigned long stat_writes;
	const ubx_type_t *in_type; /* NULL: not an input */
	size_t in_len;
	ubx_block_t **in_iblocks;
	size_t num_in_iblocks;
	unsigned long stat_reads;
	char *name;
	char *doc;
	ubx_block_t *block;
};

struct ubx_config {
	char *name;
	char *doc;
	ubx_block_t *block;
	const ubx_type_t *type;
	uint32_t min;
	uint32_t max;
	uint32_t attrs;
	ubx_data_t value; /* owned by the core; len 0: unset */
	int dynamic;      /* added by the block, not its prototype */
};

/* The fields a step touches first (trigger and block: state,
 * stat_num_steps, proto, private_data), in the first 32 bytes. */
struct ubx_block {
	int state; /* enum ubx_block_state */
	int kind;
	unsigned long stat_num_steps;
	const ubx_proto_t *proto;
	void *private_data; /* the block's own */
	char *name;
	ubx_node_t *node;
	uint32_t attrs;
	ubx_port_t **ports;
	size_t num_ports;
	ubx_config_t **configs;
	size_t num_configs;
	int loglevel; /* messages above this level are dropped */
};

/* ---- node ------------------------------------------------------------------ */

/* A node with the given name. Module path: UBX_MODULES (colon-separated)
 * first, then LIBDIR/ubx/modules beside this libubx (found at run time:
 * the build tree's or an install's). Returns NULL and sets
 * *err on failure. */
ubx_node_t *ubx_node_create(const char *name, int *err);

/* Stops active blocks, then the rest, cleans up and removes every block,
 * unloads the modules and frees the node. NULL is ignored. */
void ubx_node_destroy(ubx_node_t *nd);

const char *ubx_node_name(const ubx_node_t *nd);

/* Detail of the last failure of a call on this node ("blk1: required config
 * 'period' (struct ptrig_period) is not set"), "" before any. Each failing
 * core call that names a block, config, port or module records it here (and
 * logs it as an error). */
const char *ubx_node_last_error(const ubx_node_t *nd);

/* The config of a block that last failure is about, "" when it is about
 * none: set by the core's own config checks (a required config not set, a
 * length out of range) and when a block's init/start/on_config hook fails
 * after logging, as its first error there, a message that begins
 * "config NAME" or "config 'NAME'" (then ':', '[', ' ' or the end) where
 * NAME is one of its configs. The launcher reports such a failure where
 * the config's value was written. */
const char *ubx_node_last_error_config(const ubx_node_t *nd);

/* Prepends a directory to the module path. */
int ubx_node_add_module_dir(ubx_node_t *nd, const char *dir);

/* Number of directories on the module path and the i-th of them. */
size_t ubx_node_num_module_dirs(const ubx_node_t *nd);
const char *ubx_node_module_dir(const ubx_node_t *nd, size_t i);

/* ---- modules ---------------------------------------------------------------- */

/* A module is a shared object exporting
 *   int ubx_module_init(ubx_node_t *nd);     registers types and prototypes
 *   void ubx_module_cleanup(ubx_node_t *nd);  optional
 * Loads `import_name` ("random": random.so on the module path; a name with a
 * '/' is taken as a file path, and the module is named by the file without
 * ".so"). Loading a module twice is a no-op returning 0. On failure the
 * module is unloaded and whatever it registered removed; the reason is in
 * ubx_node_last_error. */
int ubx_module_load(ubx_node_t *nd, const char *import_name);

/* Resolves an import name to the file that would be loaded, without loading
 * it: writes at most size bytes (NUL-terminated) to path. */
int ubx_module_find(const ubx_node_t *nd, const char *import_name, char *path, size_t size);

size_t ubx_num_modules(const ubx_node_t *nd);
const char *ubx_module_name(const ubx_node_t *nd, size_t i);

/* Called by a module's init: registers a type or a prototype under the module
 * being loaded. A type's field types must already be registered. */
int ubx_type_register(ubx_node_t *nd, const ubx_type_t *type);
int ubx_proto_register(ubx_node_t *nd, const ubx_proto_t *proto);

/* A number as JavaScript's String(x) writes it (the catalog's and the
 * constraint messages' numbers: "0.001", "1e-7", "Infinity"), into buf
 * (NUL-terminated, cut at size). For a block's own check to say what the
 * declared one says. */
void ubx_number_text(double x, char *buf, size_t size);

/* ---- block catalog ------------------------------------------------------------ */

/* The block catalog (docs/catalog.md) of every loaded module as JSON: types
 * sorted by name, blocks by type. Returns a string the caller frees with
 * free(), or NULL on ENOMEM. */
char *ubx_node_catalog_json(const ubx_node_t *nd);

/* ---- reflection: types and prototypes --------------------------------------- */

const ubx_type_t *ubx_type_get(const ubx_node_t *nd, const char *name);
size_t ubx_num_types(const ubx_node_t *nd);
const ubx_type_t *ubx_type_at(const ubx_node_t *nd, size_t i);
/* Name of the module that registered a type or prototype ("" when none). */
const char *ubx_type_module(const ubx_node_t *nd, const ubx_type_t *type);

const ubx_proto_t *ubx_proto_get(const ubx_node_t *nd, const char *type_name);
size_t ubx_num_protos(const ubx_node_t *nd);
const ubx_proto_t *ubx_proto_at(const ubx_node_t *nd, size_t i);
const char *ubx_proto_module(const ubx_node_t *nd, const ubx_proto_t *proto);

/* ---- block life cycle -------------------------------------------------------- */

/* A new block of prototype `type_name` named `name`, in state preinit, with
 * the prototype's ports and configs (configs unset). */
ubx_block_t *ubx_block_create(ubx_node_t *nd, const char *type_name, const char *name, int *err);

/* Removes a preinit block (and frees it). UBX_EINVALID_STATE otherwise. */
int ubx_block_rm(ubx_node_t *nd, const char *name);

ubx_block_t *ubx_block_get(const ubx_node_t *nd, const char *name);
size_t ubx_num_blocks(const ubx_node_t *nd);
ubx_block_t *ubx_block_at(const ubx_node_t *nd, size_t i);

/* Transitions, each checking the current state first:
 *   init:    preinit  -> inactive  (checks required configs, their bounds
 *            and their declared constraints, then runs the hook)
 *   start:   inactive -> active
 *   stop:    active   -> inactive
 *   cleanup: inactive -> preinit
 * A wrong transition returns UBX_EINVALID_STATE and changes nothing; a hook
 * that fails leaves the block in its previous state. */
int ubx_block_init(ubx_block_t *b);
int ubx_block_start(ubx_block_t *b);
int ubx_block_stop(ubx_block_t *b);
int ubx_block_cleanup(ubx_block_t *b);

const char *ubx_block_state_name(int state);

/* Steps an active cblock once. Returns UBX_EINVALID_STATE when it is not
 * active, UBX_EWRONG_KIND for an iblock. Step path safe. */
int ubx_cblock_step(ubx_block_t *b);

/* ---- configs ------------------------------------------------------------------- */

ubx_config_t *ubx_config_get(const ubx_block_t *b, const char *name);

/* Copies `len` elements from `data` into the config (replacing the value).
 * Checks min/max, and const configs against the active state. In preinit,
 * runs the prototype's on_config hook afterwards. */
int ubx_config_set(ubx_block_t *b, const char *name, const void *data, size_t len);

/* The value of a config: stores a pointer to its data in *ptr and returns its
 * length (0: unset), or a negative ubx_err (UBX_ENOCONFIG; UBX_EINVALID_TYPE
 * when type_name is not NULL and differs from the config's type). */
long ubx_config_data(const ubx_block_t *b, const char *name, const char *type_name, const void **ptr);

/* Adds or removes a config of the block's own (from on_config or init). */
int ubx_config_add(ubx_block_t *b, const char *name, const char *doc, const char *type_name,
	uint32_t min, uint32_t max, uint32_t attrs);
int ubx_config_rm(ubx_block_t *b, const char *name);

/* ---- ports and connections --------------------------------------------------- */

ubx_port_t *ubx_port_get(const ubx_block_t *b, const char *name);

/* Adds or removes a port of the block's own (from on_config or init). */
int ubx_port_add(ubx_block_t *b, const char *name, const char *doc, const char *in_type_name,
	size_t in_len, const char *out_type_name, size_t out_len);
int ubx_port_rm(ubx_block_t *b, const char *name);

/* Connects an output port to an iblock (writes go into it) / an iblock to an
 * input port (reads come from it). Refused while the port's block is active.
 * Connecting the same pair twice is UBX_EEXIST. */
int ubx_port_connect_out(ubx_port_t *p, ubx_block_t *iblock);
int ubx_port_connect_in(ubx_port_t *p, ubx_block_t *iblock);
int ubx_port_disconnect_out(ubx_port_t *p, ubx_block_t *iblock);
int ubx_port_disconnect_in(ubx_port_t *p, ubx_block_t *iblock);

/* out -> iblock -> in, checking that types and lengths agree. */
int ubx_ports_connect(ubx_port_t *out, ubx_port_t *in, ubx_block_t *iblock);

/* Step path: reads at most len elements of the port's input type into buf
 * from the first connected iblock that has data. Returns the number of
 * elements read, 0 when none had data, or a negative ubx_err. */
long ubx_port_read(ubx_port_t *p, void *buf, size_t len);

/* Step path: copies len elements of the port's output type into every
 * connected iblock. */
void ubx_port_write(ubx_port_t *p, const void *buf, size_t len);

/* ---- time ------------------------------------------------------------------------ */

struct ubx_timespec {
	int64_t sec;
	int64_t nsec;
};

/* CLOCK_MONOTONIC (vDSO: no system call). Step path safe. */
int ubx_gettime(struct ubx_timespec *ts);
int64_t ubx_ts_to_ns(const struct ubx_timespec *ts);

/* Timing statistics of a trigger: step durations of a block or a whole chain. */
struct ubx_tstat {
	char id[64];
	uint64_t cnt;
	int64_t min_ns;
	int64_t max_ns;
	int64_t sum_ns;
};

/* ---- logging ----------------------------------------------------------------------- */

enum ubx_loglevel {
	UBX_LOGLEVEL_EMERG = 0,
	UBX_LOGLEVEL_ALERT = 1,
	UBX_LOGLEVEL_CRIT = 2,
	UBX_LOGLEVEL_ERR = 3,
	UBX_LOGLEVEL_WARN = 4,
	UBX_LOGLEVEL_NOTICE = 5,
	UBX_LOGLEVEL_INFO = 6,
	UBX_LOGLEVEL_DEBUG = 7,
};

/* Real-time safe: formats into a fixed slot of the node's lock-free log ring
 * (shared memory, drained by ubx-log and by ubx-launch -s); never blocks,
 * allocates or makes a system call. `src` names the origin (a block name). */
void ubx_log(const ubx_node_t *nd, int level, const char *src, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));

#ifndef UBX_FFI
/* ubx_log taking a va_list, for wrappers (block.h's ubx_block_log). */
void ubx_vlog(const ubx_node_t *nd, int level, const char *src, const char *fmt, va_list ap)
	__attribute__((format(printf, 4, 0)));
#endif

/* Messages above this level are dropped before formatting. */
void ubx_node_set_loglevel(ubx_node_t *nd, int level);
int ubx_node_loglevel(const ubx_node_t *nd);

/* Drains the ring: calls fn for every message written since the last drain
 * (not step path: the launcher's drainer thread and ubx-log call it). */
typedef void (*ubx_log_sink_fn)(void *ctx, int level, const char *src, const char *msg,
	const struct ubx_timespec *ts);
size_t ubx_log_drain(ubx_node_t *nd, ubx_log_sink_fn fn, void *ctx);

/* Messages ubx_log_drain has missed: writers lapped it (the ring holds the
 * last 1024), or a writer found its slot still busy and gave up. */
unsigned long ubx_log_dropped(const ubx_node_t *nd);

/* The shared memory object of the node's log ring ("/ubx-log-NODE", or
 * "/ubx-log-NODE-PID" when a live process had that name already); "" when
 * the ring is private because shared memory was unavailable. */
const char *ubx_node_log_shm(const ubx_node_t *nd);

/* Removes every log ring in /dev/shm whose node is no longer running (no
 * process holds its lock; a ring being created is left alone), of any node
 * name, calling fn(ctx, shm_name, pid of its creator) for each removed.
 * Returns how many were removed; rings that cannot be read are skipped. */
typedef void (*ubx_log_stale_fn)(void *ctx, const char *shm_name, int pid);
size_t ubx_log_remove_stale(ubx_log_stale_fn fn, void *ctx);

/* Reading another process's log ring (ubx-log). `name` is a shm name
 * ("/ubx-log-robot") or a node name ("robot"). A reader starts at the oldest
 * message the ring holds and keeps its own position. Open returns NULL and
 * sets *err: UBX_ENOENT (no such ring), UBX_EINVALID_TYPE (not a log ring
 * of this version), UBX_ESYSTEM, UBX_ENOMEM. */
typedef struct ubx_log_ring ubx_log_ring_t; /* opaque */
ubx_log_ring_t *ubx_log_ring_open(const char *name, int *err);
size_t ubx_log_ring_drain(ubx_log_ring_t *r, ubx_log_sink_fn fn, void *ctx);
unsigned long ubx_log_ring_dropped(const ubx_log_ring_t *r);
const char *ubx_log_ring_node(const ubx_log_ring_t *r);
/* Whether the ring's node still exists (it holds a lock on the ring for
 * its life, so this holds across PID namespaces). */
int ubx_log_ring_alive(const ubx_log_ring_t *r);
void ubx_log_ring_close(ubx_log_ring_t *r);

#ifdef __cplusplus
}
#endif

#endif
