/* test_robot_loop.c: the robot set in a closed loop (cart_trajgen -> kinematics -> robot_sim -> kinematics, the arms of examples/robot) reaches its waypoints, and its steps make no allocation and no system call.
 *
 * For the 6-DOF arm of robot_cart.usc and the planar 3-DOF arm of
 * robot_basic.usc, the blocks are connected through real ubx/lfds_cyclic
 * buffers and stepped in the order of robot_cart.usc (trig: cart_tj, then
 * robot_drv, kin). A forked child runs both loops to the end under a seccomp filter
 * that traps every system call but write and exit_group (the trap names
 * the call), with the allocator's calls counted (common/steppath.h). Not
 * under the sanitizers, which replace malloc themselves. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../common/blocktest.h"
#include "../common/steppath.h"
#include "../kinematics/frame.h"

static const char *const modules[] = { "robot_sim", "kinematics", "cart_trajgen", NULL };

/* A robot, its start and its waypoints. */
struct robot_case {
	const char *name; /* block name prefix */
	const char *model;
	long n;
	const double *init_jntpos;
	const double *waypoints;
	size_t num_wp;
};

/* The configuration of robot_cart.usc (tool pointing down: the pitches
 * 0.4 + 1.6 + (pi - 2) add up to pi). */
static const double arm6_init[] = { 0, 0.4, 1.6, 0, 1.1415926535897931, 0 };
static const double arm6_wp[] = {
	0.45,
	0.15,
	0.35,
	0.70710678118654752,
	0.70710678118654752,
	0,
	0,
	0.45,
	-0.15,
	0.35,
	0.5,
	0.86602540378443865,
	0,
	0,
	0.5,
	0,
	0.45,
	0.70710678118654752,
	0.70710678118654752,
	0,
	0,
};
/* robot_basic.usc's planar arm (3 joints < 6: the DLS leaves the
 * directions it cannot move in alone) through poses in its plane z = 0.1,
 * turned about z by 0.5 and -0.3 rad: q = (0, 0, sin(yaw/2), cos(yaw/2)). */
static const double planar3_init[] = { 0.3, 0.6, 0.4 };
static const double planar3_wp[] = {
	0.6,
	0.3,
	0.1,
	0,
	0,
	0.24740395925452294,
	0.96891242171064473,
	0.8,
	-0.2,
	0.1,
	0,
	0,
	-0.14943813247359922,
	0.98877107793604224,
};
static const struct robot_case cases[] = {
	{ "arm6", UBX_ROBOT_MODELS "/arm6.urdf", 6, arm6_init, arm6_wp, 3 },
	{ "planar3", UBX_ROBOT_MODELS "/planar3.urdf", 3, planar3_init, planar3_wp, 2 },
};

enum { NUM_CASES = 2,
	MAX_CYCLES = 20000 };

struct robot_loop {
	ubx_block_t *chain[3]; /* in trig order */
	ubx_block_t *pose_obs, *done_obs;
	ubx_block_t *pose, *twist; /* the loop's own buffers, for the faults */
	ubx_block_t *twist_obs;
};

/* A block of type `type` named CASE_name. */
static ubx_block_t *loop_block(ubx_node_t *nd, const struct robot_case *rc, const char *type, const char *name)
{
	char full[64];

	snprintf(full, sizeof(full), "%s_%s", rc->name, name);
	return bt_block(nd, type, full);
}

/* A buffer of n elements of type named CASE_name. */
static ubx_block_t *loop_buffer(ubx_node_t *nd, const struct robot_case *rc, const char *name, const char *type,
	long n)
{
	char full[64];

	snprintf(full, sizeof(full), "%s_%s", rc->name, name);
	return bt_buffer(nd, full, type, n, 1);
}

