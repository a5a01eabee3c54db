/* robot_sim.c: ubx/robot_sim, a simulated velocity-controlled robot (no hardware), a drop-in for a joint driver.
 *
 * Each step integrates the commanded joint velocities over `dt` (explicit
 * Euler, exact for a velocity held over the step):
 *   v = clamp(cmd, -max_jntvel, max_jntvel)
 *   q = clamp(q + v * dt, pos_limits_lower, pos_limits_upper)
 * and reports the new position and the velocity that was really applied
 * ((q_new - q_old) / dt, so 0 while pushing into a limit). As ubx/robot_can
 * does, a command is held between its arrivals, but for at most
 * timeout_ms (of simulated time: steps * dt), then the joints get 0: a
 * dead trajectory generator stops the arm. status per joint uses
 * robot_can's codes (0 ok, 1 stale, 2 fault: docs/robot-can.md) plus the
 * simulation's own (3, 4), see robot_sim_status. Start puts the robot
 * back at init_jntpos, at rest. */
#include <math.h>
#include <stdlib.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"
#include "../kinematics/robot_config.h"

/* Joint status values, one per joint and step (the first that applies).
 * 1 (stale feedback) is robot_can's: a simulation's feedback never is. */
enum robot_sim_status {
	ROBOT_SIM_OK = 0,
	ROBOT_SIM_FAULT = 2,       /* the command was not finite: the joint is stopped */
	ROBOT_SIM_AT_LIMIT = 3,    /* the joint stopped at pos_limits_lower or _upper */
	ROBOT_SIM_VEL_CLAMPED = 4, /* the command exceeded max_jntvel */
};

struct robot_sim_info {
	ubx_port_t *cmd_port, *pos_port, *vel_port, *status_port;
	size_t n;
	double dt;
	double init[ROBOT_MAX_JOINTS], vmax[ROBOT_MAX_JOINTS];
	double lower[ROBOT_MAX_JOINTS], upper[ROBOT_MAX_JOINTS];
	double pos[ROBOT_MAX_JOINTS], vel[ROBOT_MAX_JOINTS], cmd[ROBOT_MAX_JOINTS];
	int status[ROBOT_MAX_JOINTS];
	unsigned long hold_steps; /* a command is used for this many steps after its arrival */
	unsigned long cmd_age;    /* steps since the last command arrived */
};

static const ubx_proto_config_t robot_sim_configs[] = {
	{ .name = "num_joints", .doc = "number of joints, 1..16 (required): the length of every port", .type_name = "long", .min = 1, .max = 1, .attrs = UBX_CONFIG_CONST, ROBOT_NUM_JOINTS_CHECKS },
	{ .name = "init_jntpos", .doc = "joint positions at start [rad or m]: one for all or num_joints (default 0)", .type_name = "double", .len_config = "num_joints", .def = "0", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("num_joints"), UBX_NOT_BELOW("pos_limits_lower"), UBX_NOT_ABOVE("pos_limits_upper")) },
	{ .name = "dt", .doc = "integration step per block step [s] (default 0.001)", .type_name = "double", .max = 1, .def = "0.001", .checks = UBX_CHECKS(UBX_ABOVE(0)) },
	{ .name = "max_jntvel", .doc = "velocity limit |v| [rad/s or m/s]: one for all or num_joints (default none)", .type_name = "double", .len_config = "num_joints", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("num_joints"), UBX_AT_LEAST(0)) },
	{ .name = "pos_limits_lower", .doc = "lower position limits: one for all or num_joints (default none)", .type_name = "double", .len_config = "num_joints", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("num_joints"), UBX_NOT_ABOVE("pos_limits_upper")) },
	{ .name = "pos_limits_upper", .doc = "upper position limits: one for all or num_joints (default none)", .type_name = "double", .len_config = "num_joints", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("num_joints")) },
	{ .name = "timeout_ms", .doc = "a command is held at most this long (simulated time), then 0 (default 100)", .type_name = "int", .max = 1, ROBOT_TIMEOUT_MS_CHECKS },
	{ 0 },
};

