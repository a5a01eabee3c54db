/* blkcfg.c: config accessors shared by the standard blocks. */
#include "blkcfg.h"

#include <stdalign.h>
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

int blkcfg_dvec(const ubx_block_t *b, const char *name, double def, int required, double *out,
	size_t len)
{
	const double *v;
	long n = ubx_config_get_double(b, name, &v);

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
	for (size_t i = 0; i < len; i++)
		out[i] = n == 0 ? def : n == 1 ? v[0]
					       : v[i];
	return UBX_OK;
}

void *blkcfg_alloc_dvecs(const ubx_block_t *b, size_t head, size_t num_vecs, size_t *len, double **vecs,
	int *err)
{
	size_t off = (head + alignof(double) - 1) / alignof(double) * alignof(double);
	unsigned char *p;

	*err = blkcfg_count(b, "data_len", 1, len);
	if (*err)
		return NULL;
	p = calloc(1, off + num_vecs * *len * sizeof(double));
	if (!p) {
		*err = UBX_ENOMEM;
		return NULL;
	}
	*vecs = (double *)(void *)(p + off);
	return p;
}

void blkcfg_free_private(ubx_block_t *b)
{
	free(b->private_data);
	b->private_data = NULL;
}