static struct robot_loop robot_loop(ubx_node_t *nd, const struct robot_case *rc)
{
	static const double max_vel = 0.4, max_acc = 2.0, max_rot_vel = 1.0, jvmax = 1.5;
	ubx_block_t *tj = loop_block(nd, rc, "ubx/cart_trajgen", "cart_tj");
	ubx_block_t *sim = loop_block(nd, rc, "ubx/robot_sim", "robot_drv");
	ubx_block_t *kin = loop_block(nd, rc, "ubx/kinematics", "kin");
	ubx_block_t *pos = loop_buffer(nd, rc, "pos", "double", rc->n);
	ubx_block_t *vel = loop_buffer(nd, rc, "vel", "double", rc->n);
	ubx_block_t *jcmd = loop_buffer(nd, rc, "jcmd", "double", rc->n);
	ubx_block_t *pose = loop_buffer(nd, rc, "pose", "double", 7);
	ubx_block_t *twist = loop_buffer(nd, rc, "twist", "double", 6);
	struct robot_loop l = { { tj, sim, kin }, loop_buffer(nd, rc, "pose_obs", "double", 7),
		loop_buffer(nd, rc, "done_obs", "int", 1), pose, twist,
		loop_buffer(nd, rc, "twist_obs", "double", 6) };

	bt_set_int(sim, "num_joints", rc->n);
	bt_set_doubles(sim, "init_jntpos", rc->init_jntpos, (size_t)rc->n);
	bt_set_doubles(sim, "max_jntvel", &jvmax, 1);
	bt_set_int(kin, "num_joints", rc->n);
	bt_set_str(kin, "model", rc->model);
	bt_set_doubles(tj, "waypoints", rc->waypoints, 7 * rc->num_wp);
	bt_set_doubles(tj, "max_vel", &max_vel, 1);
	bt_set_doubles(tj, "max_acc", &max_acc, 1);
	bt_set_doubles(tj, "max_rot_vel", &max_rot_vel, 1);
	bt_connect(sim, "msr_jntpos", pos);
	bt_connect(kin, "msr_jntpos", pos);
	bt_connect(sim, "msr_jntvel", vel);
	bt_connect(kin, "msr_jntvel", vel);
	bt_connect(kin, "cmd_jntvel", jcmd);
	bt_connect(sim, "cmd_jntvel", jcmd);
	bt_connect(kin, "msr_ee_pose", pose);
	bt_connect(kin, "msr_ee_pose", l.pose_obs);
	bt_connect(tj, "msr_pos", pose);
	bt_connect(tj, "cmd_vel", twist);
	bt_connect(kin, "cmd_ee_twist", twist);
	bt_connect(tj, "done", l.done_obs);
	bt_connect(tj, "cmd_vel", l.twist_obs);
	for (int i = 0; i < 3; i++)
		bt_run(l.chain[i]);
	return l;
}

/* Steps the chain until cart_tj says done (at most MAX_CYCLES). Returns
 * the cycles run, -1 when never done. */
static int robot_loop_run(const struct robot_loop *l, double pose[7])
{
	int done = 0;

	for (int c = 1; c <= MAX_CYCLES; c++) {
		for (int i = 0; i < 3; i++)
			ubx_cblock_step(l->chain[i]);
		bt_buffer_read(l->pose_obs, "double", pose, 7);
		if (bt_buffer_read(l->done_obs, "int", &done, 1) == 1 && done)
			return c;
	}
	return -1;
}

/* The blocks' fault paths on the step path too (the warnings they log
 * included), in the middle of the arm's way to its first waypoint: 250
 * cycles, a NaN twist into the kinematics and a NaN pose into the
 * generator, 250 more, then the driver dead for 400 cycles: kin gets no
 * joint positions, so writes no pose, and cart_tj, after its timeout,
 * stops the arm (its twist exactly 0 at the end). Returns 0, or -1 when
 * the arm was not moving before, -2 when the twist did not stop. The
 * loop then goes on (robot_loop_run) with the driver back. */
