/* robot_sim.c: ubx/robot_sim, a simulated velocity-controlled robot (no hardware), a drop-in for a joint driver.
 *
 * Each step integrates the commanded joint velocities over `dt` (explicit
 * Euler, exact for a velocity held over the step):
 *   v = clamp(cmd, -max_jntvel, max_jntvel)
 *   q = clamp(q + v * dt, pos_limits_lower, pos_limits_upper)
 * and reports the new position and the velocity that was really applied
 * ((q_new - q_old) / dt, so 0 while pushing into a limit). A step without
 * a new command commands 0 (a driver must not keep moving on stale data).
 * status per joint is a bit set (0: ok), the same codes as ubx/robot_can
 * documents in docs/robot.md. Start puts the robot back at init_jntpos. */
#include <math.h>
#include <stdlib.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"
#include "../kinematics/robot_config.h"

enum {
	ROBOT_STATUS_VEL_CLAMPED = 1 << 0, /* the command exceeded max_jntvel */
	ROBOT_STATUS_AT_LOWER = 1 << 1,    /* the joint stopped at pos_limits_lower */
	ROBOT_STATUS_AT_UPPER = 1 << 2,    /* ... at pos_limits_upper */
	ROBOT_STATUS_NO_CMD = 1 << 3,      /* no new command this step: 0 applied */
};

struct robot_sim_info {
	ubx_port_t *cmd_port, *pos_port, *vel_port, *status_port;
	size_t n;
	double dt;
	double init[ROBOT_MAX_JOINTS], vmax[ROBOT_MAX_JOINTS];
	double lower[ROBOT_MAX_JOINTS], upper[ROBOT_MAX_JOINTS];
	double pos[ROBOT_MAX_JOINTS], vel[ROBOT_MAX_JOINTS], cmd[ROBOT_MAX_JOINTS];
	int status[ROBOT_MAX_JOINTS];
};

static const ubx_proto_config_t robot_sim_configs[] = {
	{ .name = "num_joints", .doc = "number of joints, 1..16 (required): the length of every port",
	  .type_name = "long", .min = 1, .max = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "init_jntpos", .doc = "joint positions at start [rad or m]: one for all or num_joints (default 0)",
	  .type_name = "double", .len_config = "num_joints" },
	{ .name = "dt", .doc = "integration step per block step [s] (default 0.001)", .type_name = "double",
	  .max = 1 },
	{ .name = "max_jntvel", .doc = "velocity limit |v| [rad/s or m/s]: one for all or num_joints (default none)",
	  .type_name = "double", .len_config = "num_joints" },
	{ .name = "pos_limits_lower", .doc = "lower position limits: one for all or num_joints (default none)",
	  .type_name = "double", .len_config = "num_joints" },
	{ .name = "pos_limits_upper", .doc = "upper position limits: one for all or num_joints (default none)",
	  .type_name = "double", .len_config = "num_joints" },
	{ 0 },
};

static const ubx_proto_port_t robot_sim_ports[] = {
	{ .name = "cmd_jntvel", .doc = "commanded joint velocities", .in_type_name = "double", .in_len = 1,
	  .len_config = "num_joints" },
	{ .name = "msr_jntpos", .doc = "joint positions after the step", .out_type_name = "double",
	  .out_len = 1, .len_config = "num_joints" },
	{ .name = "msr_jntvel", .doc = "joint velocities applied in the step", .out_type_name = "double",
	  .out_len = 1, .len_config = "num_joints" },
	{ .name = "status", .doc = "per joint: 0 ok, else bits 1 velocity clamped, 2 at lower limit, "
				   "4 at upper limit, 8 no new command",
	  .out_type_name = "int", .out_len = 1, .len_config = "num_joints" },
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
	if (!(inf->dt > 0.0) || !isfinite(inf->dt)) {
		ubx_err(b, "config dt: %g, expected a time step > 0 s", inf->dt);
		return UBX_ECONFIG_VALUE;
	}
	for (size_t i = 0; i < inf->n; i++) {
		if (!(inf->vmax[i] >= 0.0)) {
			ubx_err(b, "config max_jntvel[%zu]: %g, expected >= 0", i, inf->vmax[i]);
			return UBX_ECONFIG_VALUE;
		}
		if (!(inf->lower[i] <= inf->upper[i])) {
			ubx_err(b, "config pos_limits_lower[%zu] (%g) > pos_limits_upper[%zu] (%g)", i,
				inf->lower[i], i, inf->upper[i]);
			return UBX_ECONFIG_VALUE;
		}
		if (!(inf->init[i] >= inf->lower[i] && inf->init[i] <= inf->upper[i])) {
			ubx_err(b, "config init_jntpos[%zu]: %g, outside the position limits [%g, %g]", i,
				inf->init[i], inf->lower[i], inf->upper[i]);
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
	}
	return UBX_OK;
}

static void robot_sim_step(ubx_block_t *b)
{
	struct robot_sim_info *inf = b->private_data;
	long got = ubx_port_read_double(inf->cmd_port, inf->cmd, inf->n);

	for (size_t i = 0; i < inf->n; i++) {
		/* a short read commands its first joints; the others get 0 */
		double v = (size_t)(got > 0 ? got : 0) > i ? inf->cmd[i] : 0.0;
		double old = inf->pos[i], q;
		int st = got > 0 && (size_t)got > i ? 0 : ROBOT_STATUS_NO_CMD;

		if (!isfinite(v)) { /* NaN or inf from upstream: stop the joint */
			v = 0.0;
			st |= ROBOT_STATUS_VEL_CLAMPED;
		} else if (v > inf->vmax[i] || v < -inf->vmax[i]) {
			v = v > 0.0 ? inf->vmax[i] : -inf->vmax[i];
			st |= ROBOT_STATUS_VEL_CLAMPED;
		}
		q = old + v * inf->dt;
		if (q <= inf->lower[i] && v <= 0.0) {
			q = inf->lower[i];
			v = (q - old) / inf->dt;
			st |= ROBOT_STATUS_AT_LOWER;
		} else if (q >= inf->upper[i] && v >= 0.0) {
			q = inf->upper[i];
			v = (q - old) / inf->dt;
			st |= ROBOT_STATUS_AT_UPPER;
		}
		inf->pos[i] = q;
		inf->vel[i] = v;
		inf->status[i] = st;
	}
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
