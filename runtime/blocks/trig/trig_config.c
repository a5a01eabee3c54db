/* trig_config.c: reading a trigger's optional configs with their defaults. */
#include "trig_config.h"

#include <string.h>

#include <ubx/block.h>

int trig_config_scalar(const ubx_block_t *b, const char *name, const char *type_name, void *out,
	size_t size)
{
	const void *ptr;
	long len = ubx_config_data(b, name, type_name, &ptr);

	if (len < 0) {
		ubx_err(b, "config %s (%s expected): %s", name,
			type_name, ubx_strerror((int)len));
		return (int)len;
	}
	if (len == 0)
		return 0;
	memcpy(out, ptr, size);
	return 1;
}

long trig_config_string(const ubx_block_t *b, const char *name, char *buf, size_t size)
{
	const void *ptr;
	long len = ubx_config_data(b, name, "char", &ptr);
	size_t n;

	buf[0] = '\0';
	if (len < 0) {
		ubx_err(b, "config %s (char expected): %s", name,
			ubx_strerror((int)len));
		return len;
	}
	if (len == 0)
		return 0;
	n = strnlen(ptr, (size_t)len);
	if (n >= size) {
		ubx_err(b, "config %s: value of %zu characters, at most %zu expected", name, n, size - 1);
		return UBX_EOVERFLOW;
	}
	memcpy(buf, ptr, n);
	buf[n] = '\0';
	return (long)n;
}
