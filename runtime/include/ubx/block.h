/* block.h: conveniences for block and module authors (logging, typed config
 * and port access, struct type declarations, module entry points). Not part
 * of the FFI header: the Lua layer binds ubx.h alone. */
#ifndef UBX_BLOCK_H
#define UBX_BLOCK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ubx.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- module entry points --------------------------------------------------- */

/* Modules build with hidden visibility; the entry points must be seen by
 * dlsym. Define them as
 *   UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd) { ... }
 * ubx_module_init registers types and prototypes; a non-zero return makes
 * the core drop everything the module registered and unload it.
 * ubx_module_cleanup (optional) runs before unloading. */
#define UBX_MODULE_EXPORT __attribute__((visibility("default")))

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd);
UBX_MODULE_EXPORT void ubx_module_cleanup(ubx_node_t *nd);

/* ---- logging ---------------------------------------------------------------- */

/* Logs with the block's name as origin, dropped when level is above the
 * block's loglevel (its `loglevel` config if it has one, else the node's
 * level at creation). Real-time safe, like ubx_log. */
void ubx_block_log(const ubx_block_t *b, int level, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#define ubx_err(b, ...) ubx_block_log((b), UBX_LOGLEVEL_ERR, __VA_ARGS__)
#define ubx_warn(b, ...) ubx_block_log((b), UBX_LOGLEVEL_WARN, __VA_ARGS__)
#define ubx_notice(b, ...) ubx_block_log((b), UBX_LOGLEVEL_NOTICE, __VA_ARGS__)
#define ubx_info(b, ...) ubx_block_log((b), UBX_LOGLEVEL_INFO, __VA_ARGS__)
#define ubx_debug(b, ...) ubx_block_log((b), UBX_LOGLEVEL_DEBUG, __VA_ARGS__)

/* ---- types ------------------------------------------------------------------ */

/* The basic types stdtypes registers: X(suffix, C type, registered name).
 * The typed accessors below and stdtypes itself are expanded from it. */
#define UBX_BASIC_TYPES(X) \
	X(char, char, "char") \
	X(schar, signed char, "signed char") \
	X(uchar, unsigned char, "unsigned char") \
	X(short, short, "short") \
	X(ushort, unsigned short, "unsigned short") \
	X(int, int, "int") \
	X(uint, unsigned int, "unsigned int") \
	X(long, long, "long") \
	X(ulong, unsigned long, "unsigned long") \
	X(longlong, long long, "long long") \
	X(ulonglong, unsigned long long, "unsigned long long") \
	X(float, float, "float") \
	X(double, double, "double") \
	X(int8, int8_t, "int8_t") \
	X(uint8, uint8_t, "uint8_t") \
	X(int16, int16_t, "int16_t") \
	X(uint16, uint16_t, "uint16_t") \
	X(int32, int32_t, "int32_t") \
	X(uint32, uint32_t, "uint32_t") \
	X(int64, int64_t, "int64_t") \
	X(uint64, uint64_t, "uint64_t") \
	X(size, size_t, "size_t") \
	X(bool, bool, "bool")

#define UBX_ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

/* Number of elements of an array member. */
#define UBX_MEMBER_LEN(stype, member) (sizeof(((stype *)0)->member) / sizeof(((stype *)0)->member[0]))

/* ubx_field_t entries of a struct type:
 *   static const ubx_field_t limits_fields[] = {
 *       UBX_FIELD(struct limits, vmax, "double"),
 *       UBX_FIELD_ARRAY(struct limits, name, "char"),   // char name[32]
 *   };
 *   static const ubx_type_t limits_type =
 *       UBX_STRUCT_TYPE(struct limits, "struct limits", limits_fields, "doc");
 */
#define UBX_FIELD(stype, member, type_name) \
	{ \
#member, type_name, offsetof(stype, member), 1 \
	}
#define UBX_FIELD_ARRAY(stype, member, type_name) \
	{ \
#member, type_name, offsetof(stype, member), UBX_MEMBER_LEN(stype, member) \
	}
#define UBX_STRUCT_TYPE(stype, name, fields, doc) \
	{ \
		name, UBX_TYPE_STRUCT, sizeof(stype), doc, fields, UBX_ARRAY_LEN(fields) \
	}
#define UBX_BASIC_TYPE(ctype, name, doc) \
	{ \
		name, UBX_TYPE_BASIC, sizeof(ctype), doc, NULL, 0 \
	}

/* Registers n types in order; stops at the first failure and returns it
 * (the module's init returns it too, and the core drops what was done). */
static inline int ubx_types_register(ubx_node_t *nd, const ubx_type_t *types, size_t n)
{
	size_t i;
	int ret;

	for (i = 0; i < n; i++)
		if ((ret = ubx_type_register(nd, &types[i])) != 0)
			return ret;
	return UBX_OK;
}

/* ---- config constraints -------------------------------------------------------- */

/* The checks of a config, declared next to it (ubx.h, ubx_proto_check_t):
 *   { .name = "sched_priority", .type_name = "int", .max = 1, .def = "0",
 *     .checks = UBX_CHECKS(UBX_RANGE(0, 0, .when_config = "sched_policy",
 *                                    .when_in = UBX_VALUES("SCHED_OTHER"))) },
 * Each check macro takes optional designated initializers (.field,
 * .when_config, .when_in, .flags) after its own arguments. */
#define UBX_CHECKS(...) ((const ubx_proto_check_t[]){ __VA_ARGS__, { 0 } })
#define UBX_VALUES(...) ((const char *const[]){ __VA_ARGS__, NULL })
/* lo <= x <= hi */
#define UBX_RANGE(lo, hi, ...) \
	{ \
		.kind = UBX_CHECK_RANGE, .flags = UBX_CHECK_MIN | UBX_CHECK_MAX, .min = (lo), .max = (hi), __VA_ARGS__ \
	}
/* x >= lo */
#define UBX_AT_LEAST(lo, ...) \
	{ \
		.kind = UBX_CHECK_RANGE, .flags = UBX_CHECK_MIN, .min = (lo), __VA_ARGS__ \
	}
/* x > lo */
#define UBX_ABOVE(lo, ...) \
	{ \
		.kind = UBX_CHECK_RANGE, .flags = UBX_CHECK_MIN | UBX_CHECK_MIN_OPEN, .min = (lo), __VA_ARGS__ \
	}
/* x != 0 */
#define UBX_NONZERO(...) \
	{ \
		.kind = UBX_CHECK_RANGE, .flags = UBX_CHECK_NONZERO, __VA_ARGS__ \
	}
/* the string is one of the arguments */
#define UBX_ONE_OF(...) \
	{ \
		.kind = UBX_CHECK_ONE_OF, .values = UBX_VALUES(__VA_ARGS__) \
	}
/* as many values as integer config cfg says (UBX_LEN_ONE_OR: or one for all) */
#define UBX_LEN_OF(cfg, ...) \
	{ \
		.kind = UBX_CHECK_LENGTH, .of = (cfg), __VA_ARGS__ \
	}
#define UBX_LEN_ONE_OR(cfg, ...) \
	{ \
		.kind = UBX_CHECK_LENGTH, .flags = UBX_CHECK_OR_ONE, .of = (cfg), __VA_ARGS__ \
	}
/* as many values as config cfg has */
#define UBX_LEN_LIKE(cfg, ...) \
	{ \
		.kind = UBX_CHECK_LENGTH, .like = (cfg), __VA_ARGS__ \
	}
/* a multiple of n values */
#define UBX_LEN_MULTIPLE_OF(n, ...) \
	{ \
		.kind = UBX_CHECK_LENGTH, .multiple_of = (n), __VA_ARGS__ \
	}
/* each value <= (>=) the matching one of config cfg (with .field: of that
 * field of the same element) */
#define UBX_NOT_ABOVE(cfg, ...) \
	{ \
		.kind = UBX_CHECK_ORDER, .not_above = (cfg), __VA_ARGS__ \
	}
#define UBX_NOT_BELOW(cfg, ...) \
	{ \
		.kind = UBX_CHECK_ORDER, .not_below = (cfg), __VA_ARGS__ \
	}
/* no value twice */
#define UBX_UNIQUE(...) \
	{ \
		.kind = UBX_CHECK_UNIQUE, __VA_ARGS__ \
	}

/* ---- the step path's port write ---------------------------------------------- */

/* ubx_port_write as blocks call it: a port no iblock is connected to (an
 * output nobody reads) is handled here, in the block's own step function,
 * with no call into libubx (it counts the write, as ubx_port_write does);
 * any other goes to ubx_port_write. A block step then costs one call, the
 * trigger's call of the step hook (docs/runtime-core.md, "Step path"). */
static inline void ubx_port_write_inline(ubx_port_t *p, const void *buf, size_t len)
{
	if (p && p->num_out_iblocks == 0) {
		if (p->out_type && buf)
			p->stat_writes++;
		return;
	}
	ubx_port_write(p, buf, len);
}
#define ubx_port_write(p, buf, len) ubx_port_write_inline(p, buf, len)

/* ---- typed configs and ports -------------------------------------------------- */

/* For each basic type, e.g. double:
 *   long ubx_config_get_double(const ubx_block_t *b, const char *name, const double **val);
 *     the value's length (0: unset, *val NULL) or UBX_ENOCONFIG /
 *     UBX_EINVALID_TYPE (the config is not a double);
 *   long ubx_port_read_double(ubx_port_t *p, double *buf, size_t len);
 *   void ubx_port_write_double(ubx_port_t *p, const double *buf, size_t len);
 *     ubx_port_read/ubx_port_write with the element type checked by the
 *     compiler (step path safe).
 * A char config is always NUL-terminated: ubx_config_get_char gives a C string. */
#define UBX_TYPED_ACCESSORS(suffix, ctype, tname) \
	static inline long ubx_config_get_##suffix(const ubx_block_t *b, const char *name, \
		const ctype **val) \
	{ \
		const void *ptr = NULL; \
		long len = ubx_config_data(b, name, tname, &ptr); \
		*val = (const ctype *)ptr; \
		return len; \
	} \
	static inline long ubx_port_read_##suffix(ubx_port_t *p, ctype *buf, size_t len) \
	{ \
		return ubx_port_read(p, buf, len); \
	} \
	static inline void ubx_port_write_##suffix(ubx_port_t *p, const ctype *buf, size_t len) \
	{ \
		ubx_port_write(p, buf, len); \
	}
UBX_BASIC_TYPES(UBX_TYPED_ACCESSORS)
#undef UBX_TYPED_ACCESSORS

#ifdef __cplusplus
}
#endif

#endif
