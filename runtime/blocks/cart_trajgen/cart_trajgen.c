/* cart_trajgen.c: ubx/cart_trajgen, a cartesian trajectory generator: a twist that takes the measured pose through waypoints.
 *
 * Closed loop on the measured pose msr_pos ([x y z qx qy qz qw], base
 * frame). Towards the current waypoint, per step (translation shown; the
 * rotation is the same with the quaternion error's axis-angle, max_rot_vel,
 * max_rot_acc and rot_tolerance):
 *   d        = |p_wp - p|                            (distance left)
 *   speed    = min(max_vel, sqrt(2 max_acc (d - d0 / 2)))   for d > d0
 *            = gain d                                        for d <= d0
 *   v_target = speed * (p_wp - p) / d
 *   v        = v_prev + limit(v_target - v_prev, max_acc dt)
 * so v accelerates at max_acc, cruises at max_vel and decelerates at
 * max_acc in front of the waypoint (a trapezoidal profile). The last
 * stretch, d0 = max_acc / gain^2, is linear: a square-root profile has
 * infinite gain at the goal, and the loop's delay would make it chatter
 * there. At d0 both branches give max_acc / gain with the same slope, and
 * the linear one decelerates at gain * speed <= max_acc. |v| never
 * exceeds max_vel, |v - v_prev| never max_acc dt. A waypoint counts
 * as reached within tolerance and rot_tolerance; the next one follows
 * (after the last: the first again with loop = 1, else done = 1 and the
 * last is held). A pose is held between its arrivals for timeout_ms
 * (steps * dt); with none for longer, the command decelerates to 0 at
 * max_acc / max_rot_acc (the arm must not run on blind on the last
 * twist) until poses come again. docs/robot.md has the conventions. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"
#include "../kinematics/frame.h"
#include "../kinematics/robot_config.h"

struct trajgen_info {
	ubx_port_t *msr_port, *cmd_port, *done_port, *des_port, *index_port;
	size_t num_wp;
	double *wp; /* num_wp poses of 7, quaternions normalised */
	double max_vel, max_rot_vel, max_acc, max_rot_acc, tol, rot_tol, dt, gain;
	int loop;
	unsigned long hold_steps; /* a pose is used for this many steps after its arrival */
	/* run state */
	int have_pos, done, index;
	unsigned long pose_age; /* steps since the last good pose */
	double msr[7];
	double cmd[6]; /* the last command: v, w */
};

/* A limit, tolerance or time: finite (JSON has no other) and > 0. */
#define POSITIVE UBX_CHECKS(UBX_ABOVE(0))

static const ubx_proto_config_t trajgen_configs[] = {
	{ .name = "waypoints", .doc = "poses to visit in order, 7 values each [x y z qx qy qz qw] (required)", .type_name = "double", .min = 1, .checks = UBX_CHECKS(UBX_LEN_MULTIPLE_OF(7)) },
	{ .name = "max_vel", .doc = "linear speed limit [m/s] (default 0.1)", .type_name = "double", .max = 1, .def = "0.1", .checks = POSITIVE },
	{ .name = "max_rot_vel", .doc = "angular speed limit [rad/s] (default 0.5)", .type_name = "double", .max = 1, .def = "0.5", .checks = POSITIVE },
	{ .name = "max_acc", .doc = "linear acceleration limit [m/s^2] (default 0.5)", .type_name = "double", .max = 1, .def = "0.5", .checks = POSITIVE },
	{ .name = "max_rot_acc",
		.doc = "angular acceleration limit [rad/s^2] (default max_acc * max_rot_vel / max_vel)",
		.type_name = "double",
		.max = 1,
		.checks = POSITIVE },
	{ .name = "tolerance", .doc = "distance at which a waypoint counts as reached [m] (default 0.001)", .type_name = "double", .max = 1, .def = "0.001", .checks = POSITIVE },
	{ .name = "rot_tolerance", .doc = "angle at which a waypoint counts as reached [rad] (default 0.01)", .type_name = "double", .max = 1, .def = "0.01", .checks = POSITIVE },
	{ .name = "gain", .doc = "speed per distance left near a waypoint [1/s] (default 10)", .type_name = "double", .max = 1, .def = "10", .checks = POSITIVE },
	{ .name = "dt", .doc = "time per step [s] (default 0.001)", .type_name = "double", .max = 1, .def = "0.001", .checks = POSITIVE },
	{ .name = "loop", .doc = "1: after the last waypoint start again at the first (default 0)", .type_name = "uint32_t", .max = 1, .def = "0", .checks = UBX_CHECKS(UBX_RANGE(0, 1)) },
	{ .name = "timeout_ms", .doc = "a pose is held at most this long (simulated time), then the command "
				       "decelerates to 0 (default 100)",
		.type_name = "int",
		.max = 1,
		ROBOT_TIMEOUT_MS_CHECKS },
	{ 0 },
};

