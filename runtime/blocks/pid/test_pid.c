/* test_pid.c: ubx/pid against hand-computed values between real buffers; anti-windup; config errors. */
#include <stdio.h>

#include "../common/blocktest.h"

static const char *const modules[] = { "pid", NULL };

struct pid_rig {
	ubx_block_t *pid, *msr, *des, *out;
};

static struct pid_rig pid_rig(ubx_node_t *nd, const char *name, long len)
{
	char n[64];
	struct pid_rig r;

	r.pid = bt_block(nd, "ubx/pid", name);
	snprintf(n, sizeof(n), "%s_msr", name);
	r.msr = bt_buffer(nd, n, "double", len, 4);
	snprintf(n, sizeof(n), "%s_des", name);
	r.des = bt_buffer(nd, n, "double", len, 4);
	snprintf(n, sizeof(n), "%s_out", name);
	r.out = bt_buffer(nd, n, "double", len, 4);
	bt_set_int(r.pid, "data_len", len);
	bt_connect(r.pid, "msr", r.msr);
	bt_connect(r.pid, "des", r.des);
	bt_connect(r.pid, "out", r.out);
	return r;
}

/* Writes msr and des, steps once and returns how many outputs came out. */
static long pid_cycle(struct pid_rig *r, const double *msr, const double *des, double *out, size_t len)
{
	bt_buffer_write(r->msr, "double", msr, len);
	bt_buffer_write(r->des, "double", des, len);
	BT_OK(ubx_cblock_step(r->pid));
	return bt_buffer_read(r->out, "double", out, len);
}

/* Two channels, per-channel Kp, shared Ki and Kd; values worked out by hand
 * from out = Kp*e + Ki*sum(e) + Kd*(e - e_prev). */
static void test_known_values(ubx_node_t *nd)
{
	static const double kp[] = { 2.0, 1.0 }, ki = 0.5, kd = 1.0;
	static const double des[] = { 1.0, -2.0 };
	static const double msr[3][2] = { { 0.0, 0.0 }, { 0.5, 0.0 }, { 1.0, 0.0 } };
	static const double expect[3][2] = { { 2.5, -3.0 }, { 1.25, -4.0 }, { 0.25, -5.0 } };
	struct pid_rig r = pid_rig(nd, "pid", 2);
	double out[2];

	bt_set_doubles(r.pid, "Kp", kp, 2);
	bt_set_doubles(r.pid, "Ki", &ki, 1);
	bt_set_doubles(r.pid, "Kd", &kd, 1);
	bt_run(r.pid);
	for (int k = 0; k < 3; k++) {
		BT_CHECK(pid_cycle(&r, msr[k], des, out, 2) == 2);
		BT_NEAR(out[0], expect[k][0], 1e-12);
		BT_NEAR(out[1], expect[k][1], 1e-12);
	}
	/* only msr new: des is held (e = 1 and -2 again) */
	bt_buffer_write(r.msr, "double", msr[0], 2);
	BT_OK(ubx_cblock_step(r.pid));
	BT_CHECK(bt_buffer_read(r.out, "double", out, 2) == 2);
	BT_NEAR(out[0], 2.0 * 1 + 0.5 * 2.5 + 1.0 * 1, 1e-12);
	BT_NEAR(out[1], -2.0 - 0.5 * 8, 1e-12);
	/* a restart forgets the integral and the previous error */
	BT_OK(ubx_block_stop(r.pid));
	BT_OK(ubx_block_start(r.pid));
	BT_CHECK(pid_cycle(&r, msr[0], des, out, 2) == 2);
	BT_NEAR(out[0], expect[0][0], 1e-12);
	BT_NEAR(out[1], expect[0][1], 1e-12);
}

/* Pure I controller limited to [-2, 2], driven by e = s (s = 1: toward the
 * upper limit, s = -1: toward the lower one): the integral stops at the
 * limit, so one step of e = -s brings the output back to s at once. An
 * integral that kept winding past the limit would hold the output there. */
