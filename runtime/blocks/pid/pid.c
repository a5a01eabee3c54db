/* pid.c: ubx/pid, a discrete PID controller over data_len channels, sampled once per step.
 *
 * Per channel, with e = des - msr at step k (docs/std-blocks-notes.md):
 *   I_k = I_(k-1) + e_k,   D_k = e_k - e_(k-1) (0 on the first step after start)
 *   out = Kp*e_k + Ki*I_k + Kd*D_k
 * Gains are per step (a step is one sample), as in microblx. Inputs are
 * sampled and held: a step without new data on msr or des uses the last
 * value (0 before the first), so a loop that feeds back its own output
 * starts. With out_min and
 * out_max set, out is clamped to them and I is not accumulated while the
 * output is saturated in the direction of e (conditional-integration
 * anti-windup). */
#include <math.h>
#include <stdlib.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"

struct pid_info {
	ubx_port_t *msr_port;
	ubx_port_t *des_port;
	ubx_port_t *out_port;
	size_t len;
	int have_prev;                              /* e_(k-1) is valid */
	double *kp, *ki, *kd, *lo, *hi;             /* len each, one allocation */
	double *msr, *des, *out, *integ, *prev_err; /* msr, des: the held inputs */
};

enum { PID_NUM_VECS = 10 };

static const ubx_proto_config_t pid_configs[] = {
	{ .name = "Kp", .doc = "proportional gain: one for all channels or data_len (default 0)", .type_name = "double", .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ .name = "Ki", .doc = "integral gain per step: one or data_len (default 0)", .type_name = "double", .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ .name = "Kd", .doc = "derivative gain per step: one or data_len (default 0)", .type_name = "double", .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ .name = "data_len", .doc = "number of channels (default 1)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1" },
	{ .name = "out_min", .doc = "lower output limit with anti-windup: one or data_len (default none)", .type_name = "double", .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len"), UBX_NOT_ABOVE("out_max")) },
	{ .name = "out_max", .doc = "upper output limit with anti-windup: one or data_len (default none)", .type_name = "double", .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ 0 },
};

static const ubx_proto_port_t pid_ports[] = {
	{ .name = "msr", .doc = "measured value", .in_type_name = "double", .in_len = 1, .len_config = "data_len" },
	{ .name = "des", .doc = "desired value", .in_type_name = "double", .in_len = 1, .len_config = "data_len" },
	{ .name = "out", .doc = "controller output", .out_type_name = "double", .out_len = 1, .len_config = "data_len" },
	{ 0 },
};

/* Reads gains and limits. Fails with the (logged) config errors of blkcfg,
 * UBX_ECONFIG_VALUE (logged) when out_min > out_max, or UBX_ENOMEM. */
static int pid_init(ubx_block_t *b)
{
	struct pid_info *inf;
	double *v;
	size_t len;
	int ret;

	inf = blkcfg_alloc_dvecs(b, sizeof(*inf), PID_NUM_VECS, &len, &v, &ret);
	if (!inf)
		return ret;
	inf->len = len;
	inf->kp = v;
	inf->ki = v + len;
	inf->kd = v + 2 * len;
	inf->lo = v + 3 * len;
	inf->hi = v + 4 * len;
	inf->msr = v + 5 * len;
	inf->des = v + 6 * len;
	inf->out = v + 7 * len;
	inf->integ = v + 8 * len;
	inf->prev_err = v + 9 * len;
	ret = blkcfg_dvec(b, "Kp", 0.0, 0, inf->kp, len);
	if (!ret)
		ret = blkcfg_dvec(b, "Ki", 0.0, 0, inf->ki, len);
	if (!ret)
		ret = blkcfg_dvec(b, "Kd", 0.0, 0, inf->kd, len);
	if (!ret)
		ret = blkcfg_dvec(b, "out_min", -INFINITY, 0, inf->lo, len);
	if (!ret)
		ret = blkcfg_dvec(b, "out_max", INFINITY, 0, inf->hi, len);
	for (size_t i = 0; !ret && i < len; i++) {
		if (inf->lo[i] > inf->hi[i]) {
			ubx_err(b, "config out_min[%zu] (%g) > out_max[%zu] (%g)", i, inf->lo[i], i,
				inf->hi[i]);
			ret = UBX_ECONFIG_VALUE;
		}
	}
	inf->msr_port = ubx_port_get(b, "msr");
	inf->des_port = ubx_port_get(b, "des");
	inf->out_port = ubx_port_get(b, "out");
	if (ret) {
		free(inf);
		return ret;
	}
	b->private_data = inf;
	return UBX_OK;
}

/* Every start begins with an empty integral, no previous error and held
 * inputs of 0. */
static int pid_start(ubx_block_t *b)
{
	struct pid_info *inf = b->private_data;

	for (size_t i = 0; i < inf->len; i++) {
		inf->integ[i] = 0.0;
		inf->msr[i] = 0.0;
		inf->des[i] = 0.0;
	}
	inf->have_prev = 0;
	return UBX_OK;
}

/* Reads replace the held inputs (a short read its first elements); then
 * one controller sample, written every step. */
static void pid_step(ubx_block_t *b)
{
	struct pid_info *inf = b->private_data;

	ubx_port_read(inf->msr_port, inf->msr, inf->len);
	ubx_port_read(inf->des_port, inf->des, inf->len);
	for (size_t i = 0; i < inf->len; i++) {
		double e = inf->des[i] - inf->msr[i];
		double d = inf->have_prev ? e - inf->prev_err[i] : 0.0;
		double integ = inf->integ[i] + e;
		double u = inf->kp[i] * e + inf->ki[i] * integ + inf->kd[i] * d;

		/* integrate only while the output is not pushed further into its limit */
		if (u > inf->hi[i]) {
			u = inf->hi[i];
			if (inf->ki[i] * e > 0.0)
				integ = inf->integ[i];
		} else if (u < inf->lo[i]) {
			u = inf->lo[i];
			if (inf->ki[i] * e < 0.0)
				integ = inf->integ[i];
		}
		inf->integ[i] = integ;
		inf->prev_err[i] = e;
		inf->out[i] = u;
	}
	inf->have_prev = 1;
	ubx_port_write(inf->out_port, inf->out, inf->len);
}

static const ubx_proto_t pid_proto = {
	.name = "ubx/pid",
	.doc = "discrete PID controller, one sample per step: out = Kp*e + Ki*sum(e) + Kd*(e - e_prev)",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = pid_ports,
	.configs = pid_configs,
	.init = pid_init,
	.start = pid_start,
	.step = pid_step,
	.cleanup = blkcfg_free_private,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &pid_proto);
}
