/* bench_core_blocks.c: the core's set-up paths at N blocks, without Lua:
 * N ubx/math_double chained through N ubx/lfds_cyclic iblocks (created,
 * configured, connected, found by name, initialised, removed), timed per
 * phase, plus the core's heap per block. Run by bench/cases/core-blocks.sh;
 * prints one line "phase ns_per_block" per phase. Exits 1 on any failure
 * (naming the call). */
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <ubx/ubx.h>

static double now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static void must(ubx_node_t *nd, int ret, const char *what, size_t i)
{
	if (ret) {
		fprintf(stderr, "bench_core_blocks: %s %zu: %s (%s)\n", what, i, ubx_strerror(ret),
			ubx_node_last_error(nd));
		exit(1);
	}
}

int main(int argc, char **argv)
{
	size_t n = argc > 1 ? strtoul(argv[1], NULL, 10) : 1000, i;
	const long len = 1, buffer_len = 4;
	ubx_block_t **b, **ib;
	ubx_node_t *nd;
	char name[96];
	double t0, t1;
	size_t heap0;
	int err;

	b = calloc(n, sizeof(*b));
	ib = calloc(n, sizeof(*ib));
	nd = ubx_node_create("bench_core_blocks", &err);
	if (!b || !ib || !nd)
		return 1;
	ubx_node_set_loglevel(nd, UBX_LOGLEVEL_WARN);
	must(nd, ubx_module_load(nd, "stdtypes"), "load stdtypes", 0);
	must(nd, ubx_module_load(nd, "lfds_cyclic"), "load lfds_cyclic", 0);
	must(nd, ubx_module_load(nd, "math_double"), "load math_double", 0);
	heap0 = mallinfo2().uordblks;

	t0 = now_ns();
	for (i = 0; i < n; i++) {
		snprintf(name, sizeof(name), "sys%zu/b%zu", i / 100, i);
		b[i] = ubx_block_create(nd, "ubx/math_double", name, &err);
		must(nd, err, "create", i);
		snprintf(name, sizeof(name), "sys%zu/b%zu.y->b%zu.x", i / 100, i, i + 1);
		ib[i] = ubx_block_create(nd, "ubx/lfds_cyclic", name, &err);
		must(nd, err, "create iblock", i);
	}
	t1 = now_ns();
	printf("create %.0f\n", (t1 - t0) / (double)n);

	t0 = now_ns();
	for (i = 0; i < n; i++) {
		must(nd, ubx_config_set(b[i], "func", "sin", 4), "config func", i);
		must(nd, ubx_config_set(ib[i], "type_name", "double", 7), "config type_name", i);
		must(nd, ubx_config_set(ib[i], "data_len", &len, 1), "config data_len", i);
		must(nd, ubx_config_set(ib[i], "buffer_len", &buffer_len, 1), "config buffer_len", i);
	}
	t1 = now_ns();
	printf("configure %.0f\n", (t1 - t0) / (double)n);

	t0 = now_ns();
	for (i = 0; i < n; i++) {
		must(nd, ubx_port_connect_out(ubx_port_get(b[i], "y"), ib[i]), "connect out", i);
		must(nd, ubx_port_connect_in(ubx_port_get(b[(i + 1) % n], "x"), ib[i]), "connect in", i);
	}
	t1 = now_ns();
	printf("connect %.0f\n", (t1 - t0) / (double)n);
	printf("heap_bytes %zu\n", (mallinfo2().uordblks - heap0) / n);

	t0 = now_ns();
	for (i = 0; i < n; i++) {
		if (ubx_block_get(nd, b[i]->name) != b[i] || ubx_block_get(nd, ib[i]->name) != ib[i]) {
			fprintf(stderr, "bench_core_blocks: lookup %zu found the wrong block\n", i);
			return 1;
		}
	}
	t1 = now_ns();
	printf("get %.0f\n", (t1 - t0) / (double)n);

	t0 = now_ns();
	for (i = 0; i < n; i++) {
		must(nd, ubx_block_init(ib[i]), "init iblock", i);
		must(nd, ubx_block_init(b[i]), "init", i);
	}
	t1 = now_ns();
	printf("init %.0f\n", (t1 - t0) / (double)n);

	t0 = now_ns();
	for (i = 0; i < n; i++) {
		must(nd, ubx_block_cleanup(ib[i]), "cleanup iblock", i);
		must(nd, ubx_block_rm(nd, ib[i]->name), "rm iblock", i);
	}
	t1 = now_ns();
	printf("rm_iblock %.0f\n", (t1 - t0) / (double)n);

	t0 = now_ns();
	ubx_node_destroy(nd);
	t1 = now_ns();
	printf("destroy %.0f\n", (t1 - t0) / (double)n);
	free(b);
	free(ib);
	return 0;
}