static const ubx_proto_port_t robot_sim_ports[] = {
	{ .name = "cmd_jntvel", .doc = "commanded joint velocities", .in_type_name = "double", .in_len = 1, .len_config = "num_joints" },
	{ .name = "msr_jntpos", .doc = "joint positions after the step", .out_type_name = "double", .out_len = 1, .len_config = "num_joints" },
	{ .name = "msr_jntvel", .doc = "joint velocities applied in the step", .out_type_name = "double", .out_len = 1, .len_config = "num_joints" },
	{ .name = "status", .doc = "per joint: 0 ok, 2 fault (command not finite), 3 at a position limit, "
				   "4 velocity clamped",
		.out_type_name = "int",
		.out_len = 1,
		.len_config = "num_joints" },
	{ 0 },
};

/* A per-joint double config as blkcfg_dvec, with the length error naming
 * num_joints. Fails (logged) with UBX_ECONFIG_LEN or blkcfg_dvec's error. */
static int robot_sim_jvec(const ubx_block_t *b, const char *name, double def, double *out, size_t n)
{
	const double *v;
	long len = ubx_config_get_double(b, name, &v);

	if (len > 1 && (size_t)len != n) {
		ubx_err(b, "config %s: %ld values, expected 1 or num_joints (%zu)", name, len, n);
		return UBX_ECONFIG_LEN;
	}
	return blkcfg_dvec(b, name, def, 0, out, n);
}

/* Checks the limits against each other and init_jntpos. Fails with
 * UBX_ECONFIG_VALUE (logged) naming the joint. */
static int robot_sim_check(const ubx_block_t *b, const struct robot_sim_info *inf)
{
	char x[32], y[32];

	/* in the words of the declared checks, which init made first (this
	 * check sees the per-joint values, so it always names the joint, from 1) */
	ubx_number_text(inf->dt, x, sizeof(x));
	if (!(inf->dt > 0.0) || !isfinite(inf->dt)) {
		ubx_err(b, "config 'dt': %s, expected > 0", x);
		return UBX_ECONFIG_VALUE;
	}
	for (size_t i = 0; i < inf->n; i++) {
		if (!(inf->vmax[i] >= 0.0)) {
			ubx_number_text(inf->vmax[i], x, sizeof(x));
			ubx_err(b, "config 'max_jntvel': at [%zu]: %s, expected >= 0", i + 1, x);
			return UBX_ECONFIG_VALUE;
		}
		if (!(inf->lower[i] <= inf->upper[i])) {
			ubx_number_text(inf->lower[i], x, sizeof(x));
			ubx_number_text(inf->upper[i], y, sizeof(y));
			ubx_err(b, "config 'pos_limits_lower': at [%zu]: %s, expected <= pos_limits_upper[%zu] (%s)", i + 1,
				x, i + 1, y);
			return UBX_ECONFIG_VALUE;
		}
		if (!(inf->init[i] >= inf->lower[i] && inf->init[i] <= inf->upper[i])) {
			int below = inf->init[i] < inf->lower[i];
			ubx_number_text(inf->init[i], x, sizeof(x));
			ubx_number_text(below ? inf->lower[i] : inf->upper[i], y, sizeof(y));
			ubx_err(b, "config 'init_jntpos': at [%zu]: %s, expected %s pos_limits_%s[%zu] (%s)", i + 1, x,
				below ? ">=" : "<=", below ? "lower" : "upper", i + 1, y);
			return UBX_ECONFIG_VALUE;
		}
	}
	return UBX_OK;
}

/* Reads and checks every config. Fails with the (logged) config errors
 * above or UBX_ENOMEM; nothing is kept then. */
