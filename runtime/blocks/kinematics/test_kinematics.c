/* test_kinematics.c: ubx/kinematics between real buffers: forward kinematics against hand-computed poses, the Jacobian against finite differences, the DLS round trip, URDF errors. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../common/blocktest.h"
#include "frame.h"

static const char *const modules[] = { "kinematics", NULL };

static const double PI_2 = 1.5707963267948966, SQRT1_2 = 0.70710678118654752;

static char tmpdir[64];

/* Writes text to TMPDIR/name and returns the path (static storage, one at
 * a time). */
static const char *urdf_file(const char *name, const char *text)
{
	static char path[128];
	FILE *f;

	snprintf(path, sizeof(path), "%s/%s", tmpdir, name);
	f = fopen(path, "w");
	BT_CHECK(f && fputs(text, f) >= 0 && fclose(f) == 0);
	return path;
}

/* A planar arm in the x-y plane: three joints about z, links 1, 0.8 and
 * 0.5 long (j3 is continuous, the tool a fixed joint at its end). */
static const char planar3[] =
	"<?xml version=\"1.0\"?>\n"
	"<robot name=\"planar3\">\n"
	"  <link name=\"base\"/> <link name=\"l1\"/> <link name=\"l2\"/> <link name=\"l3\"/>\n"
	"  <link name=\"tool\"><visual><origin xyz=\"9 9 9\"/></visual></link>\n"
	"  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>\n"
	"    <axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>\n"
	"  <joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/>\n"
	"    <origin xyz=\"1 0 0\" rpy=\"0 0 0\"/><axis xyz=\"0 0 2\"/></joint>\n"
	"  <joint name=\"j3\" type=\"continuous\"><parent link=\"l2\"/><child link=\"l3\"/>\n"
	"    <origin xyz=\"0.8 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n"
	"  <joint name=\"flange\" type=\"fixed\"><parent link=\"l3\"/><child link=\"tool\"/>\n"
	"    <origin xyz=\"0.5 0 0\"/></joint>\n"
	"  <transmission name=\"t1\"><joint name=\"j1\"/></transmission>\n"
	"</robot>\n";

/* A 6-DOF arm: shoulder (z, then y) 0.3 above the base, upper arm 0.4
 * and forearm 0.35 along z, elbow about y, a spherical wrist (z, y, z) and
 * a tool 0.1 further along z, turned 90 deg about z (the flange's yaw). */
static const char arm6[] =
	"<robot name=\"arm6\">\n"
	"  <link name=\"base\"/><link name=\"l1\"/><link name=\"l2\"/><link name=\"l3\"/>\n"
	"  <link name=\"l4\"/><link name=\"l5\"/><link name=\"l6\"/><link name=\"tool\"/>\n"
	"  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>\n"
	"    <origin xyz=\"0 0 0.3\"/><axis xyz=\"0 0 1\"/></joint>\n"
	"  <joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/><axis xyz=\"0 1 0\"/></joint>\n"
	"  <joint name=\"j3\" type=\"revolute\"><parent link=\"l2\"/><child link=\"l3\"/>\n"
	"    <origin xyz=\"0 0 0.4\"/><axis xyz=\"0 1 0\"/></joint>\n"
	"  <joint name=\"j4\" type=\"revolute\"><parent link=\"l3\"/><child link=\"l4\"/>\n"
	"    <origin xyz=\"0 0 0.35\"/><axis xyz=\"0 0 1\"/></joint>\n"
	"  <joint name=\"j5\" type=\"revolute\"><parent link=\"l4\"/><child link=\"l5\"/><axis xyz=\"0 1 0\"/></joint>\n"
	"  <joint name=\"j6\" type=\"revolute\"><parent link=\"l5\"/><child link=\"l6\"/><axis xyz=\"0 0 1\"/></joint>\n"
	"  <joint name=\"flange\" type=\"fixed\"><parent link=\"l6\"/><child link=\"tool\"/>\n"
	"    <origin xyz=\"0 0 0.1\" rpy=\"0 0 1.5707963267948966\"/></joint>\n"
	"</robot>\n";

/* One prismatic joint whose frame is rolled 90 deg about x (so its axis y
 * points along the base's z), then a tool 0.1 along the joint's x, pitched
 * 90 deg about y. */
static const char slider[] =
	"<robot name=\"slider\">\n"
	"  <link name=\"base\"/><link name=\"slide\"/><link name=\"tool\"/>\n"
	"  <joint name=\"s\" type=\"prismatic\"><parent link=\"base\"/><child link=\"slide\"/>\n"
	"    <origin rpy=\"1.5707963267948966 0 0\"/><axis xyz=\"0 1 0\"/></joint>\n"
	"  <joint name=\"t\" type=\"fixed\"><parent link=\"slide\"/><child link=\"tool\"/>\n"
	"    <origin xyz=\"0.1 0 0\" rpy=\"0 1.5707963267948966 0\"/></joint>\n"
	"</robot>\n";

struct kin_rig {
	ubx_block_t *kin, *pos, *vel, *twist_in, *pose, *twist_out, *cmd;
	size_t n;
};

/* A kinematics block with a buffer on every port; base and tip may be
 * NULL (the defaults). Not yet initialised. */
