/* stamp.c: bench/stamp, a benchmark-only cblock that records when it was stepped (nothing else). */
#include <ubx/block.h>

#include "stamp.h"

UBX_MODULE_EXPORT struct stamp_log stamp_log;

static void stamp_step(ubx_block_t *b)
{
	struct ubx_timespec ts;
	long n;

	ubx_gettime(&ts);
	n = atomic_fetch_add_explicit(&stamp_log.count, 1, memory_order_relaxed);
	if (n < STAMP_MAX)
		stamp_log.t_ns[n] = ubx_ts_to_ns(&ts);
}

static const ubx_proto_t stamp_proto = {
	.name = "bench/stamp",
	.doc = "benchmark only: records the time of every step",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.step = stamp_step,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &stamp_proto);
}
