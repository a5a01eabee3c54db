/* ptrig.c: ubx/ptrig, an active trigger: a POSIX thread that steps its chain every period. */
#include <errno.h>
#include <stdio.h>
#include <limits.h>
#include <pthread.h>
#include <sched.h>
#include <semaphore.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <ubx/block.h>

#include "ptrig.h"
#include "release.h"
#include "trig_chain.h"
#include "trig_config.h"

static const ubx_field_t ptrig_period_fields[] = {
	UBX_FIELD(struct ptrig_period, sec, "long"),
	UBX_FIELD(struct ptrig_period, usec, "long"),
};

static const ubx_type_t ptrig_period_type = UBX_STRUCT_TYPE(
	struct ptrig_period, "struct ptrig_period", ptrig_period_fields,
	"period of a ptrig: sec seconds plus usec microseconds");

/* The smallest stack size a ptrig accepts anywhere (glibc's
 * PTHREAD_STACK_MIN on x86-64; start checks this machine's, which may be
 * larger). */
#define PTRIG_STACK_MIN 16384

static const ubx_proto_config_t ptrig_configs[] = {
	{ .name = "period", .type_name = "struct ptrig_period", .min = 1, .max = 1, .checks = UBX_CHECKS(UBX_RANGE(0, INT32_MAX, .field = "sec"), UBX_AT_LEAST(0, .field = "usec")), .doc = "period of the thread: { sec = S, usec = US }; { sec = 0, usec = 0 }: free-running" },
	{ .name = "sched_policy", .type_name = "char", .def = "SCHED_OTHER", .checks = UBX_CHECKS(UBX_ONE_OF("SCHED_OTHER", "SCHED_FIFO", "SCHED_RR")), .doc = "SCHED_OTHER (default), SCHED_FIFO or SCHED_RR" },
	{ .name = "sched_priority", .type_name = "int", .max = 1, .def = "0", .checks = UBX_CHECKS(UBX_RANGE(0, 0, .when_config = "sched_policy", .when_in = UBX_VALUES("SCHED_OTHER")), UBX_RANGE(1, 99, .when_config = "sched_policy", .when_in = UBX_VALUES("SCHED_FIFO", "SCHED_RR"))), .doc = "priority for the policy (0 for SCHED_OTHER, 1..99 for SCHED_FIFO/SCHED_RR)" },
	{ .name = "affinity", .type_name = "int", .checks = UBX_CHECKS(UBX_RANGE(0, CPU_SETSIZE - 1)), .doc = "CPUs the thread may run on (default: any; each must exist on the machine at start)" },
	{ .name = "thread_name", .type_name = "char", .max = 16, .doc = "name of the thread, at most 15 characters (the kernel's limit; default: block name)" },
	{ .name = "stacksize", .type_name = "long", .max = 1, .def = "0", .checks = UBX_CHECKS({ .kind = UBX_CHECK_RANGE, .flags = UBX_CHECK_MIN | UBX_CHECK_OR_ZERO, .min = PTRIG_STACK_MIN }), .doc = "stack size of the thread in bytes (default 0: the system's; this machine may need more)" },
	{ .name = "autostop_steps", .type_name = "long", .max = 1, .def = "0", .checks = UBX_CHECKS(UBX_AT_LEAST(0)), .doc = "> 0: stop stepping after this many cycles" },
	TRIG_CHAIN_CONFIGS,
	{ .name = NULL },
};

static const ubx_proto_port_t ptrig_ports[] = {
	TRIG_CHAIN_PORTS,
	{ .name = "shutdown", .in_type_name = "int", .in_len = 1, .doc = "a value other than 0 stops stepping (the block stays active until stop)" },
	{ .name = NULL },
};

/* The thread's settings, read and checked in start. */
struct ptrig_attr {
	int64_t period_ns;
	int policy;
	int priority;
	cpu_set_t cpus;
	int has_cpus;
	char thread_name[16]; /* the kernel's limit, NUL included */
	size_t stacksize;     /* 0: default */
	long autostop_steps;  /* 0: never */
};

struct ptrig_info {
	struct trig_chains chains;
	struct ptrig_attr attr;
	ubx_port_t *p_shutdown;
	pthread_t thread;
	int running;         /* a thread was created and is not yet joined */
	atomic_int stop_req; /* stop asks the thread to leave its loop */
	sem_t wake;          /* posted by stop: ends the thread's sleep at once */
	atomic_long cycles;  /* cycles stepped in this run */
	atomic_long skipped; /* releases missed in this run (overruns) */
};