static void antiwindup(ubx_node_t *nd, const char *name, double s)
{
	static const double ki = 1.0, hi = 2.0, lo = -2.0, zero = 0.0;
	const double toward = s, back = -s;
	struct pid_rig r = pid_rig(nd, name, 1);
	double out;

	bt_set_doubles(r.pid, "Ki", &ki, 1);
	bt_set_doubles(r.pid, "out_min", &lo, 1);
	bt_set_doubles(r.pid, "out_max", &hi, 1);
	bt_run(r.pid);
	for (int k = 1; k <= 5; k++) {
		BT_CHECK(pid_cycle(&r, &zero, &toward, &out, 1) == 1);
		BT_NEAR(out, s * (k < 2 ? k : 2.0), 0.0);
	}
	BT_CHECK(pid_cycle(&r, &zero, &back, &out, 1) == 1);
	BT_NEAR(out, s, 0.0);
}

static void test_antiwindup(ubx_node_t *nd)
{
	antiwindup(nd, "pid_aw_upper", 1.0);
	antiwindup(nd, "pid_aw_lower", -1.0);
}

/* The plant of examples/flat/pid: Ki = a, out fed back to msr through a
 * buffer; starts although msr has no data in the first step, and follows
 * y_k = 1 - (1 - a)^k for des = 1. */
static void test_feedback(ubx_node_t *nd)
{
	static const double ki = 0.2, one = 1.0;
	ubx_block_t *p = bt_block(nd, "ubx/pid", "plant");
	ubx_block_t *des = bt_buffer(nd, "plant_des", "double", 1, 1);
	ubx_block_t *fb = bt_buffer(nd, "plant_fb", "double", 1, 1);
	ubx_block_t *obs = bt_buffer(nd, "plant_obs", "double", 1, 1);
	double y, expect = 1.0;

	bt_set_doubles(p, "Ki", &ki, 1);
	bt_connect(p, "des", des);
	bt_connect(p, "msr", fb);
	bt_connect(p, "out", fb);
	bt_connect(p, "out", obs);
	bt_run(p);
	for (int k = 1; k <= 10; k++) {
		bt_buffer_write(des, "double", &one, 1);
		BT_OK(ubx_cblock_step(p));
		BT_CHECK(bt_buffer_read(obs, "double", &y, 1) == 1);
		expect *= 0.8;
		BT_NEAR(y, 1.0 - expect, 1e-12);
	}
}

/* A pure I controller with Ki < 0 limited to [-2, 2]: e = -1 drives the
 * output up, and the integral must stop there too (the condition is the
 * sign of Ki * e, not of e: with e's, it would wind on to 5 and hold the
 * output at 2 when e turns). */
static void test_antiwindup_negative_ki(ubx_node_t *nd)
{
	static const double ki = -1.0, hi = 2.0, lo = -2.0, zero = 0.0, one = 1.0, minus = -1.0;
	struct pid_rig r = pid_rig(nd, "pid_aw_negki", 1);
	double out;

	bt_set_doubles(r.pid, "Ki", &ki, 1);
	bt_set_doubles(r.pid, "out_min", &lo, 1);
	bt_set_doubles(r.pid, "out_max", &hi, 1);
	bt_run(r.pid);
	for (int k = 1; k <= 5; k++) {
		BT_CHECK(pid_cycle(&r, &one, &zero, &out, 1) == 1); /* e = -1 */
		BT_NEAR(out, k < 2 ? k : 2.0, 0.0);
	}
	BT_CHECK(pid_cycle(&r, &minus, &zero, &out, 1) == 1); /* e = 1 */
	BT_NEAR(out, 1.0, 0.0);
}

/* Limits per channel: each channel is clamped to its own; a channel with
 * only out_max set is unlimited below (out_min's default is none, not 0). */
