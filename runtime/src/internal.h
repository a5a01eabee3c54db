/* internal.h: what the core's files share (the node's layout, the registries
 * and the helpers between files); nothing here is part of the public API. */
#ifndef UBX_INTERNAL_H
#define UBX_INTERNAL_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <ubx/ubx.h>

#include "name_index.h"

/* A registered type or prototype and the module that registered it (NULL:
 * registered by the application itself, outside any module init). */
struct ubx_reg {
	const void *item; /* const ubx_type_t * or const ubx_proto_t * */
	const char *name; /* the item's name, its key in the registry's index */
	ubx_module_t *owner;
};

struct ubx_module {
	char *name; /* the import name it was loaded by */
	char *path; /* the file dlopen()ed (realpath) */
	void *handle;
	void (*cleanup)(ubx_node_t *nd);
};

struct ubx_log_ring; /* log.c */

struct ubx_node {
	char *name;
	char **module_dirs; /* searched in order */
	size_t num_module_dirs;
	ubx_module_t **modules; /* in load order */
	size_t num_modules;
	ubx_module_t *loading; /* the module whose init is running */
	struct ubx_reg *types; /* items: const ubx_type_t * */
	size_t num_types;
	struct ubx_name_index type_index; /* name -> const ubx_type_t * */
	struct ubx_reg *protos;           /* items: const ubx_proto_t * */
	size_t num_protos;
	struct ubx_name_index proto_index; /* name -> const ubx_proto_t * */
	ubx_block_t **blocks;              /* in creation order (ubx_block_at) */
	size_t num_blocks;
	struct ubx_name_index block_index; /* name -> ubx_block_t * */
	atomic_int loglevel;               /* read by every logging thread */
	struct ubx_log_ring *log;
	char errmsg[1024]; /* detail of the last failure (ubx_node_last_error) */
	/* The config that failure is about ("" none: ubx_node_last_error_config). */
	char err_config[64];
	/* While the control thread runs a block's init/start/on_config hook:
	 * that block and thread, and the first error the block logs there,
	 * which becomes the detail of the hook's failure. */
	_Atomic(const ubx_block_t *) hook_block;
	pthread_t hook_thread;
	char hook_msg[200];
	char hook_config[64]; /* the config hook_msg is about ("" none) */
};

/* A port or config and the prototype entry it comes from (NULL: added by the
 * block itself). The public struct comes first, so a pointer to it is a
 * pointer to the whole. */
struct ubx_port_impl {
	ubx_port_t pub;
	const ubx_proto_port_t *proto;
};

/* A block and, for an iblock, the ports connected to it (one entry per
 * port and direction), so that removing it touches only those ports
 * instead of every port of every block. */
struct ubx_block_impl {
	ubx_block_t pub;
	ubx_port_t **users;
	size_t num_users;
};

struct ubx_config_impl {
	ubx_config_t pub;
	const ubx_proto_config_t *proto;
	size_t count_index; /* NAME<i> of a count_config config */
};

/* ---- array.c ---- */

/* Appends elem (elem_size bytes) to *arr of *num elements. Returns
 * UBX_ENOMEM and leaves the array unchanged when it cannot grow. */
/* The module directory beside the library (LIBDIR/ubx/modules, found at
 * run time): 0, or -1 when it cannot be told or does not fit in size. */
int ubx__module_dir_default(char *buf, size_t size);
int ubx__array_push(void *arr, size_t *num, size_t elem_size, const void *elem);
/* Removes element i, keeping the order of the rest. Never fails. */
void ubx__array_remove(void *arr, size_t *num, size_t elem_size, size_t i);
/* strdup that returns NULL for NULL. */
char *ubx__strdup(const char *s);

/* ---- node.c ---- */

/* Records the detail of a failure (ubx_node_last_error), logs it as an error
 * with src as origin, and returns code. nd may be NULL (then only returns). */
int ubx__fail(ubx_node_t *nd, const char *src, int code, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));

/* Says that the failure just recorded by ubx__fail is about config `name`
 * (ubx_node_last_error_config); a name that does not fit is not kept.
 * Returns code. */
int ubx__fail_about(ubx_node_t *nd, const char *name, int code);

/* ---- registry.c ---- */

/* Appends item, named name (its own name string), owned by the module
 * being loaded, and indexes it by name. UBX_ENOMEM (nothing added). */
int ubx__reg_add(ubx_node_t *nd, struct ubx_reg **regs, size_t *num, struct ubx_name_index *ix,
	const void *item, const char *name);
/* Name of the module that registered item; "" for none or unknown. */
const char *ubx__reg_module(const struct ubx_reg *regs, size_t num, const void *item);
/* Removes every type and prototype registered by owner (from the index
 * too). */
void ubx__registry_drop(ubx_node_t *nd, const ubx_module_t *owner);

/* ---- proto.c ---- */

/* The directions of a prototype port: input when it names an input type
 * or, having a type_config, an input length; likewise output. */
