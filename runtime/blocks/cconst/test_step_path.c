/* test_step_path.c: the standard cblocks step without allocating or making a system call.
 *
 * The blocks (cconst, ramp_double, saturation_double, pid, math_double,
 * random, chained through real ubx/lfds_cyclic buffers) are set up and
 * started, then a forked child traps every system call but write and exit
 * (common/steppath: the trap names the call) and steps them many times
 * while the allocator's calls are counted. Not under ASan (it replaces
 * malloc). */
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../common/blocktest.h"
#include "../common/steppath.h"

static const char *const modules[] = { "cconst", "ramp_double", "saturation_double", "pid",
	"math_double", "random", NULL };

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
	ubx_block_t *chain[] = { k, ramp, pid, sat, sin, rnd };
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
	for (size_t i = 0; i < UBX_ARRAY_LEN(chain); i++)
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
			for (size_t i = 0; i < UBX_ARRAY_LEN(chain); i++)
				ubx_cblock_step(chain[i]);
		res.calls = (unsigned long)steppath_count_end();
		res.n = bt_buffer_read(b_sin, "double", &res.y, 1);
		if (write(fds[1], &res, sizeof(res)) != sizeof(res))
			_exit(3);
		_exit(0);
	}
	close(fds[1]);
	BT_CHECK(waitpid(child, &st, 0) == child);
	if (WIFEXITED(st) && WEXITSTATUS(st) == STEPPATH_TRAPPED)
		bt_fail(__FILE__, __LINE__, "a step made a system call (named above)");
	BT_CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0);
	BT_CHECK(read(fds[0], &res, sizeof(res)) == sizeof(res));
	close(fds[0]);
	if (res.calls)
		bt_fail(__FILE__, __LINE__, "%lu allocator calls in %d steps", res.calls,
			STEPS);
	/* the chain really ran: sin of a value saturated to [-0.5, 0.5] came out */
	BT_CHECK(res.n == 1 && res.y >= -0.4795 && res.y <= 0.4795 && res.y != 0.0);
	ubx_node_destroy(nd);
	return 0;
}
