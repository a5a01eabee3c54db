/* step_bench.c: cost of ubx/trig stepping N ubx/cconst blocks (for bench/cases/runtime-step.sh).
 *
 * Usage: trig_step_bench NUM_BLOCKS NUM_CYCLES
 * Prints "ns_per_cycle VALUE" and "cycles_total N" (the cycles bench_cycles
 * ran, warm-up included). All stepping happens inside bench_cycles(),
 * so that callgrind can count only it (--toggle-collect=bench_cycles): the
 * difference between a run with N blocks and one with 0 blocks, divided by
 * N x cycles, is the cost of one block step (trig's loop, the core's
 * ubx_cblock_step, cconst's step and its port write).
 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <ubx/ubx.h>

#include "trig_chain.h"

#define die(...)                              \
	do {                                  \
		fprintf(stderr, __VA_ARGS__); \
		fputc('\n', stderr);          \
		exit(1);                      \
	} while (0)

static ubx_block_t *block_new(ubx_node_t *nd, const char *type, const char *name)
{
	int err = 0;
	ubx_block_t *b = ubx_block_create(nd, type, name, &err);

	if (!b)
		die("ubx_block_create(%s): %s", type, ubx_strerror(err));
	return b;
}

static void must(int r, const char *what)
{
	if (r != 0)
		die("%s: %s", what, ubx_strerror(r));
}

__attribute__((noinline)) void bench_cycles(ubx_block_t *t, long cycles);
__attribute__((noinline)) void bench_cycles(ubx_block_t *t, long cycles)
{
	for (long i = 0; i < cycles; i++)
		ubx_cblock_step(t);
}

int main(int argc, char **argv)
{
	long n = argc > 2 ? atol(argv[1]) : 100, cycles = argc > 2 ? atol(argv[2]) : 1000;
	struct ubx_triggee *chain = calloc((size_t)n + 1, sizeof(*chain));
	struct timespec t0, t1;
	double value = 1.0;
	int err = 0;
	ubx_node_t *nd = ubx_node_create("bench", &err);
	ubx_block_t *t;

	if (!nd || !chain)
		die("ubx_node_create: %s", ubx_strerror(err));
	must(ubx_module_load(nd, "stdtypes"), "load stdtypes");
	must(ubx_module_load(nd, "cconst"), "load cconst");
	must(ubx_module_load(nd, "trig"), "load trig");
	for (long i = 0; i < n; i++) {
		char name[32];
		ubx_block_t *c;
		snprintf(name, sizeof(name), "c%ld", i);
		c = block_new(nd, "ubx/cconst", name);
		must(ubx_config_set(c, "type_name", "double", 7), "cconst type_name");
		must(ubx_config_set(c, "value", &value, 1), "cconst value");
		must(ubx_block_init(c), "cconst init");
		must(ubx_block_start(c), "cconst start");
		chain[i] = (struct ubx_triggee){ c, 1, 0 };
	}
	t = block_new(nd, "ubx/trig", "trig");
	if (n > 0)
		must(ubx_config_set(t, "chain0", chain, (size_t)n), "trig chain0");
	must(ubx_block_init(t), "trig init");
	must(ubx_block_start(t), "trig start");

	bench_cycles(t, cycles / 10 + 1); /* warm up */
	clock_gettime(CLOCK_MONOTONIC, &t0);
	bench_cycles(t, cycles);
	clock_gettime(CLOCK_MONOTONIC, &t1);
	printf("cycles_total %ld\n", cycles + cycles / 10 + 1);
	printf("ns_per_cycle %.3f\n",
	       ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) /
		       (double)cycles);
	ubx_node_destroy(nd);
	free(chain);
	return 0;
}
