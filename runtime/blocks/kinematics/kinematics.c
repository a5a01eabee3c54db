/* kinematics.c: ubx/kinematics, forward and damped least-squares inverse velocity kinematics of a serial chain read from a URDF file.
 *
 * Init reads the URDF (config model, an input file: the composition layer
 * resolves a relative path against the folder of the usc file that set it,
 * so the block opens what it is given), picks the chain base_link ..
 * tip_link and checks its movable joints against num_joints (which the
 * ports' lengths follow, so -validate and the editor know them without the
 * file). Each step then, without allocating:
 *   q    <- msr_jntpos (held: the last value received)
 *   msr_ee_pose  = [p, quat] of the tip in the base frame (the
 *                  quaternion's sign kept from step to step)
 *   msr_ee_twist = J(q) * msr_jntvel (held likewise)
 *   cmd_jntvel   = J^T (J J^T + damping^2 I)^-1 cmd_ee_twist
 * A step without a new cmd_ee_twist commands 0 joint velocity (no motion
 * on stale data); nothing but that 0 is written before the first
 * msr_jntpos, and msr_ee_pose / msr_ee_twist only in steps with a new one
 * (a held pose re-published would hide a dead driver from cart_trajgen).
 * Conventions: docs/robot.md. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"
#include "chain.h"
#include "robot_config.h"
#include "urdf.h"

enum { KIN_PATH_MAX = 4096,
	KIN_NAME_MAX = 256 };

/* The input ports, as bits of kin_info.bad_inputs. */
enum { KIN_IN_POS,
	KIN_IN_VEL,
	KIN_IN_TWIST };

struct kin_info {
	ubx_port_t *pos_port, *vel_port, *twist_in_port, *pose_port, *twist_out_port, *cmd_port;
	struct chain chain;
	struct chain_state state;
	double lambda;
	int have_pos;
	int have_pose;       /* pose holds the last pose written */
	int singular;        /* the last DLS solve's failure (CHAIN_DLS_*), 0: it worked */
	unsigned bad_inputs; /* ports whose last sample was not finite (1 << KIN_IN_*) */
	double q[CHAIN_MAX_JOINTS], qdot[CHAIN_MAX_JOINTS], cmd[CHAIN_MAX_JOINTS];
	double J[6 * CHAIN_MAX_JOINTS];
	double pose[7], twist[6], cmd_twist[6];
};

static const ubx_proto_config_t kin_configs[] = {
	{ .name = "num_joints", .doc = "movable joints of the chain, 1..16 (required; must match the model)", .type_name = "long", .min = 1, .max = 1, .attrs = UBX_CONFIG_CONST, ROBOT_NUM_JOINTS_CHECKS },
	{ .name = "model", .doc = "URDF file (required; a relative path is taken from the folder of the usc file that sets it)", .type_name = "char", .min = 1, .attrs = UBX_CONFIG_CONST | UBX_CONFIG_FILE },
	{ .name = "base_link", .doc = "first link of the chain: the frame of poses and twists (default: the root link)", .type_name = "char", .attrs = UBX_CONFIG_CONST },
	{ .name = "tip_link", .doc = "end-effector link (default: the single leaf below base_link)", .type_name = "char", .attrs = UBX_CONFIG_CONST },
	{ .name = "damping", .doc = "damped least-squares lambda, >= 0 (default 0.01)", .type_name = "double", .max = 1, .def = "0.01", .checks = UBX_CHECKS(UBX_AT_LEAST(0)) },
	{ 0 },
};

static const ubx_proto_port_t kin_ports[] = {
	{ .name = "msr_jntpos", .doc = "measured joint positions [rad or m]", .in_type_name = "double", .in_len = 1, .len_config = "num_joints" },
	{ .name = "msr_jntvel", .doc = "measured joint velocities", .in_type_name = "double", .in_len = 1, .len_config = "num_joints" },
	{ .name = "cmd_ee_twist", .doc = "commanded tip twist [vx vy vz wx wy wz] in the base frame [m/s, rad/s]", .in_type_name = "double", .in_len = 6 },
	{ .name = "msr_ee_pose", .doc = "tip pose [x y z qx qy qz qw] in the base frame [m]", .out_type_name = "double", .out_len = 7 },
	{ .name = "msr_ee_twist", .doc = "tip twist [vx vy vz wx wy wz] from msr_jntvel, in the base frame", .out_type_name = "double", .out_len = 6 },
	{ .name = "cmd_jntvel", .doc = "joint velocities realising cmd_ee_twist (damped least squares)", .out_type_name = "double", .out_len = 1, .len_config = "num_joints" },
	{ 0 },
};

