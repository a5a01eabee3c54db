/* test_cart_trajgen.c: ubx/cart_trajgen between real buffers, closing the loop over an ideal integrator: waypoints reached in order within tolerance, max_vel and max_acc kept, the trapezoid's phases, loop, config errors. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../common/blocktest.h"
#include "../kinematics/frame.h"

static const char *const modules[] = { "cart_trajgen", NULL };

struct tj_rig {
	ubx_block_t *tj, *msr, *cmd, *done, *des, *index;
};

static struct tj_rig tj_rig(ubx_node_t *nd, const char *name, const double *wp, size_t num_wp)
{
	struct tj_rig r;
	char bn[64];

	r.tj = bt_block(nd, "ubx/cart_trajgen", name);
	bt_set_doubles(r.tj, "waypoints", wp, 7 * num_wp);
#define TJ_BUF(field, port, type, len) \
	snprintf(bn, sizeof(bn), "%s_%s", name, port); \
	r.field = bt_buffer(nd, bn, type, len, 2); \
	bt_connect(r.tj, port, r.field)
	TJ_BUF(msr, "msr_pos", "double", 7);
	TJ_BUF(cmd, "cmd_vel", "double", 6);
	TJ_BUF(done, "done", "int", 1);
	TJ_BUF(des, "des_pos", "double", 7);
	TJ_BUF(index, "waypoint", "int", 1);
#undef TJ_BUF
	return r;
}

/* What a run of the loop saw. */
struct tj_run {
	int steps;    /* until done (or the limit) */
	int order_ok; /* waypoint indices only ever went up by one, or back to 0 */
	int last_index;
	int wraps;                                             /* times the index went back to 0 */
	double peak_vel, peak_rot_vel, peak_acc, peak_rot_acc; /* |v|, |w|, |dv|/dt, |dw|/dt */
	int first_at_max;                                      /* first step with |v| >= 0.999 max_vel (-1: none) */
	double pose[7];
	double max_x; /* the largest x the pose had */
};

