/* test_ptrig.c: ubx/ptrig runs a real thread with the configured policy, priority, affinity and name. */
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ptrig.h"
#include "release.h"
#include "test_util.h"
#include "trig_chain.h"

static const char *const modules[] = { "ptrig", "lfds_cyclic", NULL };

static void sleep_ms(long ms)
{
	struct timespec ts = { ms / 1000, (ms % 1000) * 1000000L };
	nanosleep(&ts, NULL);
}

static int64_t now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

/* The tests wait for events (records made, a log line), never for a time:
 * WAIT_LIMIT_NS only ends a run whose event never comes, and is generous
 * because a loaded 2-core machine makes every event late. */
enum { WAIT_LIMIT_S = 60 };

/* Waits until the journal has n records. */
static void wait_records(const struct probe_journal *j, long n)
{
	int64_t end = now_ns() + (int64_t)WAIT_LIMIT_S * 1000000000;

	while (atomic_load(&j->count) < n && now_ns() < end)
		sleep_ms(1);
	CHECK(atomic_load(&j->count) >= n);
}

/* Waits until the node's log has a message containing needle (the log is
 * drained to stderr on the way). */
static void wait_log(ubx_node_t *nd, const char *needle)
{
	int64_t end = now_ns() + (int64_t)WAIT_LIMIT_S * 1000000000;
	int found;

	while (!(found = tu_log_has(nd, needle)) && now_ns() < end)
		sleep_ms(1);
	if (!found) {
		fprintf(stderr, "no log line \"%s\" in %d s\n", needle, WAIT_LIMIT_S);
		exit(1);
	}
}

/* A ptrig "pt" stepping one probe, with the given period in microseconds. */
static ubx_block_t *ptrig_new(ubx_node_t *nd, const char *name, long usec, ubx_block_t **probe)
{
	ubx_block_t *pt = tu_block(nd, "ubx/ptrig", name);
	struct ptrig_period per = { usec / 1000000, usec % 1000000 };

	*probe = tu_probe(nd, "p", 7);
	struct ubx_triggee c0[] = { { *probe, 1, 0 } };
	CHECK_OK(ubx_config_set(pt, "chain0", c0, 1));
	CHECK_OK(ubx_config_set(pt, "period", &per, 1));
	CHECK_OK(ubx_block_init(*probe));
	CHECK_OK(ubx_block_start(*probe));
	return pt;
}

/* Every record was made by the thread as configured, in time order. */
static void check_records(const struct probe_journal *j, long n, int policy, int prio,
	uint64_t cpus, const char *thread)
{
	for (long i = 0; i < n; i++) {
		const struct probe_record *r = &j->rec[i];
		if (r->policy != policy || r->priority != prio || r->cpus != cpus ||
			strcmp(r->thread, thread) != 0) {
			fprintf(stderr,
				"record %ld: policy %d prio %d cpus %#llx thread \"%s\", expected "
				"%d %d %#llx \"%s\"\n",
				i, r->policy, r->priority, (unsigned long long)r->cpus, r->thread,
				policy, prio, (unsigned long long)cpus, thread);
			exit(1);
		}
		CHECK(r->id == 7);
		CHECK(i == 0 || r->t_ns > j->rec[i - 1].t_ns);
	}
}

/* The CPUs this process may run on (what a thread without affinity gets). */
static uint64_t own_cpus(void)
{
	cpu_set_t s;
	uint64_t m = 0;

	CHECK(sched_getaffinity(0, sizeof(s), &s) == 0);
	for (int c = 0; c < 64; c++)
		if (CPU_ISSET(c, &s))
			m |= 1ull << c;
	return m;
}

/* SCHED_FIFO, priority, affinity to the last CPU, a thread name and
 * autostop: exactly autostop_steps cycles, all in that thread. */
