/* bench_util.c: what the trigger and ring benchmark programs share: dying with a message, node set-up. */
#include "bench_util.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void bench_die(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	exit(1);
}

void bench_must(int r, const char *what)
{
	if (r != 0)
		bench_die("%s: %s", what, ubx_strerror(r));
}

ubx_node_t *bench_node(const char *const *modules)
{
	int err = 0;
	ubx_node_t *nd = ubx_node_create("bench", &err);

	if (!nd)
		bench_die("ubx_node_create: %s", ubx_strerror(err));
	for (; *modules; modules++)
		if ((err = ubx_module_load(nd, *modules)) != 0)
			bench_die("loading module %s: %s", *modules, ubx_strerror(err));
	return nd;
}

ubx_block_t *bench_block(ubx_node_t *nd, const char *type, const char *name)
{
	int err = 0;
	ubx_block_t *b = ubx_block_create(nd, type, name, &err);

	if (!b)
		bench_die("ubx_block_create(%s, %s): %s", type, name, ubx_strerror(err));
	return b;
}
