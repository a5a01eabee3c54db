/* config.c: block configs: typed values with min/max length bounds, const
 * while active, and the on_config hook run after a set in preinit. */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* Like ports, a prototype config (pc) borrows the prototype's doc, and its
 * name unless it is one NAME<i> of a count_config. */
static bool config_owns_name(const struct ubx_config_impl *ci)
{
	return !ci->proto || ci->proto->count_config;
}

static void config_free(struct ubx_config_impl *ci)
{
	if (config_owns_name(ci))
		free(ci->pub.name);
	if (!ci->proto)
		free(ci->pub.doc);
	free(ci);
}

struct ubx_config_impl *ubx__config_attach(ubx_block_t *b, const char *name, const char *doc,
	const ubx_proto_config_t *pc)
{
	struct ubx_config_impl *ci = calloc(1, sizeof(*ci));
	ubx_config_t *c = ci ? &ci->pub : NULL;

	if (!ci)
		return NULL;
	c->block = b;
	ci->proto = pc;
	c->name = config_owns_name(ci) ? strdup(name) : (char *)pc->name;
	c->doc = pc ? (char *)(pc->doc ? pc->doc : "") : strdup(doc ? doc : "");
	if (!c->name || !c->doc || ubx__array_push(&b->configs, &b->num_configs, sizeof(c), &c)) {
		config_free(ci);
		return NULL;
	}
	return ci;
}

void ubx__config_clear(ubx_config_t *c)
{
	free(c->value.ptr);
	c->value.ptr = NULL;
	c->value.len = 0;
}

void ubx__config_detach(ubx_block_t *b, size_t i)
{
	ubx_config_t *c = b->configs[i];

	ubx__array_remove(&b->configs, &b->num_configs, sizeof(c), i);
	ubx__config_clear(c);
	config_free((struct ubx_config_impl *)c);
}

/* NULL when b has no such config. */
ubx_config_t *ubx_config_get(const ubx_block_t *b, const char *name)
{
	size_t i;

	for (i = 0; b && name && i < b->num_configs; i++)
		if (strcmp(b->configs[i]->name, name) == 0)
			return b->configs[i];
	return NULL;
}

int ubx__config_check_len(const ubx_config_t *c, size_t len)
{
	if (len >= c->min && (c->max == 0 || len <= c->max))
		return UBX_OK;
	if (c->max == 0)
		ubx__fail(c->block->node, c->block->name, UBX_ECONFIG_LEN, "config '%s': %zu elements, expected at least %u",
			c->name, len, c->min);
	else
		ubx__fail(c->block->node, c->block->name, UBX_ECONFIG_LEN, "config '%s': %zu elements, expected %u..%u",
			c->name, len, c->min, c->max);
	return ubx__fail_about(c->block->node, c->name, UBX_ECONFIG_LEN);
}

/* A copy of len elements with one zero byte after them, so that a char
 * config is always a C string. NULL on ENOMEM or size overflow. */
static void *config_copy_value(const ubx_config_t *c, const void *data, size_t len)
{
	size_t bytes;
	unsigned char *v;

	if (len > (SIZE_MAX - 1) / c->type->size)
		return NULL;
	bytes = len * c->type->size;
	v = malloc(bytes + 1);
	if (!v)
		return NULL;
	if (bytes)
		memcpy(v, data, bytes);
	v[bytes] = '\0';
	return v;
}

/* The `loglevel` config, when a block has one, is the block's log level. */
static void config_apply_loglevel(ubx_block_t *b, const ubx_config_t *c)
{
	long long level;

	if (strcmp(c->name, "loglevel") == 0 && c->value.len > 0 &&
		ubx__int_value(c->type, c->value.ptr, &level) == 0 && level >= 0 && level <= INT_MAX)
		b->loglevel = (int)level;
}

/* Swaps in a new value and, in preinit, re-shapes the block and runs
 * on_config; any failure there restores the previous value and shape. */
static int config_replace(ubx_block_t *b, ubx_config_t *c, void *value, size_t len)
{
	ubx_data_t old = c->value;
	bool shapes = b->state == UBX_STATE_PREINIT && ubx__config_shapes(b, c->name);
	int ret = UBX_OK;

	c->value.ptr = value;
	c->value.len = len;
	if (shapes)
		ret = ubx__block_shape(b);
	if (!ret && b->state == UBX_STATE_PREINIT && b->proto->on_config) {
		ubx__hook_begin(b);
		ret = b->proto->on_config(b, c->name);
		ubx__hook_end(b);
		if (ret)
			ret = ubx__fail(b->node, b->name, ret < 0 ? ret : UBX_ECONFIG_VALUE,
				"config '%s': refused by the block: %s", c->name,
				b->node->hook_msg[0] ? b->node->hook_msg : ubx_strerror(ret));
	}
	if (ret) {
		c->value = old;
		free(value);
		if (shapes)
			ubx__block_shape(b);
		return ret;
	}
	free(old.ptr);
	return UBX_OK;
}