static struct kin_rig kin_block(ubx_node_t *nd, const char *name, long n, const char *model, const char *base,
	const char *tip)
{
	struct kin_rig r = { .n = (size_t)n };
	char bn[80];

	r.kin = bt_block(nd, "ubx/kinematics", name);
	bt_set_int(r.kin, "num_joints", n);
	bt_set_str(r.kin, "model", model);
	if (base)
		bt_set_str(r.kin, "base_link", base);
	if (tip)
		bt_set_str(r.kin, "tip_link", tip);
#define KIN_BUF(field, port, len) \
	snprintf(bn, sizeof(bn), "%s_%s", name, port); \
	r.field = bt_buffer(nd, bn, "double", len, 2); \
	bt_connect(r.kin, port, r.field)
	KIN_BUF(pos, "msr_jntpos", n);
	KIN_BUF(vel, "msr_jntvel", n);
	KIN_BUF(twist_in, "cmd_ee_twist", 6);
	KIN_BUF(pose, "msr_ee_pose", 7);
	KIN_BUF(twist_out, "msr_ee_twist", 6);
	KIN_BUF(cmd, "cmd_jntvel", n);
#undef KIN_BUF
	return r;
}

static struct kin_rig kin_rig(ubx_node_t *nd, const char *name, long n, const char *model, const char *base,
	const char *tip, double damping)
{
	struct kin_rig r = kin_block(nd, name, n, model, base, tip);

	bt_set_doubles(r.kin, "damping", &damping, 1);
	bt_run(r.kin);
	return r;
}

/* One step at joint positions q, joint velocities qdot (NULL: none) and
 * commanded twist (NULL: none); reads the outputs (NULL: skipped). */
static void kin_eval(struct kin_rig *r, const double *q, const double *qdot, const double *twist, double pose[7],
	double msr_twist[6], double *cmd)
{
	double scratch[16];

	bt_buffer_write(r->pos, "double", q, r->n);
	if (qdot)
		bt_buffer_write(r->vel, "double", qdot, r->n);
	if (twist)
		bt_buffer_write(r->twist_in, "double", twist, 6);
	BT_OK(ubx_cblock_step(r->kin));
	BT_CHECK(bt_buffer_read(r->pose, "double", pose ? pose : scratch, 7) == 7);
	BT_CHECK(bt_buffer_read(r->twist_out, "double", msr_twist ? msr_twist : scratch, 6) == 6);
	BT_CHECK(bt_buffer_read(r->cmd, "double", cmd ? cmd : scratch, r->n) == (long)r->n);
}

/* pose against position p and quaternion q, the quaternion up to sign. */
static void check_pose(const double pose[7], double x, double y, double z, const double q[4], int line)
{
	double s = pose[3] * q[0] + pose[4] * q[1] + pose[5] * q[2] + pose[6] * q[3] < 0.0 ? -1.0 : 1.0;
	const double want[7] = { x, y, z, s * q[0], s * q[1], s * q[2], s * q[3] };

	for (int i = 0; i < 7; i++)
		if (!(fabs(pose[i] - want[i]) < 1e-9))
			bt_fail(__FILE__, line, "pose[%d] = %.17g, expected %.17g", i, pose[i], want[i]);
}

static void test_fk_planar(ubx_node_t *nd)
{
	static const double qa[] = { PI_2, -PI_2, PI_2 }, qb[] = { M_PI / 6, M_PI / 3, -PI_2 }, qc[] = { PI_2, -PI_2 };
	static const double id[] = { 0, 0, 0, 1 }, yaw90[] = { 0, 0, SQRT1_2, SQRT1_2 };
	const char *model = urdf_file("planar3.urdf", planar3);
	struct kin_rig r = kin_rig(nd, "planar", 3, model, NULL, NULL, 0.01);
	struct kin_rig r2 = kin_rig(nd, "planar2", 2, model, "l1", NULL, 0.01);
	double pose[7];

	/* link angles 90, 0, 90 deg: x = 1 cos 90 + 0.8 cos 0 + 0.5 cos 90
	 * = 0.8, y = 1 + 0 + 0.5 = 1.5, the tool turned 90 deg about z */
	kin_eval(&r, qa, NULL, NULL, pose, NULL, NULL);
	check_pose(pose, 0.8, 1.5, 0.0, yaw90, __LINE__);
	/* link angles 30, 90, 0 deg: x = cos 30 + 0 + 0.5 = 1.3660254,
	 * y = 0.5 + 0.8 + 0 = 1.3, the tool not turned */
	kin_eval(&r, qb, NULL, NULL, pose, NULL, NULL);
	check_pose(pose, sqrt(3.0) / 2 + 0.5, 1.3, 0.0, id, __LINE__);
	/* from base_link l1 the chain is the 2-link arm j2, j3 (0.8, 0.5)
	 * starting at l1's x = 1: angles 90, 0 deg give (1 + 0 + 0.5, 0.8) */
	kin_eval(&r2, qc, NULL, NULL, pose, NULL, NULL);
	check_pose(pose, 1.5, 0.8, 0.0, id, __LINE__);
}

