/* catalog.c: the block catalog of a node's loaded modules as JSON, the
 * format docs/catalog.md defines (the editor and -validate read it). It is
 * written exactly as JavaScript's JSON.stringify(catalog, null, 2) plus a
 * final newline, so that tools in either language reproduce it byte for
 * byte. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#define JSON_MAX_DEPTH 16

/* A growing string with a JSON writer's nesting state. `failed` is sticky:
 * after an allocation failure everything else is a no-op. */
struct json {
	char *buf;
	size_t len, cap;
	bool failed;
	int depth;
	size_t items[JSON_MAX_DEPTH]; /* members written at each level */
	bool after_key;
};

static void json_raw(struct json *j, const char *s, size_t n)
{
	if (j->failed)
		return;
	if (j->len + n + 1 > j->cap) {
		size_t cap = j->cap ? j->cap : 4096;
		char *grown;

		while (j->len + n + 1 > cap)
			cap *= 2;
		grown = realloc(j->buf, cap);
		if (!grown) {
			j->failed = true;
			return;
		}
		j->buf = grown;
		j->cap = cap;
	}
	memcpy(j->buf + j->len, s, n);
	j->len += n;
	j->buf[j->len] = '\0';
}

static void json_cstr(struct json *j, const char *s)
{
	json_raw(j, s, strlen(s));
}

/* A value's position: after a key it follows "key": directly; in an array
 * it goes on a new line, indented, after a comma from its predecessor. */
static void json_item(struct json *j)
{
	int i;

	if (j->after_key) {
		j->after_key = false;
		return;
	}
	if (j->depth == 0)
		return;
	if (j->items[j->depth]++ > 0)
		json_raw(j, ",", 1);
	json_raw(j, "\n", 1);
	for (i = 0; i < j->depth; i++)
		json_raw(j, "  ", 2);
}

/* Escapes as JSON.stringify does: quote, backslash, the short escapes and
 * \u00XX for other control characters; everything else passes through. */
static void json_string_body(struct json *j, const char *s)
{
	json_raw(j, "\"", 1);
	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;
		char esc[8];

		switch (c) {
		case '"':
			json_raw(j, "\\\"", 2);
			break;
		case '\\':
			json_raw(j, "\\\\", 2);
			break;
		case '\b':
			json_raw(j, "\\b", 2);
			break;
		case '\f':
			json_raw(j, "\\f", 2);
			break;
		case '\n':
			json_raw(j, "\\n", 2);
			break;
		case '\r':
			json_raw(j, "\\r", 2);
			break;
		case '\t':
			json_raw(j, "\\t", 2);
			break;
		default:
			if (c < 0x20) {
				snprintf(esc, sizeof(esc), "\\u%04x", c);
				json_cstr(j, esc);
			} else {
				json_raw(j, s, 1);
			}
		}
	}
	json_raw(j, "\"", 1);
}

static void json_key(struct json *j, const char *key)
{
	json_item(j);
	json_string_body(j, key);
	json_raw(j, ": ", 2);
	j->after_key = true;
}

static void json_open(struct json *j, const char *bracket)
{
	json_item(j);
	json_cstr(j, bracket);
	if (j->depth + 1 >= JSON_MAX_DEPTH) {
		j->failed = true;
		return;
	}
	j->items[++j->depth] = 0;
}

static void json_close(struct json *j, const char *bracket)
{
	int i;

	if (j->items[j->depth--] > 0) {
		json_raw(j, "\n", 1);
		for (i = 0; i < j->depth; i++)
			json_raw(j, "  ", 2);
	}
	json_cstr(j, bracket);
}

/* NULL is written as null. */
static void json_str(struct json *j, const char *key, const char *s)
{
	if (key)
		json_key(j, key);
	json_item(j);
	if (s)
		json_string_body(j, s);
	else
		json_cstr(j, "null");
}

static void json_uint(struct json *j, const char *key, unsigned long long v)
{
	char num[24];

	json_key(j, key);
	json_item(j);
	snprintf(num, sizeof(num), "%llu", v);
	json_cstr(j, num);
}

static void json_true(struct json *j, const char *key)
{
	json_key(j, key);
	json_item(j);
	json_cstr(j, "true");
}

/* Optional string members are left out when unset. */
static void json_opt_str(struct json *j, const char *key, const char *s)
{
	if (s)
		json_str(j, key, s);
}