static const struct {
	const char *name;
	int policy;
} ptrig_policies[] = {
	{ "SCHED_OTHER", SCHED_OTHER },
	{ "SCHED_FIFO", SCHED_FIFO },
	{ "SCHED_RR", SCHED_RR },
};

/* sched_policy and sched_priority into attr. Fails with UBX_ECONFIG_VALUE
 * (logged) for an unknown policy or a priority out of the policy's range. */
static int attr_sched(ubx_block_t *b, struct ptrig_attr *attr)
{
	char name[32];
	long r = trig_config_string(b, "sched_policy", name, sizeof(name));
	int lo, hi;

	if (r < 0)
		return (int)r;
	attr->policy = -1;
	if (r == 0) {
		attr->policy = SCHED_OTHER;
		snprintf(name, sizeof(name), "SCHED_OTHER");
	}
	for (size_t i = 0; i < UBX_ARRAY_LEN(ptrig_policies) && attr->policy < 0; i++)
		if (strcmp(name, ptrig_policies[i].name) == 0)
			attr->policy = ptrig_policies[i].policy;
	if (attr->policy < 0) {
		ubx_err(b, "config 'sched_policy': \"%s\", expected one of \"SCHED_OTHER\", \"SCHED_FIFO\", \"SCHED_RR\"",
			name);
		return UBX_ECONFIG_VALUE;
	}
	attr->priority = 0;
	if ((r = trig_config_scalar(b, "sched_priority", "int", &attr->priority, sizeof(int))) < 0)
		return (int)r;
	lo = sched_get_priority_min(attr->policy);
	hi = sched_get_priority_max(attr->policy);
	if (attr->priority < lo || attr->priority > hi) {
		/* the declared check's words, with this system's range */
		ubx_err(b, "config 'sched_priority': %s%d, expected %d..%d (when sched_policy is \"%s\")",
			r == 0 ? "default " : "", attr->priority, lo, hi, name);
		return UBX_ECONFIG_VALUE;
	}
	return 0;
}

/* affinity into attr. Fails with UBX_ECONFIG_VALUE (logged) for a CPU id
 * that this machine does not have. */
static int attr_affinity(ubx_block_t *b, struct ptrig_attr *attr)
{
	const void *ptr;
	long len = ubx_config_data(b, "affinity", "int", &ptr);
	long ncpu = sysconf(_SC_NPROCESSORS_CONF);
	const int *cpus = ptr;

	if (len < 0) {
		ubx_err(b, "config affinity (int expected): %s", ubx_strerror((int)len));
		return (int)len;
	}
	CPU_ZERO(&attr->cpus);
	attr->has_cpus = len > 0;
	for (long i = 0; i < len; i++) {
		if (cpus[i] < 0 || cpus[i] >= ncpu || cpus[i] >= CPU_SETSIZE) {
			ubx_err(b, "config affinity[%ld]: CPU %d is not on this machine", i + 1, cpus[i]);
			return UBX_ECONFIG_VALUE;
		}
		CPU_SET(cpus[i], &attr->cpus);
	}
	return 0;
}

/* Reads and checks every thread setting. Returns 0 or a negative ubx_err
 * after logging the config and what was expected. */
