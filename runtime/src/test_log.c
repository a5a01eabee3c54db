/* test_log.c: the log ring with real writer threads and a concurrent
 * reader: order per writer, no torn messages, exact drop accounting; and a
 * reader attached through shared memory, as ubx-log is. */
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define RING_SLOTS 1024 /* log.c's geometry, part of the ring format */
#define NUM_WRITERS 4
#define PER_WRITER 20000

struct seq_check {
	long next; /* single writer: the index expected next */
	size_t count;
	long last[NUM_WRITERS]; /* threads: last index seen per writer */
	int bad;
};

/* The filler of message i: a letter run anyone can recompute, so a message
 * mixed from two writes shows. */
static void filler(char *buf, size_t size, long i)
{
	size_t n = 20 + (size_t)(i % 50);

	if (n >= size)
		n = size - 1;
	memset(buf, 'a' + (int)(i % 26), n);
	buf[n] = '\0';
}

static void single_sink(void *ctx, int level, const char *src, const char *msg, const struct ubx_timespec *ts)
{
	struct seq_check *c = ctx;
	long i;

	if (sscanf(msg, "m %ld", &i) != 1 || i != c->next || strcmp(src, "single") != 0 ||
		level != UBX_LOGLEVEL_INFO || ts->sec == 0)
		c->bad++;
	c->next = i + 1;
	c->count++;
}

static void test_in_order_and_lapped(void)
{
	ubx_node_t *nd = test_node("log-order", 0);
	struct seq_check c = { 0 };
	long i;

	test_log_contains(nd, ""); /* drop the load messages */
	c.next = 0;
	for (i = 0; i < 1000; i++)
		ubx_log(nd, UBX_LOGLEVEL_INFO, "single", "m %ld", i);
	CHECK(ubx_log_drain(nd, single_sink, &c) == 1000);
	CHECK(c.count == 1000 && c.bad == 0 && ubx_log_dropped(nd) == 0);
	CHECK(ubx_log_drain(nd, single_sink, &c) == 0);

	/* 3000 more without draining: the ring keeps the newest RING_SLOTS. */
	for (i = 1000; i < 4000; i++)
		ubx_log(nd, UBX_LOGLEVEL_INFO, "single", "m %ld", i);
	c.next = 4000 - RING_SLOTS;
	c.count = 0;
	CHECK(ubx_log_drain(nd, single_sink, &c) == RING_SLOTS);
	CHECK(c.bad == 0 && c.next == 4000);
	CHECK(ubx_log_dropped(nd) == 3000 - RING_SLOTS);

	/* Above the node's level: dropped before formatting, not counted. */
	ubx_node_set_loglevel(nd, UBX_LOGLEVEL_WARN);
	CHECK(ubx_node_loglevel(nd) == UBX_LOGLEVEL_WARN);
	ubx_log(nd, UBX_LOGLEVEL_INFO, "single", "m %d", 1);
	CHECK(ubx_log_drain(nd, single_sink, &c) == 0 && ubx_log_dropped(nd) == 3000 - RING_SLOTS);
	ubx_node_destroy(nd);
}

struct writer {
	ubx_node_t *nd;
	int id;
};

static void *writer_main(void *arg)
{
	const struct writer *w = arg;
	char src[8], fill[80];
	long i;

	snprintf(src, sizeof(src), "w%d", w->id);
	for (i = 0; i < PER_WRITER; i++) {
		filler(fill, sizeof(fill), i);
		ubx_log(w->nd, UBX_LOGLEVEL_NOTICE, src, "w%d %ld %s", w->id, i, fill);
	}
	return NULL;
}

static void thread_sink(void *ctx, int level, const char *src, const char *msg, const struct ubx_timespec *ts)
{
	struct seq_check *c = ctx;
	char fill[80], expect[80], want_src[8];
	int id;
	long i;

	c->count++;
	if (sscanf(msg, "w%d %ld %79s", &id, &i, fill) != 3 || id < 0 || id >= NUM_WRITERS) {
		c->bad++;
		return;
	}
	filler(expect, sizeof(expect), i);
	snprintf(want_src, sizeof(want_src), "w%d", id);
	if (strcmp(fill, expect) != 0 || strcmp(src, want_src) != 0 || i <= c->last[id] ||
		level != UBX_LOGLEVEL_NOTICE)
		c->bad++;
	c->last[id] = i;
}

static atomic_int writers_done;

