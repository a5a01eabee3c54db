/* iconst.c: ubx/iconst, an iblock whose every read returns a constant value of any registered type. */
#include <stdlib.h>
#include <string.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"

/* A private copy of the value: reads may come while the block is inactive
 * and the config changed, so they never touch the config's storage. */
struct iconst_info {
	const ubx_type_t *type;
	size_t len;
	unsigned char value[]; /* len * type->size bytes */
};

static const ubx_proto_config_t iconst_configs[] = {
	{ .name = "type_name", .doc = "name of the registered type of value", .type_name = "char", .min = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "data_len", .doc = "array length of value (default 1)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1" },
	{ .name = "value", .doc = "the constant (data_len elements of type_name)", .min = 1, .attrs = UBX_CONFIG_CONST, .type_config = "type_name", .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_OF("data_len")) },
	{ 0 },
};

/* Copies value (exactly data_len elements) into the block. Fails with
 * UBX_ECONFIG_LEN (logged), UBX_ENOMEM or the error of the config accessors. */
static int iconst_init(ubx_block_t *b)
{
	const ubx_config_t *c = ubx_config_get(b, "value");
	struct iconst_info *inf;
	size_t len;
	int ret = blkcfg_count(b, "data_len", 1, &len);

	if (ret)
		return ret;
	if (!c) {
		ubx_err(b, "config value: missing (is type_name set?)");
		return UBX_ENOCONFIG;
	}
	if (c->value.len != len) {
		ubx_err(b, "config value: %zu elements, expected data_len (%zu)", c->value.len, len);
		return UBX_ECONFIG_LEN;
	}
	inf = malloc(sizeof(*inf) + len * c->type->size);
	if (!inf)
		return UBX_ENOMEM;
	inf->type = c->type;
	inf->len = len;
	memcpy(inf->value, c->value.ptr, len * c->type->size);
	b->private_data = inf;
	return UBX_OK;
}

/* Fills at most d->len elements; UBX_EINVALID_TYPE for a reader of another type. */
static long iconst_read(ubx_block_t *i, ubx_data_t *d)
{
	const struct iconst_info *inf = i->private_data;
	size_t n;

	if (!inf)
		return 0;
	if (d->type != inf->type)
		return UBX_EINVALID_TYPE;
	n = d->len < inf->len ? d->len : inf->len;
	memcpy(d->ptr, inf->value, n * inf->type->size);
	return (long)n;
}

static const ubx_proto_t iconst_proto = {
	.name = "ubx/iconst",
	.doc = "every read returns the constant `value` (type_name x data_len)",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_IBLOCK,
	.configs = iconst_configs,
	.init = iconst_init,
	.cleanup = blkcfg_free_private,
	.read = iconst_read,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &iconst_proto);
}