static void test_fifo(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p, *pt = ptrig_new(nd, "pt", 1000, &p);
	int prio = 10, cpu = (int)sysconf(_SC_NPROCESSORS_ONLN) - 1;
	long autostop = 40;
	struct probe_journal *j;

	tu_set_str(pt, "sched_policy", "SCHED_FIFO");
	CHECK_OK(ubx_config_set(pt, "sched_priority", &prio, 1));
	CHECK_OK(ubx_config_set(pt, "affinity", &cpu, 1));
	tu_set_str(pt, "thread_name", "ptrig_fifo");
	CHECK_OK(ubx_config_set(pt, "autostop_steps", &autostop, 1));
	CHECK_OK(ubx_block_init(pt));
	j = tu_journal_reset();
	CHECK_OK(ubx_block_start(pt));
	CHECK(pt->state == UBX_STATE_ACTIVE);
	/* logged by the thread as it leaves its loop: no step after it */
	wait_log(nd, "autostop after 40 cycles: stepping stopped");
	CHECK(atomic_load(&j->count) == autostop);
	CHECK_OK(ubx_block_stop(pt));
	CHECK(atomic_load(&j->count) == autostop);
	check_records(j, autostop, SCHED_FIFO, prio, 1ull << cpu, "ptrig_fifo");
	printf("fifo: %ld cycles over %.3f ms\n", autostop,
		(double)(j->rec[autostop - 1].t_ns - j->rec[0].t_ns) / 1e6);
	tu_log_has(nd, NULL);
	ubx_node_destroy(nd);
}

/* SCHED_RR on CPU 0, default thread name (the block's, cut to 15
 * characters), own stack size; a non-zero value on port shutdown stops
 * stepping; the block can be started again. */
static void test_rr_shutdown_restart(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p, *pt = ptrig_new(nd, "ptrig_with_a_long_name", 500, &p);
	ubx_block_t *src = tu_probe(nd, "src", 1);
	ubx_block_t *q = tu_block(nd, "ubx/lfds_cyclic", "q");
	int prio = 5, cpu = 0, one = 1;
	long stack = 256 * 1024, n;
	struct probe_journal *j;

	tu_set_str(pt, "sched_policy", "SCHED_RR");
	CHECK_OK(ubx_config_set(pt, "sched_priority", &prio, 1));
	CHECK_OK(ubx_config_set(pt, "affinity", &cpu, 1));
	CHECK_OK(ubx_config_set(pt, "stacksize", &stack, 1));
	tu_set_str(q, "type_name", "int");
	CHECK_OK(ubx_block_init(q));
	CHECK_OK(ubx_block_start(q));
	CHECK_OK(ubx_ports_connect(ubx_port_get(src, "out"), ubx_port_get(pt, "shutdown"), q));
	CHECK_OK(ubx_block_init(pt));
	j = tu_journal_reset();
	CHECK_OK(ubx_block_start(pt));
	wait_records(j, 10);
	ubx_port_write(ubx_port_get(src, "out"), &one, 1);
	/* logged by the thread as it leaves its loop, naming its cycles */
	wait_log(nd, "shutdown requested after");
	n = atomic_load(&j->count);
	CHECK(pt->state == UBX_STATE_ACTIVE);
	CHECK_OK(ubx_block_stop(pt));
	CHECK(atomic_load(&j->count) == n); /* no more steps after shutdown */
	check_records(j, n, SCHED_RR, prio, 1ull << cpu, "ptrig_with_a_lo");

	j = tu_journal_reset();
	CHECK_OK(ubx_block_start(pt));
	wait_records(j, 5);
	CHECK_OK(ubx_block_stop(pt));
	ubx_node_destroy(nd);
}

/* Defaults: SCHED_OTHER, any CPU. A long period does not delay stop; the
 * first cycle runs at once. Statistics are written on stop. */
static void test_other_stop_tstats(const char *dir)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p, *pt = ptrig_new(nd, "pt", 30 * 1000000L, &p);
	int mode = 1;
	char path[512], line[256];
	struct probe_journal *j;
	FILE *f;

	CHECK_OK(ubx_config_set(pt, "tstats_mode", &mode, 1));
	tu_set_str(pt, "tstats_profile_path", dir);
	CHECK_OK(ubx_block_init(pt));
	j = tu_journal_reset();
	CHECK_OK(ubx_block_start(pt));
	wait_records(j, 1);
	CHECK_OK(ubx_block_stop(pt)); /* wakes the thread out of its 30 s sleep */
	CHECK(atomic_load(&j->count) == 1);
	check_records(j, 1, SCHED_OTHER, 0, own_cpus(), "pt");
	snprintf(path, sizeof(path), "%s/pt.tstats", dir);
	CHECK((f = fopen(path, "r")) != NULL);
	CHECK(fgets(line, sizeof(line), f) && strcmp(line, "block, cnt, min_us, max_us, avg_us\n") == 0);
	CHECK(fgets(line, sizeof(line), f) && strncmp(line, "chain0,#total#, 1, ", 19) == 0);
	fclose(f);
	ubx_node_destroy(nd);
}