static int attr_read(ubx_block_t *b, struct ptrig_attr *attr)
{
	struct ptrig_period p = { 0, 0 };
	long stacksize = 0;
	long r;

	memset(attr, 0, sizeof(*attr));
	if ((r = trig_config_scalar(b, "period", "struct ptrig_period", &p, sizeof(p))) < 0)
		return (int)r;
	if (p.sec < 0 || p.usec < 0 || p.sec > INT32_MAX) {
		if (p.sec < 0 || p.sec > INT32_MAX)
			ubx_err(b, "config 'period': at sec: %ld, expected 0..%ld", p.sec, (long)INT32_MAX);
		else
			ubx_err(b, "config 'period': at usec: %ld, expected >= 0", p.usec);
		return UBX_ECONFIG_VALUE;
	}
	attr->period_ns = (int64_t)p.sec * 1000000000 + (int64_t)p.usec * 1000;
	if ((r = attr_sched(b, attr)) < 0 || (r = attr_affinity(b, attr)) < 0)
		return (int)r;
	if ((r = trig_config_string(b, "thread_name", attr->thread_name, sizeof(attr->thread_name))) ==
		UBX_EOVERFLOW)
		ubx_err(b, "config thread_name: the kernel keeps at most 15 characters");
	if (r < 0)
		return (int)r;
	if (r == 0) /* the block's name, cut to what the kernel keeps */
		snprintf(attr->thread_name, sizeof(attr->thread_name), "%s", b->name);
	if ((r = trig_config_scalar(b, "stacksize", "long", &stacksize, sizeof(stacksize))) < 0)
		return (int)r;
	if (stacksize != 0 && stacksize < PTHREAD_STACK_MIN) {
		ubx_err(b, "config 'stacksize': %ld, expected 0 or >= %ld", stacksize,
			(long)PTHREAD_STACK_MIN);
		return UBX_ECONFIG_VALUE;
	}
	attr->stacksize = (size_t)stacksize;
	if ((r = trig_config_scalar(b, "autostop_steps", "long", &attr->autostop_steps,
		     sizeof(long))) < 0)
		return (int)r;
	if (attr->autostop_steps < 0) {
		ubx_err(b, "config 'autostop_steps': %ld, expected >= 0",
			attr->autostop_steps);
		return UBX_ECONFIG_VALUE;
	}
	return 0;
}

