/* testutil.c: fixtures of the core's unit tests (see testutil.h). */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

ubx_node_t *test_node(const char *name, int with_testmod)
{
	char unique[64];
	ubx_node_t *nd;
	int err;

	snprintf(unique, sizeof(unique), "%s-%d", name, (int)getpid());
	nd = ubx_node_create(unique, &err);
	if (!nd) {
		fprintf(stderr, "ubx_node_create: %s\n", ubx_strerror(err));
		exit(1);
	}
	CHECK_RET(nd, ubx_node_add_module_dir(nd, UBX_TESTMOD_DIR), UBX_OK);
	CHECK_RET(nd, ubx_module_load(nd, "stdtypes"), UBX_OK);
	if (with_testmod)
		CHECK_RET(nd, ubx_module_load(nd, "testmod"), UBX_OK);
	return nd;
}

struct find {
	const char *needle;
	int found;
};

static void find_sink(void *ctx, int level, const char *src, const char *msg, const struct ubx_timespec *ts)
{
	struct find *f = ctx;

	if (strstr(msg, f->needle))
		f->found = 1;
}

int test_log_contains(ubx_node_t *nd, const char *needle)
{
	struct find f = { needle, 0 };

	ubx_log_drain(nd, find_sink, &f);
	return f.found;
}