/* Reads the model and builds the chain into inf. Fails with
 * UBX_ECONFIG_VALUE (logged: the file and line, or the link names, or both
 * joint counts) or UBX_ENOMEM. */
static int kin_load(ubx_block_t *b, struct kin_info *inf, size_t num_joints)
{
	char path[KIN_PATH_MAX], base[KIN_NAME_MAX], tip[KIN_NAME_MAX], err[400];
	struct urdf_model m;
	long len;
	int ret;

	if ((len = blkcfg_string(b, "model", path, sizeof(path))) < 0)
		return (int)len;
	if ((len = blkcfg_string(b, "base_link", base, sizeof(base))) < 0)
		return (int)len;
	if ((len = blkcfg_string(b, "tip_link", tip, sizeof(tip))) < 0)
		return (int)len;
	ret = urdf_load(&m, path, err, sizeof(err));
	if (ret) {
		ubx_err(b, "%s", err);
		return ret;
	}
	ret = chain_from_urdf(&inf->chain, &m, base, tip, err, sizeof(err));
	if (ret) {
		ubx_err(b, "%s", err);
	} else if (inf->chain.n != num_joints) {
		ubx_err(b, "%s: the chain has %zu movable joints, config num_joints is %zu", path, inf->chain.n,
			num_joints);
		ret = UBX_ECONFIG_VALUE;
	}
	urdf_free(&m);
	return ret;
}

/* Fails with the (logged) errors of the configs and of kin_load, or
 * UBX_ENOMEM; nothing is kept then. */
static int kin_init(ubx_block_t *b)
{
	struct kin_info *inf = calloc(1, sizeof(*inf));
	const double *damping;
	size_t n;
	int ret;

	if (!inf)
		return UBX_ENOMEM;
	ret = robot_num_joints(b, &n);
	inf->lambda = ubx_config_get_double(b, "damping", &damping) > 0 ? *damping : 0.01;
	if (!ret && !(inf->lambda >= 0.0 && isfinite(inf->lambda))) {
		char x[32];

		ubx_number_text(inf->lambda, x, sizeof(x));
		ubx_err(b, "config 'damping': %s, expected >= 0", x); /* the declared check's words */
		ret = UBX_ECONFIG_VALUE;
	}
	if (!ret)
		ret = kin_load(b, inf, n);
	if (ret) {
		free(inf);
		return ret;
	}
	inf->pos_port = ubx_port_get(b, "msr_jntpos");
	inf->vel_port = ubx_port_get(b, "msr_jntvel");
	inf->twist_in_port = ubx_port_get(b, "cmd_ee_twist");
	inf->pose_port = ubx_port_get(b, "msr_ee_pose");
	inf->twist_out_port = ubx_port_get(b, "msr_ee_twist");
	inf->cmd_port = ubx_port_get(b, "cmd_jntvel");
	b->private_data = inf;
	return UBX_OK;
}

/* Forgets the held inputs: a restart waits for a new msr_jntpos. Never
 * fails. */
static int kin_start(ubx_block_t *b)
{
	struct kin_info *inf = b->private_data;

	memset(inf->q, 0, sizeof(inf->q));
	memset(inf->qdot, 0, sizeof(inf->qdot));
	inf->have_pos = 0;
	inf->have_pose = 0;
	inf->singular = 0;
	inf->bad_inputs = 0;
	return UBX_OK;
}

/* Reads at most n doubles from port into dst, only when every value read
 * is finite (a NaN or inf from a broken sensor or upstream block must not
 * reach cmd_jntvel): returns how many were taken, 0 for none or a sample
 * that is passed over (dst untouched then). Warns once each time a port
 * turns to non-finite samples. Step path safe. */
