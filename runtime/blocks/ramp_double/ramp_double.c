/* ramp_double.c: ubx/ramp_double, a cblock writing start, start+slope, start+2*slope, ... to out. */
#include <stdlib.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"

struct ramp_info {
	ubx_port_t *out;
	size_t len;
	double *start; /* len each, one allocation */
	double *slope;
	double *cur;
};

static const ubx_proto_config_t ramp_configs[] = {
	{ .name = "start", .doc = "first value: one for all elements or data_len (default 0)", .type_name = "double", .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ .name = "slope", .doc = "increment per step: one for all elements or data_len (required)", .type_name = "double", .min = 1, .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ .name = "data_len", .doc = "array length of out (default 1)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1" },
	{ 0 },
};

static const ubx_proto_port_t ramp_ports[] = {
	{ .name = "out", .doc = "the ramp value", .out_type_name = "double", .out_len = 1, .len_config = "data_len" },
	{ 0 },
};

/* Fails with the (logged) config errors of blkcfg or UBX_ENOMEM. */
static int ramp_init(ubx_block_t *b)
{
	struct ramp_info *inf;
	double *v;
	size_t len;
	int ret;

	inf = blkcfg_alloc_dvecs(b, sizeof(*inf), 3, &len, &v, &ret);
	if (!inf)
		return ret;
	inf->len = len;
	inf->start = v;
	inf->slope = inf->start + len;
	inf->cur = inf->slope + len;
	ret = blkcfg_dvec(b, "start", 0.0, 0, inf->start, len);
	if (!ret)
		ret = blkcfg_dvec(b, "slope", 0.0, 1, inf->slope, len);
	inf->out = ubx_port_get(b, "out");
	if (ret) {
		free(inf);
		return ret;
	}
	b->private_data = inf;
	return UBX_OK;
}

/* Every start begins the ramp again at `start`. Never fails. */
static int ramp_start(ubx_block_t *b)
{
	struct ramp_info *inf = b->private_data;

	for (size_t i = 0; i < inf->len; i++)
		inf->cur[i] = inf->start[i];
	return UBX_OK;
}

/* Step path: writes the current value, then advances it. */
static void ramp_step(ubx_block_t *b)
{
	struct ramp_info *inf = b->private_data;

	ubx_port_write(inf->out, inf->cur, inf->len);
	for (size_t i = 0; i < inf->len; i++)
		inf->cur[i] += inf->slope[i];
}

static const ubx_proto_t ramp_proto = {
	.name = "ubx/ramp_double",
	.doc = "ramp generator: writes start + k*slope on its k-th step after start",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = ramp_ports,
	.configs = ramp_configs,
	.init = ramp_init,
	.start = ramp_start,
	.step = ramp_step,
	.cleanup = blkcfg_free_private,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &ramp_proto);
}
