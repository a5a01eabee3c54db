/* test_util.c: what the trigger and ring tests share: checks, node set-up, the probe journal, the log. */
#include "test_util.h"

#include <dlfcn.h>
#include <string.h>

ubx_node_t *tu_node(const char *const *modules)
{
	int err = 0;
	ubx_node_t *nd = ubx_node_create("test", &err);

	if (!nd) {
		fprintf(stderr, "ubx_node_create: %s\n", ubx_strerror(err));
		exit(1);
	}
	ubx_node_set_loglevel(nd, UBX_LOGLEVEL_DEBUG); /* tests look for info messages */
	CHECK_OK(ubx_module_load(nd, "stdtypes"));
	for (; *modules; modules++)
		CHECK_OK(ubx_module_load(nd, *modules));
	CHECK_OK(ubx_module_load(nd, PROBE_PATH));
	return nd;
}

ubx_block_t *tu_block(ubx_node_t *nd, const char *type, const char *name)
{
	int err = 0;
	ubx_block_t *b = ubx_block_create(nd, type, name, &err);

	if (!b) {
		fprintf(stderr, "ubx_block_create(%s, %s): %s\n", type, name, ubx_strerror(err));
		exit(1);
	}
	return b;
}

ubx_block_t *tu_probe(ubx_node_t *nd, const char *name, int id)
{
	ubx_block_t *b = tu_block(nd, "test/probe", name);

	CHECK_OK(ubx_config_set(b, "id", &id, 1));
	return b;
}

void tu_set_str(ubx_block_t *b, const char *name, const char *s)
{
	CHECK_OK(ubx_config_set(b, name, s, strlen(s) + 1));
}

struct probe_journal *tu_journal_reset(void)
{
	void *h = dlopen(PROBE_PATH, RTLD_NOW | RTLD_NOLOAD);
	struct probe_journal *j = h ? dlsym(h, PROBE_JOURNAL_SYMBOL) : NULL;

	CHECK(j != NULL);
	dlclose(h); /* the node keeps it loaded */
	atomic_store(&j->count, 0);
	return j;
}

struct log_search {
	const char *needle;
	int found;
};

static void log_sink(void *ctx, int level, const char *src, const char *msg,
	const struct ubx_timespec *ts)
{
	struct log_search *s = ctx;

	fprintf(stderr, "  log[%d] %s: %s\n", level, src, msg);
	if (s->needle && strstr(msg, s->needle))
		s->found = 1;
}

int tu_log_has(ubx_node_t *nd, const char *needle)
{
	struct log_search s = { needle, 0 };

	ubx_log_drain(nd, log_sink, &s);
	return s.found;
}
