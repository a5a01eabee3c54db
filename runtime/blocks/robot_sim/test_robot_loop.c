/* test_robot_loop.c: the robot set in a closed loop (cart_trajgen -> kinematics -> robot_sim -> kinematics, the arm of examples/robot) reaches its waypoints, and its steps make no allocation and no system call.
 *
 * The blocks are connected through real ubx/lfds_cyclic buffers in the
 * order of examples/robot/robot_cart.usc (trig: cart_tj, then robot_drv,
 * kin). A forked child runs the loop to the end under a seccomp filter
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

/* The configuration of robot_cart.usc (tool pointing down: the pitches
 * 0.4 + 1.6 + (pi - 2) add up to pi). */
static const double init_jntpos[] = { 0, 0.4, 1.6, 0, 1.1415926535897931, 0 };
static const double waypoints[] = {
	0.45, 0.15, 0.35, 0.70710678118654752, 0.70710678118654752, 0, 0,
	0.45, -0.15, 0.35, 0.5, 0.86602540378443865, 0, 0,
	0.5, 0, 0.45, 0.70710678118654752, 0.70710678118654752, 0, 0,
};

enum { NUM_WP = 3, MAX_CYCLES = 20000 };

struct robot_loop {
	ubx_block_t *chain[3]; /* in trig order */
	ubx_block_t *pose_obs, *done_obs;
};

static struct robot_loop robot_loop(ubx_node_t *nd)
{
	static const double max_vel = 0.4, max_acc = 2.0, max_rot_vel = 1.0, jvmax = 1.5;
	ubx_block_t *tj = bt_block(nd, "ubx/cart_trajgen", "cart_tj");
	ubx_block_t *sim = bt_block(nd, "ubx/robot_sim", "robot_drv");
	ubx_block_t *kin = bt_block(nd, "ubx/kinematics", "kin");
	ubx_block_t *pos = bt_buffer(nd, "pos", "double", 6, 1), *vel = bt_buffer(nd, "vel", "double", 6, 1);
	ubx_block_t *jcmd = bt_buffer(nd, "jcmd", "double", 6, 1), *pose = bt_buffer(nd, "pose", "double", 7, 1);
	ubx_block_t *twist = bt_buffer(nd, "twist", "double", 6, 1);
	struct robot_loop l = { { tj, sim, kin }, bt_buffer(nd, "pose_obs", "double", 7, 1),
				bt_buffer(nd, "done_obs", "int", 1, 1) };

	bt_set_int(sim, "num_joints", 6);
	bt_set_doubles(sim, "init_jntpos", init_jntpos, 6);
	bt_set_doubles(sim, "max_jntvel", &jvmax, 1);
	bt_set_int(kin, "num_joints", 6);
	bt_set_str(kin, "model", UBX_ROBOT_MODELS "/arm6.urdf");
	bt_set_doubles(tj, "waypoints", waypoints, 7 * NUM_WP);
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

struct loop_result {
	long allocs;
	int cycles;
	double pose[7];
};

int main(void)
{
	ubx_node_t *nd = bt_node(modules);
	struct robot_loop l = robot_loop(nd);
	struct loop_result res = { -1, -1, { 0 } };
	int fds[2], st;
	double rv[3];
	pid_t child;

	BT_CHECK(pipe(fds) == 0);
	fflush(NULL);
	child = fork();
	BT_CHECK(child >= 0);
	if (child == 0) {
		close(fds[0]);
		if (steppath_forbid_syscalls(NULL) != 0)
			_exit(3);
		steppath_count_begin();
		res.cycles = robot_loop_run(&l, res.pose);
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
		bt_fail(__FILE__, __LINE__, "%ld allocator calls in %d cycles", res.allocs, res.cycles);
	/* the trajectory was done, and the tool is at the last waypoint */
	if (res.cycles < 0)
		bt_fail(__FILE__, __LINE__, "not done after %d cycles; pose %g %g %g", MAX_CYCLES, res.pose[0],
			res.pose[1], res.pose[2]);
	fprintf(stderr, "done after %d cycles\n", res.cycles);
	for (int k = 0; k < 3; k++)
		BT_NEAR(res.pose[k], waypoints[14 + k], 0.001);
	BT_CHECK(frame_quat_error(rv, res.pose + 3, waypoints + 17) <= 0.01);
	ubx_node_destroy(nd);
	return 0;
}
