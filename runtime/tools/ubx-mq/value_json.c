/* value_json.c: converting message values to and from JSON through type reflection. */
#include "value_json.h"

#include <errno.h>
#include <float.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* How the bytes of a basic type are read: the kind from its name, the width
 * from the registered size. */
enum vj_kind { VJ_SIGNED,
	VJ_UNSIGNED,
	VJ_FLOAT,
	VJ_CHAR,
	VJ_BOOL };

static const struct {
	const char *name;
	enum vj_kind kind;
} vj_basic[] = {
	{ "char", VJ_CHAR },
	{ "signed char", VJ_SIGNED },
	{ "unsigned char", VJ_UNSIGNED },
	{ "short", VJ_SIGNED },
	{ "unsigned short", VJ_UNSIGNED },
	{ "int", VJ_SIGNED },
	{ "unsigned int", VJ_UNSIGNED },
	{ "long", VJ_SIGNED },
	{ "unsigned long", VJ_UNSIGNED },
	{ "long long", VJ_SIGNED },
	{ "unsigned long long", VJ_UNSIGNED },
	{ "float", VJ_FLOAT },
	{ "double", VJ_FLOAT },
	{ "bool", VJ_BOOL },
	{ "_Bool", VJ_BOOL },
	{ "int8_t", VJ_SIGNED },
	{ "int16_t", VJ_SIGNED },
	{ "int32_t", VJ_SIGNED },
	{ "int64_t", VJ_SIGNED },
	{ "uint8_t", VJ_UNSIGNED },
	{ "uint16_t", VJ_UNSIGNED },
	{ "uint32_t", VJ_UNSIGNED },
	{ "uint64_t", VJ_UNSIGNED },
	{ "size_t", VJ_UNSIGNED },
	{ "ssize_t", VJ_SIGNED },
	{ "intptr_t", VJ_SIGNED },
	{ "uintptr_t", VJ_UNSIGNED },
};

