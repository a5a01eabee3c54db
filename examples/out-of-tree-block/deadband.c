/* deadband.c: an example block built outside the usc source tree, against
 * an installed runtime (its headers and libubx only): ext/deadband, a dead
 * band on a double signal. Build it with CMake (find_package(ubx), see
 * CMakeLists.txt) or with pkg-config (Makefile); docs/install.md. */
#include <math.h>
#include <stdlib.h>

#include <ubx/block.h>

struct deadband_info {
	ubx_port_t *in, *out;
	const double *width;
};

static const ubx_proto_config_t deadband_configs[] = {
	{ .name = "width", .doc = "half the width of the band around 0 that gives 0 (>= 0)", .type_name = "double", .min = 1, .max = 1 },
	{ 0 },
};

static const ubx_proto_port_t deadband_ports[] = {
	{ .name = "in", .doc = "the signal", .in_type_name = "double", .in_len = 1 },
	{ .name = "out", .doc = "0 inside the band, else the signal moved towards 0 by width", .out_type_name = "double", .out_len = 1 },
	{ 0 },
};

/* Everything resolved once: the step only reads, computes and writes. */
static int deadband_init(ubx_block_t *b)
{
	struct deadband_info *inf;
	const double *width;

	if (ubx_config_get_double(b, "width", &width) != 1 || !(*width >= 0)) {
		ubx_err(b, "config width: a number >= 0 expected");
		return UBX_ECONFIG_VALUE;
	}
	inf = calloc(1, sizeof(*inf));
	if (!inf)
		return UBX_ENOMEM;
	inf->width = width;
	inf->in = ubx_port_get(b, "in");
	inf->out = ubx_port_get(b, "out");
	b->private_data = inf;
	return UBX_OK;
}

static void deadband_step(ubx_block_t *b)
{
	struct deadband_info *inf = b->private_data;
	double x, w = *inf->width;

	if (ubx_port_read_double(inf->in, &x, 1) != 1)
		return;
	x = fabs(x) <= w ? 0.0 : x - copysign(w, x);
	ubx_port_write_double(inf->out, &x, 1);
}

static void deadband_cleanup(ubx_block_t *b)
{
	free(b->private_data);
	b->private_data = NULL;
}

static const ubx_proto_t deadband_proto = {
	.name = "ext/deadband",
	.doc = "out = 0 while |in| <= width, else in moved towards 0 by width",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = deadband_ports,
	.configs = deadband_configs,
	.init = deadband_init,
	.step = deadband_step,
	.cleanup = deadband_cleanup,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &deadband_proto);
}
