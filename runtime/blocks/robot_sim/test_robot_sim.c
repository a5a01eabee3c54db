/* test_robot_sim.c: ubx/robot_sim between real buffers: integration, velocity and position clamping, status, config errors. */
#include <math.h>
#include <stdio.h>

#include "../common/blocktest.h"

static const char *const modules[] = { "robot_sim", NULL };

struct sim_rig {
	ubx_block_t *sim, *cmd, *pos, *vel, *status;
};

/* A robot_sim of n joints with a buffer on every port (configs set by the
 * caller before bt_run). */
static struct sim_rig sim_rig(ubx_node_t *nd, const char *name, long n)
{
	static const char *const ports[] = { "cmd_jntvel", "msr_jntpos", "msr_jntvel", "status" };
	ubx_block_t **bufs[4];
	struct sim_rig r;
	char bn[64];

	r.sim = bt_block(nd, "ubx/robot_sim", name);
	bt_set_int(r.sim, "num_joints", n);
	bufs[0] = &r.cmd;
	bufs[1] = &r.pos;
	bufs[2] = &r.vel;
	bufs[3] = &r.status;
	for (int i = 0; i < 4; i++) {
		snprintf(bn, sizeof(bn), "%s_%s", name, ports[i]);
		*bufs[i] = bt_buffer(nd, bn, i == 3 ? "int" : "double", n, 4);
		bt_connect(r.sim, ports[i], *bufs[i]);
	}
	return r;
}

/* One step with command cmd (NULL: none); reads back the three outputs. */
static void sim_cycle(struct sim_rig *r, const double *cmd, double *pos, double *vel, int *st, size_t n)
{
	if (cmd)
		bt_buffer_write(r->cmd, "double", cmd, n);
	BT_OK(ubx_cblock_step(r->sim));
	BT_CHECK(bt_buffer_read(r->pos, "double", pos, n) == (long)n);
	BT_CHECK(bt_buffer_read(r->vel, "double", vel, n) == (long)n);
	BT_CHECK(bt_buffer_read(r->status, "int", st, n) == (long)n);
}

/* dt = 0.01, start at (0.5, -1): 10 steps of (1, -2) give (0.6, -1.2).
 * Without new commands the last one is held for timeout_ms = 100 ms, i.e.
 * 10 more steps (to (0.7, -1.4)); the 11th stands still. */
static void test_integration(ubx_node_t *nd)
{
	static const double init[] = { 0.5, -1.0 }, dt = 0.01, cmd[] = { 1.0, -2.0 };
	struct sim_rig r = sim_rig(nd, "sim", 2);
	double pos[2], vel[2];
	int st[2];

	bt_set_doubles(r.sim, "init_jntpos", init, 2);
	bt_set_doubles(r.sim, "dt", &dt, 1);
	bt_run(r.sim);
	for (int k = 1; k <= 10; k++) {
		sim_cycle(&r, cmd, pos, vel, st, 2);
		BT_NEAR(pos[0], 0.5 + 0.01 * k, 1e-12);
		BT_NEAR(pos[1], -1.0 - 0.02 * k, 1e-12);
		BT_NEAR(vel[0], 1.0, 0.0);
		BT_NEAR(vel[1], -2.0, 0.0);
		BT_CHECK(st[0] == 0 && st[1] == 0);
	}
	for (int k = 1; k <= 10; k++) {
		sim_cycle(&r, NULL, pos, vel, st, 2);
		BT_NEAR(pos[0], 0.6 + 0.01 * k, 1e-12);
		BT_NEAR(pos[1], -1.2 - 0.02 * k, 1e-12);
	}
	sim_cycle(&r, NULL, pos, vel, st, 2);
	BT_NEAR(pos[0], 0.7, 1e-12);
	BT_NEAR(pos[1], -1.4, 1e-12);
	BT_CHECK(vel[0] == 0.0 && vel[1] == 0.0);
	BT_CHECK(st[0] == 0 && st[1] == 0); /* status reports the joints, not the command */
	/* a restart puts the robot back at init_jntpos, at rest (the last
	 * command is forgotten) */
	sim_cycle(&r, cmd, pos, vel, st, 2);
	BT_OK(ubx_block_stop(r.sim));
	BT_OK(ubx_block_start(r.sim));
	sim_cycle(&r, NULL, pos, vel, st, 2);
	BT_NEAR(pos[0], 0.5, 0.0);
	BT_NEAR(pos[1], -1.0, 0.0);
}

