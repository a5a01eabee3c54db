/* proto.c: the block prototype registry, with the checks that make a
 * prototype's declarative dynamics well-formed before any block exists. */
#include <string.h>

#include "internal.h"

static const ubx_proto_config_t *proto_config(const ubx_proto_t *p, const char *name)
{
	const ubx_proto_config_t *c;

	for (c = p->configs; c && c->name; c++)
		if (strcmp(c->name, name) == 0)
			return c;
	return NULL;
}

/* A config another one depends on must be plain (neither typed by another
 * config nor repeated) and of the kind the dependency reads: char for a
 * type_config, an integer type for len_config and count_config. */
static int proto_check_ref(ubx_node_t *nd, const ubx_proto_t *p, const char *what, const char *role,
	const char *ref)
{
	const ubx_proto_config_t *c;
	bool want_char = strcmp(role, "type_config") == 0;

	if (!ref)
		return UBX_OK;
	c = proto_config(p, ref);
	if (!c)
		return ubx__fail(nd, p->name, UBX_ENOCONFIG, "%s: %s '%s' is not a config of the block", what,
			role, ref);
	if (c->type_config || c->count_config || !c->type_name)
		return ubx__fail(nd, p->name, UBX_EINVALID_ARG,
			"%s: %s '%s' must be a plain config (no type_config/count_config)", what, role, ref);
	if (want_char ? strcmp(c->type_name, "char") != 0 : !ubx__is_int_type_name(c->type_name))
		return ubx__fail(nd, p->name, UBX_EINVALID_TYPE, "%s: %s '%s' has type '%s', expected %s", what,
			role, ref, c->type_name, want_char ? "char" : "an integer type");
	return UBX_OK;
}

bool ubx__proto_port_is_in(const ubx_proto_port_t *pp)
{
	return pp->in_type_name || (pp->type_config && pp->in_len > 0);
}

bool ubx__proto_port_is_out(const ubx_proto_port_t *pp)
{
	return pp->out_type_name || (pp->type_config && pp->out_len > 0);
}

static int proto_check_ports(ubx_node_t *nd, const ubx_proto_t *p)
{
	const ubx_proto_port_t *pp, *q;
	int ret;

	for (pp = p->ports; pp && pp->name; pp++) {
		bool in = ubx__proto_port_is_in(pp);
		bool out = ubx__proto_port_is_out(pp);

		if (!*pp->name)
			return ubx__fail(nd, p->name, UBX_EINVALID_ARG, "a port has an empty name");
		if (!in && !out)
			return ubx__fail(nd, p->name, UBX_EPORT_DIR,
				"port '%s': neither input nor output (give a type name, or a length with type_config)",
				pp->name);
		if ((pp->flags & UBX_PORT_DYN) && !pp->type_config && !pp->len_config)
			return ubx__fail(nd, p->name, UBX_EINVALID_ARG,
				"port '%s': UBX_PORT_DYN needs a type_config or len_config", pp->name);
		for (q = p->ports; q != pp; q++)
			if (strcmp(q->name, pp->name) == 0)
				return ubx__fail(nd, p->name, UBX_EEXIST, "port '%s' is declared twice", pp->name);
		ret = proto_check_ref(nd, p, pp->name, "type_config", pp->type_config);
		if (!ret)
			ret = proto_check_ref(nd, p, pp->name, "len_config", pp->len_config);
		if (ret)
			return ret;
	}
	return UBX_OK;
}

static int proto_check_configs(ubx_node_t *nd, const ubx_proto_t *p)
{
	const ubx_proto_config_t *c, *q;
	int ret;

	for (c = p->configs; c && c->name; c++) {
		if (!*c->name)
			return ubx__fail(nd, p->name, UBX_EINVALID_ARG, "a config has an empty name");
		if (!c->type_name && !c->type_config)
			return ubx__fail(nd, p->name, UBX_EINVALID_ARG, "config '%s': no type_name nor type_config",
				c->name);
		if (c->max != 0 && c->min > c->max && !c->len_config)
			return ubx__fail(nd, p->name, UBX_EINVALID_ARG, "config '%s': min %u above max %u", c->name,
				c->min, c->max);
		for (q = p->configs; q != c; q++)
			if (strcmp(q->name, c->name) == 0)
				return ubx__fail(nd, p->name, UBX_EEXIST, "config '%s' is declared twice", c->name);
		ret = proto_check_ref(nd, p, c->name, "type_config", c->type_config);
		if (!ret)
			ret = proto_check_ref(nd, p, c->name, "len_config", c->len_config);
		if (!ret)
			ret = proto_check_ref(nd, p, c->name, "count_config", c->count_config);
		if (ret)
			return ret;
	}
	return UBX_OK;
}

/* UBX_EINVALID_ARG/UBX_EPORT_DIR/UBX_ENOCONFIG/UBX_EINVALID_TYPE (a
 * malformed prototype, detail in ubx_node_last_error), UBX_EEXIST,
 * UBX_ENOMEM; nothing registered then. Port and config types are resolved
 * when a block is created, so modules need not be loaded in type order. */
int ubx_proto_register(ubx_node_t *nd, const ubx_proto_t *proto)
{
	int ret;

	if (!nd || !proto || !proto->name || !*proto->name)
		return ubx__fail(nd, NULL, UBX_EINVALID_ARG, "a block prototype needs a name");
	if (proto->kind != UBX_BLOCK_CBLOCK && proto->kind != UBX_BLOCK_IBLOCK)
		return ubx__fail(nd, proto->name, UBX_EINVALID_ARG, "kind must be UBX_BLOCK_CBLOCK or UBX_BLOCK_IBLOCK");
	if (ubx_proto_get(nd, proto->name))
		return ubx__fail(nd, proto->name, UBX_EEXIST, "block type is already registered (by module '%s')",
			ubx_proto_module(nd, ubx_proto_get(nd, proto->name)));
	ret = proto_check_configs(nd, proto);
	if (!ret)
		ret = proto_check_ports(nd, proto);
	if (!ret)
		ret = ubx__proto_check_constraints(nd, proto);
	if (ret)
		return ret;
	return ubx__reg_add(nd, &nd->protos, &nd->num_protos, &nd->proto_index, proto, proto->name);
}

/* NULL when unknown. */
const ubx_proto_t *ubx_proto_get(const ubx_node_t *nd, const char *type_name)
{
	return ubx__name_index_get(&nd->proto_index, type_name);
}

size_t ubx_num_protos(const ubx_node_t *nd)
{
	return nd->num_protos;
}

/* NULL when i is out of range. */
const ubx_proto_t *ubx_proto_at(const ubx_node_t *nd, size_t i)
{
	return i < nd->num_protos ? nd->protos[i].item : NULL;
}

const char *ubx_proto_module(const ubx_node_t *nd, const ubx_proto_t *proto)
{
	return ubx__reg_module(nd->protos, nd->num_protos, proto);
}
