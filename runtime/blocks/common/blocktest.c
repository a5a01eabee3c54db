/* blocktest.c: helpers for the tests of the standard blocks. */
#include "blocktest.h"

#include <errno.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/vfs.h>

void bt_fail(const char *file, int line, const char *fmt, ...)
{
	va_list ap;

	fprintf(stderr, "%s:%d: ", file, line);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	exit(1);
}

ubx_node_t *bt_node(const char *const *modules)
{
	static const char *const base[] = { "stdtypes", "lfds_cyclic" };
	int err = 0;
	ubx_node_t *nd = ubx_node_create("test", &err);

	if (!nd)
		bt_fail(__FILE__, __LINE__, "ubx_node_create: %s", ubx_strerror(err));
	for (size_t i = 0; i < 2; i++) {
		err = ubx_module_load(nd, base[i]);
		if (err)
			bt_fail(__FILE__, __LINE__, "load %s: %s", base[i], ubx_strerror(err));
	}
	for (; *modules; modules++) {
		err = ubx_module_load(nd, *modules);
		if (err)
			bt_fail(__FILE__, __LINE__, "load %s: %s", *modules, ubx_strerror(err));
	}
	return nd;
}

ubx_block_t *bt_block(ubx_node_t *nd, const char *type, const char *name)
{
	int err = 0;
	ubx_block_t *b = ubx_block_create(nd, type, name, &err);

	if (!b)
		bt_fail(__FILE__, __LINE__, "create %s %s: %s", type, name, ubx_strerror(err));
	return b;
}

void bt_set_str(ubx_block_t *b, const char *config, const char *s)
{
	int ret = ubx_config_set(b, config, s, strlen(s) + 1);

	if (ret)
		bt_fail(__FILE__, __LINE__, "%s.%s = '%s': %s", b->name, config, s, ubx_strerror(ret));
}

void bt_set_int(ubx_block_t *b, const char *config, long v)
{
	const ubx_config_t *c = ubx_config_get(b, config);
	union {
		int32_t i32;
		int64_t i64;
	} u;
	int ret;

	if (!c)
		bt_fail(__FILE__, __LINE__, "%s: no config %s", b->name, config);
	/* every integer type of stdtypes is 4 or 8 bytes wide here */
	if (c->type->size == sizeof(int32_t))
		u.i32 = (int32_t)v;
	else if (c->type->size == sizeof(int64_t))
		u.i64 = v;
	else
		bt_fail(__FILE__, __LINE__, "%s.%s: type %s is not a 4- or 8-byte integer", b->name, config,
			c->type->name);
	ret = ubx_config_set(b, config, &u, 1);
	if (ret)
		bt_fail(__FILE__, __LINE__, "%s.%s = %ld: %s", b->name, config, v, ubx_strerror(ret));
}

void bt_set_doubles(ubx_block_t *b, const char *config, const double *v, size_t n)
{
	int ret = ubx_config_set(b, config, v, n);

	if (ret)
		bt_fail(__FILE__, __LINE__, "%s.%s (%zu doubles): %s", b->name, config, n, ubx_strerror(ret));
}

void bt_run(ubx_block_t *b)
{
	int ret = ubx_block_init(b);

	if (!ret)
		ret = ubx_block_start(b);
	if (ret) {
		bt_log_contains(b->node, "");
		bt_fail(__FILE__, __LINE__, "init/start %s: %s", b->name, ubx_strerror(ret));
	}
}

ubx_block_t *bt_buffer(ubx_node_t *nd, const char *name, const char *type, long data_len,
	long buffer_len)
{
	ubx_block_t *b = bt_block(nd, "ubx/lfds_cyclic", name);

	bt_set_str(b, "type_name", type);
	bt_set_int(b, "data_len", data_len);
	bt_set_int(b, "buffer_len", buffer_len);
	bt_run(b);
	return b;
}

ubx_block_t *bt_partial_buffer(ubx_node_t *nd, const char *name, const char *type, long data_len,
	long buffer_len)
{
	ubx_block_t *b = bt_block(nd, "ubx/lfds_cyclic", name);

	bt_set_str(b, "type_name", type);
	bt_set_int(b, "data_len", data_len);
	bt_set_int(b, "buffer_len", buffer_len);
	bt_set_int(b, "allow_partial", 1);
	bt_run(b);
	return b;
}

/* The data descriptor of n elements of `type` at p. */
static ubx_data_t bt_data(ubx_block_t *buf, const char *type, const void *p, size_t n)
{
	ubx_data_t d = { .type = ubx_type_get(buf->node, type), .len = n, .ptr = (void *)(uintptr_t)p };

	if (!d.type)
		bt_fail(__FILE__, __LINE__, "unknown type %s", type);
	return d;
}

void bt_buffer_write(ubx_block_t *buf, const char *type, const void *src, size_t n)
{
	ubx_data_t d = bt_data(buf, type, src, n);

	buf->proto->write(buf, &d);
}

long bt_buffer_read(ubx_block_t *buf, const char *type, void *dst, size_t n)
{
	ubx_data_t d = bt_data(buf, type, dst, n);

	return buf->proto->read(buf, &d);
}

void bt_connect(ubx_block_t *b, const char *port, ubx_block_t *iblock)
{
	ubx_port_t *p = ubx_port_get(b, port);
	int ret;

	if (!p)
		bt_fail(__FILE__, __LINE__, "%s: no port %s", b->name, port);
	ret = p->out_type ? ubx_port_connect_out(p, iblock) : ubx_port_connect_in(p, iblock);
	if (ret)
		bt_fail(__FILE__, __LINE__, "connect %s.%s to %s: %s", b->name, port, iblock->name,
			ubx_strerror(ret));
}

struct bt_log_search {
	const char *needle;
	int found;
};

static void bt_log_sink(void *ctx, int level, const char *src, const char *msg,
	const struct ubx_timespec *ts)
{
	struct bt_log_search *s = ctx;

	fprintf(stderr, "log %d %s: %s\n", level, src, msg);
	if (strstr(msg, s->needle))
		s->found = 1;
}

int bt_log_contains(ubx_node_t *nd, const char *needle)
{
	struct bt_log_search s = { needle, 0 };

	ubx_log_drain(nd, bt_log_sink, &s);
	return s.found;
}

void bt_mqueue_require(void)
{
	struct statfs st;

	if (statfs("/dev/mqueue", &st) == 0 && st.f_type == 0x19800202) /* MQUEUE_MAGIC */
		return;
	bt_fail(__FILE__, __LINE__,
		"no mqueue file system at /dev/mqueue: run the test through "
		"runtime/tests/isolated.sh (as CTest does), which mounts one");
}
