/* saturation_double.c: ubx/saturation_double, a cblock clamping each element of in to [lower, upper]. */
#include <stdlib.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"

struct sat_info {
	ubx_port_t *in;
	ubx_port_t *out;
	size_t len;
	double *lower; /* len each, one allocation */
	double *upper;
	double *buf;
};

static const ubx_proto_config_t sat_configs[] = {
	{ .name = "data_len", .doc = "array length of in and out (default 1)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1" },
	{ .name = "lower_limits", .doc = "lower bounds: one for all elements or data_len (required)", .type_name = "double", .min = 1, .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len"), UBX_NOT_ABOVE("upper_limits")) },
	{ .name = "upper_limits", .doc = "upper bounds: one for all elements or data_len (required)", .type_name = "double", .min = 1, .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ 0 },
};

static const ubx_proto_port_t sat_ports[] = {
	{ .name = "in", .doc = "signal", .in_type_name = "double", .in_len = 1, .len_config = "data_len" },
	{ .name = "out", .doc = "signal clamped to the limits", .out_type_name = "double", .out_len = 1, .len_config = "data_len" },
	{ 0 },
};

/* Fails with the (logged) config errors of blkcfg, UBX_ECONFIG_VALUE (logged)
 * when a lower limit exceeds its upper limit, or UBX_ENOMEM. */
static int sat_init(ubx_block_t *b)
{
	struct sat_info *inf;
	double *v;
	size_t len;
	int ret;

	inf = blkcfg_alloc_dvecs(b, sizeof(*inf), 3, &len, &v, &ret);
	if (!inf)
		return ret;
	inf->len = len;
	inf->lower = v;
	inf->upper = inf->lower + len;
	inf->buf = inf->upper + len;
	ret = blkcfg_dvec(b, "lower_limits", 0.0, 1, inf->lower, len);
	if (!ret)
		ret = blkcfg_dvec(b, "upper_limits", 0.0, 1, inf->upper, len);
	for (size_t i = 0; !ret && i < len; i++) {
		if (inf->lower[i] > inf->upper[i]) {
			ubx_err(b, "config lower_limits[%zu] (%g) > upper_limits[%zu] (%g)", i,
				inf->lower[i], i, inf->upper[i]);
			ret = UBX_ECONFIG_VALUE;
		}
	}
	inf->in = ubx_port_get(b, "in");
	inf->out = ubx_port_get(b, "out");
	if (ret) {
		free(inf);
		return ret;
	}
	b->private_data = inf;
	return UBX_OK;
}

/* Writes only when new input arrived, as many elements as were read. */
static void sat_step(ubx_block_t *b)
{
	struct sat_info *inf = b->private_data;
	long n = ubx_port_read(inf->in, inf->buf, inf->len);

	if (n <= 0)
		return;
	for (long i = 0; i < n; i++) {
		if (inf->buf[i] < inf->lower[i])
			inf->buf[i] = inf->lower[i];
		else if (inf->buf[i] > inf->upper[i])
			inf->buf[i] = inf->upper[i];
	}
	ubx_port_write(inf->out, inf->buf, (size_t)n);
}

static const ubx_proto_t sat_proto = {
	.name = "ubx/saturation_double",
	.doc = "clamps each element of in to [lower_limits, upper_limits] and writes it to out",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = sat_ports,
	.configs = sat_configs,
	.init = sat_init,
	.step = sat_step,
	.cleanup = blkcfg_free_private,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &sat_proto);
}
