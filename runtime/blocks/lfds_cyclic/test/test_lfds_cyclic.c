/* test_lfds_cyclic.c: ubx/lfds_cyclic: order, overwrite and drop counting, partial policy, two-thread stress. */
#include <limits.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

static const char *const modules[] = { "lfds_cyclic", NULL };

/* An initialised and started ring of buffer_len x data_len x type. */
static ubx_block_t *ring_new(ubx_node_t *nd, const char *name, const char *type, long data_len,
	long buffer_len, int allow_partial)
{
	ubx_block_t *q = tu_block(nd, "ubx/lfds_cyclic", name);

	tu_set_str(q, "type_name", type);
	CHECK_OK(ubx_config_set(q, "data_len", &data_len, 1));
	CHECK_OK(ubx_config_set(q, "buffer_len", &buffer_len, 1));
	CHECK_OK(ubx_config_set(q, "allow_partial", &allow_partial, 1));
	CHECK_OK(ubx_block_init(q));
	CHECK_OK(ubx_block_start(q));
	return q;
}

/* Writes and reads as a port does: through the iblock's hooks. */
static void ring_write(ubx_block_t *q, const char *type, const void *ptr, size_t len)
{
	ubx_data_t d = { ubx_type_get(q->node, type), len, (void *)(uintptr_t)ptr };
	q->proto->write(q, &d);
}

static long ring_read(ubx_block_t *q, const char *type, void *ptr, size_t len)
{
	ubx_data_t d = { ubx_type_get(q->node, type), len, ptr };
	return q->proto->read(q, &d);
}

/* Port overruns of q into a one-sample ring: its latest value. */
static ubx_block_t *overruns_sink(ubx_node_t *nd, ubx_block_t *q)
{
	ubx_block_t *s = ring_new(nd, "overruns", "unsigned long", 1, 1, 0);

	int active = q->state == UBX_STATE_ACTIVE;

	if (active) /* ports connect only while their block is inactive */
		CHECK_OK(ubx_block_stop(q));
	CHECK_OK(ubx_port_connect_out(ubx_port_get(q, "overruns"), s));
	if (active)
		CHECK_OK(ubx_block_start(q));
	return s;
}

/* The latest value on port overruns (0 when none was written). */
static unsigned long overruns(ubx_block_t *sink)
{
	unsigned long v = 0;
	return ring_read(sink, "unsigned long", &v, 1) == 1 ? v : 0;
}

/* The reader counts the samples it passes; the count reaches port overruns
 * with the next write, or on stop: stop and start q, then look. */
static unsigned long overruns_synced(ubx_block_t *q, ubx_block_t *sink)
{
	CHECK_OK(ubx_block_stop(q));
	CHECK_OK(ubx_block_start(q));
	return overruns(sink);
}

/* Reads are in write order; a full ring overwrites its oldest sample, the
 * reader counts what it missed; an empty ring reads 0. */
static void test_fill_overflow(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *q = ring_new(nd, "q", "int", 1, 4, 0);
	ubx_block_t *sink = overruns_sink(nd, q);
	int v;

	CHECK(ring_read(q, "int", &v, 1) == 0);
	for (int i = 1; i <= 4; i++)
		ring_write(q, "int", &i, 1);
	for (int i = 1; i <= 4; i++) {
		CHECK(ring_read(q, "int", &v, 1) == 1);
		CHECK(v == i);
	}
	CHECK(ring_read(q, "int", &v, 1) == 0);
	CHECK(overruns(sink) == 0);

	for (int i = 1; i <= 6; i++)
		ring_write(q, "int", &i, 1);
	for (int i = 3; i <= 6; i++) {
		CHECK(ring_read(q, "int", &v, 1) == 1);
		CHECK(v == i);
	}
	CHECK(ring_read(q, "int", &v, 1) == 0);
	CHECK(overruns_synced(q, sink) == 2);

	/* Lapped several times: the last 4 remain; the count reaches the
	 * port with the next write. */
	for (int i = 1; i <= 21; i++)
		ring_write(q, "int", &i, 1);
	for (int i = 18; i <= 21; i++) {
		CHECK(ring_read(q, "int", &v, 1) == 1);
		CHECK(v == i);
	}
	CHECK(ring_read(q, "int", &v, 1) == 0);
	v = 22;
	ring_write(q, "int", &v, 1);
	CHECK(overruns(sink) == 2 + 17);
	ubx_node_destroy(nd);
}

