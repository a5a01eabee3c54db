/* ring_bench.c: ubx/lfds_cyclic throughput beside memcpy of the same bytes (for bench/cases/runtime-ring.sh).
 *
 * Usage: lfds_ring_bench SAMPLE_BYTES BUFFER_LEN SAMPLES [WHAT]
 * WHAT (default all): memcpy, one_thread, two_threads or two_threads_free.
 * Prints lines "NAME VALUE" (M samples/s):
 *   memcpy     the baseline: each sample copied into a slot of a ring-sized
 *              array and out again (the two copies any write+read makes),
 *   one_thread write then read of each sample in one thread,
 *   two_threads a producer thread (CPU 0) writing and a consumer (CPU 1)
 *              reading, lossless: the producer never runs more than
 *              BUFFER_LEN samples ahead of what the consumer has received
 *              (as a bounded queue would pace it), so nothing is dropped;
 *   two_threads_free the same with the producer free-running: the rate of
 *              samples delivered, and `dropped`, the fraction overwritten
 *              before the consumer got them.
 * Samples are uint8_t arrays, written and read through the iblock's hooks
 * exactly as ubx_port_write/ubx_port_read call them. The threads run
 * SCHED_FIFO 1 where allowed (see pin()).
 */
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <ubx/ubx.h>

#include "bench_util.h"

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec / 1e9;
}

static ubx_block_t *ring_new(ubx_node_t *nd, const char *name, long bytes, long buffer_len)
{
	ubx_block_t *q = bench_block(nd, "ubx/lfds_cyclic", name);

	if (ubx_config_set(q, "type_name", "uint8_t", 8) || ubx_config_set(q, "data_len", &bytes, 1) ||
		ubx_config_set(q, "buffer_len", &buffer_len, 1) || ubx_block_init(q) || ubx_block_start(q))
		bench_die("lfds_cyclic set-up failed");
	return q;
}

/* Keeps the compiler from dropping copies nobody reads. */
static volatile uint8_t sink;

static double bench_memcpy(size_t bytes, size_t slots, long samples)
{
	uint8_t *in = calloc(1, bytes), *out = calloc(1, bytes), *ring = calloc(slots, bytes);
	double t0;

	if (!in || !out || !ring)
		bench_die("out of memory");
	t0 = now_s();
	for (long i = 0; i < samples; i++) {
		uint8_t *slot = ring + (size_t)i % slots * bytes;
		in[0] = (uint8_t)i;
		memcpy(slot, in, bytes);
		__asm__ volatile("" ::
					 : "memory");
		memcpy(out, slot, bytes);
		sink = out[0];
	}
	t0 = now_s() - t0;
	free(in);
	free(out);
	free(ring);
	return (double)samples / t0 / 1e6;
}

static double bench_one_thread(ubx_block_t *q, size_t bytes, long samples)
{
	uint8_t *in = calloc(1, bytes), *out = calloc(1, bytes);
	ubx_data_t din = { ubx_type_get(q->node, "uint8_t"), bytes, in };
	ubx_data_t dout = { din.type, bytes, out };
	double t0;

	if (!in || !out)
		bench_die("out of memory");
	t0 = now_s();
	for (long i = 0; i < samples; i++) {
		in[0] = (uint8_t)i;
		q->proto->write(q, &din);
		if (q->proto->read(q, &dout) != (long)bytes)
			bench_die("one_thread: sample %ld not read back", i);
		sink = out[0];
	}
	t0 = now_s() - t0;
	free(in);
	free(out);
	return (double)samples / t0 / 1e6;
}

struct producer {
	ubx_block_t *q;
	size_t bytes;
	long samples;
	long window; /* > 0: stay at most this many samples ahead of `received` */
	atomic_int go, done;
	_Alignas(64) atomic_long received; /* by the consumer */
};

/* Pins the calling thread to cpu and, where allowed, runs it SCHED_FIFO 1:
 * on a shared machine an ordinary task taking one of the two CPUs would
 * otherwise leave the other thread spinning (the runs are short). */
static void pin(int cpu)
{
	cpu_set_t s;
	struct sched_param sp = { .sched_priority = 1 };

	CPU_ZERO(&s);
	CPU_SET(cpu, &s);
	pthread_setaffinity_np(pthread_self(), sizeof(s), &s);
	pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
}