/* A chain slower than the period: the missed releases are skipped (and
 * reported), not run in a burst afterwards. */
static void test_overrun(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p, *pt = ptrig_new(nd, "pt", 1000, &p);
	int sleep_us = 3000;
	long autostop = 5;
	struct probe_journal *j;

	CHECK_OK(ubx_block_stop(p));
	CHECK_OK(ubx_config_set(p, "sleep_us", &sleep_us, 1));
	CHECK_OK(ubx_block_start(p));
	CHECK_OK(ubx_config_set(pt, "autostop_steps", &autostop, 1));
	CHECK_OK(ubx_block_init(pt));
	j = tu_journal_reset();
	CHECK_OK(ubx_block_start(pt));
	wait_records(j, autostop);
	CHECK_OK(ubx_block_stop(pt));
	CHECK(tu_log_has(nd, "releases skipped"));
	ubx_node_destroy(nd);
}

/* The release rule after an overrun, without timing: releases stay on the
 * grid start + k * period (the phase is kept), every boundary already past
 * is counted as skipped, and a cycle done in time skips nothing. */
static void test_release_phase(void)
{
	const int64_t period = 1000, start = 123;
	long skipped = 0;

	CHECK(ptrig_release_next(start, period, start + 10, &skipped) == start + period && skipped == 0);
	/* done exactly at the boundary: that release is still ahead or now */
	CHECK(ptrig_release_next(start, period, start + period, &skipped) == start + period && skipped == 0);
	/* done 3.5 periods late: releases 1..3 are past, the next is the 4th */
	CHECK(ptrig_release_next(start, period, start + 3500, &skipped) == start + 4 * period);
	CHECK(skipped == 3);
	/* later cycles keep the phase and add to the count */
	CHECK(ptrig_release_next(start + 4 * period, period, start + 6 * period + 1, &skipped) == start + 7 * period);
	CHECK(skipped == 5);
}

/* period { sec = 0, usec = 0 }: free-running, each cycle right after the
 * previous one, without a sleep; stop still ends it at once. */
static void test_free_running(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p, *pt = ptrig_new(nd, "pt", 0, &p);
	long n;
	struct probe_journal *j;

	CHECK_OK(ubx_block_init(pt));
	j = tu_journal_reset();
	CHECK_OK(ubx_block_start(pt));
	wait_records(j, 500);
	CHECK_OK(ubx_block_stop(pt));
	n = atomic_load(&j->count);
	sleep_ms(5);                        /* not a wait: room for a thread left running (a bug) to step */
	CHECK(atomic_load(&j->count) == n); /* stopped: no more steps */
	check_records(j, n < PROBE_MAX_RECORDS ? n : PROBE_MAX_RECORDS, SCHED_OTHER, 0, own_cpus(), "pt");
	CHECK(!tu_log_has(nd, "releases skipped"));
	ubx_node_destroy(nd);
}

/* Settings that make init (declared constraints: the message -validate
 * gives too) or start (what only this machine knows) fail: an error naming
 * the config, the block stays in its state and nothing was stepped.
 * prio < -1000 leaves sched_priority unset. */
static void expect_error(int at_init, const char *policy, int prio, int cpu, long usec, long stack,
	const char *msg)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p, *pt = ptrig_new(nd, "pt", usec, &p);
	struct probe_journal *j;

	if (policy)
		tu_set_str(pt, "sched_policy", policy);
	if (prio >= -1000)
		CHECK_OK(ubx_config_set(pt, "sched_priority", &prio, 1));
	if (cpu >= 0)
		CHECK_OK(ubx_config_set(pt, "affinity", &cpu, 1));
	CHECK_OK(ubx_config_set(pt, "stacksize", &stack, 1));
	j = tu_journal_reset();
	if (at_init) {
		CHECK(ubx_block_init(pt) == UBX_ECONFIG_VALUE);
		CHECK(pt->state == UBX_STATE_PREINIT);
		if (strcmp(ubx_node_last_error(nd), msg) != 0) {
			fprintf(stderr, "init error \"%s\", expected \"%s\"\n", ubx_node_last_error(nd), msg);
			exit(1);
		}
	} else {
		CHECK_OK(ubx_block_init(pt));
		CHECK(ubx_block_start(pt) != 0);
		CHECK(pt->state == UBX_STATE_INACTIVE);
		if (!tu_log_has(nd, msg)) {
			fprintf(stderr, "log has no \"%s\"\n", msg);
			exit(1);
		}
	}
	sleep_ms(5); /* not a wait: room for a thread started anyway (a bug) to step */
	CHECK(atomic_load(&j->count) == 0);
	ubx_node_destroy(nd);
}