bool ubx__proto_port_is_in(const ubx_proto_port_t *pp);
bool ubx__proto_port_is_out(const ubx_proto_port_t *pp);

/* ---- module.c ---- */

/* Runs the module's cleanup, drops what it registered, unloads and frees it. */
void ubx__module_unload(ubx_node_t *nd, ubx_module_t *m);

/* ---- type.c ---- */

/* The type named by the first n bytes of name (a config value need not be
 * NUL-terminated); NULL when unknown. */
const ubx_type_t *ubx__type_get_n(const ubx_node_t *nd, const char *name, size_t n);
/* Whether a type name is one of the integer types ubx__int_value reads. */
bool ubx__is_int_type_name(const char *name);
/* Reads element 0 of an integer-typed value. UBX_EINVALID_TYPE for a
 * non-integer type, UBX_EOVERFLOW for an unsigned value above LLONG_MAX. */
int ubx__int_value(const ubx_type_t *type, const void *ptr, long long *out);


/* ---- block.c ---- */

/* Frees every block of nd whatever its state (node teardown, after the
 * blocks were stopped and cleaned up). */
void ubx__blocks_free_all(ubx_node_t *nd);

/* ---- port.c / config.c ---- */

/* A new port of block b (not yet attached); NULL on ENOMEM. With a
 * prototype entry pp, name and doc are pp's, borrowed, not copied. */
struct ubx_port_impl *ubx__port_new(ubx_block_t *b, const char *name, const char *doc, const ubx_proto_port_t *pp);
void ubx__port_free(ubx_port_t *p);
/* Appends a new port/config to b, from the prototype entry pp/pc (its
 * strings borrowed; a count_config instance's name NAME<i> is copied) or,
 * NULL, one the block adds (name and doc copied). Returns it, NULL on
 * ENOMEM. */
struct ubx_port_impl *ubx__port_attach(ubx_block_t *b, const char *name, const char *doc, const ubx_proto_port_t *pp);
struct ubx_config_impl *ubx__config_attach(ubx_block_t *b, const char *name, const char *doc,
	const ubx_proto_config_t *pc);
/* Detaches and frees port/config i of b. */
void ubx__port_detach(ubx_block_t *b, size_t i);
void ubx__config_detach(ubx_block_t *b, size_t i);
/* UBX_ECONFIG_LEN (logged) unless len lies within the config's min..max. */
int ubx__config_check_len(const ubx_config_t *c, size_t len);
/* Frees the value of a config (it becomes unset). */
void ubx__config_clear(ubx_config_t *c);
/* Disconnects iblock from every port connected to it (its users). */
void ubx__iblock_forget_users(ubx_block_t *iblock);
/* Disconnects port p from every iblock it is connected to. */
void ubx__port_forget_iblocks(ubx_port_t *p);
bool ubx__port_connected(const ubx_port_t *p);

/* ---- dynamics.c ---- */

/* Brings b's prototype-derived ports and configs in line with its prototype
 * and the current values of the configs they depend on (type_config,
 * len_config, count_config). Checks everything before changing anything:
 * on failure (UBX_ENOTYPE, UBX_ECONFIG_VALUE, UBX_EBUSY for a connected port
 * that would change) b is unchanged, except on UBX_ENOMEM. */
int ubx__block_shape(ubx_block_t *b);
/* Whether another port or config of b's prototype depends on config name. */
bool ubx__config_shapes(const ubx_block_t *b, const char *name);

/* ---- constraint.c ---- */

/* The declared constraints of b's configs (ubx_proto_check_t) on their
 * values: UBX_ECONFIG_VALUE or UBX_ECONFIG_LEN for the first that does not
 * hold, with "config 'NAME': PROBLEM" in ubx_node_last_error. */
int ubx__block_check_constraints(ubx_block_t *b);
/* Whether p declares its defaults and checks well (what they name exists,
 * with a fitting type). UBX_EINVALID_ARG / UBX_ENOCONFIG (logged). */
int ubx__proto_check_constraints(ubx_node_t *nd, const ubx_proto_t *p);

/* ---- number.c ---- */

/* x as JavaScript's String(x) writes it. */
void ubx__js_number(double x, char *buf, size_t size);

/* ---- log.c ---- */

/* Brackets a hook call of b (see ubx_node.hook_block); afterwards
 * nd->hook_msg holds the first error b logged meanwhile ("" when none). */
void ubx__hook_begin(ubx_block_t *b);
void ubx__hook_end(ubx_block_t *b);

/* Creates the node's log ring (POSIX shared memory /ubx-log-<node>, or a
 * private mapping when shared memory is unavailable). UBX_ESYSTEM or
 * UBX_ENOMEM on failure. */
int ubx__log_open(ubx_node_t *nd);
/* Unmaps and unlinks the ring. */
void ubx__log_close(ubx_node_t *nd);
/* Writes a message into the ring without level filtering. Step path safe. */
void ubx__log_write(const ubx_node_t *nd, int level, const char *src, const char *fmt, va_list ap)
	__attribute__((format(printf, 4, 0)));

#endif