static void *producer_run(void *arg)
{
	struct producer *p = arg;
	uint64_t *in = calloc(1, p->bytes < 8 ? 8 : p->bytes);
	ubx_data_t d = { ubx_type_get(p->q->node, "uint8_t"), p->bytes, in };

	pin(0); /* already there (see bench_two_threads); SCHED_FIFO too */
	while (!atomic_load(&p->go))
		;
	long seen = 0; /* `received` as last loaded: reloaded only when the window looks full */

	for (long i = 0; i < p->samples; i++) {
		in[0] = (uint64_t)i;
		if (p->window)
			while (i - seen >= p->window)
				seen = atomic_load_explicit(&p->received, memory_order_acquire);
		p->q->proto->write(p->q, &d);
	}
	atomic_store(&p->done, 1);
	free(in);
	return NULL;
}

/* Delivered M samples/s; *dropped: the fraction not delivered. window: see
 * struct producer. */
static double bench_two_threads(ubx_block_t *q, size_t bytes, long samples, long window,
	double *dropped)
{
	struct producer p = { q, bytes, samples, window, 0, 0, 0 };
	uint64_t *out = calloc(1, bytes < 8 ? 8 : bytes);
	ubx_data_t d = { ubx_type_get(q->node, "uint8_t"), bytes, out };
	long received = 0, idle = 0;
	pthread_t th;
	double t0;

	pthread_attr_t pa;
	cpu_set_t cpu0;

	/* Created on CPU 0 already: on CPU 1, where this thread spins at
	 * SCHED_FIFO, it would never get to run. */
	CPU_ZERO(&cpu0);
	CPU_SET(0, &cpu0);
	if (pthread_attr_init(&pa) != 0 || pthread_attr_setaffinity_np(&pa, sizeof(cpu0), &cpu0) != 0 ||
		pthread_create(&th, &pa, producer_run, &p) != 0)
		bench_die("pthread_create failed");
	pthread_attr_destroy(&pa);
	t0 = now_s();
	atomic_store(&p.go, 1);
	for (;;) {
		int done = atomic_load_explicit(&p.done, memory_order_acquire);
		if (q->proto->read(q, &d) > 0)
			atomic_store_explicit(&p.received, ++received, memory_order_release);
		else if (done)
			break;
		else if ((++idle & 0xffff) == 0 && now_s() - t0 > 20.0)
			bench_die("two_threads: no progress after 20 s");
	}
	t0 = now_s() - t0;
	pthread_join(th, NULL);
	free(out);
	*dropped = 1.0 - (double)received / (double)samples;
	return (double)received / t0 / 1e6;
}

int main(int argc, char **argv)
{
	long bytes = argc > 3 ? atol(argv[1]) : 8, buffer_len = argc > 3 ? atol(argv[2]) : 1024;
	long samples = argc > 3 ? atol(argv[3]) : 1000000;
	const char *what = argc > 4 ? argv[4] : "all";
	static const char *const modules[] = { "stdtypes", "lfds_cyclic", NULL };
	ubx_node_t *nd = bench_node(modules);
	double dropped, rate;

	pin(1); /* every measurement runs here; the producer thread on CPU 0 */
#define WANT(name) (strcmp(what, "all") == 0 || strcmp(what, name) == 0)
	if (WANT("memcpy"))
		printf("memcpy %.3f\n", bench_memcpy((size_t)bytes, (size_t)buffer_len, samples));
	if (WANT("one_thread"))
		printf("one_thread %.3f\n", bench_one_thread(ring_new(nd, "q1", bytes, buffer_len), (size_t)bytes, samples));
	if (WANT("two_threads")) {
		rate = bench_two_threads(ring_new(nd, "q2", bytes, buffer_len), (size_t)bytes,
			samples, buffer_len > 1 ? buffer_len / 2 : 1, &dropped);
		if (dropped != 0.0)
			bench_die("two_threads: %.4f of the samples dropped, none expected", dropped);
		printf("two_threads %.3f\n", rate);
	}
	if (WANT("two_threads_free")) {
		rate = bench_two_threads(ring_new(nd, "q3", bytes, buffer_len), (size_t)bytes,
			samples, 0, &dropped);
		printf("two_threads_free %.3f\n", rate);
		printf("dropped %.4f\n", dropped);
	}
	ubx_node_destroy(nd);
	return 0;
}