/* max_jntvel 0.5 (one for all), limits [-0.1, 0.18], dt 0.1 (the default
 * dt is 0.001, so this also checks dt is used): joint 0 is commanded 2
 * (clamped to 0.5, status 4: +0.05 per step; step 4 would reach 0.2,
 * stops at 0.18 with the partial velocity 0.03/0.1 = 0.3 and status 3,
 * then held with velocity 0); joint 1 is commanded -0.4 (-0.04 per step,
 * reaches -0.1 in step 3 with the partial velocity -0.02/0.1 = -0.2,
 * status 3). */
static void test_clamping(ubx_node_t *nd)
{
	static const double vmax = 0.5, lo = -0.1, hi = 0.18, dt = 0.1, cmd[] = { 2.0, -0.4 };
	static const double pos0[] = { 0.05, 0.1, 0.15, 0.18, 0.18 }, pos1[] = { -0.04, -0.08, -0.1, -0.1, -0.1 };
	static const double vel0[] = { 0.5, 0.5, 0.5, 0.3, 0.0 }, vel1[] = { -0.4, -0.4, -0.2, 0.0, 0.0 };
	static const int st0[] = { 4, 4, 4, 3, 3 }, st1[] = { 0, 0, 3, 3, 3 };
	struct sim_rig r = sim_rig(nd, "sim_lim", 2);
	double pos[2], vel[2];
	int st[2];

	bt_set_doubles(r.sim, "max_jntvel", &vmax, 1);
	bt_set_doubles(r.sim, "pos_limits_lower", &lo, 1);
	bt_set_doubles(r.sim, "pos_limits_upper", &hi, 1);
	bt_set_doubles(r.sim, "dt", &dt, 1);
	bt_run(r.sim);
	for (int k = 0; k < 5; k++) {
		sim_cycle(&r, cmd, pos, vel, st, 2);
		BT_NEAR(pos[0], pos0[k], 1e-12);
		BT_NEAR(pos[1], pos1[k], 1e-12);
		BT_NEAR(vel[0], vel0[k], 1e-12);
		BT_NEAR(vel[1], vel1[k], 1e-12);
		BT_CHECK(st[0] == st0[k] && st[1] == st1[k]);
	}
	/* leaving the limit is free; a NaN command stops the joint */
	{
		const double back[] = { -0.5, NAN };

		sim_cycle(&r, back, pos, vel, st, 2);
		BT_NEAR(pos[0], 0.13, 1e-12);
		BT_NEAR(pos[1], -0.1, 0.0);
		BT_CHECK(st[0] == 0 && st[1] == 2); /* fault wins over the limit */
	}
}

/* timeout_ms 0: a command acts only in the step it arrives. */
static void test_no_hold(ubx_node_t *nd)
{
	static const double cmd = 2.0;
	struct sim_rig r = sim_rig(nd, "sim_nohold", 1);
	double pos, vel;
	int st;

	bt_set_int(r.sim, "timeout_ms", 0);
	bt_run(r.sim);
	sim_cycle(&r, &cmd, &pos, &vel, &st, 1);
	BT_NEAR(pos, 0.002, 1e-15);
	sim_cycle(&r, NULL, &pos, &vel, &st, 1);
	BT_NEAR(pos, 0.002, 1e-15);
	BT_CHECK(vel == 0.0 && st == 0);
}

