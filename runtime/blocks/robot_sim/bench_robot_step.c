/* bench_robot_step.c: the step cost of the robot set's blocks through the core (ubx_cblock_step), against ubx/math_double's in the same run.
 *
 * Each block gets constant inputs from ubx/iconst iblocks (so every step
 * does its full work: kinematics FK, Jacobian and the 6 x 6 DLS of the
 * 6-DOF arm of examples/robot; cart_trajgen the profile towards a waypoint
 * it never reaches; robot_sim the integration of 6 joints) and writes its
 * outputs into ubx/lfds_cyclic buffers, as in a composition. The baseline
 * is ubx/math_double (sin of one value, iconst in, lfds_cyclic out): the
 * smallest real block step, so the ratios say how many such steps each
 * robot block costs. Run by bench/cases/robot-step.sh.
 * usage: bench_robot_step [CYCLES] (default 200000); prints one line
 * "block ns_per_step" per block; exits 1 on any failure (blocktest.h). */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "../common/blocktest.h"

#ifndef UBX_ROBOT_MODELS
#error "UBX_ROBOT_MODELS (examples/robot/models) must be defined"
#endif

static const char *const modules[] = { "iconst", "math_double", "robot_sim", "kinematics", "cart_trajgen", NULL };

static double now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* An ubx/iconst of n doubles connected to input port `port` of b. */
static void const_input(ubx_node_t *nd, ubx_block_t *b, const char *port, const double *v, long n)
{
	char name[96];
	ubx_block_t *c;

	snprintf(name, sizeof(name), "%s_%s", b->name, port);
	c = bt_block(nd, "ubx/iconst", name);
	bt_set_str(c, "type_name", "double");
	bt_set_int(c, "data_len", n);
	bt_set_doubles(c, "value", v, (size_t)n);
	bt_run(c);
	bt_connect(b, port, c);
}

/* An lfds_cyclic buffer behind output port `port` of b. */
static void buffered_output(ubx_node_t *nd, ubx_block_t *b, const char *port, const char *type, long n)
{
	char name[96];

	snprintf(name, sizeof(name), "%s_%s", b->name, port);
	bt_connect(b, port, bt_buffer(nd, name, type, n, 4));
}

/* ns per ubx_cblock_step of b over `cycles` steps (after a warm-up). */
static double step_ns(ubx_block_t *b, long cycles)
{
	double t0;

	for (long i = 0; i < 1000; i++)
		BT_OK(ubx_cblock_step(b));
	t0 = now_ns();
	for (long i = 0; i < cycles; i++)
		ubx_cblock_step(b);
	return (now_ns() - t0) / (double)cycles;
}

int main(int argc, char **argv)
{
	static const double x = 0.3, q6[] = { 0.3, -0.4, 0.9, 0.5, -0.7, 0.2 };
	static const double qd6[] = { 0.1, 0.2, -0.1, 0.3, 0.0, -0.2 }, tw[] = { 0.05, -0.02, 0.01, 0.1, 0.0, -0.1 };
	static const double pose[] = { 0.4, 0.1, 0.3, 0.70710678118654752, 0.70710678118654752, 0, 0 };
	static const double wp[] = { 0.45, 0.15, 0.35, 0.70710678118654752, 0.70710678118654752, 0, 0,
		0.45, -0.15, 0.35, 0.5, 0.86602540378443865, 0, 0 };
	long cycles = argc > 1 ? strtol(argv[1], NULL, 10) : 200000;
	ubx_node_t *nd = bt_node(modules);
	ubx_block_t *math, *kin, *tj, *sim;

	if (cycles < 1) {
		fprintf(stderr, "usage: bench_robot_step [CYCLES >= 1]\n");
		return 1;
	}
	ubx_node_set_loglevel(nd, UBX_LOGLEVEL_WARN);

	math = bt_block(nd, "ubx/math_double", "math");
	bt_set_str(math, "func", "sin");
	const_input(nd, math, "x", &x, 1);
	buffered_output(nd, math, "y", "double", 1);
	bt_run(math);

	kin = bt_block(nd, "ubx/kinematics", "kin");
	bt_set_int(kin, "num_joints", 6);
	bt_set_str(kin, "model", UBX_ROBOT_MODELS "/arm6.urdf");
	const_input(nd, kin, "msr_jntpos", q6, 6);
	const_input(nd, kin, "msr_jntvel", qd6, 6);
	const_input(nd, kin, "cmd_ee_twist", tw, 6);
	buffered_output(nd, kin, "msr_ee_pose", "double", 7);
	buffered_output(nd, kin, "msr_ee_twist", "double", 6);
	buffered_output(nd, kin, "cmd_jntvel", "double", 6);
	bt_run(kin);

	tj = bt_block(nd, "ubx/cart_trajgen", "cart_tj");
	bt_set_doubles(tj, "waypoints", wp, sizeof(wp) / sizeof(wp[0]));
	const_input(nd, tj, "msr_pos", pose, 7);
	buffered_output(nd, tj, "cmd_vel", "double", 6);
	buffered_output(nd, tj, "done", "int", 1);
	buffered_output(nd, tj, "des_pos", "double", 7);
	buffered_output(nd, tj, "waypoint", "int", 1);
	bt_run(tj);

	sim = bt_block(nd, "ubx/robot_sim", "robot_drv");
	bt_set_int(sim, "num_joints", 6);
	const_input(nd, sim, "cmd_jntvel", qd6, 6);
	buffered_output(nd, sim, "msr_jntpos", "double", 6);
	buffered_output(nd, sim, "msr_jntvel", "double", 6);
	buffered_output(nd, sim, "status", "int", 6);
	bt_run(sim);

	printf("math_double %.2f\n", step_ns(math, cycles));
	printf("kinematics %.2f\n", step_ns(kin, cycles));
	printf("cart_trajgen %.2f\n", step_ns(tj, cycles));
	printf("robot_sim %.2f\n", step_ns(sim, cycles));
	ubx_node_destroy(nd);
	return 0;
}
