/* jitter_bench.c: wake-up lateness of a ubx/ptrig thread (for bench/cases/runtime-jitter.sh).
 *
 * Usage: ptrig_jitter_bench PERIOD_US CYCLES PRIORITY CPU
 * A SCHED_FIFO ptrig steps bench/stamp every period, CYCLES times
 * (autostop_steps). The lateness of a cycle is its step time minus its
 * release time. Releases are t0 + k x period, t0 being the first step
 * (which runs right after the thread reads the clock for its first
 * release); after an overrun ptrig skips to the first release still ahead,
 * and so does this reconstruction (as cyclictest does for itself). Prints
 * "p50_us V", "p99_us V", "max_us V" and "cycles N".
 * Like cyclictest, it holds /dev/cpu_dma_latency at 0 while it runs (no
 * deep CPU idle states), so that both measure the same machine set-up.
 */
#include <dlfcn.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <ubx/ubx.h>

#include "bench_util.h"

#include "ptrig.h"
#include "stamp.h"
#include "trig_chain.h"

static int cmp_i64(const void *a, const void *b)
{
	int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
	return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
	long period_us = argc > 4 ? atol(argv[1]) : 1000, cycles = argc > 4 ? atol(argv[2]) : 1000;
	int prio = argc > 4 ? atoi(argv[3]) : 80, cpu = argc > 4 ? atoi(argv[4]) : 0;
	struct ptrig_period per = { period_us / 1000000, period_us % 1000000 };
	struct timespec pause = { 0, 10 * 1000000L };
	static const char *const modules[] = { "stdtypes", "ptrig", STAMP_PATH, NULL };
	ubx_node_t *nd;
	ubx_block_t *s, *pt;
	struct stamp_log *log;
	int64_t *late;
	long n;
	void *h;

	if (cycles < 2 || cycles > STAMP_MAX)
		bench_die("cycles: 2..%d expected", STAMP_MAX);
	if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
		perror("mlockall (continuing)");
	int dma_fd = open("/dev/cpu_dma_latency", O_WRONLY);
	int32_t zero = 0;
	if (dma_fd < 0 || write(dma_fd, &zero, sizeof(zero)) != sizeof(zero))
		perror("/dev/cpu_dma_latency (continuing)");
	nd = bench_node(modules);
	h = dlopen(STAMP_PATH, RTLD_NOW | RTLD_NOLOAD);
	if (!h || !(log = dlsym(h, STAMP_LOG_SYMBOL)))
		bench_die("stamp module: no %s", STAMP_LOG_SYMBOL);
	s = bench_block(nd, "bench/stamp", "stamp");
	pt = bench_block(nd, "ubx/ptrig", "ptrig");
	struct ubx_triggee chain[] = { { s, 1, 0 } };
	bench_must(ubx_config_set(pt, "chain0", chain, 1), "chain0");
	bench_must(ubx_config_set(pt, "period", &per, 1), "period");
	bench_must(ubx_config_set(pt, "sched_policy", "SCHED_FIFO", 11), "sched_policy");
	bench_must(ubx_config_set(pt, "sched_priority", &prio, 1), "sched_priority");
	bench_must(ubx_config_set(pt, "affinity", &cpu, 1), "affinity");
	bench_must(ubx_config_set(pt, "autostop_steps", &cycles, 1), "autostop_steps");
	bench_must(ubx_block_init(s), "stamp init");
	bench_must(ubx_block_start(s), "stamp start");
	bench_must(ubx_block_init(pt), "ptrig init");
	bench_must(ubx_block_start(pt), "ptrig start");
	while (atomic_load(&log->count) < cycles)
		nanosleep(&pause, NULL);
	bench_must(ubx_block_stop(pt), "ptrig stop");

	n = cycles - 1;
	if (!(late = malloc((size_t)n * sizeof(*late))))
		bench_die("out of memory");
	int64_t release = log->t_ns[0], period = period_us * 1000;
	for (long k = 1; k <= n; k++) {
		release += period;
		if (release < log->t_ns[k - 1]) /* ptrig skipped the missed ones */
			release += ((log->t_ns[k - 1] - release) / period + 1) * period;
		late[k - 1] = log->t_ns[k] - release;
	}
	if (getenv("JITTER_DEBUG"))
		for (long k = 0; k < n; k++)
			if (late[k] > 1000000)
				fprintf(stderr, "cycle %ld: %.3f us late\n", k + 1, (double)late[k] / 1e3);
	qsort(late, (size_t)n, sizeof(*late), cmp_i64);
	printf("p50_us %.3f\n", (double)late[n / 2] / 1e3);
	printf("p99_us %.3f\n", (double)late[(n * 99) / 100] / 1e3);
	printf("max_us %.3f\n", (double)late[n - 1] / 1e3);
	printf("cycles %ld\n", cycles);
	free(late);
	if (dma_fd >= 0)
		close(dma_fd);
	ubx_node_destroy(nd);
	return 0;
}