static int robot_loop_faults(const struct robot_loop *l)
{
	static const double nan6[6] = { NAN, 0, 0, 0, 0, 0 }, nan7[7] = { 0, NAN, 0, 0, 0, 0, 1 };
	ubx_block_t *tj = l->chain[0], *sim = l->chain[1], *kin = l->chain[2];
	double scratch[7], tw[6] = { 0 }, moving = 0.0;

	for (int c = 0; c < 900; c++) {
		if (c == 250) {
			bt_buffer_write(l->twist, "double", nan6, 6);
			ubx_cblock_step(kin);
			bt_buffer_read(l->pose, "double", scratch, 7);
			bt_buffer_write(l->pose, "double", nan7, 7);
		}
		ubx_cblock_step(tj);
		if (c < 500)
			ubx_cblock_step(sim);
		ubx_cblock_step(kin);
		bt_buffer_read(l->twist_obs, "double", tw, 6);
		if (c == 499)
			moving = fabs(tw[0]) + fabs(tw[1]) + fabs(tw[2]);
	}
	if (!(moving > 0.01))
		return -1;
	for (int k = 0; k < 6; k++)
		if (tw[k] != 0.0)
			return -2;
	return 0;
}

struct loop_result {
	long allocs;
	int faults;
	int cycles[NUM_CASES];
	double pose[NUM_CASES][7];
};

int main(void)
{
	ubx_node_t *nd = bt_node(modules);
	struct robot_loop loops[NUM_CASES];
	struct loop_result res = { -1, -1, { -1, -1 }, { { 0 } } };
	int fds[2], st;
	double rv[3];
	pid_t child;

	for (int i = 0; i < NUM_CASES; i++)
		loops[i] = robot_loop(nd, &cases[i]);
	BT_CHECK(pipe(fds) == 0);
	fflush(NULL);
	child = fork();
	BT_CHECK(child >= 0);
	if (child == 0) {
		close(fds[0]);
		if (steppath_forbid_syscalls(NULL) != 0)
			_exit(3);
		steppath_count_begin();
		res.faults = robot_loop_faults(&loops[0]);
		for (int i = 0; i < NUM_CASES; i++)
			res.cycles[i] = robot_loop_run(&loops[i], res.pose[i]);
		res.allocs = steppath_count_end();
		if (write(fds[1], &res, sizeof(res)) != sizeof(res))
			_exit(4);
		_exit(0);
	}
	close(fds[1]);
	BT_CHECK(waitpid(child, &st, 0) == child);
	if (WIFEXITED(st) && WEXITSTATUS(st) == STEPPATH_TRAPPED)
		bt_fail(__FILE__, __LINE__, "the robot blocks made a system call on the step path (above)");
	BT_CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0);
	BT_CHECK(read(fds[0], &res, sizeof(res)) == sizeof(res));
	close(fds[0]);
	if (res.allocs != 0)
		bt_fail(__FILE__, __LINE__, "%ld allocator calls in the loops", res.allocs);
	/* the dead driver stopped the arm; with it back the arm got to its
	 * last waypoint again */
	if (res.faults)
		bt_fail(__FILE__, __LINE__, "faults: %s",
			res.faults == -2 ? "cart_tj did not stop without joint positions" : "the arm was not moving");
	BT_CHECK(bt_log_contains(nd, "no msr_pos for 100 ms: stopping"));
	/* each trajectory was done, and the tool is at its last waypoint */
	for (int i = 0; i < NUM_CASES; i++) {
		const double *last = cases[i].waypoints + 7 * (cases[i].num_wp - 1);
		const double *p = res.pose[i];

		if (res.cycles[i] < 0)
			bt_fail(__FILE__, __LINE__, "%s: not done after %d cycles; pose %g %g %g", cases[i].name,
				MAX_CYCLES, p[0], p[1], p[2]);
		fprintf(stderr, "%s: done after %d cycles\n", cases[i].name, res.cycles[i]);
		for (int k = 0; k < 3; k++)
			BT_NEAR(p[k], last[k], 0.001);
		BT_CHECK(frame_quat_error(rv, p + 3, last + 3) <= 0.01);
	}
	ubx_node_destroy(nd);
	return 0;
}