static int cmp_type(const void *a, const void *b)
{
	return strcmp((*(const ubx_type_t *const *)a)->name, (*(const ubx_type_t *const *)b)->name);
}

static int cmp_proto(const void *a, const void *b)
{
	return strcmp((*(const ubx_proto_t *const *)a)->name, (*(const ubx_proto_t *const *)b)->name);
}

static void catalog_type(struct json *j, const ubx_node_t *nd, const ubx_type_t *t)
{
	size_t i;

	json_open(j, "{");
	json_str(j, "name", t->name);
	json_str(j, "kind", t->type_class == UBX_TYPE_STRUCT ? "struct" : "basic");
	json_uint(j, "size", t->size);
	json_str(j, "module", ubx_type_module(nd, t));
	json_str(j, "doc", t->doc ? t->doc : "");
	if (t->type_class == UBX_TYPE_STRUCT) {
		json_key(j, "fields");
		json_open(j, "[");
		for (i = 0; i < t->num_fields; i++) {
			json_open(j, "{");
			json_str(j, "name", t->fields[i].name);
			json_str(j, "type", t->fields[i].type_name);
			json_uint(j, "len", t->fields[i].len);
			json_close(j, "}");
		}
		json_close(j, "]");
	}
	json_close(j, "}");
}

static void catalog_port_dir(struct json *j, const char *key, const char *type_name, size_t len)
{
	json_key(j, key);
	json_open(j, "{");
	json_str(j, "type", type_name);
	json_uint(j, "len", len ? len : 1);
	json_close(j, "}");
}

static void catalog_port(struct json *j, const ubx_proto_port_t *pp)
{
	json_open(j, "{");
	json_str(j, "name", pp->name);
	json_str(j, "doc", pp->doc ? pp->doc : "");
	if (ubx__proto_port_is_in(pp))
		catalog_port_dir(j, "in", pp->in_type_name, pp->in_len);
	if (ubx__proto_port_is_out(pp))
		catalog_port_dir(j, "out", pp->out_type_name, pp->out_len);
	json_opt_str(j, "type_config", pp->type_config);
	json_opt_str(j, "len_config", pp->len_config);
	if (pp->flags & UBX_PORT_DYN)
		json_true(j, "dynamic");
	json_close(j, "}");
}

/* A number as JavaScript writes it (constraint bounds may be negative or
 * fractional). */
static void json_number(struct json *j, const char *key, double v)
{
	char num[32];

	json_key(j, key);
	json_item(j);
	ubx__js_number(v, num, sizeof(num));
	json_cstr(j, num);
}

/* A NULL-ended list of strings as an array. */
static void json_strings(struct json *j, const char *key, const char *const *list)
{
	json_key(j, key);
	json_open(j, "[");
	for (; list && *list; list++)
		json_str(j, NULL, *list);
	json_close(j, "]");
}

static const char *const check_kinds[] = { NULL, "range", "one_of", "length", "order", "unique" };

/* CHECK (docs/catalog.md): members in this order, each only when it
 * applies. */
static void catalog_check(struct json *j, const ubx_proto_check_t *ck)
{
	uint32_t f = ck->flags;

	json_open(j, "{");
	json_str(j, "kind", check_kinds[ck->kind]);
	json_opt_str(j, "field", ck->field);
	if (ck->kind == UBX_CHECK_RANGE) {
		if (f & UBX_CHECK_MIN)
			json_number(j, "min", ck->min);
		if (f & UBX_CHECK_MAX)
			json_number(j, "max", ck->max);
		if (f & UBX_CHECK_MIN_OPEN)
			json_true(j, "min_open");
		if (f & UBX_CHECK_MAX_OPEN)
			json_true(j, "max_open");
		if (f & UBX_CHECK_OR_ZERO)
			json_true(j, "or_zero");
		if (f & UBX_CHECK_NONZERO)
			json_true(j, "nonzero");
	}
	if (ck->kind == UBX_CHECK_ONE_OF)
		json_strings(j, "values", ck->values);
	if (ck->kind == UBX_CHECK_LENGTH) {
		json_opt_str(j, "of", ck->of);
		json_opt_str(j, "like", ck->like);
		if (ck->multiple_of)
			json_uint(j, "multiple_of", ck->multiple_of);
		if (f & UBX_CHECK_OR_ONE)
			json_true(j, "or_one");
	}
	if (ck->kind == UBX_CHECK_ORDER) {
		json_opt_str(j, "not_above", ck->not_above);
		json_opt_str(j, "not_below", ck->not_below);
	}
	if (ck->when_config) {
		json_key(j, "when");
		json_open(j, "{");
		json_str(j, "config", ck->when_config);
		json_strings(j, "in", ck->when_in);
		json_close(j, "}");
	}
	json_close(j, "}");
}

