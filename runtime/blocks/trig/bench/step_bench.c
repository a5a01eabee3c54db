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

#include "bench_util.h"

#include "trig_chain.h"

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
	static const char *const modules[] = { "stdtypes", "cconst", "trig", NULL };
	ubx_node_t *nd = bench_node(modules);
	ubx_block_t *t;

	if (!chain)
		bench_die("out of memory");
	for (long i = 0; i < n; i++) {
		char name[32];
		ubx_block_t *c;
		snprintf(name, sizeof(name), "c%ld", i);
		c = bench_block(nd, "ubx/cconst", name);
		bench_must(ubx_config_set(c, "type_name", "double", 7), "cconst type_name");
		bench_must(ubx_config_set(c, "value", &value, 1), "cconst value");
		bench_must(ubx_block_init(c), "cconst init");
		bench_must(ubx_block_start(c), "cconst start");
		chain[i] = (struct ubx_triggee){ c, 1, 0 };
	}
	t = bench_block(nd, "ubx/trig", "trig");
	if (n > 0)
		bench_must(ubx_config_set(t, "chain0", chain, (size_t)n), "trig chain0");
	bench_must(ubx_block_init(t), "trig init");
	bench_must(ubx_block_start(t), "trig start");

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