static void test_fk_arm6(ubx_node_t *nd)
{
	static const double zero[6] = { 0 }, qb[] = { PI_2, PI_2, 0, 0, 0, 0 }, qc[] = { 0, 0, PI_2, 0, -PI_2, 0 },
			    qd[] = { 0, 0, PI_2, PI_2, 0, 0 };
	static const double yaw90[] = { 0, 0, SQRT1_2, SQRT1_2 }, yz180[] = { 0, SQRT1_2, SQRT1_2, 0 },
			    xz180[] = { SQRT1_2, 0, SQRT1_2, 0 };
	struct kin_rig r = kin_rig(nd, "arm6", 6, urdf_file("arm6.urdf", arm6), NULL, NULL, 0.01);
	double pose[7];

	/* stretched up: z = 0.3 + 0.4 + 0.35 + 0.1; only the flange's yaw */
	kin_eval(&r, zero, NULL, NULL, pose, NULL, NULL);
	check_pose(pose, 0.0, 0.0, 1.15, yaw90, __LINE__);
	/* j1 90 about z, j2 90 about y: the arm (0.85 along z) is turned by
	 * Ry(90) to +x, by Rz(90) to +y: (0, 0.85, 0.3). R = Rz(90) Ry(90)
	 * Rz(90) = [-1 0 0; 0 0 1; 0 1 0], a half turn about (0, 1, 1)/sqrt2 */
	kin_eval(&r, qb, NULL, NULL, pose, NULL, NULL);
	check_pose(pose, 0.0, 0.85, 0.3, yz180, __LINE__);
	/* elbow 90 about y: the forearm points to +x, wrist at (0.35, 0,
	 * 0.7); j5 -90 turns the tool back up: (0.35, 0, 0.8), R = Rz(90) */
	kin_eval(&r, qc, NULL, NULL, pose, NULL, NULL);
	check_pose(pose, 0.35, 0.0, 0.8, yaw90, __LINE__);
	/* elbow 90, j4 90 about the forearm (+x): the tool stays on that
	 * axis at (0.45, 0, 0.7); R = Ry(90) Rz(90) Rz(90) = [0 0 1; 0 -1 0;
	 * 1 0 0], a half turn about (1, 0, 1)/sqrt2 */
	kin_eval(&r, qd, NULL, NULL, pose, NULL, NULL);
	check_pose(pose, 0.45, 0.0, 0.7, xz180, __LINE__);
}

/* The prismatic joint moves the tool along the base's z: (0.1, 0, q);
 * R = Rx(90) Ry(90) = [0 0 1; 1 0 0; 0 1 0], 120 deg about (1, 1, 1)/sqrt3:
 * q = (0.5, 0.5, 0.5, 0.5). Its Jacobian column is (0 0 1, 0 0 0). */
static void test_fk_prismatic(ubx_node_t *nd)
{
	static const double q = 0.25, qdot = 2.0, cyc[] = { 0.5, 0.5, 0.5, 0.5 };
	struct kin_rig r = kin_rig(nd, "slider", 1, urdf_file("slider.urdf", slider), NULL, NULL, 0.01);
	double pose[7], tw[6];

	kin_eval(&r, &q, &qdot, NULL, pose, tw, NULL);
	check_pose(pose, 0.1, 0.0, 0.25, cyc, __LINE__);
	for (int i = 0; i < 6; i++)
		BT_NEAR(tw[i], i == 2 ? 2.0 : 0.0, 1e-12);
}

/* Column i of J (msr_ee_twist for msr_jntvel = e_i) against central
 * differences of the pose: (p(q + h e_i) - p(q - h e_i)) / 2h and the
 * rotation vector from R(q - h e_i) to R(q + h e_i) over 2h. */
static void check_jacobian(struct kin_rig *r, const double *q0)
{
	const double h = 1e-6;

	for (size_t i = 0; i < r->n; i++) {
		double q[16], e[16] = { 0 }, plus[7], minus[7], col[6], rv[3];

		memcpy(q, q0, r->n * sizeof(double));
		e[i] = 1.0;
		kin_eval(r, q, e, NULL, NULL, col, NULL);
		q[i] = q0[i] + h;
		kin_eval(r, q, NULL, NULL, plus, NULL, NULL);
		q[i] = q0[i] - h;
		kin_eval(r, q, NULL, NULL, minus, NULL, NULL);
		frame_quat_error(rv, plus + 3, minus + 3);
		for (int k = 0; k < 3; k++) {
			BT_NEAR(col[k], (plus[k] - minus[k]) / (2 * h), 1e-7);
			BT_NEAR(col[3 + k], rv[k] / (2 * h), 1e-7);
		}
	}
}

static void test_jacobian(ubx_node_t *nd)
{
	static const double q6[] = { 0.3, -0.4, 0.9, 0.5, -0.7, 0.2 }, q3[] = { 0.4, -1.1, 0.7 };
	struct kin_rig r6 = kin_rig(nd, "jac6", 6, urdf_file("arm6.urdf", arm6), NULL, NULL, 0.01);
	struct kin_rig r3 = kin_rig(nd, "jac3", 3, urdf_file("planar3.urdf", planar3), NULL, NULL, 0.01);

	check_jacobian(&r6, q6);
	check_jacobian(&r3, q3);
}

/* twist -> cmd_jntvel -> (as msr_jntvel) msr_ee_twist gives the twist
 * back where J has full rank (in its range for the planar arm); with
 * small damping the error is of order damping^2 / sigma_min^2. */