static void test_channel_limits(ubx_node_t *nd)
{
	static const double kp = 1.0, lo[] = { -1.0, -10.0 }, hi[] = { 1.0, 10.0 };
	static const double zero[] = { 0.0, 0.0 }, up[] = { 5.0, 5.0 }, down[] = { -50.0, -5.0 };
	struct pid_rig r = pid_rig(nd, "pid_lim", 2);
	struct pid_rig h = pid_rig(nd, "pid_hi_only", 1);
	double out[2];

	bt_set_doubles(r.pid, "Kp", &kp, 1);
	bt_set_doubles(r.pid, "out_min", lo, 2);
	bt_set_doubles(r.pid, "out_max", hi, 2);
	bt_run(r.pid);
	BT_CHECK(pid_cycle(&r, zero, up, out, 2) == 2);
	BT_CHECK(out[0] == 1.0 && out[1] == 5.0);
	BT_CHECK(pid_cycle(&r, zero, down, out, 2) == 2);
	BT_CHECK(out[0] == -1.0 && out[1] == -5.0);

	bt_set_doubles(h.pid, "Kp", &kp, 1);
	bt_set_doubles(h.pid, "out_max", hi, 1);
	bt_run(h.pid);
	BT_CHECK(pid_cycle(&h, zero, down, out, 1) == 1 && out[0] == -50.0);
	BT_CHECK(pid_cycle(&h, zero, up, out, 1) == 1 && out[0] == 1.0);
}

/* A read of fewer elements than data_len replaces only the elements it
 * brought: the others keep their held value (not 0, not stale garbage). */
static void test_partial_read(ubx_node_t *nd)
{
	static const double kp = 1.0, msr[] = { 1.0, 2.0 }, zero[] = { 0.0, 0.0 }, five = 5.0;
	ubx_block_t *p = bt_block(nd, "ubx/pid", "pid_partial");
	ubx_block_t *m = bt_partial_buffer(nd, "pid_partial_msr", "double", 2, 4);
	ubx_block_t *d = bt_partial_buffer(nd, "pid_partial_des", "double", 2, 4);
	ubx_block_t *o = bt_buffer(nd, "pid_partial_out", "double", 2, 4);
	double out[2];

	bt_set_int(p, "data_len", 2);
	bt_set_doubles(p, "Kp", &kp, 1);
	bt_connect(p, "msr", m);
	bt_connect(p, "des", d);
	bt_connect(p, "out", o);
	bt_run(p);
	bt_buffer_write(m, "double", msr, 2);
	bt_buffer_write(d, "double", zero, 2);
	BT_OK(ubx_cblock_step(p));
	BT_CHECK(bt_buffer_read(o, "double", out, 2) == 2 && out[0] == -1.0 && out[1] == -2.0);
	bt_buffer_write(m, "double", &five, 1); /* msr[0] only */
	BT_OK(ubx_cblock_step(p));
	BT_CHECK(bt_buffer_read(o, "double", out, 2) == 2);
	BT_CHECK(out[0] == -5.0 && out[1] == -2.0);
}

/* Unconnected inputs read as held zeros, an empty iblock the same; an
 * unconnected output is no error: the block steps. */
static void test_unconnected(ubx_node_t *nd)
{
	static const double kp = 3.0, ki = 1.0;
	ubx_block_t *p = bt_block(nd, "ubx/pid", "pid_alone");
	ubx_block_t *empty = bt_buffer(nd, "pid_alone_msr", "double", 1, 1);
	ubx_block_t *o = bt_buffer(nd, "pid_alone_out", "double", 1, 1);
	ubx_block_t *q = bt_block(nd, "ubx/pid", "pid_no_out");
	double out = -1.0;

	bt_set_doubles(p, "Kp", &kp, 1);
	bt_set_doubles(p, "Ki", &ki, 1);
	bt_connect(p, "msr", empty);
	bt_connect(p, "out", o);
	bt_run(p);
	for (int k = 0; k < 3; k++) {
		BT_OK(ubx_cblock_step(p));
		BT_CHECK(bt_buffer_read(o, "double", &out, 1) == 1 && out == 0.0);
	}
	bt_set_doubles(q, "Kp", &kp, 1);
	bt_run(q);
	BT_OK(ubx_cblock_step(q));
}

