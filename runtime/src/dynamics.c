/* dynamics.c: a block's shape (its prototype-derived ports and configs)
 * as the declarative dynamics type_config, len_config and count_config make
 * it from the current config values. Block creation and every config set in
 * preinit go through ubx__block_shape, so there is one place for it. */
#include <stdio.h>
#include <string.h>

#include "internal.h"

/* count_config bound: a typo like 1e9 chains is an error, not an allocation. */
#define UBX_COUNT_MAX 4096

/* What a prototype config or port should currently be. */
struct config_want {
	size_t count; /* instances; 0: it does not exist */
	const ubx_type_t *type;
	uint32_t max;
};

struct port_want {
	bool exists;
	const ubx_type_t *in_type, *out_type;
	size_t in_len, out_len;
};

/* The type named by config ref; *type NULL when unset or empty.
 * UBX_ENOTYPE when it names no registered type. */
static int dep_type(const ubx_block_t *b, const char *owner, const char *ref, const ubx_type_t **type)
{
	const ubx_config_t *c = ubx_config_get(b, ref);
	size_t n;

	*type = NULL;
	if (!c || c->value.len == 0)
		return UBX_OK;
	n = strnlen(c->value.ptr, c->value.len);
	if (n == 0)
		return UBX_OK;
	*type = ubx__type_get_n(b->node, c->value.ptr, n);
	if (!*type)
		return ubx__fail(b->node, b->name, UBX_ENOTYPE, "%s: %s names unknown type '%.*s'", owner, ref,
			(int)n, (const char *)c->value.ptr);
	return UBX_OK;
}

/* The integer value of config ref, *set false when unset: the `what`
 * ("length", "number") of owner. It must lie in lo..hi, else
 * UBX_ECONFIG_VALUE, naming ref, its value and what it gives (a range
 * whose top is the type's limit reads "lo or more"). */
static int dep_int(const ubx_block_t *b, const char *owner, const char *what, const char *ref, long long lo,
	long long hi, long long *v, bool *set)
{
	const ubx_config_t *c = ubx_config_get(b, ref);
	int ret;

	*set = false;
	if (!c || c->value.len == 0)
		return UBX_OK;
	ret = ubx__int_value(c->type, c->value.ptr, v);
	if (ret)
		return ubx__fail(b->node, b->name, UBX_ECONFIG_VALUE, "config '%s': not an integer (the %s of '%s')",
			ref, what, owner);
	if (*v < lo || *v > hi) {
		if (hi >= (long long)UINT32_MAX)
			return ubx__fail(b->node, b->name, UBX_ECONFIG_VALUE,
				"config '%s': %lld is not a valid %s of '%s' (%lld or more)", ref, *v, what,
				owner, lo);
		return ubx__fail(b->node, b->name, UBX_ECONFIG_VALUE,
			"config '%s': %lld is not a valid %s of '%s' (%lld..%lld)", ref, *v, what, owner, lo,
			hi);
	}
	*set = true;
	return UBX_OK;
}

static int config_want(const ubx_block_t *b, const ubx_proto_config_t *pc, struct config_want *w)
{
	long long v;
	bool set;
	int ret;

	w->count = 1;
	w->max = pc->max;
	if (pc->count_config) {
		ret = dep_int(b, pc->name, "number", pc->count_config, 0, UBX_COUNT_MAX, &v, &set);
		if (ret)
			return ret;
		if (set)
			w->count = (size_t)v;
	}
	if (pc->len_config) {
		ret = dep_int(b, pc->name, "length", pc->len_config, 1, UINT32_MAX, &v, &set);
		if (ret)
			return ret;
		if (set)
			w->max = (uint32_t)v;
	}
	if (pc->type_config) {
		ret = dep_type(b, pc->name, pc->type_config, &w->type);
		if (ret)
			return ret;
		if (!w->type)
			w->count = 0;
		return UBX_OK;
	}
	w->type = ubx_type_get(b->node, pc->type_name);
	if (!w->type)
		return ubx__fail(b->node, b->name, UBX_ENOTYPE, "config '%s': unknown type '%s' (module not loaded?)",
			pc->name, pc->type_name);
	return UBX_OK;
}