/* Settings at the limits of the declared constraints pass init. */
static void expect_init_ok(const char *policy, int prio, int cpu, long stack)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p, *pt = ptrig_new(nd, "pt", 1000, &p);

	tu_set_str(pt, "sched_policy", policy);
	CHECK_OK(ubx_config_set(pt, "sched_priority", &prio, 1));
	if (cpu >= 0)
		CHECK_OK(ubx_config_set(pt, "affinity", &cpu, 1));
	CHECK_OK(ubx_config_set(pt, "stacksize", &stack, 1));
	if (ubx_block_init(pt) != 0) {
		tu_log_has(nd, NULL);
		fprintf(stderr, "init refused %s prio %d cpu %d stack %ld\n", policy, prio, cpu, stack);
		exit(1);
	}
	ubx_node_destroy(nd);
}

static void test_setting_errors(void)
{
	long minus = -1;

	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *pt = tu_block(nd, "ubx/ptrig", "pt");
	const char *name = "a_thread_name_too_long";

	expect_error(1, "SCHED_BOGUS", 0, -1, 1000, 0,
		"pt: config 'sched_policy': \"SCHED_BOGUS\", expected one of \"SCHED_OTHER\", \"SCHED_FIFO\", \"SCHED_RR\"");
	expect_error(1, "SCHED_FIFO", 100, -1, 1000, 0,
		"pt: config 'sched_priority': 100, expected 1..99 (when sched_policy is \"SCHED_FIFO\")");
	expect_error(1, "SCHED_RR", 0, -1, 1000, 0,
		"pt: config 'sched_priority': 0, expected 1..99 (when sched_policy is \"SCHED_RR\")");
	expect_error(1, "SCHED_FIFO", -2000, -1, 1000, 0,
		"pt: config 'sched_priority': default 0, expected 1..99 (when sched_policy is \"SCHED_FIFO\")");
	expect_error(1, NULL, 5, -1, 1000, 0,
		"pt: config 'sched_priority': 5, expected 0..0 (when sched_policy is \"SCHED_OTHER\")");
	expect_error(1, NULL, 0, 4096, 1000, 0, "pt: config 'affinity': 4096, expected 0..1023");
	expect_error(1, NULL, 0, -1, -1, 0, "pt: config 'period': at usec: -1, expected >= 0");
	expect_error(1, NULL, 0, -1, 1000, 100, "pt: config 'stacksize': 100, expected 0 or >= 16384");
	expect_error(0, NULL, 0, 1000, 1000, 0, "config affinity[1]: CPU 1000 is not on this machine");
	expect_error(1, NULL, 0, -1, 1000, 16383, "pt: config 'stacksize': 16383, expected 0 or >= 16384");
	/* both ends of each range pass */
	expect_init_ok("SCHED_FIFO", 1, 0, 16384);
	expect_init_ok("SCHED_RR", 99, 1023, 0);
	expect_init_ok("SCHED_OTHER", 0, -1, 0);
	{
		ubx_block_t *p, *st = ptrig_new(nd, "pt_stop", 1000, &p);

		CHECK_OK(ubx_config_set(st, "autostop_steps", &minus, 1));
		CHECK(ubx_block_init(st) == UBX_ECONFIG_VALUE);
		CHECK(strcmp(ubx_node_last_error(nd), "pt_stop: config 'autostop_steps': -1, expected >= 0") == 0);
	}
	/* the kernel's 15 characters: refused when set */
	CHECK(ubx_config_set(pt, "thread_name", name, strlen(name) + 1) == UBX_ECONFIG_LEN);
	ubx_node_destroy(nd);
}

int main(void)
{
	char dir[] = "/tmp/test_ptrig_XXXXXX";
	char cmd[64];

	CHECK(mkdtemp(dir) != NULL);
	test_release_phase();
	test_fifo();
	test_rr_shutdown_restart();
	test_other_stop_tstats(dir);
	test_overrun();
	test_free_running();
	test_setting_errors();
	snprintf(cmd, sizeof(cmd), "rm -rf %s", dir);
	CHECK(system(cmd) == 0);
	printf("test_ptrig: ok\n");
	return 0;
}
