/* trig_config.h: reading a trigger's optional configs with their defaults. */
#ifndef UBX_TRIG_CONFIG_H
#define UBX_TRIG_CONFIG_H

#include <stddef.h>

#include <ubx/ubx.h>

/* Copies the single value of config `name` (of type `type_name`, `size`
 * bytes) to *out. Returns 1 when copied, 0 when the config is unset (*out is
 * untouched: it keeps the caller's default), or a negative ubx_err after
 * logging it (no such config, wrong type). */
int trig_config_scalar(const ubx_block_t *b, const char *name, const char *type_name, void *out,
	size_t size);

/* The value of char config `name` as a NUL-terminated copy in buf (at most
 * size bytes). Returns its length, 0 when unset or empty (buf = ""), or a
 * negative ubx_err after logging it (no such config, wrong type,
 * UBX_EOVERFLOW when it does not fit). */
long trig_config_string(const ubx_block_t *b, const char *name, char *buf, size_t size);

#endif