/* buffer_len 1 (the default): a reader always gets the newest sample. */
static void test_latest_value(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *q = tu_block(nd, "ubx/lfds_cyclic", "q");
	ubx_block_t *sink;
	double v;

	tu_set_str(q, "type_name", "double");
	CHECK_OK(ubx_block_init(q));
	CHECK_OK(ubx_block_start(q));
	sink = overruns_sink(nd, q);
	for (int i = 1; i <= 3; i++) {
		v = i * 0.5;
		ring_write(q, "double", &v, 1);
	}
	CHECK(ring_read(q, "double", &v, 1) == 1 && v == 1.5);
	CHECK(ring_read(q, "double", &v, 1) == 0);
	CHECK(overruns_synced(q, sink) == 2);
	ubx_node_destroy(nd);
}

/* allow_partial 0: a write or read of another length (or type) is refused
 * and counted, the ring unchanged. 1: shorter writes, any read length. */
static void test_partial(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *q = ring_new(nd, "q", "int", 4, 4, 0);
	ubx_block_t *qp = ring_new(nd, "qp", "int", 4, 4, 1);
	ubx_block_t *sink = overruns_sink(nd, q);
	int a[5] = { 1, 2, 3, 4, 5 }, b[5];
	double dbl[4] = { 0 };

	ring_write(q, "int", a, 2);
	CHECK(overruns(sink) == 1);
	ring_write(q, "int", a, 5);
	CHECK(overruns(sink) == 2);
	ring_write(q, "double", dbl, 4);
	CHECK(overruns(sink) == 3);
	CHECK(ring_read(q, "int", b, 4) == 0); /* none of them got in */
	CHECK(tu_log_has(nd, "write of 2 x int refused (4 x int expected)"));
	ring_write(q, "int", a, 4);
	CHECK(ring_read(q, "int", b, 2) == UBX_EPORT_LEN);
	CHECK(ring_read(q, "double", dbl, 4) == UBX_EINVALID_TYPE);
	CHECK(tu_log_has(nd, "read of 2 x int refused"));
	memset(b, 0, sizeof(b));
	CHECK(ring_read(q, "int", b, 4) == 4); /* still there */
	CHECK(memcmp(a, b, 4 * sizeof(int)) == 0);

	ring_write(qp, "int", a, 2);
	memset(b, 0, sizeof(b));
	CHECK(ring_read(qp, "int", b, 4) == 2);
	CHECK(b[0] == 1 && b[1] == 2 && b[2] == 0);
	ring_write(qp, "int", a, 4);
	CHECK(ring_read(qp, "int", b, 3) == 3); /* cut off, and consumed */
	CHECK(ring_read(qp, "int", b, 4) == 0);
	ring_write(qp, "int", a, 5); /* more than a sample: never fits */
	CHECK(ring_read(qp, "int", b, 4) == 0);

	/* Byte-sized samples of every length up to 20 (the small-copy paths),
	 * each with other bytes than the one before, so a byte left unwritten
	 * shows (the slots are reused). */
	ubx_block_t *qc = ring_new(nd, "qc", "char", 20, 2, 1);
	for (size_t n = 1; n <= 20; n++) {
		char in[21] = { 0 }, got[21] = { 0 };
		for (size_t i = 0; i < n; i++)
			in[i] = (char)('a' + (i * 7 + n) % 26);
		ring_write(qc, "char", in, n);
		CHECK(ring_read(qc, "char", got, 20) == (long)n);
		CHECK(memcmp(in, got, n) == 0 && got[n] == 0);
	}
	ubx_node_destroy(nd);
}

/* Bad configs fail init, naming the config. */
static void test_config_errors(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *q = tu_block(nd, "ubx/lfds_cyclic", "q");
	long zero = 0, neg = -3, one = 1, huge = LONG_MAX;

	CHECK(ubx_block_init(q) != 0); /* type_name is required */
	tu_set_str(q, "type_name", "struct nonesuch");
	CHECK(ubx_block_init(q) != 0);
	CHECK(tu_log_has(nd, "type \"struct nonesuch\" is not registered"));
	tu_set_str(q, "type_name", "int");
	CHECK_OK(ubx_config_set(q, "buffer_len", &zero, 1));
	CHECK(ubx_block_init(q) != 0);
	CHECK(tu_log_has(nd, "config 'buffer_len': 0, expected 1..1073741824"));
	{
		long over = (1L << 30) + 1; /* one past the ring's largest */

		CHECK_OK(ubx_config_set(q, "buffer_len", &over, 1));
		CHECK(ubx_block_init(q) != 0);
		CHECK(tu_log_has(nd, "config 'buffer_len': 1073741825, expected 1..1073741824"));
	}
	CHECK_OK(ubx_config_set(q, "buffer_len", &one, 1));
	CHECK_OK(ubx_config_set(q, "data_len", &neg, 1));
	CHECK(ubx_block_init(q) != 0);
	CHECK(tu_log_has(nd, "config 'data_len': -3, expected >= 1"));
	/* more elements than a sample's bytes can count: the block's own bound */
	CHECK_OK(ubx_config_set(q, "data_len", &huge, 1));
	CHECK(ubx_block_init(q) != 0);
	CHECK(tu_log_has(nd, "config 'data_len': 9223372036854775807, expected 1..1152921504606846975"));
	CHECK(q->state == UBX_STATE_PREINIT);
	CHECK_OK(ubx_config_set(q, "data_len", &one, 1));
	CHECK_OK(ubx_block_init(q));
	ubx_node_destroy(nd);
}

