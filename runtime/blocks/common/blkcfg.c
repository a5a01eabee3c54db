/* blkcfg.c: config accessors shared by the standard blocks. */
#include "blkcfg.h"

#include <stdalign.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

long blkcfg_string(const ubx_block_t *b, const char *name, char *buf, size_t size)
{
	const char *s;
	long len = ubx_config_get_char(b, name, &s);
	size_t n;

	if (len < 0) {
		ubx_err(b, "config %s: %s", name, ubx_strerror((int)len));
		return len;
	}
	n = len > 0 ? strlen(s) : 0;
	if (n >= size) {
		ubx_err(b, "config %s: longer than %zu characters", name, size - 1);
		return UBX_EOVERFLOW;
	}
	memcpy(buf, len > 0 ? s : "", n + 1);
	return (long)n;
}

int blkcfg_count(const ubx_block_t *b, const char *name, long def, size_t *out)
{
	const long *v;
	long len = ubx_config_get_long(b, name, &v);
	long n;

	if (len < 0) {
		ubx_err(b, "config %s: %s", name, ubx_strerror((int)len));
		return (int)len;
	}
	n = len > 0 ? *v : def;
	if (n < 1) {
		ubx_err(b, "config %s: %ld, expected a value >= 1", name, n);
		return UBX_ECONFIG_VALUE;
	}
	*out = (size_t)n;
	return UBX_OK;
}

int blkcfg_flag(const ubx_block_t *b, const char *name, int def, int *out)
{
	const uint32_t *v;
	long len = ubx_config_get_uint32(b, name, &v);
	uint32_t f;

	if (len < 0) {
		ubx_err(b, "config %s: %s", name, ubx_strerror((int)len));
		return (int)len;
	}
	f = len > 0 ? *v : (uint32_t)def;
	if (f > 1) {
		ubx_err(b, "config %s: %u, expected 0 or 1", name, f);
		return UBX_ECONFIG_VALUE;
	}
	*out = (int)f;
	return UBX_OK;
}

int blkcfg_vec(const ubx_block_t *b, const char *name, const char *type_name, size_t size,
	const void *def, int required, void *out, size_t len)
{
	const void *v = NULL;
	long n = ubx_config_data(b, name, type_name, &v);
	unsigned char *o = out;

	if (n < 0) {
		ubx_err(b, "config %s: %s", name, ubx_strerror((int)n));
		return (int)n;
	}
	if (n == 0 && required) {
		ubx_err(b, "config %s: required, not set", name);
		return UBX_ECONFIG_UNSET;
	}
	if (n > 1 && (size_t)n != len) {
		ubx_err(b, "config %s: %ld values, expected 1 or data_len (%zu)", name, n, len);
		return UBX_ECONFIG_LEN;
	}
	if (n > 1) {
		memcpy(out, v, len * size);
		return UBX_OK;
	}
	for (size_t i = 0; i < len; i++) {
		if (n == 1)
			memcpy(o + i * size, v, size);
		else if (def)
			memcpy(o + i * size, def, size);
		else
			memset(o + i * size, 0, size);
	}
	return UBX_OK;
}

int blkcfg_dvec(const ubx_block_t *b, const char *name, double def, int required, double *out,
	size_t len)
{
	return blkcfg_vec(b, name, "double", sizeof(double), &def, required, out, len);
}

void *blkcfg_alloc_vecs(const ubx_block_t *b, size_t head, size_t size, size_t num_vecs, size_t *len,
	void **vecs, int *err)
{
	const size_t align = alignof(max_align_t);
	size_t off = (head + align - 1) / align * align;
	unsigned char *p;

	*err = blkcfg_count(b, "data_len", 1, len);
	if (*err)
		return NULL;
	if (*len > (SIZE_MAX - off) / (num_vecs * size)) {
		ubx_err(b, "config data_len: %zu, too large", *len);
		*err = UBX_ECONFIG_VALUE;
		return NULL;
	}
	p = calloc(1, off + num_vecs * *len * size);
	if (!p) {
		*err = UBX_ENOMEM;
		return NULL;
	}
	*vecs = p + off;
	return p;
}

void *blkcfg_alloc_dvecs(const ubx_block_t *b, size_t head, size_t num_vecs, size_t *len, double **vecs,
	int *err)
{
	void *v = NULL;
	void *p = blkcfg_alloc_vecs(b, head, sizeof(double), num_vecs, len, &v, err);

	*vecs = v;
	return p;
}

void blkcfg_free_private(ubx_block_t *b)
{
	free(b->private_data);
	b->private_data = NULL;
}
