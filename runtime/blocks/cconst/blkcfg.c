/* blkcfg.c: config accessors shared by the standard blocks. */
#include "blkcfg.h"

#include <stdint.h>
#include <string.h>

long blkcfg_string(ubx_block_t *b, const char *name, char *buf, size_t size)
{
	const void *ptr;
	long len = ubx_config_data(b, name, "char", &ptr);
	size_t n;

	if (len < 0) {
		blkcfg_err(b, "config %s: %s", name, ubx_strerror((int)len));
		return len;
	}
	/* a value set from Lua may or may not include the terminating NUL */
	n = strnlen((const char *)ptr, (size_t)len);
	if (n >= size) {
		blkcfg_err(b, "config %s: longer than %zu characters", name, size - 1);
		return UBX_EOVERFLOW;
	}
	memcpy(buf, ptr, n);
	buf[n] = '\0';
	return (long)n;
}

int blkcfg_count(ubx_block_t *b, const char *name, long def, size_t *out)
{
	const void *ptr;
	long len = ubx_config_data(b, name, "long", &ptr);
	long v;

	if (len < 0) {
		blkcfg_err(b, "config %s: %s", name, ubx_strerror((int)len));
		return (int)len;
	}
	v = len > 0 ? *(const long *)ptr : def;
	if (v < 1) {
		blkcfg_err(b, "config %s: %ld, expected a value >= 1", name, v);
		return UBX_ECONFIG_VALUE;
	}
	*out = (size_t)v;
	return UBX_OK;
}

int blkcfg_flag(ubx_block_t *b, const char *name, int def, int *out)
{
	const void *ptr;
	long len = ubx_config_data(b, name, "uint32_t", &ptr);
	uint32_t v;

	if (len < 0) {
		blkcfg_err(b, "config %s: %s", name, ubx_strerror((int)len));
		return (int)len;
	}
	v = len > 0 ? *(const uint32_t *)ptr : (uint32_t)def;
	if (v > 1) {
		blkcfg_err(b, "config %s: %u, expected 0 or 1", name, v);
		return UBX_ECONFIG_VALUE;
	}
	*out = (int)v;
	return UBX_OK;
}

int blkcfg_dvec(ubx_block_t *b, const char *name, double def, int required, double *out,
		size_t len)
{
	const void *ptr;
	long n = ubx_config_data(b, name, "double", &ptr);
	const double *v = ptr;

	if (n < 0) {
		blkcfg_err(b, "config %s: %s", name, ubx_strerror((int)n));
		return (int)n;
	}
	if (n == 0 && required) {
		blkcfg_err(b, "config %s: required, not set", name);
		return UBX_ECONFIG_UNSET;
	}
	if (n > 1 && (size_t)n != len) {
		blkcfg_err(b, "config %s: %ld values, expected 1 or data_len (%zu)", name, n, len);
		return UBX_ECONFIG_LEN;
	}
	for (size_t i = 0; i < len; i++)
		out[i] = n == 0 ? def : n == 1 ? v[0] : v[i];
	return UBX_OK;
}
