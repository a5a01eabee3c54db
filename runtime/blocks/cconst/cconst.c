/* cconst.c: ubx/cconst, a cblock that writes a constant value of any registered type each step. */
#include <stdlib.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"

/* Resolved in init/start so that step only writes. */
struct cconst_info {
	ubx_port_t *out;
	const void *value; /* the config's own storage: `value` is const while active */
	size_t len;
};

static const ubx_proto_config_t cconst_configs[] = {
	{ .name = "type_name", .doc = "name of the registered type of value and out", .type_name = "char", .min = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "data_len", .doc = "array length of value and out (default 1)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1" },
	{ .name = "value", .doc = "the constant (data_len elements of type_name)", .min = 1, .attrs = UBX_CONFIG_CONST, .type_config = "type_name", .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_OF("data_len")) },
	{ 0 },
};

static const ubx_proto_port_t cconst_ports[] = {
	{ .name = "out", .doc = "the value, written every step", .out_len = 1, .type_config = "type_name", .len_config = "data_len", .flags = UBX_PORT_DYN },
	{ 0 },
};

/* Checks that value holds exactly data_len elements. Fails with
 * UBX_ECONFIG_LEN (logged) or the error of the config accessors. */
static int cconst_init(ubx_block_t *b)
{
	struct cconst_info *inf;
	const void *ptr;
	size_t len;
	long n;
	int ret = blkcfg_count(b, "data_len", 1, &len);

	if (ret)
		return ret;
	n = ubx_config_data(b, "value", NULL, &ptr);
	if (n < 0) {
		ubx_err(b, "config value: %s (is type_name set?)", ubx_strerror((int)n));
		return (int)n;
	}
	if ((size_t)n != len) {
		ubx_err(b, "config value: %ld elements, expected data_len (%zu)", n, len);
		return UBX_ECONFIG_LEN;
	}
	inf = calloc(1, sizeof(*inf));
	if (!inf)
		return UBX_ENOMEM;
	inf->len = len;
	b->private_data = inf;
	return UBX_OK;
}

/* Takes the port and the value's storage; the value cannot change until stop. */
static int cconst_start(ubx_block_t *b)
{
	struct cconst_info *inf = b->private_data;
	long n = ubx_config_data(b, "value", NULL, &inf->value);

	inf->out = ubx_port_get(b, "out");
	if (n < 0 || (size_t)n != inf->len || !inf->out) {
		ubx_err(b, "start: value or port out changed since init");
		return UBX_EINVALID_STATE;
	}
	return UBX_OK;
}

/* Step path: one port write. */
static void cconst_step(ubx_block_t *b)
{
	struct cconst_info *inf = b->private_data;

	ubx_port_write(inf->out, inf->value, inf->len);
}

static const ubx_proto_t cconst_proto = {
	.name = "ubx/cconst",
	.doc = "writes the constant `value` (type_name x data_len) to port out on every step",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = cconst_ports,
	.configs = cconst_configs,
	.init = cconst_init,
	.start = cconst_start,
	.step = cconst_step,
	.cleanup = blkcfg_free_private,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &cconst_proto);
}