static const ubx_proto_port_t trajgen_ports[] = {
	{ .name = "msr_pos", .doc = "measured pose [x y z qx qy qz qw] in the base frame", .in_type_name = "double", .in_len = 7 },
	{ .name = "cmd_vel", .doc = "commanded twist [vx vy vz wx wy wz] in the base frame", .out_type_name = "double", .out_len = 6 },
	{ .name = "done", .doc = "1 once the last waypoint is reached (never with loop = 1), else 0", .out_type_name = "int", .out_len = 1 },
	{ .name = "des_pos", .doc = "the waypoint being approached [x y z qx qy qz qw]", .out_type_name = "double", .out_len = 7 },
	{ .name = "waypoint", .doc = "index of the waypoint being approached (0-based)", .out_type_name = "int", .out_len = 1 },
	{ 0 },
};

/* The number of poses in waypoints. Fails with UBX_ECONFIG_LEN (logged)
 * when its length is not a multiple of 7. */
static int trajgen_count(const ubx_block_t *b, size_t *num_wp)
{
	const double *v;
	long len = ubx_config_get_double(b, "waypoints", &v);

	if (len < 0)
		return (int)len;
	if (len % 7) {
		ubx_err(b, "config 'waypoints': %ld values, expected a multiple of 7", len);
		return UBX_ECONFIG_LEN;
	}
	*num_wp = (size_t)len / 7;
	return UBX_OK;
}

/* waypoints' length is checked when set, so that -validate reports it. */
static int trajgen_on_config(ubx_block_t *b, const char *name)
{
	size_t n;

	return strcmp(name, "waypoints") == 0 ? trajgen_count(b, &n) : UBX_OK;
}

/* A positive double config, def when unset. Fails with UBX_ECONFIG_VALUE
 * (logged) for a value that is not finite and > 0. */
static int trajgen_positive(const ubx_block_t *b, const char *name, double def, double *out)
{
	const double *v;

	char x[32];

	*out = ubx_config_get_double(b, name, &v) > 0 ? *v : def;
	if (!(*out > 0.0) || !isfinite(*out)) {
		ubx_number_text(*out, x, sizeof(x));
		ubx_err(b, "config '%s': %s, expected > 0", name, x); /* the declared check's words */
		return UBX_ECONFIG_VALUE;
	}
	return UBX_OK;
}

/* The positive double configs: name, default (0: max_acc * max_rot_vel /
 * max_vel, read before it), where it goes. */
static const struct trajgen_param {
	const char *name;
	double def;
	size_t offset;
} trajgen_params[] = {
	{ "max_vel", 0.1, offsetof(struct trajgen_info, max_vel) },
	{ "max_rot_vel", 0.5, offsetof(struct trajgen_info, max_rot_vel) },
	{ "max_acc", 0.5, offsetof(struct trajgen_info, max_acc) },
	{ "max_rot_acc", 0.0, offsetof(struct trajgen_info, max_rot_acc) },
	{ "tolerance", 0.001, offsetof(struct trajgen_info, tol) },
	{ "rot_tolerance", 0.01, offsetof(struct trajgen_info, rot_tol) },
	{ "gain", 10.0, offsetof(struct trajgen_info, gain) },
	{ "dt", 0.001, offsetof(struct trajgen_info, dt) },
};

/* Reads and checks the configs into inf (waypoints copied, quaternions
 * normalised). Fails with the (logged) config errors or UBX_ENOMEM. */