static void vj_err(char *err, size_t errsize, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void vj_err(char *err, size_t errsize, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(err, errsize, fmt, ap);
	va_end(ap);
}

/* The kind of basic type t; -1 when the name is not known or the size does
 * not fit the kind. */
static int vj_kind_of(const ubx_type_t *t)
{
	for (size_t i = 0; i < sizeof(vj_basic) / sizeof(vj_basic[0]); i++) {
		if (strcmp(vj_basic[i].name, t->name) != 0)
			continue;
		if (vj_basic[i].kind == VJ_FLOAT)
			return t->size == sizeof(float) || t->size == sizeof(double) ? VJ_FLOAT : -1;
		return t->size == 1 || t->size == 2 || t->size == 4 || t->size == 8 ? (int)vj_basic[i].kind
										    : -1;
	}
	return -1;
}

/* A signed integer of 1, 2, 4 or 8 bytes at p (any alignment). */
static int64_t vj_load_signed(const void *p, size_t size)
{
	int8_t i8;
	int16_t i16;
	int32_t i32;
	int64_t i64;

	switch (size) {
	case 1:
		memcpy(&i8, p, 1);
		return i8;
	case 2:
		memcpy(&i16, p, 2);
		return i16;
	case 4:
		memcpy(&i32, p, 4);
		return i32;
	default:
		memcpy(&i64, p, 8);
		return i64;
	}
}

/* An unsigned integer of 1, 2, 4 or 8 bytes at p (any alignment). */
static uint64_t vj_load_unsigned(const void *p, size_t size)
{
	uint8_t u8;
	uint16_t u16;
	uint32_t u32;
	uint64_t u64;

	switch (size) {
	case 1:
		memcpy(&u8, p, 1);
		return u8;
	case 2:
		memcpy(&u16, p, 2);
		return u16;
	case 4:
		memcpy(&u32, p, 4);
		return u32;
	default:
		memcpy(&u64, p, 8);
		return u64;
	}
}

/* Stores the low `size` bytes of v at p (little and big endian alike). */
static void vj_store(void *p, size_t size, uint64_t v)
{
	uint8_t u8 = (uint8_t)v;
	uint16_t u16 = (uint16_t)v;
	uint32_t u32 = (uint32_t)v;

	switch (size) {
	case 1:
		memcpy(p, &u8, 1);
		break;
	case 2:
		memcpy(p, &u16, 2);
		break;
	case 4:
		memcpy(p, &u32, 4);
		break;
	default:
		memcpy(p, &v, 8);
		break;
	}
}

static int vj_print_one(FILE *f, const ubx_node_t *nd, const ubx_type_t *t, const unsigned char *p,
	char *err, size_t errsize);

/* len elements: char arrays as strings, one element bare, else an array. */
static int vj_print_elems(FILE *f, const ubx_node_t *nd, const ubx_type_t *t, const unsigned char *p,
	size_t len, int bare_single, char *err, size_t errsize)
{
	if (len > 1 && t->type_class == UBX_TYPE_BASIC && vj_kind_of(t) == VJ_CHAR) {
		json_print_string(f, (const char *)p, strnlen((const char *)p, len));
		return 0;
	}
	if (len == 1 && bare_single)
		return vj_print_one(f, nd, t, p, err, errsize);
	fputc('[', f);
	for (size_t i = 0; i < len; i++) {
		if (i)
			fputc(',', f);
		if (vj_print_one(f, nd, t, p + i * t->size, err, errsize))
			return -1;
	}
	fputc(']', f);
	return 0;
}

static int vj_print_one(FILE *f, const ubx_node_t *nd, const ubx_type_t *t, const unsigned char *p,
	char *err, size_t errsize)
{
	if (t->type_class == UBX_TYPE_STRUCT) {
		fputc('{', f);
		for (size_t i = 0; i < t->num_fields; i++) {
			const ubx_field_t *fl = &t->fields[i];
			const ubx_type_t *ft = ubx_type_get(nd, fl->type_name);

			if (!ft) {
				vj_err(err, errsize, "%s: field %s has the unregistered type %s", t->name,
					fl->name, fl->type_name);
				return -1;
			}
			if (i)
				fputc(',', f);
			json_print_string(f, fl->name, strlen(fl->name));
			fputc(':', f);
			if (vj_print_elems(f, nd, ft, p + fl->offset, fl->len, 1, err, errsize))
				return -1;
		}
		fputc('}', f);
		return 0;
	}
	switch (vj_kind_of(t)) {
	case VJ_SIGNED:
		fprintf(f, "%" PRId64, vj_load_signed(p, t->size));
		return 0;
	case VJ_UNSIGNED:
		fprintf(f, "%" PRIu64, vj_load_unsigned(p, t->size));
		return 0;
	case VJ_CHAR:
		fprintf(f, "%d", (int)*(const char *)p);
		return 0;
	case VJ_BOOL:
		fputs(vj_load_unsigned(p, t->size) ? "true" : "false", f);
		return 0;
	case VJ_FLOAT:
		if (t->size == sizeof(float)) {
			float v;

			memcpy(&v, p, sizeof(v));
			json_print_double(f, v);
		} else {
			double v;

			memcpy(&v, p, sizeof(v));
			json_print_double(f, v);
		}
		return 0;
	default:
		vj_err(err, errsize, "cannot decode the basic type %s (%zu bytes)", t->name, t->size);
		return -1;
	}
}

int value_json_print(FILE *f, const ubx_node_t *nd, const ubx_type_t *t, const void *p, size_t len,
	int as_array, char *err, size_t errsize)
{
	return vj_print_elems(f, nd, t, p, len, !as_array, err, errsize);
}

/* Integer literal text into the size bytes at p, range-checked. */
static int vj_read_int(const struct json *v, int kind, size_t size, void *p, const char *what, char *err,
	size_t errsize)
{
	char *end;
	unsigned bits = (unsigned)size * 8;

	errno = 0;
	if (kind == VJ_SIGNED || kind == VJ_CHAR) {
		long long x = strtoll(v->text, &end, 10);
		long long lim = bits == 64 ? INT64_MAX : (1ll << (bits - 1)) - 1;

		if (*end || errno || x > lim || x < -lim - 1) {
			vj_err(err, errsize, "%s: %s is not a %u-bit signed integer", what, v->text, bits);
			return -1;
		}
		vj_store(p, size, (uint64_t)x);
	} else {
		unsigned long long x = strtoull(v->text, &end, 10);
		unsigned long long lim = bits == 64 ? UINT64_MAX : (1ull << bits) - 1;

		if (*end || errno || v->text[0] == '-' || x > lim) {
			vj_err(err, errsize, "%s: %s is not a %u-bit unsigned integer", what, v->text, bits);
			return -1;
		}
		vj_store(p, size, x);
	}
	return 0;
}

static int vj_read_one(const ubx_node_t *nd, const ubx_type_t *t, const struct json *v, unsigned char *p,
	const char *what, char *err, size_t errsize, int nonfinite);

/* Elements of t from v (an array, or one value when bare ones are allowed)
 * into room for max; returns the count or -1. */
static long vj_read_elems(const ubx_node_t *nd, const ubx_type_t *t, const struct json *v,
	unsigned char *p, size_t max, const char *what, char *err, size_t errsize, int nonfinite)
{
	if (v->kind == JSON_STRING && t->type_class == UBX_TYPE_BASIC && vj_kind_of(t) == VJ_CHAR) {
		if (v->text_len > max) {
			vj_err(err, errsize, "%s: string of %zu bytes, room for %zu", what, v->text_len, max);
			return -1;
		}
		memcpy(p, v->text, v->text_len);
		/* the terminator counts when it fits, so C readers see a string */
		return (long)(v->text_len < max ? v->text_len + 1 : v->text_len);
	}
	if (v->kind != JSON_ARRAY)
		return vj_read_one(nd, t, v, p, what, err, errsize, nonfinite) ? -1 : 1;
	if (v->num_items > max) {
		vj_err(err, errsize, "%s: %zu elements, room for %zu", what, v->num_items, max);
		return -1;
	}
	for (size_t i = 0; i < v->num_items; i++) {
		char item[160];

		snprintf(item, sizeof(item), "%s[%zu]", what, i);
		if (vj_read_one(nd, t, &v->items[i], p + i * t->size, item, err, errsize, nonfinite))
			return -1;
	}
	return (long)v->num_items;
}

static int vj_read_struct(const ubx_node_t *nd, const ubx_type_t *t, const struct json *v, unsigned char *p,
	const char *what, char *err, size_t errsize, int nonfinite)
{
	for (size_t m = 0; m < v->num_items; m++) {
		const struct json *mv = &v->items[m];
		const ubx_field_t *fl = NULL;
		const ubx_type_t *ft;
		char fwhat[160];

		for (size_t i = 0; i < t->num_fields && !fl; i++)
			if (strcmp(t->fields[i].name, mv->key) == 0)
				fl = &t->fields[i];
		if (!fl) {
			vj_err(err, errsize, "%s: %s has no field %s", what, t->name, mv->key);
			return -1;
		}
		ft = ubx_type_get(nd, fl->type_name);
		if (!ft) {
			vj_err(err, errsize, "%s: field %s has the unregistered type %s", what, fl->name,
				fl->type_name);
			return -1;
		}
		snprintf(fwhat, sizeof(fwhat), "%s.%s", what, fl->name);
		if (vj_read_elems(nd, ft, mv, p + fl->offset, fl->len, fwhat, err, errsize, nonfinite) < 0)
			return -1;
	}
	return 0;
}

static int vj_read_one(const ubx_node_t *nd, const ubx_type_t *t, const struct json *v, unsigned char *p,
	const char *what, char *err, size_t errsize, int nonfinite)
{
	int kind;

	if (t->type_class == UBX_TYPE_STRUCT) {
		if (v->kind != JSON_OBJECT) {
			vj_err(err, errsize, "%s: expected an object for %s, got %s", what, t->name,
				json_kind_name(v->kind));
			return -1;
		}
		return vj_read_struct(nd, t, v, p, what, err, errsize, nonfinite);
	}
	kind = vj_kind_of(t);
	if (kind < 0) {
		vj_err(err, errsize, "%s: cannot encode the basic type %s (%zu bytes)", what, t->name, t->size);
		return -1;
	}
	if (kind == VJ_BOOL && (v->kind == JSON_TRUE || v->kind == JSON_FALSE)) {
		vj_store(p, t->size, v->kind == JSON_TRUE);
		return 0;
	}
	if (v->kind != JSON_NUMBER) {
		vj_err(err, errsize, "%s: expected a number for %s, got %s", what, t->name,
			json_kind_name(v->kind));
		return -1;
	}
	if (kind == VJ_FLOAT) {
		double d = strtod(v->text, NULL);
		int is_float = t->size == sizeof(float);
		/* beyond FLT_MAX the conversion is undefined: made inf explicitly */
		float fv = !isfinite(d) || fabs(d) <= FLT_MAX ? (float)d : (d > 0 ? INFINITY : -INFINITY);

		/* JSON has no infinity, but 1e999 (or 1e39 for a float) becomes
		 * one: a controller input that is never finite again */
		if (!nonfinite && (is_float ? !isfinite(fv) : !isfinite(d))) {
			vj_err(err, errsize, "%s: %.40s is beyond %s (not finite; --allow-nonfinite writes it)",
				what, v->text, t->name);
			return -1;
		}
		if (is_float)
			memcpy(p, &fv, sizeof(fv));
		else
			memcpy(p, &d, sizeof(d));
		return 0;
	}
	return vj_read_int(v, kind == VJ_BOOL ? VJ_UNSIGNED : kind, t->size, p, what, err, errsize);
}

long value_json_read(const ubx_node_t *nd, const ubx_type_t *t, const struct json *v, void *p,
	size_t max, int nonfinite, char *err, size_t errsize)
{
	memset(p, 0, max * t->size);
	return vj_read_elems(nd, t, v, p, max, "value", err, errsize, nonfinite);
}
