/* threshold.c: ubx/threshold, a cblock telling whether its input is above a threshold: the state on every input, an event when it changes. */
#include <stdlib.h>

#include <ubx/block.h>

#include "thres_event.h"

struct thres_info {
	ubx_port_t *in;
	ubx_port_t *state;
	ubx_port_t *event;
	double threshold;
	int above; /* the state last written: 1 above, 0 at or below */
};

static const ubx_proto_config_t thres_configs[] = {
	{ .name = "threshold", .doc = "the value the input is compared with (required)", .type_name = "double", .min = 1, .max = 1 },
	{ .name = "loglevel", .doc = "the block's log level (default: the node's)", .type_name = "int", .max = 1 },
	{ 0 },
};

static const ubx_proto_port_t thres_ports[] = {
	{ .name = "in", .doc = "the value compared", .in_type_name = "double", .in_len = 1 },
	{ .name = "state", .doc = "1 while in > threshold, 0 otherwise; written for every input", .out_type_name = "int", .out_len = 1 },
	{ .name = "event", .doc = "written when the state changes: dir 1 rising, 0 falling, and the time", .out_type_name = "struct thres_event", .out_len = 1 },
	{ 0 },
};

static const ubx_field_t thres_event_fields[] = {
	UBX_FIELD(struct thres_event, dir, "int"),
	UBX_FIELD(struct thres_event, ts, "struct ubx_timespec"),
};

static const ubx_type_t thres_event_type = UBX_STRUCT_TYPE(struct thres_event, "struct thres_event",
	thres_event_fields, "a threshold crossing: dir 1 rising, 0 falling; ts when it was seen");

/* Fails with UBX_ENOMEM, or the config's error (logged). */
static int thres_init(ubx_block_t *b)
{
	struct thres_info *inf;
	const double *thr;
	long n = ubx_config_get_double(b, "threshold", &thr);

	if (n != 1) { /* the core checked min = max = 1: only a wrong type gets here */
		ubx_err(b, "config threshold: %s", n < 0 ? ubx_strerror((int)n) : "expected one value");
		return n < 0 ? (int)n : UBX_ECONFIG_LEN;
	}
	inf = calloc(1, sizeof(*inf));
	if (!inf)
		return UBX_ENOMEM;
	inf->threshold = *thr;
	inf->in = ubx_port_get(b, "in");
	inf->state = ubx_port_get(b, "state");
	inf->event = ubx_port_get(b, "event");
	b->private_data = inf;
	return UBX_OK;
}

/* Each start begins below the threshold (state 0): the first input above
 * it gives a rising event, as microblx's threshold does. */
static int thres_start(ubx_block_t *b)
{
	struct thres_info *inf = b->private_data;

	inf->above = 0;
	return UBX_OK;
}

/* Step path: nothing without new input. */
static void thres_step(ubx_block_t *b)
{
	struct thres_info *inf = b->private_data;
	double x;
	long n = ubx_port_read(inf->in, &x, 1);
	int above;

	if (n <= 0) {
		if (n < 0)
			ubx_err(b, "reading in: %s", ubx_strerror((int)n));
		return;
	}
	above = x > inf->threshold;
	if (above != inf->above) {
		struct thres_event ev = { .dir = above };

		ubx_gettime(&ev.ts);
		ubx_debug(b, "threshold %g passed %s", inf->threshold, above ? "rising" : "falling");
		ubx_port_write(inf->event, &ev, 1);
		inf->above = above;
	}
	ubx_port_write(inf->state, &above, 1);
}

static void thres_cleanup(ubx_block_t *b)
{
	free(b->private_data);
	b->private_data = NULL;
}

static const ubx_proto_t thres_proto = {
	.name = "ubx/threshold",
	.doc = "writes whether in is above threshold (state) and an event when that changes, in both directions",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = thres_ports,
	.configs = thres_configs,
	.init = thres_init,
	.start = thres_start,
	.step = thres_step,
	.cleanup = thres_cleanup,
};

/* struct thres_event needs struct ubx_timespec and int: stdtypes first. */
UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	int ret = ubx_type_register(nd, &thres_event_type);

	return ret ? ret : ubx_proto_register(nd, &thres_proto);
}