static int trajgen_configure(ubx_block_t *b, struct trajgen_info *inf)
{
	const double *wp;
	int ret = trajgen_count(b, &inf->num_wp);

	for (size_t i = 0; !ret && i < UBX_ARRAY_LEN(trajgen_params); i++) {
		const struct trajgen_param *p = &trajgen_params[i];
		double def = p->def > 0.0 ? p->def : inf->max_acc * inf->max_rot_vel / inf->max_vel;

		ret = trajgen_positive(b, p->name, def, (double *)(void *)((char *)inf + p->offset));
	}
	if (!ret)
		ret = blkcfg_flag(b, "loop", 0, &inf->loop);
	if (!ret)
		ret = robot_timeout_steps(b, inf->dt, &inf->hold_steps);
	if (ret)
		return ret;
	/* The approach is the discrete loop d' = d - c d(two steps ago) with
	 * c = gain dt (the composition's delay): it overshoots above c = 4/27
	 * (its roots turn complex) and diverges from c ~ 0.6. The defaults
	 * give 0.01. */
	if (inf->gain * inf->dt > 4.0 / 27.0)
		ubx_warn(b, "config gain: gain * dt = %g; above 0.148 the approach to a waypoint overshoots",
			inf->gain * inf->dt);
	inf->wp = malloc(inf->num_wp * 7 * sizeof(double));
	if (!inf->wp)
		return UBX_ENOMEM;
	ubx_config_get_double(b, "waypoints", &wp);
	memcpy(inf->wp, wp, inf->num_wp * 7 * sizeof(double));
	for (size_t i = 0; i < inf->num_wp; i++) {
		double *p = inf->wp + 7 * i;

		const char *bad = NULL;

		if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2]))
			bad = "a position that is not finite, expected 3 finite numbers";
		else if (!isfinite(p[3]) || !isfinite(p[4]) || !isfinite(p[5]) || !isfinite(p[6]))
			bad = "a quaternion that is not finite, expected 4 finite numbers, not all 0";
		else if (frame_quat_normalize(p + 3))
			bad = "a quaternion of length 0, expected 4 finite numbers, not all 0";
		if (bad) {
			ubx_err(b, "config waypoints: pose %zu (values %zu..%zu) has %s", i, 7 * i, 7 * i + 6, bad);
			return UBX_ECONFIG_VALUE;
		}
	}
	return UBX_OK;
}

/* Frees the waypoints and the private data (also after a failed
 * configure). */
static void trajgen_cleanup(ubx_block_t *b)
{
	struct trajgen_info *inf = b->private_data;

	free(inf->wp);
	free(inf);
	b->private_data = NULL;
}

/* Fails with the errors of trajgen_configure or UBX_ENOMEM; nothing is
 * kept then. */
static int trajgen_init(ubx_block_t *b)
{
	struct trajgen_info *inf = calloc(1, sizeof(*inf));
	int ret;

	if (!inf)
		return UBX_ENOMEM;
	b->private_data = inf;
	ret = trajgen_configure(b, inf);
	if (ret) {
		trajgen_cleanup(b);
		return ret;
	}
	inf->msr_port = ubx_port_get(b, "msr_pos");
	inf->cmd_port = ubx_port_get(b, "cmd_vel");
	inf->done_port = ubx_port_get(b, "done");
	inf->des_port = ubx_port_get(b, "des_pos");
	inf->index_port = ubx_port_get(b, "waypoint");
	return UBX_OK;
}

/* Every start begins at the first waypoint, at rest, waiting for a pose.
 * Never fails. */
static int trajgen_start(ubx_block_t *b)
{
	struct trajgen_info *inf = b->private_data;

	inf->have_pos = 0;
	inf->pose_age = 0;
	inf->done = 0;
	inf->index = 0;
	memset(inf->cmd, 0, sizeof(inf->cmd));
	return UBX_OK;
}

/* One axis of the profile: err (3 values, of norm dist) the way left,
 * cmd (3 values) the last command, updated. */
