/* saturation.c: ubx/saturation_<type> (ubx/sat_int32, ubx/sat_int64), a cblock clamping each element of in to [lower, upper].
 *
 * One source for the family: CMakeLists.txt builds it once per element
 * type with SAT_T (the C type, also its registered name), SAT_BLOCK (the
 * block type without "ubx/": microblx names the integer ones sat_int32 and
 * sat_int64) and SAT_INTEGER for integer types. */
#include <stdlib.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"

#ifndef SAT_T
#error "SAT_T (the element type) is not defined: built by CMakeLists.txt"
#endif

#define SAT_STR_(x) #x
#define SAT_STR(x) SAT_STR_(x)
#define SAT_TYPE_NAME SAT_STR(SAT_T)

/* How a limit reads in the init check's message: exactly for integers (an
 * int64 limit beyond 2^53 is compared exactly here, where the declared
 * check compares doubles). */
#ifdef SAT_INTEGER
#define SAT_FMT "%lld"
#define SAT_ARG(x) ((long long)(x))
#else
#define SAT_FMT "%g"
#define SAT_ARG(x) ((double)(x))
#endif

struct sat_info {
	ubx_port_t *in;
	ubx_port_t *out;
	size_t len;
	SAT_T *lower; /* len each, one allocation */
	SAT_T *upper;
	SAT_T *buf;
};

static const ubx_proto_config_t sat_configs[] = {
	{ .name = "data_len", .doc = "array length of in and out (default 1)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1" },
	{ .name = "lower_limits", .doc = "lower bounds: one for all elements or data_len (required)", .type_name = SAT_TYPE_NAME, .min = 1, .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len"), UBX_NOT_ABOVE("upper_limits")) },
	{ .name = "upper_limits", .doc = "upper bounds: one for all elements or data_len (required)", .type_name = SAT_TYPE_NAME, .min = 1, .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ 0 },
};

static const ubx_proto_port_t sat_ports[] = {
	{ .name = "in", .doc = "signal", .in_type_name = SAT_TYPE_NAME, .in_len = 1, .len_config = "data_len" },
	{ .name = "out", .doc = "signal clamped to the limits", .out_type_name = SAT_TYPE_NAME, .out_len = 1, .len_config = "data_len" },
	{ 0 },
};

/* Fails with the (logged) config errors of blkcfg, UBX_ECONFIG_VALUE (logged)
 * when a lower limit exceeds its upper limit, or UBX_ENOMEM. */
static int sat_init(ubx_block_t *b)
{
	struct sat_info *inf;
	void *v;
	size_t len;
	int ret;

	inf = blkcfg_alloc_vecs(b, sizeof(*inf), sizeof(SAT_T), 3, &len, &v, &ret);
	if (!inf)
		return ret;
	inf->len = len;
	inf->lower = v;
	inf->upper = inf->lower + len;
	inf->buf = inf->upper + len;
	ret = blkcfg_vec(b, "lower_limits", SAT_TYPE_NAME, sizeof(SAT_T), NULL, 1, inf->lower, len);
	if (!ret)
		ret = blkcfg_vec(b, "upper_limits", SAT_TYPE_NAME, sizeof(SAT_T), NULL, 1, inf->upper, len);
	for (size_t i = 0; !ret && i < len; i++) {
		if (inf->lower[i] > inf->upper[i]) {
			ubx_err(b, "config lower_limits[%zu] (" SAT_FMT ") > upper_limits[%zu] (" SAT_FMT ")", i,
				SAT_ARG(inf->lower[i]), i, SAT_ARG(inf->upper[i]));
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
	.name = "ubx/" SAT_STR(SAT_BLOCK),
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