/* A very small dt: the command's hold (timeout_ms / dt steps, 1e29 here)
 * is beyond any step counter, so the command is held for good, never cut
 * to a wrapped or undefined count (converting 1e29 to unsigned long is
 * undefined behaviour; on x86-64 it gave a hold of 0 steps: the arm
 * stopped one step after each command). A very large dt holds a command
 * for the step it arrives in only. */
static void test_extreme_dt(ubx_node_t *nd)
{
	static const double cmd = 2.0, tiny = 1e-30, huge = 1e6;
	struct sim_rig r = sim_rig(nd, "sim_tiny_dt", 1), h = sim_rig(nd, "sim_huge_dt", 1);
	double pos, vel;
	int st;

	bt_set_doubles(r.sim, "dt", &tiny, 1);
	bt_run(r.sim);
	sim_cycle(&r, &cmd, &pos, &vel, &st, 1);
	for (int s = 0; s < 5; s++) {
		sim_cycle(&r, NULL, &pos, &vel, &st, 1);
		BT_CHECK(vel == 2.0 && st == 0);
	}
	bt_set_doubles(h.sim, "dt", &huge, 1);
	bt_run(h.sim);
	sim_cycle(&h, &cmd, &pos, &vel, &st, 1);
	BT_CHECK(pos == 2e6 && vel == 2.0);
	sim_cycle(&h, NULL, &pos, &vel, &st, 1);
	BT_CHECK(pos == 2e6 && vel == 0.0);
}

/* Per-joint limits: each joint meets its own (max_jntvel 0.1 and 1,
 * limits [0, 0.05] and [-1, 1]; dt 0.1). A short cmd_jntvel read replaces
 * only the joints it brought: joint 1 keeps its command (2 joints, then
 * one element). An unconnected cmd_jntvel leaves the robot at rest. */
static void test_per_joint_and_partial(ubx_node_t *nd)
{
	static const double vmax[] = { 0.1, 1.0 }, lo[] = { 0.0, -1.0 }, hi[] = { 0.05, 1.0 }, dt = 0.1;
	static const double cmd[] = { 0.5, 0.5 }, one = -0.2, init[] = { 0.01, 0.0 };
	struct sim_rig r = sim_rig(nd, "sim_joints", 2);
	ubx_block_t *p = bt_block(nd, "ubx/robot_sim", "sim_partial");
	ubx_block_t *pcmd = bt_partial_buffer(nd, "sim_partial_cmd", "double", 2, 2);
	ubx_block_t *ppos = bt_buffer(nd, "sim_partial_pos", "double", 2, 1);
	ubx_block_t *alone = bt_block(nd, "ubx/robot_sim", "sim_alone");
	ubx_block_t *apos = bt_buffer(nd, "sim_alone_pos", "double", 1, 1);
	double pos[2], vel[2];
	int st[2];

	bt_set_doubles(r.sim, "max_jntvel", vmax, 2);
	bt_set_doubles(r.sim, "pos_limits_lower", lo, 2);
	bt_set_doubles(r.sim, "pos_limits_upper", hi, 2);
	bt_set_doubles(r.sim, "init_jntpos", init, 2);
	bt_set_doubles(r.sim, "dt", &dt, 1);
	bt_run(r.sim);
	sim_cycle(&r, cmd, pos, vel, st, 2);
	BT_NEAR(pos[0], 0.02, 1e-12); /* clamped to 0.1: +0.01 */
	BT_NEAR(pos[1], 0.05, 1e-12); /* within 1: +0.05 */
	BT_CHECK(st[0] == 4 && st[1] == 0);
	for (int k = 0; k < 3; k++)
		sim_cycle(&r, cmd, pos, vel, st, 2);
	BT_NEAR(pos[0], 0.05, 1e-12); /* its own upper limit */
	BT_NEAR(pos[1], 0.2, 1e-12);
	BT_CHECK(st[0] == 3 && st[1] == 0);

	bt_set_int(p, "num_joints", 2);
	bt_set_doubles(p, "dt", &dt, 1);
	bt_connect(p, "cmd_jntvel", pcmd);
	bt_connect(p, "msr_jntpos", ppos);
	bt_run(p);
	bt_buffer_write(pcmd, "double", cmd, 2);
	BT_OK(ubx_cblock_step(p));
	bt_buffer_write(pcmd, "double", &one, 1);
	BT_OK(ubx_cblock_step(p));
	BT_CHECK(bt_buffer_read(ppos, "double", pos, 2) == 2);
	BT_NEAR(pos[0], 0.05 - 0.02, 1e-12);
	BT_NEAR(pos[1], 0.05 + 0.05, 1e-12);

	bt_set_int(alone, "num_joints", 1);
	bt_connect(alone, "msr_jntpos", apos);
	bt_run(alone);
	BT_OK(ubx_cblock_step(alone));
	BT_CHECK(bt_buffer_read(apos, "double", pos, 1) == 1 && pos[0] == 0.0);
}