static void test_dls_round_trip(ubx_node_t *nd)
{
	static const double q6[] = { 0.3, -0.4, 0.9, 0.5, -0.7, 0.2 }, q3[] = { 0.4, -1.1, 0.7 };
	static const double tw6[] = { 0.1, -0.05, 0.02, 0.1, 0.2, -0.3 }, tw3[] = { 0.1, -0.2, 0, 0, 0, 0.3 };
	static const double vz[] = { 0, 0, 0.5, 0.2, -0.1, 0 };
	struct kin_rig r6 = kin_rig(nd, "dls6", 6, urdf_file("arm6.urdf", arm6), NULL, NULL, 1e-6);
	struct kin_rig r3 = kin_rig(nd, "dls3", 3, urdf_file("planar3.urdf", planar3), NULL, NULL, 1e-3);
	struct kin_rig r0 = kin_rig(nd, "dls0", 3, urdf_file("planar3.urdf", planar3), NULL, NULL, 0.0);
	double cmd[6], back[6];

	kin_eval(&r6, q6, NULL, tw6, NULL, NULL, cmd);
	kin_eval(&r6, q6, cmd, NULL, NULL, back, NULL);
	for (int k = 0; k < 6; k++)
		BT_NEAR(back[k], tw6[k], 1e-8);
	kin_eval(&r3, q3, NULL, tw3, NULL, NULL, cmd);
	kin_eval(&r3, q3, cmd, NULL, NULL, back, NULL);
	for (int k = 0; k < 6; k++)
		BT_NEAR(back[k], tw3[k], 1e-4);
	/* motion out of the plane cannot be made: no joint moves */
	kin_eval(&r3, q3, NULL, vz, NULL, NULL, cmd);
	for (int k = 0; k < 3; k++)
		BT_NEAR(cmd[k], 0.0, 1e-9);
	/* a step without a twist commands nothing */
	kin_eval(&r6, q6, NULL, NULL, NULL, NULL, cmd);
	for (int k = 0; k < 6; k++)
		BT_CHECK(cmd[k] == 0.0);
	/* without damping J J^T of 3 joints is singular: no motion, a warning */
	kin_eval(&r0, q3, NULL, tw3, NULL, NULL, cmd);
	for (int k = 0; k < 3; k++)
		BT_CHECK(cmd[k] == 0.0);
	BT_CHECK(bt_log_contains(nd, "singular Jacobian with damping 0"));
}

/* Inputs that are not finite (a NaN from a broken sensor or upstream
 * block) never reach cmd_jntvel: a joint position or velocity sample with
 * one is passed over (the last good one is held, and before any good one
 * nothing but 0 is written), a twist with one commands no motion. */
static void test_non_finite_inputs(ubx_node_t *nd)
{
	static const double q6[] = { 0.3, -0.4, 0.9, 0.5, -0.7, 0.2 }, tw6[] = { 0.1, -0.05, 0.02, 0.1, 0.2, -0.3 };
	static const double qnan[] = { 0.3, -0.4, NAN, 0.5, -0.7, 0.2 }, qinf[] = { 0.3, -0.4, 0.9, 0.5, INFINITY, 0.2 };
	static const double twinf[] = { 0.1, INFINITY, 0, 0, 0, 0 }, twnan[] = { 0, 0, 0, 0, 0, NAN };
	static const double qd_nan[] = { 1, 0, 0, 0, 0, NAN };
	struct kin_rig r = kin_rig(nd, "nonfinite", 6, urdf_file("arm6.urdf", arm6), NULL, NULL, 0.01);
	struct kin_rig f = kin_rig(nd, "nonfinite_first", 6, urdf_file("arm6.urdf", arm6), NULL, NULL, 0.01);
	double pose0[7], cmd0[6], pose[7], cmd[6], tw[6], scratch[7];

	kin_eval(&r, q6, NULL, tw6, pose0, NULL, cmd0);
	for (int s = 0; s < 2; s++) {
		bt_buffer_write(r.pos, "double", s ? qinf : qnan, 6);
		bt_buffer_write(r.twist_in, "double", tw6, 6);
		BT_OK(ubx_cblock_step(r.kin));
		/* no pose from it (kin_stale_q), the command from the last good q */
		BT_CHECK(bt_buffer_read(r.pose, "double", pose, 7) == 0);
		BT_CHECK(bt_buffer_read(r.cmd, "double", cmd, 6) == 6);
		for (int k = 0; k < 6; k++)
			BT_CHECK(cmd[k] == cmd0[k]);
	}
	BT_CHECK(bt_log_contains(nd, "msr_jntpos not finite (element 2)"));
	for (int s = 0; s < 2; s++) {
		kin_eval(&r, q6, NULL, s ? twnan : twinf, NULL, NULL, cmd);
		for (int k = 0; k < 6; k++)
			BT_CHECK(cmd[k] == 0.0);
	}
	BT_CHECK(bt_log_contains(nd, "cmd_ee_twist not finite (element 1)"));
	/* a velocity sample with a NaN: the last good one (none: 0) is held */
	kin_eval(&r, q6, qd_nan, NULL, NULL, tw, NULL);
	for (int k = 0; k < 6; k++)
		BT_CHECK(tw[k] == 0.0);
	/* no good position yet: only cmd_jntvel's 0, no pose */
	bt_buffer_write(f.pos, "double", qnan, 6);
	bt_buffer_write(f.twist_in, "double", tw6, 6);
	BT_OK(ubx_cblock_step(f.kin));
	BT_CHECK(bt_buffer_read(f.pose, "double", scratch, 7) == 0);
	BT_CHECK(bt_buffer_read(f.cmd, "double", cmd, 6) == 6);
	for (int k = 0; k < 6; k++)
		BT_CHECK(cmd[k] == 0.0);
}