/* A declared length of 0 means 1, the scalar. */
static size_t port_default_len(size_t len)
{
	return len ? len : 1;
}

/* One direction of a port: the type_config's type when set, else the
 * declared type. *exists becomes false when a type is needed and none is
 * known yet (no default). */
static int port_dir_type(const ubx_block_t *b, const ubx_proto_port_t *pp, const char *type_name,
	const ubx_type_t *configured, const ubx_type_t **type, bool *exists)
{
	*type = configured;
	if (*type)
		return UBX_OK;
	if (!type_name) {
		*exists = false;
		return UBX_OK;
	}
	*type = ubx_type_get(b->node, type_name);
	if (!*type)
		return ubx__fail(b->node, b->name, UBX_ENOTYPE, "port '%s': unknown type '%s' (module not loaded?)",
			pp->name, type_name);
	return UBX_OK;
}

static int port_want(const ubx_block_t *b, const ubx_proto_port_t *pp, struct port_want *w)
{
	const ubx_type_t *configured = NULL;
	long long len = 0;
	bool len_set = false;
	int ret;

	memset(w, 0, sizeof(*w));
	if (pp->type_config && (ret = dep_type(b, pp->name, pp->type_config, &configured)))
		return ret;
	if (pp->len_config && (ret = dep_int(b, pp->name, "length", pp->len_config, 1, SIZE_MAX / 2, &len, &len_set)))
		return ret;
	w->exists = !(pp->flags & UBX_PORT_DYN) || (pp->type_config ? configured != NULL : len_set);
	if (ubx__proto_port_is_in(pp)) {
		if ((ret = port_dir_type(b, pp, pp->in_type_name, configured, &w->in_type, &w->exists)))
			return ret;
		w->in_len = len_set ? (size_t)len : port_default_len(pp->in_len);
	}
	if (ubx__proto_port_is_out(pp)) {
		if ((ret = port_dir_type(b, pp, pp->out_type_name, configured, &w->out_type, &w->exists)))
			return ret;
		w->out_len = len_set ? (size_t)len : port_default_len(pp->out_len);
	}
	return UBX_OK;
}

static bool port_matches(const ubx_port_t *p, const struct port_want *w)
{
	return w->exists && p->in_type == w->in_type && p->out_type == w->out_type &&
		p->in_len == (w->in_type ? w->in_len : 0) && p->out_len == (w->out_type ? w->out_len : 0);
}

static void port_set(ubx_port_t *p, const struct port_want *w)
{
	p->in_type = w->in_type;
	p->in_len = w->in_type ? w->in_len : 0;
	p->out_type = w->out_type;
	p->out_len = w->out_type ? w->out_len : 0;
}

static struct ubx_config_impl *config_instance(const ubx_block_t *b, const ubx_proto_config_t *pc, size_t idx)
{
	size_t i;

	for (i = 0; i < b->num_configs; i++) {
		struct ubx_config_impl *ci = (struct ubx_config_impl *)b->configs[i];

		if (ci->proto == pc && ci->count_index == idx)
			return ci;
	}
	return NULL;
}

static struct ubx_port_impl *port_instance(const ubx_block_t *b, const ubx_proto_port_t *pp)
{
	size_t i;

	for (i = 0; i < b->num_ports; i++) {
		struct ubx_port_impl *pi = (struct ubx_port_impl *)b->ports[i];

		if (pi->proto == pp)
			return pi;
	}
	return NULL;
}