static void catalog_config(struct json *j, const ubx_proto_config_t *pc)
{
	json_open(j, "{");
	json_str(j, "name", pc->name);
	json_str(j, "type", pc->type_name);
	json_uint(j, "min", pc->min);
	json_uint(j, "max", pc->max);
	json_str(j, "doc", pc->doc ? pc->doc : "");
	if (pc->attrs & UBX_CONFIG_CONST)
		json_true(j, "const");
	if (pc->attrs & UBX_CONFIG_FILE)
		json_true(j, "file");
	json_opt_str(j, "type_config", pc->type_config);
	json_opt_str(j, "len_config", pc->len_config);
	json_opt_str(j, "count_config", pc->count_config);
	if (pc->def && strcmp(pc->type_name, "char") == 0)
		json_str(j, "default", pc->def);
	else if (pc->def)
		json_number(j, "default", strtod(pc->def, NULL));
	if (pc->checks && pc->checks->kind) {
		json_key(j, "checks");
		json_open(j, "[");
		for (const ubx_proto_check_t *ck = pc->checks; ck->kind; ck++)
			catalog_check(j, ck);
		json_close(j, "]");
	}
	json_close(j, "}");
}

static void catalog_block(struct json *j, const ubx_node_t *nd, const ubx_proto_t *p)
{
	const ubx_proto_port_t *pp;
	const ubx_proto_config_t *pc;

	json_open(j, "{");
	json_str(j, "type", p->name);
	json_str(j, "module", ubx_proto_module(nd, p));
	json_str(j, "kind", p->kind == UBX_BLOCK_IBLOCK ? "iblock" : "cblock");
	json_key(j, "attrs");
	json_open(j, "[");
	if (p->attrs & UBX_BLOCK_ATTR_TRIGGER)
		json_str(j, NULL, "trigger");
	if (p->attrs & UBX_BLOCK_ATTR_ACTIVE)
		json_str(j, NULL, "active");
	json_close(j, "]");
	json_str(j, "doc", p->doc ? p->doc : "");
	json_key(j, "ports");
	json_open(j, "[");
	for (pp = p->ports; pp && pp->name; pp++)
		catalog_port(j, pp);
	json_close(j, "]");
	json_key(j, "configs");
	json_open(j, "[");
	for (pc = p->configs; pc && pc->name; pc++)
		catalog_config(j, pc);
	json_close(j, "]");
	json_close(j, "}");
}

/* NULL on ENOMEM; the caller frees the string with free(). */
char *ubx_node_catalog_json(const ubx_node_t *nd)
{
	const ubx_type_t **types = calloc(nd->num_types + 1, sizeof(*types));
	const ubx_proto_t **protos = calloc(nd->num_protos + 1, sizeof(*protos));
	struct json j = { 0 };
	size_t i;

	if (!types || !protos) {
		j.failed = true;
		goto out;
	}
	for (i = 0; i < nd->num_types; i++)
		types[i] = nd->types[i].item;
	for (i = 0; i < nd->num_protos; i++)
		protos[i] = nd->protos[i].item;
	qsort(types, nd->num_types, sizeof(*types), cmp_type);
	qsort(protos, nd->num_protos, sizeof(*protos), cmp_proto);

	json_open(&j, "{");
	json_uint(&j, "version", 1);
	json_key(&j, "types");
	json_open(&j, "[");
	for (i = 0; i < nd->num_types; i++)
		catalog_type(&j, nd, types[i]);
	json_close(&j, "]");
	json_key(&j, "blocks");
	json_open(&j, "[");
	for (i = 0; i < nd->num_protos; i++)
		catalog_block(&j, nd, protos[i]);
	json_close(&j, "]");
	json_close(&j, "}");
	json_raw(&j, "\n", 1);
out:
	free(types);
	free(protos);
	if (j.failed) {
		free(j.buf);
		return NULL;
	}
	return j.buf;
}