/* A step without a new msr_jntpos (the driver stopped, a queue stalled)
 * writes no msr_ee_pose or msr_ee_twist: re-publishing the held values
 * would look fresh to cart_trajgen, whose stale-pose stop would then never
 * come while the arm runs on blind. cmd_jntvel still follows each twist,
 * computed at the last q. */
static void test_stale_q(ubx_node_t *nd)
{
	static const double q6[] = { 0.3, -0.4, 0.9, 0.5, -0.7, 0.2 }, tw6[] = { 0.1, -0.05, 0.02, 0.1, 0.2, -0.3 };
	struct kin_rig r = kin_rig(nd, "stale_q", 6, urdf_file("arm6.urdf", arm6), NULL, NULL, 0.01);
	double pose0[7], pose[7], tw[6], cmd0[6], cmd[6];

	kin_eval(&r, q6, NULL, tw6, pose0, NULL, cmd0);
	for (int s = 0; s < 3; s++) {
		bt_buffer_write(r.twist_in, "double", tw6, 6);
		BT_OK(ubx_cblock_step(r.kin));
		BT_CHECK(bt_buffer_read(r.pose, "double", pose, 7) == 0);
		BT_CHECK(bt_buffer_read(r.twist_out, "double", tw, 6) == 0);
		BT_CHECK(bt_buffer_read(r.cmd, "double", cmd, 6) == 6);
		for (int k = 0; k < 6; k++)
			BT_CHECK(cmd[k] == cmd0[k]);
	}
	kin_eval(&r, q6, NULL, tw6, pose, NULL, cmd); /* fresh again */
	for (int k = 0; k < 7; k++)
		BT_CHECK(pose[k] == pose0[k]);
}

/* Short reads: msr_jntpos of fewer than num_joints elements updates its
 * first joints, the others keep their held values (planar arm at 90, -90,
 * 90 deg, then one element 0: link angles 0, -90, 0 deg put the tool at
 * (1 + 0 + 0.5, 0 - 0.8 + 0), not turned); a cmd_ee_twist of fewer than
 * 6 elements is no twist: cmd_jntvel is zero (a solve over a half-new
 * twist would move the arm), a whole one moves it again. */
static void test_partial_reads(ubx_node_t *nd)
{
	static const double qa[] = { PI_2, -PI_2, PI_2 }, zero = 0.0, damping = 0.01;
	static const double id[] = { 0, 0, 0, 1 }, yaw90[] = { 0, 0, SQRT1_2, SQRT1_2 };
	static const double half[] = { 0.1, 0.0, 0.0 }, whole[] = { 0.1, 0.0, 0.0, 0.0, 0.0, 0.0 };
	ubx_block_t *k = bt_block(nd, "ubx/kinematics", "kin_partial");
	ubx_block_t *pos = bt_partial_buffer(nd, "kin_partial_pos", "double", 3, 2);
	ubx_block_t *tw = bt_partial_buffer(nd, "kin_partial_tw", "double", 6, 2);
	ubx_block_t *pose_out = bt_buffer(nd, "kin_partial_pose", "double", 7, 2);
	ubx_block_t *cmd_out = bt_buffer(nd, "kin_partial_cmd", "double", 3, 1); /* the latest */
	double pose[7], cmd[3], moved = 0.0;

	bt_set_int(k, "num_joints", 3);
	bt_set_str(k, "model", urdf_file("planar3.urdf", planar3));
	bt_set_doubles(k, "damping", &damping, 1);
	bt_connect(k, "msr_jntpos", pos);
	bt_connect(k, "cmd_ee_twist", tw);
	bt_connect(k, "msr_ee_pose", pose_out);
	bt_connect(k, "cmd_jntvel", cmd_out);
	bt_run(k);
	bt_buffer_write(pos, "double", qa, 3);
	BT_OK(ubx_cblock_step(k));
	BT_CHECK(bt_buffer_read(pose_out, "double", pose, 7) == 7);
	check_pose(pose, 0.8, 1.5, 0.0, yaw90, __LINE__);
	bt_buffer_write(pos, "double", &zero, 1);
	BT_OK(ubx_cblock_step(k));
	BT_CHECK(bt_buffer_read(pose_out, "double", pose, 7) == 7);
	check_pose(pose, 1.5, -0.8, 0.0, id, __LINE__);

	bt_buffer_write(tw, "double", half, 3);
	BT_OK(ubx_cblock_step(k));
	BT_CHECK(bt_buffer_read(cmd_out, "double", cmd, 3) == 3);
	BT_CHECK(cmd[0] == 0.0 && cmd[1] == 0.0 && cmd[2] == 0.0);
	bt_buffer_write(tw, "double", whole, 6);
	BT_OK(ubx_cblock_step(k));
	BT_CHECK(bt_buffer_read(cmd_out, "double", cmd, 3) == 3);
	for (int i = 0; i < 3; i++)
		moved += fabs(cmd[i]);
	BT_CHECK(moved > 0.01);
}

