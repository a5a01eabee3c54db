/* blkcfg.h: config accessors shared by the standard blocks (strings, lengths, double vectors). */
#ifndef UBX_BLKCFG_H
#define UBX_BLKCFG_H

#include <stddef.h>

#include <ubx/ubx.h>

/* Logs an error of block b (level ERR, the block's name as source). */
#define blkcfg_err(b, ...) ubx_log((b)->node, UBX_LOGLEVEL_ERR, (b)->name, __VA_ARGS__)

/* Copies the char config `name` into buf as a NUL-terminated string (the
 * config may or may not carry its own NUL). Returns its length, 0 when unset,
 * or a negative ubx_err (UBX_EOVERFLOW when it does not fit in size bytes,
 * logged). */
long blkcfg_string(ubx_block_t *b, const char *name, char *buf, size_t size);

/* The integer (type "long") config `name` as a count: `def` when unset.
 * Fails with UBX_ECONFIG_VALUE (logged) when the value is < 1, and with the
 * ubx_err of ubx_config_data when the config is missing or of another type. */
int blkcfg_count(ubx_block_t *b, const char *name, long def, size_t *out);

/* A uint32_t flag config (0/1): `def` when unset; UBX_ECONFIG_VALUE (logged)
 * for anything but 0 or 1. */
int blkcfg_flag(ubx_block_t *b, const char *name, int def, int *out);

/* Fills out[0..len) from the double config `name`: unset gives `def` in
 * every element (or UBX_ECONFIG_UNSET, logged, when `required`); one value is
 * used for every element; `len` values are copied. Any other length fails
 * with UBX_ECONFIG_LEN (logged) and leaves out unchanged. */
int blkcfg_dvec(ubx_block_t *b, const char *name, double def, int required, double *out,
		size_t len);

#endif
