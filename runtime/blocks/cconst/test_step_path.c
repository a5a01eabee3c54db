/* test_step_path.c: the standard cblocks step without allocating or making a system call.
 *
 * The blocks (cconst, ramp_double, saturation_double, pid, math_double,
 * random, chained through real ubx/lfds_cyclic buffers; a ramp of every
 * other type, the other saturations, threshold fed through a
 * ubx/simple_fifo, and the C++ cppdemo) are set up and started, then a forked child traps every system call but write and exit
 * (common/steppath: the trap names the call) and steps them many times
 * while the allocator's calls are counted. Not under ASan (it replaces
 * malloc). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../common/blocktest.h"
#include "../common/steppath.h"

static const char *const modules[] = { "cconst", "ramp_double", "saturation_double", "pid",
	"math_double", "random", "ramp_float", "ramp_int8", "ramp_int16", "ramp_int32", "ramp_int64",
	"ramp_uint8", "ramp_uint16", "ramp_uint32", "ramp_uint64", "saturation_float", "saturation_int32",
	"saturation_int64", "threshold", "simple_fifo", "cppdemo", NULL };

/* The ramps of the other types, each into a buffer of its type. */
static const struct {
	const char *type, *elem;
} typed_ramps[] = {
	{ "ubx/ramp_float", "float" },
	{ "ubx/ramp_int8", "int8_t" },
	{ "ubx/ramp_int16", "int16_t" },
	{ "ubx/ramp_int32", "int32_t" },
	{ "ubx/ramp_int64", "int64_t" },
	{ "ubx/ramp_uint8", "uint8_t" },
	{ "ubx/ramp_uint16", "uint16_t" },
	{ "ubx/ramp_uint32", "uint32_t" },
	{ "ubx/ramp_uint64", "uint64_t" },
};
enum { NUM_TYPED = sizeof(typed_ramps) / sizeof(typed_ramps[0]) };

/* The saturations of the other types, fed by the ramp of their type. */
static const struct {
	const char *type;
	size_t ramp; /* index in typed_ramps */
} typed_sats[] = { { "ubx/saturation_float", 0 }, { "ubx/sat_int32", 3 }, { "ubx/sat_int64", 4 } };
enum { NUM_SATS = sizeof(typed_sats) / sizeof(typed_sats[0]) };

/* One value of the ramp's type whatever it is: 1 (slope) in every byte
 * width, as a config wants it. */
static void set_one(ubx_block_t *b, const char *config, const char *elem)
{
	union {
		float f;
		int8_t i8;
		int16_t i16;
		int32_t i32;
		int64_t i64;
	} u;

	if (elem[0] == 'f')
		u.f = 1.0f;
	else if (strstr(elem, "8_"))
		u.i8 = 1;
	else if (strstr(elem, "16_"))
		u.i16 = 1;
	else if (strstr(elem, "32_"))
		u.i32 = 1;
	else
		u.i64 = 1;
	BT_OK(ubx_config_set(b, config, &u, 1));
}

enum { STEPS = 10000 };

