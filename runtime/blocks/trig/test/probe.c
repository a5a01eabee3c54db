/* probe.c: test/probe, a test-only cblock that records who stepped it, when and how.
 *
 * Each step appends a record to the exported journal (probe.h), which the
 * test reads through dlsym. The probe also has plain ports so that tests can
 * feed other blocks through real connections: out `out` (int), in `in`
 * (int) and in `tstat` (struct ubx_tstat). Test code only: the step path
 * here makes system calls on purpose (it asks the kernel how it runs).
 */
#include <pthread.h>
#include <sched.h>
#include <string.h>
#include <time.h>

#include <ubx/block.h>

#include "probe.h"

__attribute__((visibility("default"))) struct probe_journal probe_journal;

static const ubx_proto_config_t probe_configs[] = {
	{ .name = "id", .type_name = "int", .max = 1, .doc = "written into each record" },
	{ .name = "sleep_us", .type_name = "int", .max = 1, .doc = "sleeps this long in each step (an overrunning block)" },
	{ .name = NULL },
};

static const ubx_proto_port_t probe_ports[] = {
	{ .name = "out", .out_type_name = "int", .out_len = 1, .doc = "written by the test" },
	{ .name = "in", .in_type_name = "int", .in_len = 1, .doc = "read by the test" },
	{ .name = "tstat", .in_type_name = "struct ubx_tstat", .in_len = 1, .doc = "read by the test" },
	{ .name = NULL },
};

static void probe_step(ubx_block_t *b)
{
	long n = atomic_fetch_add(&probe_journal.count, 1);
	struct probe_record *r;
	struct ubx_timespec ts;
	struct sched_param sp;
	cpu_set_t cpus;
	const void *ptr;
	int policy;

	if (n >= PROBE_MAX_RECORDS)
		return;
	r = &probe_journal.rec[n];
	memset(r, 0, sizeof(*r));
	r->id = -1;
	if (ubx_config_data(b, "id", "int", &ptr) == 1)
		memcpy(&r->id, ptr, sizeof(int));
	ubx_gettime(&ts);
	r->t_ns = ubx_ts_to_ns(&ts);
	r->policy = sched_getscheduler(0);
	pthread_getschedparam(pthread_self(), &policy, &sp);
	r->priority = sp.sched_priority;
	CPU_ZERO(&cpus);
	pthread_getaffinity_np(pthread_self(), sizeof(cpus), &cpus);
	for (int c = 0; c < 64; c++)
		if (CPU_ISSET(c, &cpus))
			r->cpus |= 1ull << c;
	pthread_getname_np(pthread_self(), r->thread, sizeof(r->thread));
	if (ubx_config_data(b, "sleep_us", "int", &ptr) == 1) {
		int us;
		memcpy(&us, ptr, sizeof(us));
		struct timespec pause = { us / 1000000, (us % 1000000) * 1000L };
		nanosleep(&pause, NULL);
	}
}

static const ubx_proto_t probe_proto = {
	.name = "test/probe",
	.doc = "test only: records every step (who, when, scheduling) in a journal",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = probe_ports,
	.configs = probe_configs,
	.step = probe_step,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &probe_proto);
}