/* Every want can be computed, and no connected port would change. */
static int shape_check(const ubx_block_t *b)
{
	const ubx_proto_config_t *pc;
	const ubx_proto_port_t *pp;
	struct config_want cw;
	struct port_want pw;
	int ret;

	for (pc = b->proto->configs; pc && pc->name; pc++)
		if ((ret = config_want(b, pc, &cw)))
			return ret;
	for (pp = b->proto->ports; pp && pp->name; pp++) {
		struct ubx_port_impl *pi;

		if ((ret = port_want(b, pp, &pw)))
			return ret;
		pi = port_instance(b, pp);
		if (pi && ubx__port_connected(&pi->pub) && !port_matches(&pi->pub, &pw))
			return ubx__fail(b->node, b->name, UBX_EBUSY,
				"port '%s' is connected and would change: configure before connecting", pp->name);
	}
	return UBX_OK;
}

static int shape_configs(ubx_block_t *b)
{
	const ubx_proto_config_t *pc;
	struct config_want w;
	size_t i = b->num_configs, idx;

	while (i-- > 0) {
		struct ubx_config_impl *ci = (struct ubx_config_impl *)b->configs[i];

		if (!ci->proto)
			continue;
		config_want(b, ci->proto, &w);
		if (ci->count_index >= w.count) {
			ubx__config_detach(b, i);
			continue;
		}
		if (ci->pub.type != w.type) {
			ubx__config_clear(&ci->pub); /* the old bytes mean nothing in the new type */
			ci->pub.type = w.type;
		}
		ci->pub.max = w.max;
	}
	for (pc = b->proto->configs; pc && pc->name; pc++) {
		config_want(b, pc, &w);
		for (idx = 0; idx < w.count; idx++) {
			char name[128];
			struct ubx_config_impl *ci;

			if (config_instance(b, pc, idx))
				continue;
			if (pc->count_config) /* else the name is pc's own, borrowed */
				snprintf(name, sizeof(name), "%s%zu", pc->name, idx);
			ci = ubx__config_attach(b, pc->count_config ? name : pc->name, pc->doc, pc);
			if (!ci)
				return UBX_ENOMEM;
			ci->proto = pc;
			ci->count_index = idx;
			ci->pub.type = w.type;
			ci->pub.min = pc->min;
			ci->pub.max = w.max;
			ci->pub.attrs = pc->attrs;
		}
	}
	return UBX_OK;
}

static int shape_ports(ubx_block_t *b)
{
	const ubx_proto_port_t *pp;
	struct port_want w;
	size_t i = b->num_ports;

	while (i-- > 0) {
		struct ubx_port_impl *pi = (struct ubx_port_impl *)b->ports[i];

		if (!pi->proto)
			continue;
		port_want(b, pi->proto, &w);
		if (!w.exists)
			ubx__port_detach(b, i);
		else
			port_set(&pi->pub, &w);
	}
	for (pp = b->proto->ports; pp && pp->name; pp++) {
		struct ubx_port_impl *pi;

		port_want(b, pp, &w);
		if (!w.exists || port_instance(b, pp))
			continue;
		pi = ubx__port_attach(b, pp->name, pp->doc, pp);
		if (!pi)
			return UBX_ENOMEM;
		pi->proto = pp;
		port_set(&pi->pub, &w);
	}
	return UBX_OK;
}

int ubx__block_shape(ubx_block_t *b)
{
	int ret = shape_check(b);

	if (!ret)
		ret = shape_configs(b);
	if (!ret)
		ret = shape_ports(b);
	return ret;
}

bool ubx__config_shapes(const ubx_block_t *b, const char *name)
{
	const ubx_proto_config_t *pc;
	const ubx_proto_port_t *pp;

	for (pc = b->proto->configs; pc && pc->name; pc++)
		if ((pc->type_config && strcmp(pc->type_config, name) == 0) ||
			(pc->len_config && strcmp(pc->len_config, name) == 0) ||
			(pc->count_config && strcmp(pc->count_config, name) == 0))
			return true;
	for (pp = b->proto->ports; pp && pp->name; pp++)
		if ((pp->type_config && strcmp(pp->type_config, name) == 0) ||
			(pp->len_config && strcmp(pp->len_config, name) == 0))
			return true;
	return false;
}