static long kin_read_finite(ubx_block_t *b, struct kin_info *inf, int which, double *dst, size_t n)
{
	static const char *const names[] = { "msr_jntpos", "msr_jntvel", "cmd_ee_twist" };
	ubx_port_t *port = which == KIN_IN_POS ? inf->pos_port : which == KIN_IN_VEL ? inf->vel_port
										     : inf->twist_in_port;
	double v[CHAIN_MAX_JOINTS];
	long got = ubx_port_read_double(port, v, n);
	unsigned bit = 1u << which;

	if (got <= 0)
		return 0;
	for (long i = 0; i < got; i++) {
		if (!isfinite(v[i])) {
			if (!(inf->bad_inputs & bit))
				ubx_warn(b, "%s not finite (element %ld): passed over until finite", names[which], i);
			inf->bad_inputs |= bit;
			return 0;
		}
	}
	inf->bad_inputs &= ~bit;
	memcpy(dst, v, (size_t)got * sizeof(double));
	return got;
}

/* Reads, computes and writes as the file comment says; never fails,
 * allocates nothing, makes no system call. */
static void kin_step(ubx_block_t *b)
{
	struct kin_info *inf = b->private_data;
	size_t n = inf->chain.n;
	double quat[4], sign;
	long got;
	int fresh = kin_read_finite(b, inf, KIN_IN_POS, inf->q, n) > 0;

	/* a short read updates its first joints, the rest stay held */
	if (fresh)
		inf->have_pos = 1;
	kin_read_finite(b, inf, KIN_IN_VEL, inf->qdot, n);
	got = kin_read_finite(b, inf, KIN_IN_TWIST, inf->cmd_twist, 6);
	memset(inf->cmd, 0, sizeof(inf->cmd));
	if (!inf->have_pos) {
		ubx_port_write_double(inf->cmd_port, inf->cmd, n);
		return;
	}
	chain_fk(&inf->chain, inf->q, &inf->state);
	chain_jacobian(&inf->chain, &inf->state, inf->J);
	memcpy(inf->pose, inf->state.tip.p, 3 * sizeof(double));
	frame_quat_from_rot(quat, inf->state.tip.R);
	/* q and -q are the same orientation: keep the sign of the last pose,
	 * so that a consumer sees a continuous signal (w >= 0 the first time) */
	sign = inf->have_pose && quat[0] * inf->pose[3] + quat[1] * inf->pose[4] + quat[2] * inf->pose[5] + quat[3] * inf->pose[6] < 0.0 ? -1.0 : 1.0;
	for (int k = 0; k < 4; k++)
		inf->pose[3 + k] = sign * quat[k];
	inf->have_pose = 1;
	chain_twist(&inf->chain, inf->J, inf->qdot, inf->twist);
	if (got == 6) {
		int ret = chain_dls(&inf->chain, inf->J, inf->lambda, inf->cmd_twist, inf->cmd);

		if (ret && ret != inf->singular)
			ubx_warn(b, ret == CHAIN_DLS_SINGULAR ? "singular Jacobian with damping %g: commanding no motion" : "cmd_ee_twist too large (joint velocities overflow), damping %g: "
															    "commanding no motion",
				inf->lambda);
		inf->singular = ret;
	}
	/* measurements only from a new msr_jntpos: held ones re-published
	 * would look fresh downstream (cart_trajgen's stale-pose stop) */
	if (fresh) {
		ubx_port_write_double(inf->pose_port, inf->pose, 7);
		ubx_port_write_double(inf->twist_out_port, inf->twist, 6);
	}
	ubx_port_write_double(inf->cmd_port, inf->cmd, n);
}

static const ubx_proto_t kin_proto = {
	.name = "ubx/kinematics",
	.doc = "serial-chain kinematics from a URDF file: tip pose and twist from the joints, joint velocities "
	       "for a tip twist by damped least squares",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = kin_ports,
	.configs = kin_configs,
	.on_config = robot_on_config,
	.init = kin_init,
	.start = kin_start,
	.step = kin_step,
	.cleanup = blkcfg_free_private,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &kin_proto);
}