int main(void)
{
	static const double one = 1.0, slope = 0.001, lo = -0.5, hi = 0.5, kp = 2.0, ki = 0.1;
	struct {
		int min, max;
	} mm = { 0, 100 };
	ubx_node_t *nd = bt_node(modules);
	ubx_block_t *k = bt_block(nd, "ubx/cconst", "k");
	ubx_block_t *ramp = bt_block(nd, "ubx/ramp_double", "ramp");
	ubx_block_t *pid = bt_block(nd, "ubx/pid", "pid");
	ubx_block_t *sat = bt_block(nd, "ubx/saturation_double", "sat");
	ubx_block_t *sin = bt_block(nd, "ubx/math_double", "sin");
	ubx_block_t *rnd = bt_block(nd, "ubx/random", "rnd");
	ubx_block_t *b_k = bt_buffer(nd, "b_k", "double", 1, 2);
	ubx_block_t *b_ramp = bt_buffer(nd, "b_ramp", "double", 1, 2);
	ubx_block_t *b_pid = bt_buffer(nd, "b_pid", "double", 1, 2);
	ubx_block_t *b_sat = bt_buffer(nd, "b_sat", "double", 1, 2);
	ubx_block_t *b_sin = bt_buffer(nd, "b_sin", "double", 1, 2);
	ubx_block_t *b_rnd = bt_buffer(nd, "b_rnd", "unsigned int", 1, 2);
	ubx_block_t *thr = bt_block(nd, "ubx/threshold", "thr");
	ubx_block_t *fifo = bt_block(nd, "ubx/simple_fifo", "fifo");
	ubx_block_t *b_state = bt_buffer(nd, "b_state", "int", 1, 2);
	ubx_block_t *b_event = bt_buffer(nd, "b_event", "struct thres_event", 1, 2);
	ubx_block_t *cpp = bt_block(nd, "ubx/cppdemo", "cpp");
	ubx_block_t *b_cpp = bt_buffer(nd, "b_cpp", "unsigned int", 1, 2);
	ubx_block_t *b_demo = bt_buffer(nd, "b_demo", "struct cpp_demo_type", 1, 2);
	ubx_block_t *chain[6 + NUM_TYPED + NUM_SATS + 2] = { k, ramp, pid, sat, sin, rnd };
	size_t num_chain = 6;
	struct {
		int state;
	} thr_res = { -1 };
	struct {
		unsigned long calls; /* allocator calls while stepping */
		long n;              /* elements read from the last buffer */
		double y;            /* and its value */
	} res = { ~0ul, -1, 0.0 };
	int fds[2], st;
	pid_t child;

	bt_set_str(k, "type_name", "double");
	bt_set_doubles(k, "value", &one, 1);
	bt_connect(k, "out", b_k);
	bt_set_doubles(ramp, "slope", &slope, 1);
	bt_connect(ramp, "out", b_ramp);
	bt_set_doubles(pid, "Kp", &kp, 1);
	bt_set_doubles(pid, "Ki", &ki, 1);
	bt_connect(pid, "des", b_k);
	bt_connect(pid, "msr", b_ramp);
	bt_connect(pid, "out", b_pid);
	bt_set_doubles(sat, "lower_limits", &lo, 1);
	bt_set_doubles(sat, "upper_limits", &hi, 1);
	bt_connect(sat, "in", b_pid);
	bt_connect(sat, "out", b_sat);
	bt_set_str(sin, "func", "sin");
	bt_connect(sin, "x", b_sat);
	bt_connect(sin, "y", b_sin);
	BT_OK(ubx_config_set(rnd, "min_max_config", &mm, 1));
	bt_connect(rnd, "seed", b_rnd);
	bt_connect(rnd, "rnd", b_rnd);
	for (size_t i = 0; i < NUM_TYPED; i++) {
		char name[32];
		ubx_block_t *r, *buf;

		snprintf(name, sizeof(name), "r%zu", i);
		r = bt_block(nd, typed_ramps[i].type, name);
		snprintf(name, sizeof(name), "b_r%zu", i);
		buf = bt_buffer(nd, name, typed_ramps[i].elem, 1, 2);
		set_one(r, "slope", typed_ramps[i].elem);
		bt_connect(r, "out", buf);
		chain[num_chain++] = r;
	}
	for (size_t i = 0; i < NUM_SATS; i++) {
		const char *elem = typed_ramps[typed_sats[i].ramp].elem;
		char name[32];
		ubx_block_t *s = bt_block(nd, typed_sats[i].type, typed_sats[i].type + 4), *out;

		snprintf(name, sizeof(name), "b_r%zu", typed_sats[i].ramp);
		bt_connect(s, "in", ubx_block_get(nd, name));
		snprintf(name, sizeof(name), "b_s%zu", i);
		out = bt_buffer(nd, name, elem, 1, 2);
		set_one(s, "upper_limits", elem);
		set_one(s, "lower_limits", elem);
		bt_connect(s, "out", out);
		chain[num_chain++] = s;
	}
	/* threshold reads the sine through a simple_fifo (its read and write on
	 * the step path too); the sine comes from b_sin as well */
	bt_run(fifo);
	bt_connect(sin, "y", fifo);
	bt_set_doubles(thr, "threshold", &slope, 1);
	bt_connect(thr, "in", fifo);
	bt_connect(thr, "state", b_state);
	bt_connect(thr, "event", b_event);
	chain[num_chain++] = thr;
	/* cppdemo reads the random numbers */
	bt_connect(cpp, "foo", b_rnd);
	bt_connect(cpp, "bar", b_cpp);
	bt_connect(cpp, "demo", b_demo);
	chain[num_chain++] = cpp;
	for (size_t i = 0; i < num_chain; i++)
		bt_run(chain[i]);
	BT_CHECK(pipe(fds) == 0);
	fflush(NULL);

	child = fork();
	BT_CHECK(child >= 0);
	if (child == 0) {
		if (steppath_forbid_syscalls(NULL) != 0)
			_exit(2);
		steppath_count_begin();
		for (int s = 0; s < STEPS; s++)
			for (size_t i = 0; i < num_chain; i++)
				ubx_cblock_step(chain[i]);
		res.calls = (unsigned long)steppath_count_end();
		res.n = bt_buffer_read(b_sin, "double", &res.y, 1);
		if (bt_buffer_read(b_state, "int", &thr_res.state, 1) != 1)
			thr_res.state = -2;
		if (write(fds[1], &res, sizeof(res)) != sizeof(res) ||
			write(fds[1], &thr_res, sizeof(thr_res)) != sizeof(thr_res))
			_exit(3);
		_exit(0);
	}
	close(fds[1]);
	BT_CHECK(waitpid(child, &st, 0) == child);
	if (WIFEXITED(st) && WEXITSTATUS(st) == STEPPATH_TRAPPED)
		bt_fail(__FILE__, __LINE__, "a step made a system call (named above)");
	BT_CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0);
	BT_CHECK(read(fds[0], &res, sizeof(res)) == sizeof(res));
	BT_CHECK(read(fds[0], &thr_res, sizeof(thr_res)) == sizeof(thr_res));
	close(fds[0]);
	if (res.calls)
		bt_fail(__FILE__, __LINE__, "%lu allocator calls in %d steps", res.calls,
			STEPS);
	/* the chain really ran: sin of a value saturated to [-0.5, 0.5] came out */
	BT_CHECK(res.n == 1 && res.y >= -0.4795 && res.y <= 0.4795 && res.y != 0.0);
	/* and the threshold saw it through the fifo */
	BT_CHECK(thr_res.state == 0 || thr_res.state == 1);
	ubx_node_destroy(nd);
	return 0;
}