static void trajgen_profile(double cmd[3], const double err[3], double dist, double vmax, double amax, double gain,
	double dt)
{
	double d0 = amax / (gain * gain);
	double speed = fmin(vmax, dist <= d0 ? gain * dist : sqrt(2.0 * amax * (dist - 0.5 * d0)));
	double dv[3], n, lim = amax * dt;

	for (int k = 0; k < 3; k++)
		dv[k] = (dist > 0.0 ? speed * err[k] / dist : 0.0) - cmd[k];
	n = sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
	for (int k = 0; k < 3; k++)
		cmd[k] += n > lim ? dv[k] * lim / n : dv[k];
}

/* The way left to waypoint wp from the measured pose: position error and
 * its norm in *dist, rotation vector and its angle in *angle. */
static void trajgen_error(const double *wp, const double msr[7], double perr[3], double *dist, double rerr[3],
	double *angle)
{
	for (int k = 0; k < 3; k++)
		perr[k] = wp[k] - msr[k];
	*dist = sqrt(perr[0] * perr[0] + perr[1] * perr[1] + perr[2] * perr[2]);
	*angle = frame_quat_error(rerr, wp + 3, msr + 3);
}

/* One step of the profile towards the current waypoint (moving on when
 * it is reached); never fails, allocates nothing, makes no system call. */
static void trajgen_step(ubx_block_t *b)
{
	struct trajgen_info *inf = b->private_data;
	double msr[7], perr[3], rerr[3], dist, angle;

	/* a pose with a non-finite value is no pose (the command is integrated
	 * from step to step: one NaN would stay in it for good) */
	if (ubx_port_read_double(inf->msr_port, msr, 7) == 7 && isfinite(msr[0] + msr[1] + msr[2]) &&
		frame_quat_normalize(msr + 3) == 0) {
		memcpy(inf->msr, msr, sizeof(msr));
		inf->have_pos = 1;
		inf->pose_age = 0;
	} else if (inf->have_pos && inf->pose_age <= inf->hold_steps && ++inf->pose_age > inf->hold_steps) {
		ubx_warn(b, "no msr_pos for %g ms: stopping (decelerating at max_acc) until it comes again",
			(double)inf->hold_steps * inf->dt * 1e3);
	}
	if (inf->have_pos && inf->pose_age > inf->hold_steps) {
		/* blind: towards rest, within the acceleration limits */
		static const double none[3] = { 0.0, 0.0, 0.0 };

		trajgen_profile(inf->cmd, none, 0.0, inf->max_vel, inf->max_acc, inf->gain, inf->dt);
		trajgen_profile(inf->cmd + 3, none, 0.0, inf->max_rot_vel, inf->max_rot_acc, inf->gain, inf->dt);
	} else if (inf->have_pos) {
		trajgen_error(inf->wp + 7 * inf->index, inf->msr, perr, &dist, rerr, &angle);
		/* at most one waypoint per step: each is reached for a step */
		if (dist <= inf->tol && angle <= inf->rot_tol && !inf->done) {
			if ((size_t)inf->index + 1 < inf->num_wp)
				inf->index++;
			else if (inf->loop)
				inf->index = 0;
			else
				inf->done = 1;
			trajgen_error(inf->wp + 7 * inf->index, inf->msr, perr, &dist, rerr, &angle);
		}
		trajgen_profile(inf->cmd, perr, dist, inf->max_vel, inf->max_acc, inf->gain, inf->dt);
		trajgen_profile(inf->cmd + 3, rerr, angle, inf->max_rot_vel, inf->max_rot_acc, inf->gain, inf->dt);
	}
	ubx_port_write_double(inf->cmd_port, inf->cmd, 6);
	ubx_port_write_int(inf->done_port, &inf->done, 1);
	ubx_port_write_double(inf->des_port, inf->wp + 7 * inf->index, 7);
	ubx_port_write_int(inf->index_port, &inf->index, 1);
}

static const ubx_proto_t trajgen_proto = {
	.name = "ubx/cart_trajgen",
	.doc = "cartesian trajectory generator: a twist taking the measured pose through waypoints with a "
	       "trapezoidal velocity profile (max_vel, max_acc), orientation by the quaternion error's axis-angle",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = trajgen_ports,
	.configs = trajgen_configs,
	.on_config = trajgen_on_config,
	.init = trajgen_init,
	.start = trajgen_start,
	.step = trajgen_step,
	.cleanup = trajgen_cleanup,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &trajgen_proto);
}