/* msr on two iblocks, as in examples/flat/pid (the plant's own output
 * first, its initial value second): the first that has data is read; when
 * it is empty, the second; when both have data, the first, not the last. */
static void test_first_iblock(ubx_node_t *nd)
{
	static const double kp = 1.0, zero = 0.0, a = 1.0, b = 2.0;
	ubx_block_t *p = bt_block(nd, "ubx/pid", "pid_two_in");
	ubx_block_t *first = bt_buffer(nd, "pid_two_in_1", "double", 1, 1);
	ubx_block_t *second = bt_buffer(nd, "pid_two_in_2", "double", 1, 1);
	ubx_block_t *des = bt_buffer(nd, "pid_two_in_des", "double", 1, 1);
	ubx_block_t *o = bt_buffer(nd, "pid_two_in_out", "double", 1, 1);
	double out;

	bt_set_doubles(p, "Kp", &kp, 1);
	bt_connect(p, "msr", first);
	bt_connect(p, "msr", second);
	bt_connect(p, "des", des);
	bt_connect(p, "out", o);
	bt_run(p);
	bt_buffer_write(des, "double", &zero, 1);
	bt_buffer_write(second, "double", &b, 1);
	BT_OK(ubx_cblock_step(p));
	BT_CHECK(bt_buffer_read(o, "double", &out, 1) == 1 && out == -2.0);
	bt_buffer_write(first, "double", &a, 1);
	bt_buffer_write(second, "double", &b, 1);
	BT_OK(ubx_cblock_step(p));
	BT_CHECK(bt_buffer_read(o, "double", &out, 1) == 1 && out == -1.0);
}

static void test_config_errors(ubx_node_t *nd)
{
	static const double three[] = { 1, 2, 3 }, lo = 1.0, hi = -1.0;
	ubx_block_t *p = bt_block(nd, "ubx/pid", "pid_err");

	bt_set_int(p, "data_len", 3);
	bt_set_doubles(p, "Kp", three, 2);
	BT_ERR(ubx_block_init(p), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'Kp': 2 values, expected 1 or data_len (3)"));
	bt_set_doubles(p, "Kp", three, 3);
	bt_set_doubles(p, "out_min", &lo, 1);
	bt_set_doubles(p, "out_max", &hi, 1);
	BT_ERR(ubx_block_init(p), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'out_min': 1, expected <= out_max (-1)"));
	BT_CHECK(p->state == UBX_STATE_PREINIT);
	/* per channel: only channel 2's pair is crossed */
	{
		static const double los[] = { 0.0, 0.0, 5.0 }, his[] = { 1.0, 1.0, 2.0 };

		bt_set_doubles(p, "out_min", los, 3);
		bt_set_doubles(p, "out_max", his, 3);
		BT_ERR(ubx_block_init(p), UBX_ECONFIG_VALUE);
		BT_CHECK(bt_log_contains(nd, "config 'out_min': at [3]: 5, expected <= out_max[3] (2)"));
		/* equal limits are allowed: a constant output */
		bt_set_doubles(p, "out_min", his, 3);
		BT_OK(ubx_block_init(p));
		BT_OK(ubx_block_cleanup(p));
	}
	/* Ki of the wrong length, and data_len 0 */
	bt_set_doubles(p, "Ki", three, 2);
	BT_ERR(ubx_block_init(p), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'Ki': 2 values, expected 1 or data_len (3)"));
	{
		long zero = 0;

		BT_CHECK(ubx_config_set(p, "data_len", &zero, 1) != 0 || ubx_block_init(p) != 0);
		BT_CHECK(p->state == UBX_STATE_PREINIT);
	}
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_known_values(nd);
	test_antiwindup(nd);
	test_antiwindup_negative_ki(nd);
	test_channel_limits(nd);
	test_partial_read(nd);
	test_unconnected(nd);
	test_first_iblock(nd);
	test_feedback(nd);
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
