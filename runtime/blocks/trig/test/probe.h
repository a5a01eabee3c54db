/* probe.h: the journal of test/probe, a test-only cblock that records who stepped it, when and how. */
#ifndef UBX_TEST_PROBE_H
#define UBX_TEST_PROBE_H

#include <stdatomic.h>
#include <stdint.h>

#define PROBE_MAX_RECORDS 16384

struct probe_record {
	int id;          /* the stepped probe's config `id` */
	int64_t t_ns;    /* ubx_gettime at the step */
	int policy;      /* sched_getscheduler(0) of the stepping thread */
	int priority;    /* its sched_priority */
	uint64_t cpus;   /* its affinity mask (CPUs 0..63) */
	char thread[16]; /* its name */
};

/* Filled by the probes' step in order; steps beyond PROBE_MAX_RECORDS are
 * counted but not recorded. */
struct probe_journal {
	atomic_long count;
	struct probe_record rec[PROBE_MAX_RECORDS];
};

#define PROBE_JOURNAL_SYMBOL "probe_journal"

#endif