/* Failures (the config unchanged): UBX_ENOCONFIG, UBX_ECONFIG_CONST (const
 * and active), UBX_ECONFIG_LEN (len outside min..max), UBX_EINVALID_STATE
 * (a config that shapes ports or configs, set after preinit), the errors of
 * the dynamics it drives (UBX_ENOTYPE, UBX_ECONFIG_VALUE, UBX_EBUSY), the
 * on_config hook's error, UBX_ENOMEM. Outside preinit a value of unchanged
 * length is copied in place, so pointers blocks took stay valid. */
int ubx_config_set(ubx_block_t *b, const char *name, const void *data, size_t len)
{
	ubx_config_t *c;
	void *value;

	if (!b || !name || (len > 0 && !data))
		return UBX_EINVALID_ARG;
	c = ubx_config_get(b, name);
	if (!c)
		return ubx__fail(b->node, b->name, UBX_ENOCONFIG, "no config '%s' (block type %s)", name,
			b->proto->name);
	if ((c->attrs & UBX_CONFIG_CONST) && b->state == UBX_STATE_ACTIVE)
		return ubx__fail(b->node, b->name, UBX_ECONFIG_CONST, "config '%s' is const: stop the block first", name);
	if (ubx__config_check_len(c, len))
		return UBX_ECONFIG_LEN;
	if (b->state != UBX_STATE_PREINIT && ubx__config_shapes(b, name))
		return ubx__fail(b->node, b->name, UBX_EINVALID_STATE,
			"config '%s' shapes ports or configs: set it before init", name);
	if (b->state != UBX_STATE_PREINIT && len == c->value.len && len > 0) {
		memcpy(c->value.ptr, data, len * c->type->size);
	} else {
		int ret;

		value = len ? config_copy_value(c, data, len) : NULL; /* len 0: unset */
		if (len && !value)
			return ubx__fail(b->node, b->name, UBX_ENOMEM, "config '%s': out of memory", name);
		ret = config_replace(b, c, value, len);
		if (ret)
			return ret;
	}
	config_apply_loglevel(b, c);
	return UBX_OK;
}

/* UBX_ENOCONFIG, UBX_EINVALID_TYPE (type_name given and different). */
long ubx_config_data(const ubx_block_t *b, const char *name, const char *type_name, const void **ptr)
{
	const ubx_config_t *c = ubx_config_get(b, name);

	if (!c)
		return UBX_ENOCONFIG;
	if (type_name && strcmp(type_name, c->type->name) != 0)
		return UBX_EINVALID_TYPE;
	if (ptr)
		*ptr = c->value.ptr;
	return (long)c->value.len;
}

/* UBX_EEXIST, UBX_ENOTYPE, UBX_EINVALID_STATE (active), UBX_ENOMEM; the
 * block is unchanged then. */
int ubx_config_add(ubx_block_t *b, const char *name, const char *doc, const char *type_name,
	uint32_t min, uint32_t max, uint32_t attrs)
{
	const ubx_type_t *type;
	struct ubx_config_impl *ci;

	if (!b || !name || !*name || !type_name || (max != 0 && min > max))
		return UBX_EINVALID_ARG;
	if (b->state == UBX_STATE_ACTIVE)
		return ubx__fail(b->node, b->name, UBX_EINVALID_STATE, "config '%s': cannot add while active", name);
	if (ubx_config_get(b, name))
		return ubx__fail(b->node, b->name, UBX_EEXIST, "config '%s' exists already", name);
	type = ubx_type_get(b->node, type_name);
	if (!type)
		return ubx__fail(b->node, b->name, UBX_ENOTYPE, "config '%s': unknown type '%s'", name, type_name);
	ci = ubx__config_attach(b, name, doc, NULL);
	if (!ci)
		return UBX_ENOMEM;
	ci->pub.type = type;
	ci->pub.min = min;
	ci->pub.max = max;
	ci->pub.attrs = attrs;
	ci->pub.dynamic = 1;
	return UBX_OK;
}

/* Only configs the block added itself. UBX_ENOCONFIG, UBX_EINVALID_ARG (a
 * prototype config), UBX_EINVALID_STATE (active). */
int ubx_config_rm(ubx_block_t *b, const char *name)
{
	size_t i;

	if (!b || !name)
		return UBX_EINVALID_ARG;
	for (i = 0; i < b->num_configs; i++) {
		if (strcmp(b->configs[i]->name, name) != 0)
			continue;
		if (!b->configs[i]->dynamic)
			return ubx__fail(b->node, b->name, UBX_EINVALID_ARG,
				"config '%s' comes from the prototype and cannot be removed", name);
		if (b->state == UBX_STATE_ACTIVE)
			return ubx__fail(b->node, b->name, UBX_EINVALID_STATE, "config '%s': cannot remove while active",
				name);
		ubx__config_detach(b, i);
		return UBX_OK;
	}
	return ubx__fail(b->node, b->name, UBX_ENOCONFIG, "no config '%s'", name);
}
