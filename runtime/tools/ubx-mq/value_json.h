/* value_json.h: message values <-> JSON, directed by the reflection of the registered types. */
#ifndef UBX_MQ_VALUE_JSON_H
#define UBX_MQ_VALUE_JSON_H

#include <stddef.h>
#include <stdio.h>

#include <ubx/ubx.h>

#include "json.h"

/* Writes len elements of type t at p: as an array, or, when len is 1 and
 * not as_array, as a plain value; char arrays as a string (up to the first
 * NUL). Basic types are
 * known by name (int, double, uint32_t, ...); struct types become objects by
 * their fields. Returns 0, or -1 with a message in err for a type it cannot
 * decode (an unknown basic type, a field of an unregistered type). */
int value_json_print(FILE *f, const ubx_node_t *nd, const ubx_type_t *t, const void *p, size_t len,
	int as_array, char *err, size_t errsize);

/* Fills p (room for max elements of t, zeroed first) from v: a number, a
 * string for char, an object for a struct (missing fields stay 0), or an
 * array of those. Returns the number of elements, or -1 with a message
 * naming the offending part ("field max: expected a number, got string") in
 * err for a value that does not fit the type, also for a number that is not
 * finite as its float or double (1e999) unless `nonfinite` is set. */
long value_json_read(const ubx_node_t *nd, const ubx_type_t *t, const struct json *v, void *p,
	size_t max, int nonfinite, char *err, size_t errsize);

#endif