static int64_t mono_ns(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

/* Reads port shutdown: does it ask to stop? */
static int shutdown_requested(struct ptrig_info *inf)
{
	int v = 0;
	return inf->p_shutdown && ubx_port_read(inf->p_shutdown, &v, 1) > 0 && v != 0;
}

/* The thread: steps the chain, then sleeps until the next absolute release
 * time (so the period does not drift with the step's duration); with a
 * period of 0 (free-running, as microblx) it steps again at once. The sleep
 * is a wait on the `wake` semaphore until that time: stop() posts it, so the
 * thread leaves at once even in a long period and always by returning,
 * never by cancellation (a cancelled thread unwinds past frames that
 * sanitizers and cleanup code still consider live). */
static void *ptrig_thread(void *arg)
{
	ubx_block_t *b = arg;
	struct ptrig_info *inf = b->private_data;
	int64_t next;
	long cycles = 0, skipped = 0;
	int e;

	/* Named by itself before its first step (start checked the length). */
	if ((e = pthread_setname_np(pthread_self(), inf->attr.thread_name)) != 0)
		ubx_warn(b, "thread_name \"%s\" not set: %s", inf->attr.thread_name, strerror(e));
	next = mono_ns();
	while (!atomic_load_explicit(&inf->stop_req, memory_order_relaxed)) {
		trig_chains_step(&inf->chains);
		atomic_store_explicit(&inf->cycles, ++cycles, memory_order_relaxed);
		if (inf->attr.autostop_steps > 0 && cycles >= inf->attr.autostop_steps) {
			ubx_info(b, "autostop after %ld cycles: stepping stopped", cycles);
			break;
		}
		if (shutdown_requested(inf)) {
			ubx_info(b, "shutdown requested after %ld cycles: stepping stopped", cycles);
			break;
		}
		if (inf->attr.period_ns == 0)
			continue;
		long before = skipped;
		next = ptrig_release_next(next, inf->attr.period_ns, mono_ns(), &skipped);
		if (skipped != before) {
			atomic_store_explicit(&inf->skipped, skipped, memory_order_relaxed);
			if (before == 0) /* once per run: the total comes on stop */
				ubx_warn(b, "overrun in cycle %ld: %ld releases skipped", cycles,
					skipped - before);
		}
		struct timespec ts = { (time_t)(next / 1000000000), (long)(next % 1000000000) };
		while (sem_clockwait(&inf->wake, CLOCK_MONOTONIC, &ts) != 0 && errno == EINTR)
			;
	}
	return NULL;
}

/* Creates the thread with the settings of attr. Returns 0, or UBX_ESYSTEM
 * after logging which setting the system refused. */
static int thread_create(ubx_block_t *b, struct ptrig_info *inf)
{
	const struct ptrig_attr *a = &inf->attr;
	struct sched_param sp = { .sched_priority = a->priority };
	pthread_attr_t pa;
	const char *what = "pthread_attr_init";
	int e;

	if ((e = pthread_attr_init(&pa)) != 0)
		goto fail;
	what = "sched_policy/sched_priority";
	if ((e = pthread_attr_setinheritsched(&pa, PTHREAD_EXPLICIT_SCHED)) != 0 ||
		(e = pthread_attr_setschedpolicy(&pa, a->policy)) != 0 ||
		(e = pthread_attr_setschedparam(&pa, &sp)) != 0)
		goto fail_attr;
	what = "affinity";
	if (a->has_cpus && (e = pthread_attr_setaffinity_np(&pa, sizeof(a->cpus), &a->cpus)) != 0)
		goto fail_attr;
	what = "stacksize";
	if (a->stacksize && (e = pthread_attr_setstacksize(&pa, a->stacksize)) != 0)
		goto fail_attr;
	what = "pthread_create (policy, priority, affinity)";
	if ((e = pthread_create(&inf->thread, &pa, ptrig_thread, b)) != 0)
		goto fail_attr;
	pthread_attr_destroy(&pa);
	return 0;
fail_attr:
	pthread_attr_destroy(&pa);
fail:
	ubx_err(b, "start: %s refused: %s", what, strerror(e));
	return UBX_ESYSTEM;
}

/* Reads the chains; fails (logged) on a bad chain config. */
static int ptrig_init(ubx_block_t *b)
{
	struct ptrig_info *inf = calloc(1, sizeof(*inf));
	int r;

	if (!inf)
		return UBX_ENOMEM;
	if ((r = trig_chains_configure(&inf->chains, b)) < 0) {
		free(inf);
		return r;
	}
	inf->p_shutdown = ubx_port_get(b, "shutdown");
	b->private_data = inf;
	return 0;
}

/* Checks the thread settings and starts the thread. On failure (logged)
 * nothing runs and the block stays inactive. */
static int ptrig_start(ubx_block_t *b)
{
	struct ptrig_info *inf = b->private_data;
	int r;

	if ((r = attr_read(b, &inf->attr)) < 0)
		return r;
	if ((r = trig_chains_check_cycle(b)) < 0)
		return r;
	trig_chains_reset(&inf->chains);
	atomic_store(&inf->stop_req, 0);
	atomic_store(&inf->cycles, 0);
	atomic_store(&inf->skipped, 0);
	if (sem_init(&inf->wake, 0, 0) != 0) {
		ubx_err(b, "start: sem_init: %s", strerror(errno));
		return UBX_ESYSTEM;
	}
	if ((r = thread_create(b, inf)) < 0) {
		sem_destroy(&inf->wake);
		return r;
	}
	inf->running = 1;
	return 0;
}

/* Stops and joins the thread (at once, also in the middle of a long
 * period), then writes the statistics. */
static void ptrig_stop(ubx_block_t *b)
{
	struct ptrig_info *inf = b->private_data;

	if (inf->running) {
		atomic_store(&inf->stop_req, 1);
		sem_post(&inf->wake);
		pthread_join(inf->thread, NULL);
		sem_destroy(&inf->wake);
		inf->running = 0;
	}
	if (atomic_load(&inf->skipped))
		ubx_warn(b, "stopped after %ld cycles; %ld releases skipped by overruns",
			atomic_load(&inf->cycles), atomic_load(&inf->skipped));
	else
		ubx_debug(b, "stopped after %ld cycles", atomic_load(&inf->cycles));
	trig_chains_write_tstats(&inf->chains);
}

static void ptrig_cleanup(ubx_block_t *b)
{
	struct ptrig_info *inf = b->private_data;

	trig_chains_release(&inf->chains);
	free(inf);
	b->private_data = NULL;
}

static const ubx_proto_t ptrig_proto = {
	.name = "ubx/ptrig",
	.doc = "active trigger: a thread that steps the active chain every period",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.attrs = UBX_BLOCK_ATTR_TRIGGER | UBX_BLOCK_ATTR_ACTIVE,
	.ports = ptrig_ports,
	.configs = ptrig_configs,
	.init = ptrig_init,
	.start = ptrig_start,
	.stop = ptrig_stop,
	.cleanup = ptrig_cleanup,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	int r;

	if ((r = trig_types_register(nd)) < 0 || (r = ubx_type_register(nd, &ptrig_period_type)) < 0)
		return r;
	return ubx_proto_register(nd, &ptrig_proto);
}
