/* testmod.c: module testmod, a cblock and an iblock that exercise every
 * part of the core (life cycle, configs and their dynamics, ports) and
 * report their hooks through the log, so tests observe real behaviour. */
#include <stdlib.h>
#include <string.h>

#include <ubx/block.h>

struct test_point {
	double x, y;
	int id;
	char tag[8];
};

static const ubx_field_t test_point_fields[] = {
	UBX_FIELD(struct test_point, x, "double"),
	UBX_FIELD(struct test_point, y, "double"),
	UBX_FIELD(struct test_point, id, "int"),
	UBX_FIELD_ARRAY(struct test_point, tag, "char"),
};

static const ubx_type_t test_types[] = {
	UBX_STRUCT_TYPE(struct test_point, "struct test_point", test_point_fields, "a point for the tests"),
};

/* ---- test/cblock: out = gain * in ---- */

static const ubx_proto_config_t cblock_configs[] = {
	{ .name = "gain", .doc = "factor", .type_name = "double", .min = 1, .max = 1 },
	{ .name = "mode", .doc = "const", .type_name = "int", .max = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "data_len", .doc = "length of vec, vin and dyn", .type_name = "long", .max = 1 },
	{ .name = "vec", .doc = "data_len doubles", .type_name = "double", .len_config = "data_len" },
	{ .name = "num_extra", .doc = "how many extraN", .type_name = "int", .max = 1 },
	{ .name = "extra", .doc = "repeated", .type_name = "int", .max = 1, .count_config = "num_extra" },
	{ .name = "type_name", .doc = "type of value and dyn", .type_name = "char" },
	{ .name = "value", .doc = "typed by type_name", .type_config = "type_name", .len_config = "data_len" },
	{ .name = "reject", .doc = "on_config refuses 13", .type_name = "int", .max = 1 },
	{ .name = "fail", .doc = "1: init fails, 2: start fails", .type_name = "int", .max = 1 },
	{ .name = "loglevel", .doc = "block log level", .type_name = "int", .max = 1 },
	{ 0 },
};

static const ubx_proto_port_t cblock_ports[] = {
	{ .name = "in", .doc = "input", .in_type_name = "double", .in_len = 1 },
	{ .name = "out", .doc = "gain * in", .out_type_name = "double", .out_len = 1 },
	{ .name = "vin", .doc = "data_len doubles", .in_type_name = "double", .len_config = "data_len" },
	{ .name = "dyn", .doc = "exists once type_name is set", .out_len = 1, .type_config = "type_name", .len_config = "data_len", .flags = UBX_PORT_DYN },
	{ .name = "pt", .doc = "points", .in_type_name = "struct test_point", .out_type_name = "struct test_point" },
	{ 0 },
};

static int config_int(const ubx_block_t *b, const char *name)
{
	const int *v;

	return ubx_config_get_int(b, name, &v) > 0 ? *v : 0;
}

static int cblock_on_config(ubx_block_t *b, const char *name)
{
	ubx_info(b, "hook on_config %s", name);
	if (strcmp(name, "reject") == 0 && config_int(b, "reject") == 13) {
		ubx_err(b, "reject: 13 is refused");
		return UBX_ECONFIG_VALUE;
	}
	return UBX_OK;
}

static int cblock_init(ubx_block_t *b)
{
	ubx_info(b, "hook init");
	/* 3, 4: an error about a config of the block, and one naming none */
	if (config_int(b, "fail") == 3) {
		ubx_err(b, "config gain: refused (fail = 3)");
		return UBX_ECONFIG_VALUE;
	}
	if (config_int(b, "fail") == 4) {
		ubx_err(b, "config 'nosuch': not a config of this block (fail = 4)");
		return UBX_ECONFIG_VALUE;
	}
	if (config_int(b, "fail") != 1)
		return UBX_OK;
	ubx_err(b, "init asked to fail (fail = %d)", 1);
	ubx_err(b, "a second error, not the cause");
	return UBX_EINVALID_ARG;
}

static int cblock_start(ubx_block_t *b)
{
	ubx_info(b, "hook start");
	return config_int(b, "fail") == 2 ? UBX_EINVALID_ARG : UBX_OK;
}

static void cblock_stop(ubx_block_t *b)
{
	ubx_info(b, "hook stop");
}

static void cblock_cleanup(ubx_block_t *b)
{
	ubx_info(b, "hook cleanup");
}

static void cblock_step(ubx_block_t *b)
{
	const double *gain;
	double in = 0, out;

	ubx_config_get_double(b, "gain", &gain);
	if (ubx_port_read_double(ubx_port_get(b, "in"), &in, 1) <= 0)
		return;
	out = *gain * in;
	ubx_port_write_double(ubx_port_get(b, "out"), &out, 1);
}

/* ---- test/buffer: keeps the last value written; a read takes it once ---- */

struct buffer {
	size_t len;   /* elements held */
	bool fresh;   /* not read yet */
	size_t bytes; /* capacity */
	unsigned char data[];
};

static const ubx_proto_config_t buffer_configs[] = {
	{ .name = "type_name", .doc = "element type", .type_name = "char", .min = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "data_len", .doc = "capacity in elements (default 1)", .type_name = "long", .max = 1 },
	{ 0 },
};