static int robot_sim_init(ubx_block_t *b)
{
	struct robot_sim_info *inf = calloc(1, sizeof(*inf));
	const double *dt;
	int ret;

	if (!inf)
		return UBX_ENOMEM;
	ret = robot_num_joints(b, &inf->n);
	inf->dt = ubx_config_get_double(b, "dt", &dt) > 0 ? *dt : 0.001;
	if (!ret)
		ret = robot_sim_jvec(b, "init_jntpos", 0.0, inf->init, inf->n);
	if (!ret)
		ret = robot_sim_jvec(b, "max_jntvel", INFINITY, inf->vmax, inf->n);
	if (!ret)
		ret = robot_sim_jvec(b, "pos_limits_lower", -INFINITY, inf->lower, inf->n);
	if (!ret)
		ret = robot_sim_jvec(b, "pos_limits_upper", INFINITY, inf->upper, inf->n);
	if (!ret)
		ret = robot_sim_check(b, inf);
	if (!ret)
		ret = robot_timeout_steps(b, inf->dt, &inf->hold_steps);
	if (ret) {
		free(inf);
		return ret;
	}
	inf->cmd_port = ubx_port_get(b, "cmd_jntvel");
	inf->pos_port = ubx_port_get(b, "msr_jntpos");
	inf->vel_port = ubx_port_get(b, "msr_jntvel");
	inf->status_port = ubx_port_get(b, "status");
	b->private_data = inf;
	return UBX_OK;
}

/* The robot starts at rest at init_jntpos. Never fails. */
static int robot_sim_start(ubx_block_t *b)
{
	struct robot_sim_info *inf = b->private_data;

	for (size_t i = 0; i < inf->n; i++) {
		inf->pos[i] = inf->init[i];
		inf->vel[i] = 0.0;
		inf->cmd[i] = 0.0;
	}
	inf->cmd_age = inf->hold_steps + 1;
	return UBX_OK;
}

/* One joint's step with velocity command v: the new position, applied
 * velocity and status. */
static void robot_sim_joint(struct robot_sim_info *inf, size_t i, double v)
{
	double old = inf->pos[i], q;
	int st = ROBOT_SIM_OK;

	if (!isfinite(v)) { /* NaN or inf from upstream: stop the joint */
		v = 0.0;
		st = ROBOT_SIM_FAULT;
	} else if (v > inf->vmax[i] || v < -inf->vmax[i]) {
		v = v > 0.0 ? inf->vmax[i] : -inf->vmax[i];
		st = ROBOT_SIM_VEL_CLAMPED;
	}
	q = old + v * inf->dt;
	if ((q <= inf->lower[i] && v <= 0.0) || (q >= inf->upper[i] && v >= 0.0)) {
		/* at a limit, or moving into it: stop there */
		q = q <= inf->lower[i] ? inf->lower[i] : inf->upper[i];
		v = (q - old) / inf->dt;
		if (st != ROBOT_SIM_FAULT)
			st = ROBOT_SIM_AT_LIMIT;
	}
	inf->pos[i] = q;
	inf->vel[i] = v;
	inf->status[i] = st;
}

/* Integrates one step for every joint; never fails, allocates nothing,
 * makes no system call. */
static void robot_sim_step(ubx_block_t *b)
{
	struct robot_sim_info *inf = b->private_data;

	/* a short read updates the first joints' commands; the rest are held */
	if (ubx_port_read_double(inf->cmd_port, inf->cmd, inf->n) > 0)
		inf->cmd_age = 0;
	else if (inf->cmd_age <= inf->hold_steps)
		inf->cmd_age++;
	for (size_t i = 0; i < inf->n; i++)
		robot_sim_joint(inf, i, inf->cmd_age <= inf->hold_steps ? inf->cmd[i] : 0.0);
	ubx_port_write_double(inf->pos_port, inf->pos, inf->n);
	ubx_port_write_double(inf->vel_port, inf->vel, inf->n);
	ubx_port_write_int(inf->status_port, inf->status, inf->n);
}

static const ubx_proto_t robot_sim_proto = {
	.name = "ubx/robot_sim",
	.doc = "simulated velocity-controlled robot: integrates cmd_jntvel over dt per step, with velocity "
	       "and position limits; the joint ports of ubx/robot_can",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = robot_sim_ports,
	.configs = robot_sim_configs,
	.on_config = robot_on_config,
	.init = robot_sim_init,
	.start = robot_sim_start,
	.step = robot_sim_step,
	.cleanup = blkcfg_free_private,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &robot_sim_proto);
}