static void test_config_errors(ubx_node_t *nd)
{
	static const double two[] = { 1.0, 2.0 }, lo = 0.0, hi = 1.0, out = 1.5, neg = -1.0, good_dt = 0.001;
	ubx_block_t *b = bt_block(nd, "ubx/robot_sim", "sim_err");
	long seventeen = 17;

	/* num_joints is checked when set (so -validate sees it) */
	BT_ERR(ubx_config_set(b, "num_joints", &seventeen, 1), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'num_joints': 17, expected 1..16"));
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_UNSET); /* required */
	bt_set_int(b, "num_joints", 3);
	bt_set_doubles(b, "init_jntpos", two, 2);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'init_jntpos': 2 values, expected 1 or num_joints (3)"));
	bt_set_doubles(b, "init_jntpos", &out, 1);
	bt_set_doubles(b, "pos_limits_lower", &lo, 1);
	bt_set_doubles(b, "pos_limits_upper", &hi, 1);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'init_jntpos': 1.5, expected <= pos_limits_upper (1)"));
	bt_set_doubles(b, "init_jntpos", &lo, 1);
	bt_set_doubles(b, "dt", &neg, 1);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'dt': -1, expected > 0"));
	bt_set_doubles(b, "dt", &good_dt, 1);
	bt_set_int(b, "timeout_ms", -5);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'timeout_ms': -5, expected >= 0"));
	BT_CHECK(b->state == UBX_STATE_PREINIT);
	bt_set_int(b, "timeout_ms", 100);
	bt_set_doubles(b, "max_jntvel", &neg, 1);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'max_jntvel': -1, expected >= 0"));
	/* per joint: the joint named, from 1 */
	{
		static const double vm[] = { 1.0, 1.0, -2.0 }, los[] = { 0.0, 0.5, 0.0 }, his[] = { 1.0, 0.25, 1.0 };

		bt_set_doubles(b, "max_jntvel", vm, 3);
		BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
		BT_CHECK(bt_log_contains(nd, "config 'max_jntvel': at [3]: -2, expected >= 0"));
		bt_set_doubles(b, "max_jntvel", vm, 1);
		bt_set_doubles(b, "pos_limits_lower", los, 3);
		bt_set_doubles(b, "pos_limits_upper", his, 3);
		/* crossed limits hold no position: init_jntpos's check (declared
		 * first) is the one that names joint 2 */
		BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
		BT_CHECK(bt_log_contains(nd, "config 'init_jntpos': 0, expected >= pos_limits_lower[2] (0.5)"));
	}
	BT_CHECK(b->state == UBX_STATE_PREINIT);
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_integration(nd);
	test_clamping(nd);
	test_no_hold(nd);
	test_extreme_dt(nd);
	test_per_joint_and_partial(nd);
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