static int buffer_init(ubx_block_t *i)
{
	const char *tname;
	const long *len;
	const ubx_type_t *t;
	struct buffer *buf;
	size_t n;

	ubx_config_get_char(i, "type_name", &tname);
	t = ubx_type_get(i->node, tname);
	if (!t) {
		ubx_err(i, "unknown type %s", tname);
		return UBX_ENOTYPE;
	}
	n = ubx_config_get_long(i, "data_len", &len) > 0 ? (size_t)*len : 1;
	buf = calloc(1, sizeof(*buf) + n * t->size);
	if (!buf)
		return UBX_ENOMEM;
	buf->bytes = n * t->size;
	i->private_data = buf;
	return UBX_OK;
}

static void buffer_cleanup(ubx_block_t *i)
{
	free(i->private_data);
	i->private_data = NULL;
}

static void buffer_write(ubx_block_t *i, const ubx_data_t *d)
{
	struct buffer *buf = i->private_data;
	size_t bytes = d->len * d->type->size;

	if (bytes > buf->bytes)
		bytes = buf->bytes;
	memcpy(buf->data, d->ptr, bytes);
	buf->len = bytes / d->type->size;
	buf->fresh = true;
}

static long buffer_read(ubx_block_t *i, ubx_data_t *d)
{
	struct buffer *buf = i->private_data;
	size_t n = buf->len < d->len ? buf->len : d->len;

	if (!buf->fresh)
		return 0;
	memcpy(d->ptr, buf->data, n * d->type->size);
	buf->fresh = false;
	return (long)n;
}

/* ---- test/checked: every kind of declared constraint (constraint.c) ---- */

static const ubx_proto_config_t checked_configs[] = {
	{ .name = "policy", .doc = "A (default) or B", .type_name = "char", .def = "A", .checks = UBX_CHECKS(UBX_ONE_OF("A", "B")) },
	{ .name = "level",
		.doc = "0 for A, 1..9 for B",
		.type_name = "int",
		.max = 1,
		.def = "0",
		.checks = UBX_CHECKS(UBX_RANGE(0, 0, .when_config = "policy", .when_in = UBX_VALUES("A")), UBX_RANGE(1, 9, .when_config = "policy", .when_in = UBX_VALUES("B"))) },
	{ .name = "ratio",
		.doc = "open bounds",
		.type_name = "double",
		.checks = UBX_CHECKS({ .kind = UBX_CHECK_RANGE, .flags = UBX_CHECK_MIN | UBX_CHECK_MAX | UBX_CHECK_MIN_OPEN | UBX_CHECK_MAX_OPEN, .min = -0.5, .max = 2.5e-7 }) },
	{ .name = "size", .doc = "0 or >= 1e21", .type_name = "double", .max = 1, .checks = UBX_CHECKS({ .kind = UBX_CHECK_RANGE, .flags = UBX_CHECK_MIN | UBX_CHECK_OR_ZERO, .min = 1e21 }) },
	{ .name = "scale", .doc = "not 0", .type_name = "double", .checks = UBX_CHECKS(UBX_NONZERO()) },
	{ .name = "n", .doc = "length of vals", .type_name = "long", .max = 1, .def = "2" },
	{ .name = "vals", .doc = "1 or n, <= hi, unique", .type_name = "double", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("n"), UBX_NOT_ABOVE("hi"), UBX_UNIQUE()) },
	{ .name = "hi", .doc = "as many as vals", .type_name = "double", .checks = UBX_CHECKS(UBX_LEN_LIKE("vals")) },
	{ .name = "triples", .doc = "a multiple of 3", .type_name = "int", .checks = UBX_CHECKS(UBX_LEN_MULTIPLE_OF(3)) },
	{ .name = "pts", .doc = "x >= 0, x <= y", .type_name = "struct test_point", .checks = UBX_CHECKS(UBX_AT_LEAST(0, .field = "x"), UBX_NOT_ABOVE("y", .field = "x"), { .kind = UBX_CHECK_ONE_OF, .field = "tag", .values = UBX_VALUES("a", "b") }) },
	{ 0 },
};

static const ubx_proto_t test_protos[] = {
	{ .name = "test/cblock", .doc = "out = gain * in; every hook logs", .license = "MIT", .kind = UBX_BLOCK_CBLOCK, .ports = cblock_ports, .configs = cblock_configs, .on_config = cblock_on_config, .init = cblock_init, .start = cblock_start, .stop = cblock_stop, .cleanup = cblock_cleanup, .step = cblock_step },
	{ .name = "test/buffer", .doc = "holds the last write; a read takes it once", .license = "MIT", .kind = UBX_BLOCK_IBLOCK, .configs = buffer_configs, .init = buffer_init, .cleanup = buffer_cleanup, .read = buffer_read, .write = buffer_write },
	{ .name = "test/checked", .doc = "declared constraints", .kind = UBX_BLOCK_CBLOCK, .configs = checked_configs },
	{ .name = "test/trigger", .doc = "attributes only; escapes: \"q\" \\ \t\n\x01 é", .kind = UBX_BLOCK_CBLOCK, .attrs = UBX_BLOCK_ATTR_TRIGGER | UBX_BLOCK_ATTR_ACTIVE },
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	size_t i;
	int ret = ubx_types_register(nd, test_types, UBX_ARRAY_LEN(test_types));

	for (i = 0; !ret && i < UBX_ARRAY_LEN(test_protos); i++)
		ret = ubx_proto_register(nd, &test_protos[i]);
	return ret;
}