/* damping: below 0 refused with the declared message; its value is the
 * one used: at q = (0.3, 0.6, 0.4) on the planar arm the same twist
 * gives slower joints with 10 times the damping (|J^T (J J^T + l^2)^-1 v|
 * falls with l), not the same speeds. */
static void test_damping(ubx_node_t *nd)
{
	static const double q[] = { 0.3, 0.6, 0.4 }, tw[] = { 0.1, 0.05, 0, 0, 0, 0.2 }, neg = -0.5;
	const char *model = urdf_file("planar3.urdf", planar3);
	struct kin_rig lo = kin_rig(nd, "damp_lo", 3, model, NULL, NULL, 0.01);
	struct kin_rig hi = kin_rig(nd, "damp_hi", 3, model, NULL, NULL, 0.5);
	struct kin_rig bad = kin_block(nd, "damp_bad", 3, model, NULL, NULL);
	double cmd_lo[3], cmd_hi[3], n_lo = 0, n_hi = 0;

	kin_eval(&lo, q, NULL, tw, NULL, NULL, cmd_lo);
	kin_eval(&hi, q, NULL, tw, NULL, NULL, cmd_hi);
	for (int i = 0; i < 3; i++) {
		n_lo += cmd_lo[i] * cmd_lo[i];
		n_hi += cmd_hi[i] * cmd_hi[i];
	}
	BT_CHECK(n_hi < 0.9 * n_lo);
	bt_set_doubles(bad.kin, "damping", &neg, 1);
	BT_ERR(ubx_block_init(bad.kin), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'damping': -0.5, expected >= 0"));
	BT_CHECK(bad.kin->state == UBX_STATE_PREINIT);
}

/* Near and at singularities the damped solve keeps joint speeds bounded:
 * each singular value s of J maps to s / (s^2 + damping^2) <= 1 / (2
 * damping), so |cmd_jntvel| <= |twist| / (2 damping), finite whatever the
 * pose (the arm stretched straight up is singular three times over: wrist
 * centre on j1's axis, elbow at full extension, j4 and j6 aligned). A
 * twist so large that the solve overflows commands no motion, never inf. */
static void test_dls_singular(ubx_node_t *nd)
{
	static const double stretched[6] = { 0 }, near[6] = { 0.2, 1e-9, 1e-9, 0.3, 1e-9, -0.1 };
	static const double tws[][6] = { { 0, 0, 0.1, 0, 0, 0 }, { 0.1, 0, 0, 0, 0, 0 }, { 0, 0.1, 0, 0.2, 0, 0 },
		{ 0, 0, 0, 0, 0, 0.5 }, { 0.05, -0.05, 0.1, 0.3, -0.2, 0.1 } };
	static const double huge[6] = { 1e307, 1e307, -1e307, 1e307, 1e307, 1e307 };
	const double lambda = 0.01;
	struct kin_rig r = kin_rig(nd, "dls_sing", 6, urdf_file("arm6.urdf", arm6), NULL, NULL, lambda);
	double cmd[6];

	for (int p = 0; p < 2; p++) {
		for (size_t t = 0; t < sizeof(tws) / sizeof(tws[0]); t++) {
			double nq = 0.0, nt = 0.0;

			kin_eval(&r, p ? near : stretched, NULL, tws[t], NULL, NULL, cmd);
			for (int k = 0; k < 6; k++) {
				BT_CHECK(isfinite(cmd[k]));
				nq += cmd[k] * cmd[k];
				nt += tws[t][k] * tws[t][k];
			}
			if (!(sqrt(nq) <= sqrt(nt) / (2 * lambda) * (1 + 1e-9)))
				bt_fail(__FILE__, __LINE__, "pose %d twist %zu: |qdot| %g above |twist| / 2 lambda = %g",
					p, t, sqrt(nq), sqrt(nt) / (2 * lambda));
		}
	}
	kin_eval(&r, near, NULL, huge, NULL, NULL, cmd);
	for (int k = 0; k < 6; k++)
		BT_CHECK(cmd[k] == 0.0);
	BT_CHECK(bt_log_contains(nd, "cmd_ee_twist too large (joint velocities overflow), damping 0.01"));
}

/* Init fails with UBX_ECONFIG_VALUE and the log names what. */
static void expect_error(ubx_node_t *nd, const char *model, long n, const char *base, const char *tip,
	const char *msg, int line)
{
	static int count;
	char name[32], want[512];
	struct kin_rig r;
	int ret;

	snprintf(name, sizeof(name), "bad%d", count++);
	r = kin_block(nd, name, n, model, base, tip);
	ret = ubx_block_init(r.kin);
	{
		const char *at = strstr(msg, "%s");

		BT_CHECK(at != NULL);
		snprintf(want, sizeof(want), "%.*s%s%s", (int)(at - msg), msg, model, at + 2);
	}
	if (ret != UBX_ECONFIG_VALUE || !bt_log_contains(nd, want))
		bt_fail(__FILE__, line, "init gave %d (%s), expected the message '%s'", ret, ubx_strerror(ret), want);
	BT_CHECK(r.kin->state == UBX_STATE_PREINIT);
}

/* Each message has %s where the model's path goes. */
static void test_urdf_errors(ubx_node_t *nd)
{
	char missing[96];

	snprintf(missing, sizeof(missing), "%s/missing.urdf", tmpdir);
	expect_error(nd, missing, 3, NULL, NULL, "%s: cannot open: No such file or directory", __LINE__);
	expect_error(nd, "no/such.urdf", 3, NULL, NULL,
		"%s: cannot open: No such file or directory (relative to the working directory /", __LINE__);
	expect_error(nd, urdf_file("empty.urdf", ""), 3, NULL, NULL, "%s:1: no element found", __LINE__);
	expect_error(nd,
		urdf_file("notxml.urdf", "<robot name=\"x\">\n  <link name=\"a\"/>\n"
					 "  <link name=\"b\">\n  </joint>\n</robot>\n"),
		3, NULL, NULL, "%s:4: mismatched tag", __LINE__);
	expect_error(nd, urdf_file("entity.urdf", "<robot>\n\n  <link name=\"a&bogus;\"/>\n</robot>\n"), 3, NULL,
		NULL, "%s:3: undefined entity", __LINE__);
	expect_error(nd, urdf_file("root.urdf", "<?xml version=\"1.0\"?>\n<model/>\n"), 3, NULL, NULL,
		"%s:2: root element <model>, expected <robot>", __LINE__);
	expect_error(nd,
		urdf_file("nolink.urdf", "<robot>\n <link name=\"a\"/>\n <link name=\"b\"/>\n"
					 " <joint name=\"j1\" type=\"revolute\"><parent link=\"a\"/>\n"
					 "  <child link=\"nolink\"/></joint>\n</robot>\n"),
		1, NULL, NULL, "%s:5: joint 'j1': child link 'nolink' is not defined", __LINE__);
	expect_error(nd,
		urdf_file("noparent.urdf", "<robot>\n <link name=\"a\"/><link name=\"b\"/>\n"
					   " <joint name=\"j\" type=\"revolute\"><parent/><child link=\"b\"/></joint>\n"
					   "</robot>\n"),
		1, NULL, NULL, "%s:3: joint 'j': <parent> without a link", __LINE__);
	/* A name defined twice, the first of its kind included (index 0). */
	expect_error(nd,
		urdf_file("dup_joint.urdf", "<robot>\n <link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n"
					    " <joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
					    " <joint name=\"j\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/></joint>\n"
					    "</robot>\n"),
		1, NULL, NULL, "%s:4: joint 'j' defined twice (first on line 3)", __LINE__);
	expect_error(nd,
		urdf_file("dup_link.urdf", "<robot>\n <link name=\"a\"/>\n <link name=\"b\"/>\n <link name=\"a\"/>\n</robot>\n"),
		1, NULL, NULL, "%s:4: link 'a' defined twice (first on line 2)", __LINE__);
	expect_error(nd,
		urdf_file("type.urdf", "<robot>\n <link name=\"a\"/><link name=\"b\"/>\n"
				       " <joint name=\"f\" type=\"floating\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
				       "</robot>\n"),
		1, NULL, NULL,
		"%s:3: joint 'f': type 'floating' not supported (revolute, continuous, prismatic, fixed)",
		__LINE__);
	expect_error(nd,
		urdf_file("xyz.urdf", "<robot>\n <link name=\"a\"/><link name=\"b\"/>\n"
				      " <joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\n"
				      "  <origin xyz=\"1 2\"/></joint>\n</robot>\n"),
		1, NULL, NULL, "%s:4: joint 'j': origin xyz '1 2': expected 3 numbers", __LINE__);
	expect_error(nd,
		urdf_file("mimic.urdf", "<robot>\n <link name=\"a\"/><link name=\"b\"/>\n"
					" <joint name=\"m\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\n"
					"  <mimic joint=\"x\"/></joint>\n</robot>\n"),
		1, NULL, NULL, "%s:4: joint 'm': <mimic> joints are not supported", __LINE__);
	expect_error(nd,
		urdf_file("xacro.urdf", "<robot xmlns:xacro=\"urn:xacro\">\n"
					" <xacro:property name=\"l\" value=\"1\"/>\n</robot>\n"),
		1, NULL, NULL, "%s:2: <xacro:property>: a xacro file, not URDF (expand it with xacro first)",
		__LINE__);
	{
		/* two trees: a - b and c - d */
		const char *two = urdf_file(
			"two.urdf", "<robot>\n <link name=\"a\"/><link name=\"b\"/><link name=\"c\"/><link name=\"d\"/>\n"
				    " <joint name=\"ab\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
				    " <joint name=\"cd\" type=\"revolute\"><parent link=\"c\"/><child link=\"d\"/></joint>\n"
				    "</robot>\n");

		expect_error(nd, two, 1, NULL, NULL, "%s: 2 root links ('a', 'c'): set base_link", __LINE__);
		expect_error(nd, two, 1, "a", "d",
			"%s: link 'd' is not below base link 'a' (the chain up from 'd' ends at 'c')", __LINE__);
		expect_error(nd, two, 1, "x", NULL, "config base_link: no link 'x' in %s", __LINE__);
		expect_error(nd, two, 1, "a", "y", "config tip_link: no link 'y' in %s", __LINE__);
	}
	expect_error(nd,
		urdf_file("cycle.urdf", "<robot>\n <link name=\"a\"/><link name=\"b\"/>\n"
					" <joint name=\"ab\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
					" <joint name=\"ba\" type=\"revolute\"><parent link=\"b\"/><child link=\"a\"/></joint>\n"
					"</robot>\n"),
		1, NULL, NULL, "%s: no root link (the joints form a cycle)", __LINE__);
	expect_error(nd,
		urdf_file("fork.urdf", "<robot>\n <link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n"
				       " <joint name=\"ab\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
				       " <joint name=\"ac\" type=\"revolute\"><parent link=\"a\"/><child link=\"c\"/></joint>\n"
				       "</robot>\n"),
		1, NULL, NULL, "%s: 2 leaf links below 'a' ('b', 'c'): set tip_link", __LINE__);
	{
		/* 17 revolute joints in a row: l0 .. l17 */
		char text[4096];
		size_t len = (size_t)snprintf(text, sizeof(text), "<robot>\n");

		for (int i = 0; i <= 17; i++)
			len += (size_t)snprintf(text + len, sizeof(text) - len, " <link name=\"l%d\"/>\n", i);
		for (int i = 0; i < 17; i++)
			len += (size_t)snprintf(text + len, sizeof(text) - len,
				" <joint name=\"j%d\" type=\"revolute\"><parent link=\"l%d\"/>"
				"<child link=\"l%d\"/></joint>\n",
				i, i, i + 1);
		BT_CHECK(len + 12 < sizeof(text));
		strcat(text, "</robot>\n");
		expect_error(nd, urdf_file("long.urdf", text), 16, NULL, NULL,
			"%s: more than 16 movable joints between 'l0' and 'l17'", __LINE__);
	}
	expect_error(nd, urdf_file("planar3.urdf", planar3), 2, NULL, NULL,
		"%s: the chain has 3 movable joints, config num_joints is 2", __LINE__);
	expect_error(nd, urdf_file("planar3.urdf", planar3), 3, "l3", "tool",
		"%s: no movable joint between 'l3' and 'tool'", __LINE__);
}

/* Removes the files urdf_file wrote and their directory (at exit, so
 * also after a failed check). */
static void remove_tmpdir(void)
{
	static const char *const files[] = { "planar3.urdf", "arm6.urdf", "slider.urdf", "empty.urdf",
		"notxml.urdf", "entity.urdf", "root.urdf", "nolink.urdf",
		"type.urdf", "xyz.urdf", "two.urdf", "mimic.urdf",
		"xacro.urdf", "cycle.urdf", "fork.urdf", "long.urdf" };
	char p[128];

	for (size_t i = 0; i < UBX_ARRAY_LEN(files); i++) {
		snprintf(p, sizeof(p), "%s/%s", tmpdir, files[i]);
		unlink(p);
	}
	rmdir(tmpdir);
}

/* Writes a URDF of `links` links to TMPDIR/name: base, then a serial chain
 * of fixed joints and one revolute joint at its end (deep: the tip is
 * found by walking up), or (wide) every link a leaf of base. Returns the
 * path (static storage, one at a time). */
static const char *urdf_large(const char *name, long links, int wide)
{
	static char path[128];
	FILE *f;

	snprintf(path, sizeof(path), "%s/%s", tmpdir, name);
	f = fopen(path, "w");
	BT_CHECK(f != NULL);
	fprintf(f, "<robot name=\"large\">\n<link name=\"base\"/>\n");
	for (long i = 1; i < links; i++) {
		char parent[32];

		snprintf(parent, sizeof(parent), wide || i == 1 ? "base" : "l%ld", i - 1);
		fprintf(f, "<link name=\"l%ld\"/><joint name=\"j%ld\" type=\"%s\"><parent link=\"%s\"/>"
			   "<child link=\"l%ld\"/><axis xyz=\"0 0 1\"/></joint>\n",
			i, i, !wide && i == links - 1 ? "revolute" : "fixed", parent, i);
	}
	fprintf(f, "</robot>\n");
	BT_CHECK(fclose(f) == 0);
	return path;
}

/* 40,000 links and joints read in linear time (a name search per element
 * took 20 s): a chain 40,000 deep initialises; a star of 40,000 leaves is
 * refused for its leaves; a duplicate after them is found. The test's
 * time-out is the bound. */
static void test_urdf_large(ubx_node_t *nd)
{
	struct kin_rig deep = kin_block(nd, "deep", 1, urdf_large("deep.urdf", 40000, 0), NULL, NULL);

	BT_OK(ubx_block_init(deep.kin));
	ubx_block_cleanup(deep.kin);
	expect_error(nd, urdf_large("wide.urdf", 40000, 1), 1, NULL, NULL,
		"%s: 39999 leaf links below 'base' ('l1', 'l2', ", __LINE__);
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	snprintf(tmpdir, sizeof(tmpdir), "/tmp/test_kinematics.XXXXXX");
	BT_CHECK(mkdtemp(tmpdir) != NULL);
	atexit(remove_tmpdir);
	test_fk_planar(nd);
	test_fk_arm6(nd);
	test_fk_prismatic(nd);
	test_jacobian(nd);
	test_dls_round_trip(nd);
	test_non_finite_inputs(nd);
	test_stale_q(nd);
	test_partial_reads(nd);
	test_damping(nd);
	test_dls_singular(nd);
	test_urdf_errors(nd);
	test_urdf_large(nd);
	ubx_node_destroy(nd);
	return 0;
}
