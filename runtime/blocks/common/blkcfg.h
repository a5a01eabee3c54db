/* blkcfg.h: config accessors shared by the standard blocks (strings, counts, flags, double vectors). */
#ifndef UBX_BLKCFG_H
#define UBX_BLKCFG_H

#include <stddef.h>

#include <ubx/block.h>

/* Copies the char config `name` into buf (size bytes) as a C string.
 * Returns its length, 0 when unset, or a negative ubx_err (logged): the
 * error of ubx_config_get_char, UBX_EOVERFLOW when it does not fit. */
long blkcfg_string(const ubx_block_t *b, const char *name, char *buf, size_t size);

/* The long config `name` as a count: `def` when unset. Fails (logged) with
 * UBX_ECONFIG_VALUE when the value is < 1, or the error of
 * ubx_config_get_long. */
int blkcfg_count(const ubx_block_t *b, const char *name, long def, size_t *out);

/* A uint32_t flag config (0/1): `def` when unset; fails (logged) with
 * UBX_ECONFIG_VALUE for anything but 0 or 1. */
int blkcfg_flag(const ubx_block_t *b, const char *name, int def, int *out);

/* Fills out[0..len) (elements of `size` bytes) from the config `name` of
 * type `type_name`: unset gives *def in every element (all bytes zero when
 * def is NULL; UBX_ECONFIG_UNSET when `required`); one value is used for
 * every element; `len` values are copied. Any other length fails with
 * UBX_ECONFIG_LEN. Failures are logged and leave out unchanged. */
int blkcfg_vec(const ubx_block_t *b, const char *name, const char *type_name, size_t size,
	const void *def, int required, void *out, size_t len);

/* blkcfg_vec for a double config. */
int blkcfg_dvec(const ubx_block_t *b, const char *name, double def, int required, double *out,
	size_t len);

/* The private data of a block of vectors: reads data_len (as blkcfg_count,
 * default 1) into *len, then makes one zeroed allocation of `head` bytes
 * (its info struct) followed by num_vecs arrays of *len elements of `size`
 * bytes, the first stored in *vecs (aligned for any type). Returns NULL
 * with *err set (the logged config error, or UBX_ENOMEM). Freed by
 * blkcfg_free_private. */
void *blkcfg_alloc_vecs(const ubx_block_t *b, size_t head, size_t size, size_t num_vecs, size_t *len,
	void **vecs, int *err);

/* blkcfg_alloc_vecs for vectors of doubles. */
void *blkcfg_alloc_dvecs(const ubx_block_t *b, size_t head, size_t num_vecs, size_t *len, double **vecs,
	int *err);

/* The cleanup hook of blocks whose private data is one allocation: frees
 * it. */
void blkcfg_free_private(ubx_block_t *b);

#endif