static double norm3(const double *v)
{
	return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Steps the generator against an ideal robot (pose += twist * dt, the
 * orientation turned by w dt in the base frame) from pose0 until done or
 * max_steps, with one step of delay like the composition's buffers. */
static struct tj_run tj_loop(struct tj_rig *r, const double pose0[7], double dt, double max_vel, int max_steps)
{
	struct tj_run run = { .order_ok = 1, .first_at_max = -1 };
	double prev[6] = { 0 }, cmd[6];
	struct frame f, turn;
	int done = 0, index = 0;

	memcpy(run.pose, pose0, sizeof(run.pose));
	for (run.steps = 0; run.steps < max_steps && !done; run.steps++) {
		bt_buffer_write(r->msr, "double", run.pose, 7);
		BT_OK(ubx_cblock_step(r->tj));
		BT_CHECK(bt_buffer_read(r->cmd, "double", cmd, 6) == 6);
		BT_CHECK(bt_buffer_read(r->done, "int", &done, 1) == 1);
		BT_CHECK(bt_buffer_read(r->index, "int", &index, 1) == 1);
		if (index == 0 && run.last_index > 0)
			run.wraps++;
		else if (index != run.last_index && index != run.last_index + 1)
			run.order_ok = 0;
		run.last_index = index;
		run.peak_vel = fmax(run.peak_vel, norm3(cmd));
		run.peak_rot_vel = fmax(run.peak_rot_vel, norm3(cmd + 3));
		for (int k = 0; k < 6; k++)
			prev[k] = cmd[k] - prev[k];
		run.peak_acc = fmax(run.peak_acc, norm3(prev) / dt);
		run.peak_rot_acc = fmax(run.peak_rot_acc, norm3(prev + 3) / dt);
		memcpy(prev, cmd, sizeof(prev));
		if (run.first_at_max < 0 && norm3(cmd) >= 0.999 * max_vel)
			run.first_at_max = run.steps;
		/* the ideal robot */
		for (int k = 0; k < 3; k++)
			run.pose[k] += cmd[k] * dt;
		run.max_x = fmax(run.max_x, run.pose[0]);
		BT_CHECK(frame_rot_from_quat(f.R, run.pose + 3) == 0);
		if (norm3(cmd + 3) > 0.0) {
			const double axis[3] = { cmd[3] / norm3(cmd + 3), cmd[4] / norm3(cmd + 3),
				cmd[5] / norm3(cmd + 3) };

			frame_identity(&turn);
			frame_rot_axis_angle(turn.R, axis, norm3(cmd + 3) * dt);
			memset(f.p, 0, sizeof(f.p));
			frame_mul(&f, &turn, &f);
			frame_quat_from_rot(run.pose + 3, f.R);
		}
	}
	return run;
}

static double angle_between(const double *qa, const double *qb)
{
	double rv[3];

	return frame_quat_error(rv, qa, qb);
}

/* A straight 0.3 m move (max_vel 0.1, max_acc 0.5, gain 10, dt 0.001):
 * the speed ramps up for max_vel / max_acc = 0.2 s (200 steps, 0.01 m),
 * cruises until sqrt(2 a (d - d0/2)) = 0.1 with d0 = a / gain^2 = 0.005,
 * i.e. d = 0.0125 (2.775 s), decelerates to a / gain = 0.05 at d0 (0.1 s),
 * then approaches linearly (time constant 1 / gain: 0.1 ln 5 = 0.16 s to
 * the tolerance 0.001): about 3.24 s. Then a turn of 90 deg about z and
 * a move back. */
static void test_profile(ubx_node_t *nd)
{
	static const double wp[] = { 0.3, 0, 0.5, 0, 0, 0, 1,
		0.3, 0, 0.5, 0, 0, 0.70710678118654752, 0.70710678118654752,
		0, 0.1, 0.5, 0, 0, 0, 1 };
	static const double pose0[] = { 0, 0, 0.5, 0, 0, 0, 1 };
	struct tj_rig r = tj_rig(nd, "tj", wp, 3);
	struct tj_run run;
	double des[7];

	bt_run(r.tj);
	run = tj_loop(&r, pose0, 0.001, 0.1, 20000);
	BT_CHECK(run.steps < 20000); /* done */
	BT_CHECK(run.order_ok && run.last_index == 2);
	BT_CHECK(norm3((const double[]){ run.pose[0] - wp[14], run.pose[1] - wp[15], run.pose[2] - wp[16] }) <=
		0.001);
	BT_CHECK(angle_between(run.pose + 3, wp + 17) <= 0.01);
	BT_CHECK(bt_buffer_read(r.des, "double", des, 7) == 7);
	for (int k = 0; k < 7; k++)
		BT_NEAR(des[k], wp[14 + k], 1e-12);
	/* limits: max_vel, max_rot_vel 0.5, max_acc, max_rot_acc 0.5 * 0.5 / 0.1 */
	BT_CHECK(run.peak_vel <= 0.1 + 1e-12 && run.peak_vel >= 0.0999);
	BT_CHECK(run.peak_rot_vel <= 0.5 + 1e-12 && run.peak_rot_vel >= 0.499);
	BT_CHECK(run.peak_acc <= 0.5 + 1e-9);
	BT_CHECK(run.peak_rot_acc <= 2.5 + 1e-9);
	/* the acceleration phase of the first move */
	BT_CHECK(run.first_at_max >= 199 && run.first_at_max <= 201);

	/* the first move alone: about 3.2 s + 0.23 s */
	{
		struct tj_rig r1 = tj_rig(nd, "tj1", wp, 1);
		struct tj_run one;

		bt_run(r1.tj);
		one = tj_loop(&r1, pose0, 0.001, 0.1, 20000);
		BT_CHECK(one.steps >= 3200 && one.steps <= 3270);
		BT_NEAR(one.pose[0], 0.3, 0.001);
		BT_CHECK(one.max_x <= 0.3); /* approached from one side: no overshoot */
	}
}

/* dt and the limits are configs: dt 0.01, max_vel 0.2, max_acc 1: the
 * ramp takes 0.2 s = 20 steps. With loop = 1 the generator goes round
 * (0, 1, 0, 1, ...) and never says done. */
static void test_loop_and_configs(ubx_node_t *nd)
{
	static const double wp[] = { 0.1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1 };
	static const double pose0[] = { 0, 0, 0, 0, 0, 0, 1 }, dt = 0.01, vmax = 0.2, amax = 1.0;
	struct tj_rig r = tj_rig(nd, "tj_loop", wp, 2);
	struct tj_run run;

	bt_set_doubles(r.tj, "dt", &dt, 1);
	bt_set_doubles(r.tj, "max_vel", &vmax, 1);
	bt_set_doubles(r.tj, "max_acc", &amax, 1);
	bt_set_int(r.tj, "loop", 1);
	bt_run(r.tj);
	/* 0.1 m each way takes about 0.5 + 0.2 s + the approach: 70+ steps */
	run = tj_loop(&r, pose0, dt, vmax, 1000);
	BT_CHECK(run.steps == 1000); /* never done */
	BT_CHECK(run.first_at_max >= 19 && run.first_at_max <= 21);
	BT_CHECK(run.peak_acc <= 1.0 + 1e-9 && run.peak_vel <= 0.2 + 1e-12);
	BT_CHECK(run.order_ok && run.wraps >= 2);
	/* gain 10 at dt 0.01 is 0.1: no warning */
	BT_CHECK(!bt_log_contains(nd, "gain * dt"));
}

static void test_config_errors(ubx_node_t *nd)
{
	static const double eight[8] = { 0, 0, 0, 0, 0, 0, 1, 0 }, zeroq[7] = { 0 }, neg = -0.1;
	static const double good[7] = { 0, 0, 0, 0, 0, 0, 1 };
	ubx_block_t *b = bt_block(nd, "ubx/cart_trajgen", "tj_err");

	BT_ERR(ubx_block_init(b), UBX_ECONFIG_UNSET);
	BT_ERR(ubx_config_set(b, "waypoints", eight, 8), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'waypoints': 8 values, expected a multiple of 7"));
	bt_set_doubles(b, "waypoints", zeroq, 7);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config waypoints: pose 0 (values 0..6) has a quaternion of length 0"));
	{
		/* a quaternion that is not finite is named so, not "length 0" */
		static const double nanq[7] = { 0, 0, 0, 0, 0, NAN, 1 };

		bt_set_doubles(b, "waypoints", nanq, 7);
		BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
		BT_CHECK(bt_log_contains(nd, "config waypoints: pose 0 (values 0..6) has a quaternion that is not "
					     "finite, expected 4 finite numbers, not all 0"));
	}
	bt_set_doubles(b, "waypoints", good, 7);
	{
		/* a loop gain the approach cannot take is warned about */
		ubx_block_t *g = bt_block(nd, "ubx/cart_trajgen", "tj_gain");
		static const double gain = 300.0;

		bt_set_doubles(g, "waypoints", good, 7);
		bt_set_doubles(g, "gain", &gain, 1);
		bt_run(g);
		BT_CHECK(bt_log_contains(nd, "config gain: gain * dt = 0.3; above 0.148"));
	}
	{
		/* each scalar config takes one value (docs/std-blocks: cart_trajgen) */
		static const char *const scalars[] = { "max_vel", "max_rot_vel", "max_acc", "tolerance",
			"rot_tolerance", "gain", "dt" };
		static const double two[2] = { 0.5, 0.5 };
		static const uint32_t two_flags[2] = { 0, 1 };
		char msg[96];

		for (size_t i = 0; i < sizeof(scalars) / sizeof(scalars[0]); i++) {
			BT_ERR(ubx_config_set(b, scalars[i], two, 2), UBX_ECONFIG_LEN);
			snprintf(msg, sizeof(msg), "config '%s': 2 elements, expected 0..1", scalars[i]);
			BT_CHECK(bt_log_contains(nd, msg));
		}
		BT_ERR(ubx_config_set(b, "loop", two_flags, 2), UBX_ECONFIG_LEN);
		BT_CHECK(bt_log_contains(nd, "config 'loop': 2 elements, expected 0..1"));
	}
	bt_set_doubles(b, "max_vel", &neg, 1);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'max_vel': -0.1, expected > 0"));
	BT_CHECK(b->state == UBX_STATE_PREINIT);
}

/* Before a pose arrives the command is 0; a NaN quaternion is not a pose. */
static void test_no_pose(ubx_node_t *nd)
{
	static const double wp[] = { 1, 0, 0, 0, 0, 0, 1 }, bad[] = { 0, 0, 0, 0, 0, 0, 0 };
	struct tj_rig r = tj_rig(nd, "tj_nopose", wp, 1);
	double cmd[6];
	int done;

	bt_run(r.tj);
	BT_OK(ubx_cblock_step(r.tj));
	BT_CHECK(bt_buffer_read(r.cmd, "double", cmd, 6) == 6);
	BT_CHECK(bt_buffer_read(r.done, "int", &done, 1) == 1 && done == 0);
	for (int k = 0; k < 6; k++)
		BT_CHECK(cmd[k] == 0.0);
	bt_buffer_write(r.msr, "double", bad, 7);
	BT_OK(ubx_cblock_step(r.tj));
	BT_CHECK(bt_buffer_read(r.cmd, "double", cmd, 6) == 6);
	for (int k = 0; k < 6; k++)
		BT_CHECK(cmd[k] == 0.0);
}

/* One step; reads what it wrote (every output, every step: the rings
 * hold two, so an unread one would be read a step late). */
static void tj_step(struct tj_rig *r, double cmd[6], int *done, int *index)
{
	BT_OK(ubx_cblock_step(r->tj));
	BT_CHECK(bt_buffer_read(r->cmd, "double", cmd, 6) == 6);
	BT_CHECK(bt_buffer_read(r->done, "int", done, 1) == 1);
	BT_CHECK(bt_buffer_read(r->index, "int", index, 1) == 1);
}

/* A read of fewer than 7 elements is no pose (a position with the last
 * orientation, or none, is not a measurement): before any pose the
 * command stays 0; after a good pose far from the waypoint, short reads
 * of a position at the waypoint reach nothing (no done, the command still
 * towards it). */
static void test_short_pose(ubx_node_t *nd)
{
	static const double wp[] = { 1, 0, 0, 0, 0, 0, 1 }, at_wp[] = { 1, 0, 0 };
	static const double far[] = { 0, 0, 0, 0, 0, 0, 1 };
	struct tj_rig r = tj_rig(nd, "tj_short", wp, 1);
	ubx_block_t *msr = bt_partial_buffer(nd, "tj_short_pmsr", "double", 7, 2);
	double cmd[6];
	int done, index;

	bt_connect(r.tj, "msr_pos", msr); /* the first iblock, r.msr, stays empty */
	bt_run(r.tj);
	bt_buffer_write(msr, "double", at_wp, 3);
	tj_step(&r, cmd, &done, &index);
	for (int k = 0; k < 6; k++)
		BT_CHECK(cmd[k] == 0.0);
	BT_CHECK(done == 0);
	bt_buffer_write(msr, "double", far, 7);
	tj_step(&r, cmd, &done, &index);
	BT_CHECK(cmd[0] > 0.0 && done == 0);
	for (int s = 0; s < 3; s++) {
		bt_buffer_write(msr, "double", at_wp, 3);
		tj_step(&r, cmd, &done, &index);
		BT_CHECK(done == 0 && index == 0 && cmd[0] > 0.0);
	}
	/* a whole pose there is reached */
	bt_buffer_write(msr, "double", wp, 7);
	tj_step(&r, cmd, &done, &index);
	BT_CHECK(done == 1);
}

/* One step of a fresh generator (waypoint wp, tolerance tol and
 * rot_tolerance rtol, 0: the defaults) at pose; whether it was done. */
static int tj_reached(ubx_node_t *nd, const char *name, const double wp[7], double tol, double rtol,
	const double pose[7])
{
	struct tj_rig r = tj_rig(nd, name, wp, 1);
	double cmd[6];
	int done, index;

	if (tol > 0)
		bt_set_doubles(r.tj, "tolerance", &tol, 1);
	if (rtol > 0)
		bt_set_doubles(r.tj, "rot_tolerance", &rtol, 1);
	bt_run(r.tj);
	bt_buffer_write(r.msr, "double", pose, 7);
	tj_step(&r, cmd, &done, &index);
	return done;
}

/* tolerance and rot_tolerance decide what is reached, each on its own
 * part of the pose, both limits inclusive: 0.25 m off (exact in binary) is
 * reached at tolerance 0.25, not at 0.2 or the default 0.001; 0.1 rad off
 * about z is reached at rot_tolerance 0.2, not at the default 0.01, nor
 * by a large tolerance (the angle is not a distance). */
static void test_tolerances(ubx_node_t *nd)
{
	static const double wp[] = { 0.5, 0, 0, 0, 0, 0, 1 }, off[] = { 0.25, 0, 0, 0, 0, 0, 1 };
	double turned[7] = { 0.5, 0, 0, 0, 0, 0, 0 };

	turned[5] = sin(0.05); /* 0.1 rad about z */
	turned[6] = cos(0.05);
	BT_CHECK(tj_reached(nd, "tj_tol_at", wp, 0.25, 0, off) == 1);
	BT_CHECK(tj_reached(nd, "tj_tol_below", wp, 0.2, 0, off) == 0);
	BT_CHECK(tj_reached(nd, "tj_tol_default", wp, 0, 0, off) == 0);
	BT_CHECK(tj_reached(nd, "tj_rtol_wide", wp, 0, 0.2, turned) == 1);
	BT_CHECK(tj_reached(nd, "tj_rtol_default", wp, 0, 0, turned) == 0);
	BT_CHECK(tj_reached(nd, "tj_rtol_not_tol", wp, 0.5, 0, turned) == 0);
	BT_CHECK(tj_reached(nd, "tj_tol_not_rtol", wp, 0, 0.5, off) == 0);
}

/* A pose that is not finite is no pose: one NaN position (a glitch
 * upstream) must not poison the command, which is integrated from step to
 * step; the generator goes on from the last good pose and, with good poses
 * again, commands finite twists within max_vel. */
static void test_nan_pose(ubx_node_t *nd)
{
	static const double wp[] = { 1, 0, 0, 0, 0, 0, 1 }, good[] = { 0, 0, 0, 0, 0, 0, 1 };
	static const double nan_pos[] = { NAN, 0, 0, 0, 0, 0, 1 }, inf_pos[] = { 0, INFINITY, 0, 0, 0, 0, 1 };
	struct tj_rig r = tj_rig(nd, "tj_nanpose", wp, 1);
	double cmd[6], before[6];

	bt_run(r.tj);
	for (int s = 0; s < 10; s++) {
		bt_buffer_write(r.msr, "double", good, 7);
		BT_OK(ubx_cblock_step(r.tj));
		BT_CHECK(bt_buffer_read(r.cmd, "double", before, 6) == 6);
	}
	BT_CHECK(before[0] > 0.0);
	for (int s = 0; s < 2; s++) {
		bt_buffer_write(r.msr, "double", s ? inf_pos : nan_pos, 7);
		BT_OK(ubx_cblock_step(r.tj));
		BT_CHECK(bt_buffer_read(r.cmd, "double", cmd, 6) == 6);
		for (int k = 0; k < 6; k++)
			BT_CHECK(isfinite(cmd[k]));
	}
	for (int s = 0; s < 10; s++) {
		bt_buffer_write(r.msr, "double", good, 7);
		BT_OK(ubx_cblock_step(r.tj));
		BT_CHECK(bt_buffer_read(r.cmd, "double", cmd, 6) == 6);
		for (int k = 0; k < 6; k++)
			BT_CHECK(isfinite(cmd[k]));
		BT_CHECK(norm3(cmd) <= 0.1 + 1e-12);
	}
	BT_CHECK(cmd[0] > before[0]); /* still accelerating towards x = 1 */
}

/* A pose that stops coming (its producer died, a queue stalled) must not
 * leave the last twist commanded for good: the arm would run on blind.
 * The pose is held for timeout_ms (simulated time, steps x dt, as
 * robot_sim's command), then the command decelerates to 0 at max_acc;
 * with poses again the approach goes on. dt 0.001, timeout_ms 50, max_vel
 * 0.1, max_acc 0.5: 50 steps held, then 0.1 / (0.5 * 0.001) = 200 steps
 * to rest. */
static void test_stale_pose(ubx_node_t *nd)
{
	static const double wp[] = { 1, 0, 0, 0, 0, 0, 1 };
	struct tj_rig r = tj_rig(nd, "tj_stale", wp, 1);
	double pose[7] = { 0, 0, 0, 0, 0, 0, 1 }, cmd[6], prev = 0.0;

	bt_set_int(r.tj, "timeout_ms", 50);
	bt_run(r.tj);
	for (int s = 0; s < 400; s++) { /* to cruise: 200 steps of ramp */
		bt_buffer_write(r.msr, "double", pose, 7);
		BT_OK(ubx_cblock_step(r.tj));
		BT_CHECK(bt_buffer_read(r.cmd, "double", cmd, 6) == 6);
		pose[0] += cmd[0] * 0.001;
	}
	BT_NEAR(cmd[0], 0.1, 1e-12);
	for (int s = 1; s <= 300; s++) { /* no pose from here */
		BT_OK(ubx_cblock_step(r.tj));
		BT_CHECK(bt_buffer_read(r.cmd, "double", cmd, 6) == 6);
		if (s <= 50)
			BT_NEAR(cmd[0], 0.1, 1e-12); /* held within the timeout */
		else
			BT_CHECK(cmd[0] < prev || cmd[0] == 0.0);
		BT_CHECK(prev - cmd[0] <= 0.5 * 0.001 + 1e-12); /* never faster than max_acc */
		prev = cmd[0];
	}
	BT_CHECK(norm3(cmd) == 0.0 && norm3(cmd + 3) == 0.0);
	BT_CHECK(bt_log_contains(nd, "no msr_pos for 50 ms: stopping"));
	/* poses again: it goes on towards the waypoint */
	for (int s = 0; s < 10; s++) {
		bt_buffer_write(r.msr, "double", pose, 7);
		BT_OK(ubx_cblock_step(r.tj));
		BT_CHECK(bt_buffer_read(r.cmd, "double", cmd, 6) == 6);
	}
	BT_CHECK(cmd[0] > 0.0);
}

/* Segments of length 0 and waypoints already reached: each reached
 * waypoint is passed in one step (at most one per step), with no motion
 * and nothing that is not finite (d = 0 divides nothing); a single
 * waypoint with loop = 1 where the tool already is: never done, index 0,
 * at rest. */
static void test_degenerate_waypoints(ubx_node_t *nd)
{
	static const double wp[] = { 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0.01, 0, 0, 0, 0, 0, 1 };
	static const double pose0[] = { 0, 0, 0, 0, 0, 0, 1 };
	struct tj_rig r = tj_rig(nd, "tj_zero", wp, 3), l = tj_rig(nd, "tj_one", wp, 1);
	double cmd[6];
	int index, done;
	struct tj_run run;

	bt_run(r.tj);
	for (int s = 0; s < 2; s++) {
		bt_buffer_write(r.msr, "double", pose0, 7);
		BT_OK(ubx_cblock_step(r.tj));
		BT_CHECK(bt_buffer_read(r.index, "int", &index, 1) == 1 && index == s + 1);
		BT_CHECK(bt_buffer_read(r.cmd, "double", cmd, 6) == 6);
		BT_CHECK(bt_buffer_read(r.done, "int", &done, 1) == 1 && done == 0);
		/* towards A (none), then towards B (one step of max_acc dt) */
		BT_NEAR(norm3(cmd), s ? 0.5 * 0.001 : 0.0, 1e-15);
	}
	ubx_block_stop(r.tj);
	BT_OK(ubx_block_start(r.tj));
	run = tj_loop(&r, pose0, 0.001, 0.1, 10000);
	BT_CHECK(run.last_index == 2 && run.order_ok && run.steps < 10000);
	BT_NEAR(run.pose[0], 0.01, 0.001);

	bt_set_int(l.tj, "loop", 1);
	bt_run(l.tj);
	for (int s = 0; s < 5; s++) {
		bt_buffer_write(l.msr, "double", pose0, 7);
		BT_OK(ubx_cblock_step(l.tj));
		BT_CHECK(bt_buffer_read(l.index, "int", &index, 1) == 1 && index == 0);
		BT_CHECK(bt_buffer_read(l.done, "int", &done, 1) == 1 && done == 0);
		BT_CHECK(bt_buffer_read(l.cmd, "double", cmd, 6) == 6);
		BT_CHECK(norm3(cmd) == 0.0 && norm3(cmd + 3) == 0.0);
	}
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_profile(nd);
	test_loop_and_configs(nd);
	test_config_errors(nd);
	test_no_pose(nd);
	test_short_pose(nd);
	test_tolerances(nd);
	test_nan_pose(nd);
	test_stale_pose(nd);
	test_degenerate_waypoints(nd);
	ubx_node_destroy(nd);
	return 0;
}
