/* stamp.h: the timestamps of bench/stamp, a benchmark-only cblock that records when it was stepped. */
#ifndef UBX_BENCH_STAMP_H
#define UBX_BENCH_STAMP_H

#include <stdatomic.h>
#include <stdint.h>

#define STAMP_MAX 65536

struct stamp_log {
	atomic_long count;       /* steps so far (may exceed STAMP_MAX) */
	int64_t t_ns[STAMP_MAX]; /* ubx_gettime of each step */
};

#define STAMP_LOG_SYMBOL "stamp_log"

#endif