static void *reader_main(void *arg)
{
	ubx_node_t *nd = arg;
	struct seq_check *c = calloc(1, sizeof(*c));
	int i;

	CHECK(c);
	for (i = 0; i < NUM_WRITERS; i++)
		c->last[i] = -1;
	while (!atomic_load(&writers_done))
		ubx_log_drain(nd, thread_sink, c);
	ubx_log_drain(nd, thread_sink, c);
	return c;
}

/* Writers against two drainer threads sharing the node's reader position:
 * each message reaches exactly one of them, in order per writer. */
static void test_threads(void)
{
	ubx_node_t *nd = test_node("log-threads", 0);
	pthread_t writers[NUM_WRITERS], readers[2];
	struct writer w[NUM_WRITERS];
	size_t delivered = 0;
	void *res;
	int i;

	test_log_contains(nd, "");
	atomic_store(&writers_done, 0);
	for (i = 0; i < 2; i++)
		CHECK(pthread_create(&readers[i], NULL, reader_main, nd) == 0);
	for (i = 0; i < NUM_WRITERS; i++) {
		w[i].nd = nd;
		w[i].id = i;
		CHECK(pthread_create(&writers[i], NULL, writer_main, &w[i]) == 0);
	}
	for (i = 0; i < NUM_WRITERS; i++)
		CHECK(pthread_join(writers[i], NULL) == 0);
	atomic_store(&writers_done, 1);
	for (i = 0; i < 2; i++) {
		struct seq_check *c;

		CHECK(pthread_join(readers[i], &res) == 0);
		c = res;
		CHECK(c->bad == 0);
		delivered += c->count;
		free(c);
	}
	printf("threads: %zu delivered, %lu dropped of %d\n", delivered, ubx_log_dropped(nd),
		NUM_WRITERS * PER_WRITER);
	CHECK(delivered + ubx_log_dropped(nd) == (size_t)NUM_WRITERS * PER_WRITER);
	CHECK(delivered >= RING_SLOTS / 2); /* the final drains alone find most of a ring-full */
	ubx_node_destroy(nd);
}

static void ext_sink(void *ctx, int level, const char *src, const char *msg, const struct ubx_timespec *ts)
{
	struct seq_check *c = ctx;

	if (strcmp(src, "ext") == 0 && strlen(msg) == 423 && msg[0] == 'x') /* truncated to the slot */
		c->count++;
	else if (strcmp(src, "ext") == 0)
		c->bad++;
}

static void test_external_reader(void)
{
	ubx_node_t *nd = test_node("log-ext", 0);
	struct seq_check c = { 0 };
	char big[1000];
	ubx_log_ring_t *r, *by_node;
	int err;

	memset(big, 'x', sizeof(big) - 1);
	big[sizeof(big) - 1] = '\0';
	CHECK(strncmp(ubx_node_log_shm(nd), "/ubx-log-log-ext-", 17) == 0);
	ubx_log(nd, UBX_LOGLEVEL_ERR, "ext", "%s", big);
	r = ubx_log_ring_open(ubx_node_log_shm(nd), &err);
	CHECK(r && err == UBX_OK);
	by_node = ubx_log_ring_open(ubx_node_name(nd), &err);
	CHECK(by_node && strcmp(ubx_log_ring_node(by_node), ubx_node_name(nd)) == 0);
	CHECK(ubx_log_ring_alive(r));
	/* A new reader sees what the ring holds, independently of others. */
	ubx_log_ring_drain(r, ext_sink, &c);
	CHECK(c.count == 1 && c.bad == 0);
	ubx_log(nd, UBX_LOGLEVEL_ERR, "ext", "%s", big);
	ubx_log_ring_drain(r, ext_sink, &c);
	ubx_log_ring_drain(by_node, ext_sink, &c);
	CHECK(c.count == 4 && c.bad == 0 && ubx_log_ring_dropped(r) == 0);
	ubx_log_ring_close(r);
	ubx_log_ring_close(by_node);

	/* A second node of the same name gets its own ring. */
	{
		ubx_node_t *twin = ubx_node_create(ubx_node_name(nd), &err);

		CHECK(twin && strcmp(ubx_node_log_shm(twin), ubx_node_log_shm(nd)) != 0);
		ubx_node_destroy(twin);
	}
	CHECK(ubx_log_ring_open("no-such-node-anywhere", &err) == NULL && err == UBX_ENOENT);
	ubx_node_destroy(nd);
}

int main(void)
{
	test_in_order_and_lapped();
	test_external_reader();
	test_threads();
	return 0;
}