/* Through real ports: out -> ring -> in. */
static void test_ports(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *src = tu_probe(nd, "src", 1), *dst = tu_probe(nd, "dst", 2);
	ubx_block_t *q = ring_new(nd, "q", "int", 1, 2, 0);
	int v = 42, got = 0;

	CHECK_OK(ubx_ports_connect(ubx_port_get(src, "out"), ubx_port_get(dst, "in"), q));
	CHECK(ubx_port_read(ubx_port_get(dst, "in"), &got, 1) == 0);
	ubx_port_write(ubx_port_get(src, "out"), &v, 1);
	CHECK(ubx_port_read(ubx_port_get(dst, "in"), &got, 1) == 1 && got == 42);
	ubx_node_destroy(nd);
}

#define STRESS_SAMPLES 300000
#define STRESS_LEN 4

struct stress {
	ubx_block_t *q;
	long window; /* > 0: the producer stays at most this far ahead of the reader */
	atomic_int done;
	atomic_long received;
};

static void *stress_producer(void *arg)
{
	struct stress *s = arg;
	uint64_t v[STRESS_LEN];

	for (uint64_t seq = 0; seq < STRESS_SAMPLES; seq++) {
		while (s->window && (long)seq - atomic_load(&s->received) >= s->window)
			;
		for (int i = 0; i < STRESS_LEN; i++)
			v[i] = seq;
		ring_write(s->q, "uint64_t", v, STRESS_LEN);
	}
	atomic_store(&s->done, 1);
	return NULL;
}

/* Two threads: every sample arrives whole and in order, or is counted as
 * dropped, exactly. Paced (the producer never a ring ahead): none dropped. */
static void stress(long buffer_len, int paced)
{
	ubx_node_t *nd = tu_node(modules);
	struct stress s = { ring_new(nd, "q", "uint64_t", STRESS_LEN, buffer_len, 0),
		paced ? buffer_len : 0, 0, 0 };
	ubx_block_t *sink = overruns_sink(nd, s.q);
	uint64_t v[STRESS_LEN], received = 0, gaps = 0;
	int64_t last = -1;
	pthread_t th;

	CHECK(pthread_create(&th, NULL, stress_producer, &s) == 0);
	for (;;) {
		int done = atomic_load(&s.done);
		long n = ring_read(s.q, "uint64_t", v, STRESS_LEN);
		if (n == 0) {
			if (done)
				break;
			continue;
		}
		CHECK(n == STRESS_LEN);
		for (int i = 1; i < STRESS_LEN; i++)
			CHECK(v[i] == v[0]); /* never torn */
		CHECK((int64_t)v[0] > last);
		gaps += v[0] - (uint64_t)(last + 1);
		last = (int64_t)v[0];
		atomic_store(&s.received, (long)++received);
	}
	CHECK(pthread_join(th, NULL) == 0);
	gaps += STRESS_SAMPLES - (uint64_t)(last + 1);
	CHECK_OK(ubx_block_stop(s.q)); /* reports the reader's last drops */
	unsigned long dropped = overruns(sink);
	printf("stress buffer_len %ld%s: %llu received, %lu dropped\n", buffer_len,
		paced ? " paced" : "", (unsigned long long)received, dropped);
	if (paced)
		CHECK(dropped == 0);
	CHECK(received > 0);
	CHECK(last == STRESS_SAMPLES - 1); /* the newest sample is never lost */
	CHECK(gaps == dropped);
	CHECK(received + dropped == STRESS_SAMPLES);
	ubx_node_destroy(nd);
}

int main(void)
{
	test_fill_overflow();
	test_latest_value();
	test_partial();
	test_config_errors();
	test_ports();
	stress(64, 1);
	stress(64, 0);
	stress(1, 0);
	printf("test_lfds_cyclic: ok\n");
	return 0;
}
