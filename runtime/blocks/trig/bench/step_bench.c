/* step_bench.c: cost of ubx/trig stepping N ubx/cconst blocks (for bench/cases/runtime-step.sh),
 * beside its reference, a C loop calling N function pointers that each
 * write 8 bytes (step_ref.c).
 *
 * Usage: trig_step_bench NUM_BLOCKS NUM_CYCLES [ROUNDS]
 * Prints "cycles_total N" (the cycles bench_cycles ran, warm-up included,
 * and as many of bench_ref_cycles; ROUNDS 0: one run of each, unprinted),
 * then per round "round R ours NS ref NS", the ns per cycle of each: the
 * fastest of SAMPLES short runs of each, the two measured one after the
 * other in the same process (which goes first alternates), so that both
 * see the same load. All of ours happens inside
 * bench_cycles(), all of the reference inside bench_ref_cycles(), so that
 * callgrind can count only one (--toggle-collect): the difference between
 * a run with N blocks and one with 0 blocks, divided by N x cycles, is the
 * cost of one block step (trig's loop, the core's ubx_cblock_step,
 * cconst's step and its port write).
 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <ubx/ubx.h>

#include "bench_util.h"

#include "step_ref.h"
#include "trig_chain.h"

__attribute__((noinline)) void bench_cycles(ubx_block_t *t, long cycles);
__attribute__((noinline)) void bench_cycles(ubx_block_t *t, long cycles)
{
	for (long i = 0; i < cycles; i++)
		ubx_cblock_step(t);
}

/* Samples per round: each round is SAMPLES short pairs of ours and the
 * reference, and takes the fastest of each side: another task preempting
 * or evicting the caches only ever adds time, so on a shared machine the
 * least time is the closest to what the code costs, for both alike. */
#define SAMPLES 15

static double now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* ns per cycle of `cycles` cycles of ours (ref NULL) or of the reference. */
static double measure(ubx_block_t *t, const struct step_ref *ref, size_t n, long cycles)
{
	double t0 = now_ns();

	if (ref)
		bench_ref_cycles(ref, n, cycles);
	else
		bench_cycles(t, cycles);
	return (now_ns() - t0) / (double)cycles;
}

int main(int argc, char **argv)
{
	long n = argc > 2 ? atol(argv[1]) : 100, cycles = argc > 2 ? atol(argv[2]) : 1000;
	long rounds = argc > 3 ? atol(argv[3]) : 0;
	struct ubx_triggee *chain = calloc((size_t)n + 1, sizeof(*chain));
	struct step_ref *ref = calloc((size_t)n + 1, sizeof(*ref));
	double *ref_buf = calloc((size_t)n + 1, sizeof(*ref_buf));
	double value = 1.0;
	static const char *const modules[] = { "stdtypes", "cconst", "trig", NULL };
	ubx_node_t *nd = bench_node(modules);
	ubx_block_t *t;

	if (!chain || !ref || !ref_buf || n < 0 || cycles < 1 || rounds < 0)
		bench_die("usage: trig_step_bench NUM_BLOCKS NUM_CYCLES [ROUNDS] (or out of memory)");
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
	step_ref_init(ref, ref_buf, (size_t)n);

	/* warm up both */
	bench_cycles(t, cycles / 10 + 1);
	bench_ref_cycles(ref, (size_t)n, cycles / 10 + 1);
	printf("cycles_total %ld\n", cycles * (rounds > 0 ? rounds : 1) + cycles / 10 + 1);
	if (rounds == 0) { /* one run of each (what callgrind counts) */
		measure(t, NULL, (size_t)n, cycles);
		measure(t, ref, (size_t)n, cycles);
	}
	for (long r = 0; r < rounds; r++) {
		double ours = 1e300, theirs = 1e300;
		long part = cycles / SAMPLES > 0 ? cycles / SAMPLES : 1;
		for (int k = 0; k < SAMPLES; k++) {
			double a, b;
			if ((r + k) % 2 == 0) {
				a = measure(t, NULL, (size_t)n, part);
				b = measure(t, ref, (size_t)n, part);
			} else {
				b = measure(t, ref, (size_t)n, part);
				a = measure(t, NULL, (size_t)n, part);
			}
			ours = a < ours ? a : ours;
			theirs = b < theirs ? b : theirs;
		}
		printf("round %ld ours %.3f ref %.3f\n", r + 1, ours, theirs);
	}
	ubx_node_destroy(nd);
	free(chain);
	free(ref);
	free(ref_buf);
	return 0;
}
