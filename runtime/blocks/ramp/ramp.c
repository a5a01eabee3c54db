/* ramp.c: ubx/ramp_<type>, a cblock writing start, start+slope, start+2*slope, ... to out.
 *
 * One source for the whole family: CMakeLists.txt builds it once per
 * element type with RAMP_T (the C type, also its registered name),
 * RAMP_SUFFIX (the block type's and module's suffix) and, for integer
 * types, RAMP_WRAP_T (the unsigned type of the same width). Integer ramps
 * wrap around modulo 2^N: the sum is taken in RAMP_WRAP_T (no signed
 * overflow, which C leaves undefined) and converted back, so a signed ramp
 * passes from its maximum to its minimum and an unsigned one from its
 * maximum to 0 (an unsigned ramp counts down with slope 2^N - k). */
#include <stdlib.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"

#ifndef RAMP_T
#error "RAMP_T (the element type) is not defined: built by CMakeLists.txt"
#endif

#define RAMP_STR_(x) #x
#define RAMP_STR(x) RAMP_STR_(x)
#define RAMP_TYPE_NAME RAMP_STR(RAMP_T)

#ifdef RAMP_WRAP_T
#define RAMP_DOC "ramp generator: writes start + k*slope on its k-th step after start, wrapping around modulo 2^N"
#define RAMP_ADD(a, b) ((RAMP_T)((RAMP_WRAP_T)(a) + (RAMP_WRAP_T)(b)))
#else
#define RAMP_DOC "ramp generator: writes start + k*slope on its k-th step after start"
#define RAMP_ADD(a, b) ((a) + (b))
#endif

struct ramp_info {
	ubx_port_t *out;
	size_t len;
	RAMP_T *start; /* len each, one allocation */
	RAMP_T *slope;
	RAMP_T *cur;
};

static const ubx_proto_config_t ramp_configs[] = {
	{ .name = "start", .doc = "first value: one for all elements or data_len (default 0)", .type_name = RAMP_TYPE_NAME, .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ .name = "slope", .doc = "increment per step: one for all elements or data_len (required)", .type_name = RAMP_TYPE_NAME, .min = 1, .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ .name = "data_len", .doc = "array length of out (default 1)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1" },
	{ 0 },
};

static const ubx_proto_port_t ramp_ports[] = {
	{ .name = "out", .doc = "the ramp value", .out_type_name = RAMP_TYPE_NAME, .out_len = 1, .len_config = "data_len" },
	{ 0 },
};

/* Fails with the (logged) config errors of blkcfg or UBX_ENOMEM. */
static int ramp_init(ubx_block_t *b)
{
	struct ramp_info *inf;
	void *v;
	size_t len;
	int ret;

	inf = blkcfg_alloc_vecs(b, sizeof(*inf), sizeof(RAMP_T), 3, &len, &v, &ret);
	if (!inf)
		return ret;
	inf->len = len;
	inf->start = v;
	inf->slope = inf->start + len;
	inf->cur = inf->slope + len;
	ret = blkcfg_vec(b, "start", RAMP_TYPE_NAME, sizeof(RAMP_T), NULL, 0, inf->start, len);
	if (!ret)
		ret = blkcfg_vec(b, "slope", RAMP_TYPE_NAME, sizeof(RAMP_T), NULL, 1, inf->slope, len);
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
		inf->cur[i] = RAMP_ADD(inf->cur[i], inf->slope[i]);
}

static const ubx_proto_t ramp_proto = {
	.name = "ubx/ramp_" RAMP_STR(RAMP_SUFFIX),
	.doc = RAMP_DOC,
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
