/* constraint.c: the declarative constraints on config values (ubx.h,
 * ubx_proto_check_t): that a prototype declares them well, and the check
 * ubx_block_init makes before the block's init hook. The messages are the
 * ones blockdiagram's check (runtime/lua/blockdiagram/constraints.lua) and
 * shared-schema's check() (src/constraints.ts) give, byte for byte; the
 * rules are in docs/catalog.md (CHECK). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

enum { MSG_MAX = 512,
	NUM_MAX = 32 };

/* A config's value as the checks read it: `len` elements of `type` at
 * `ptr`, or (ptr NULL, len 1) the declared default `def`; len 0: unset
 * without a default (nothing is checked). */
struct cval {
	const ubx_node_t *nd;
	const ubx_type_t *type;
	const unsigned char *ptr;
	size_t len;
	const char *def;
};

static const ubx_proto_config_t *config_proto(const ubx_config_t *c)
{
	return ((const struct ubx_config_impl *)(const void *)c)->proto;
}

/* The value of config `name` of b (set, else its default); len 0 when the
 * block has no such config or it is unset without a default. */
static struct cval config_value(const ubx_block_t *b, const char *name)
{
	const ubx_config_t *c = name ? ubx_config_get(b, name) : NULL;
	struct cval v = { b->node, NULL, NULL, 0, NULL };
	const ubx_proto_config_t *pc;

	if (!c)
		return v;
	v.type = c->type;
	if (c->value.len > 0) {
		v.ptr = c->value.ptr;
		v.len = strcmp(c->type->name, "char") == 0 ? 1 : c->value.len;
	} else if ((pc = config_proto(c)) && pc->def) {
		v.def = pc->def;
		v.len = 1;
	}
	return v;
}

static bool type_number(const ubx_type_t *t, const void *p, double *out)
{
	long long ll;

	if (!t)
		return false;
	if (ubx__int_value(t, p, &ll) == UBX_OK) {
		*out = (double)ll;
		return true;
	}
	if (strcmp(t->name, "double") == 0 && t->size == sizeof(double)) {
		double d;
		memcpy(&d, p, sizeof(d));
		*out = d;
		return true;
	}
	if (strcmp(t->name, "float") == 0 && t->size == sizeof(float)) {
		float f;
		memcpy(&f, p, sizeof(f));
		*out = f;
		return true;
	}
	if (strcmp(t->name, "bool") == 0 && t->size == 1) {
		*out = *(const unsigned char *)p ? 1 : 0;
		return true;
	}
	return false;
}

static const ubx_field_t *type_field(const ubx_type_t *t, const char *name)
{
	for (size_t i = 0; t && i < t->num_fields; i++)
		if (strcmp(t->fields[i].name, name) == 0)
			return &t->fields[i];
	return NULL;
}

/* Element i of v (its `field` when not NULL) as a number; false when it is
 * none (a default has no fields). */
static bool elem_number(const struct cval *v, size_t i, const char *field, double *out)
{
	const unsigned char *p;
	const ubx_field_t *f;

	if (!v->ptr) {
		if (field)
			return false;
		char *end;
		*out = strtod(v->def, &end);
		return end != v->def;
	}
	p = v->ptr + i * v->type->size;
	if (!field)
		return type_number(v->type, p, out);
	if (!(f = type_field(v->type, field)))
		return false;
	return type_number(ubx_type_get(v->nd, f->type_name), p + f->offset, out);
}

/* Element i of v (or its char-array `field`) as a string into buf. */
static bool elem_string(const struct cval *v, size_t i, const char *field, char *buf, size_t size)
{
	const ubx_field_t *f;
	size_t n;

	if (!v->ptr) {
		if (field)
			return false;
		snprintf(buf, size, "%s", v->def);
		return true;
	}
	if (!field) {
		if (strcmp(v->type->name, "char") != 0)
			return false;
		snprintf(buf, size, "%s", (const char *)v->ptr);
		return true;
	}
	f = type_field(v->type, field);
	if (!f || strcmp(f->type_name, "char") != 0)
		return false;
	n = strnlen((const char *)v->ptr + i * v->type->size + f->offset, f->len);
	snprintf(buf, size, "%.*s", (int)n, (const char *)v->ptr + i * v->type->size + f->offset);
	return true;
}

static void num_text(double x, char buf[NUM_MAX])
{
	ubx__js_number(x, buf, NUM_MAX);
}

/* "at [I].FIELD: ", "at [I]: ", "at FIELD: " or "": where in a value of n
 * elements element i is (indexes from 1, as the checks in Lua and TS). */
static void at_text(size_t n, size_t i, const char *field, char *buf, size_t size)
{
	if (n > 1 && field)
		snprintf(buf, size, "at [%zu].%s: ", i + 1, field);
	else if (n > 1)
		snprintf(buf, size, "at [%zu]: ", i + 1);
	else if (field)
		snprintf(buf, size, "at %s: ", field);
	else
		buf[0] = '\0';
}

/* " (when C is "V")" for a conditional check that applies, "" otherwise;
 * false when the condition does not hold (the check is skipped). */
static bool check_applies(const ubx_block_t *b, const ubx_proto_check_t *ck, char *when, size_t size)
{
	char s[128];
	struct cval w;

	when[0] = '\0';
	if (!ck->when_config)
		return true;
	w = config_value(b, ck->when_config);
	if (w.len == 0 || !elem_string(&w, 0, NULL, s, sizeof(s)) || !ck->when_in)
		return false;
	for (const char *const *in = ck->when_in; *in; in++)
		if (strcmp(*in, s) == 0) {
			snprintf(when, size, " (when %s is \"%s\")", ck->when_config, s);
			return true;
		}
	return false;
}

static bool range_ok(const ubx_proto_check_t *ck, double x)
{
	uint32_t f = ck->flags;

	if (!isfinite(x)) /* only C data can hold one; a range wants a number */
		return false;
	if ((f & UBX_CHECK_OR_ZERO) && x == 0)
		return true;
	if ((f & UBX_CHECK_NONZERO) && x == 0)
		return false;
	if ((f & UBX_CHECK_MIN) && ((f & UBX_CHECK_MIN_OPEN) ? !(x > ck->min) : !(x >= ck->min)))
		return false;
	if ((f & UBX_CHECK_MAX) && ((f & UBX_CHECK_MAX_OPEN) ? !(x < ck->max) : !(x <= ck->max)))
		return false;
	return true;
}

/* What a range accepts: "1..99", ">= 0", "> 0 and <= 1", "0 or >= 16384",
 * "a number other than 0". */
static void range_text(const ubx_proto_check_t *ck, char *buf, size_t size)
{
	uint32_t f = ck->flags;
	char lo[NUM_MAX], hi[NUM_MAX];
	int n = 0;

	num_text(ck->min, lo);
	num_text(ck->max, hi);
	buf[0] = '\0';
	if (f & UBX_CHECK_OR_ZERO)
		n += snprintf(buf + n, size - (size_t)n, "0 or ");
	if ((f & UBX_CHECK_MIN) && (f & UBX_CHECK_MAX) && !(f & (UBX_CHECK_MIN_OPEN | UBX_CHECK_MAX_OPEN))) {
		n += snprintf(buf + n, size - (size_t)n, "%s..%s", lo, hi);
	} else {
		if (f & UBX_CHECK_MIN)
			n += snprintf(buf + n, size - (size_t)n, "%s %s", (f & UBX_CHECK_MIN_OPEN) ? ">" : ">=", lo);
		if (f & UBX_CHECK_MAX)
			n += snprintf(buf + n, size - (size_t)n, "%s%s %s", (f & UBX_CHECK_MIN) ? " and " : "",
				(f & UBX_CHECK_MAX_OPEN) ? "<" : "<=", hi);
	}
	if (f & UBX_CHECK_NONZERO)
		snprintf(buf + n, size - (size_t)n, "%s",
			(f & (UBX_CHECK_MIN | UBX_CHECK_MAX)) ? " and not 0" : "a number other than 0");
}

/* The value text of element i: the number, or "default N". */
static void value_text(const struct cval *v, double x, char *buf, size_t size)
{
	char num[NUM_MAX];

	num_text(x, num);
	snprintf(buf, size, "%s%s", v->ptr ? "" : "default ", num);
}

static bool check_range(const ubx_proto_check_t *ck, const struct cval *v, const char *when, char *msg)
{
	char at[96], val[48], want[96];
	double x;

	for (size_t i = 0; i < v->len; i++) {
		if (!elem_number(v, i, ck->field, &x) || range_ok(ck, x))
			continue;
		at_text(v->len, i, ck->field, at, sizeof(at));
		value_text(v, x, val, sizeof(val));
		range_text(ck, want, sizeof(want));
		snprintf(msg, MSG_MAX, "%s%s, expected %s%s", at, val, want, when);
		return false;
	}
	return true;
}

static bool check_one_of(const ubx_proto_check_t *ck, const struct cval *v, const char *when, char *msg)
{
	char s[128], at[96];
	int n;

	for (size_t i = 0; i < v->len; i++) {
		const char *const *a;

		if (!elem_string(v, i, ck->field, s, sizeof(s)) || !ck->values)
			continue;
		for (a = ck->values; *a && strcmp(*a, s) != 0; a++)
			;
		if (*a)
			continue;
		at_text(v->len, i, ck->field, at, sizeof(at));
		n = snprintf(msg, MSG_MAX, "%s%s\"%s\", expected one of ", at, v->ptr ? "" : "default ", s);
		for (a = ck->values; *a && n < MSG_MAX; a++)
			n += snprintf(msg + n, MSG_MAX - (size_t)n, "%s\"%s\"", a == ck->values ? "" : ", ", *a);
		if (n < MSG_MAX)
			snprintf(msg + n, MSG_MAX - (size_t)n, "%s", when);
		return false;
	}
	return true;
}

static bool check_length(const ubx_block_t *b, const ubx_proto_check_t *ck, const struct cval *v,
	const char *when, char *msg)
{
	size_t n = v->len;
	const char *one = (ck->flags & UBX_CHECK_OR_ONE) ? "1 or " : "";
	const char *values = n == 1 ? "value" : "values";
	bool one_ok = (ck->flags & UBX_CHECK_OR_ONE) && n == 1;

	if (!v->ptr || strcmp(v->type->name, "char") == 0)
		return true; /* a default is one value; a string's length is not counted */
	if (ck->multiple_of > 0 && n % ck->multiple_of != 0) {
		snprintf(msg, MSG_MAX, "%zu %s, expected a multiple of %u%s", n, values, ck->multiple_of, when);
		return false;
	}
	if (ck->of) {
		struct cval o = config_value(b, ck->of);
		double m;
		char num[NUM_MAX];

		if (o.len > 0 && elem_number(&o, 0, NULL, &m) && (double)n != m && !one_ok) {
			num_text(m, num);
			snprintf(msg, MSG_MAX, "%zu %s, expected %s%s (%s)%s", n, values, one, ck->of, num, when);
			return false;
		}
	}
	if (ck->like) {
		struct cval o = config_value(b, ck->like);

		if (o.ptr && o.len != n && !one_ok) {
			snprintf(msg, MSG_MAX, "%zu %s, expected %sas many as %s (%zu)%s", n, values, one, ck->like,
				o.len, when);
			return false;
		}
	}
	return true;
}

/* One side of an order: x against y, the other's element (label names it). */
static bool order_pair(const ubx_proto_check_t *ck, const struct cval *v, size_t i, double x, double y,
	const char *label, const char *when, char *msg)
{
	char at[96], val[48], num[NUM_MAX];
	const char *op = NULL;

	if (ck->not_above && x > y)
		op = "<=";
	else if (ck->not_below && x < y)
		op = ">=";
	if (!op)
		return true;
	at_text(v->len, i, ck->field, at, sizeof(at));
	value_text(v, x, val, sizeof(val));
	num_text(y, num);
	snprintf(msg, MSG_MAX, "%s%s, expected %s %s (%s)%s", at, val, op, label, num, when);
	return false;
}

static bool check_order(const ubx_block_t *b, const ubx_proto_check_t *ck, const struct cval *v,
	const char *when, char *msg)
{
	const char *other = ck->not_above ? ck->not_above : ck->not_below;
	struct cval o;
	size_t n = v->len, m, count;
	char label[96];
	double x, y;

	if (!other)
		return true;
	if (ck->field) { /* another field of the same element */
		for (size_t i = 0; i < n; i++)
			if (elem_number(v, i, ck->field, &x) && elem_number(v, i, other, &y) &&
				!order_pair(ck, v, i, x, y, other, when, msg))
				return false;
		return true;
	}
	o = config_value(b, other);
	m = o.len;
	if (n == 0 || m == 0 || (n != m && n != 1 && m != 1))
		return true; /* lengths that do not pair up are a LENGTH check's */
	count = n > m ? n : m;
	for (size_t i = 0; i < count; i++) {
		size_t j = m == 1 ? 0 : i;

		if (m > 1)
			snprintf(label, sizeof(label), "%s[%zu]", other, j + 1);
		else
			snprintf(label, sizeof(label), "%s", other);
		if (elem_number(v, n == 1 ? 0 : i, NULL, &x) && elem_number(&o, j, NULL, &y) &&
			!order_pair(ck, v, n == 1 ? 0 : i, x, y, label, when, msg))
			return false;
	}
	return true;
}

static bool check_unique(const ubx_proto_check_t *ck, const struct cval *v, const char *when, char *msg)
{
	char at[96], val[48];
	double x, y;

	for (size_t i = 1; i < v->len; i++) {
		if (!elem_number(v, i, ck->field, &x))
			continue;
		for (size_t j = 0; j < i; j++) {
			if (!elem_number(v, j, ck->field, &y) || x != y)
				continue;
			at_text(v->len, i, ck->field, at, sizeof(at));
			value_text(v, x, val, sizeof(val));
			snprintf(msg, MSG_MAX, "%s%s, expected no value twice (also at [%zu])%s", at, val, j + 1, when);
			return false;
		}
	}
	return true;
}

/* The first constraint of config c that its value breaks: false and the
 * message in msg. */
static bool config_checks_hold(const ubx_block_t *b, const ubx_config_t *c, const ubx_proto_check_t *checks,
	char *msg, int *code)
{
	struct cval v = config_value(b, c->name);
	char when[160];

	for (const ubx_proto_check_t *ck = checks; ck->kind; ck++) {
		bool ok = true;

		if (v.len == 0 || !check_applies(b, ck, when, sizeof(when)))
			continue;
		*code = UBX_ECONFIG_VALUE;
		switch (ck->kind) {
		case UBX_CHECK_RANGE:
			ok = check_range(ck, &v, when, msg);
			break;
		case UBX_CHECK_ONE_OF:
			ok = check_one_of(ck, &v, when, msg);
			break;
		case UBX_CHECK_LENGTH:
			*code = UBX_ECONFIG_LEN;
			ok = check_length(b, ck, &v, when, msg);
			break;
		case UBX_CHECK_ORDER:
			ok = check_order(b, ck, &v, when, msg);
			break;
		case UBX_CHECK_UNIQUE:
			ok = check_unique(ck, &v, when, msg);
			break;
		default:
			break;
		}
		if (!ok)
			return false;
	}
	return true;
}

int ubx__block_check_constraints(ubx_block_t *b)
{
	char msg[MSG_MAX];
	int code = UBX_ECONFIG_VALUE;

	for (size_t i = 0; i < b->num_configs; i++) {
		const ubx_config_t *c = b->configs[i];
		const ubx_proto_config_t *pc = config_proto(c);

		if (pc && pc->checks && !config_checks_hold(b, c, pc->checks, msg, &code))
			return ubx__fail_about(b->node, c->name,
				ubx__fail(b->node, b->name, code, "config '%s': %s", c->name, msg));
	}
	return UBX_OK;
}

/* ---- declarations ---------------------------------------------------------- */

static const ubx_proto_config_t *proto_config(const ubx_proto_t *p, const char *name)
{
	for (const ubx_proto_config_t *c = p->configs; c && c->name; c++)
		if (strcmp(c->name, name) == 0)
			return c;
	return NULL;
}

static bool is_number_type(const char *name)
{
	return ubx__is_int_type_name(name) || strcmp(name, "double") == 0 || strcmp(name, "float") == 0 ||
		strcmp(name, "bool") == 0;
}

/* A sibling a check names: another config (fieldless) or, with a field,
 * another field of the config's struct type. */
static int check_sibling(ubx_node_t *nd, const ubx_proto_t *p, const ubx_proto_config_t *pc,
	const ubx_proto_check_t *ck, const char *role, const char *name)
{
	const ubx_type_t *t;

	if (!name)
		return UBX_OK;
	if (ck->field) {
		t = ubx_type_get(nd, pc->type_name);
		if (t && !type_field(t, name))
			return ubx__fail(nd, p->name, UBX_EINVALID_ARG, "config '%s': check %s '%s' is not a field of %s",
				pc->name, role, name, t->name);
		return UBX_OK;
	}
	if (!proto_config(p, name))
		return ubx__fail(nd, p->name, UBX_ENOCONFIG, "config '%s': check %s '%s' is not a config of the block",
			pc->name, role, name);
	return UBX_OK;
}

int ubx__proto_check_constraints(ubx_node_t *nd, const ubx_proto_t *p)
{
	for (const ubx_proto_config_t *pc = p->configs; pc && pc->name; pc++) {
		const ubx_proto_config_t *w;
		int ret;

		if (pc->def) {
			char *end;
			bool is_char = pc->type_name && strcmp(pc->type_name, "char") == 0;

			if (!pc->type_name || pc->type_config || (!is_char && !is_number_type(pc->type_name)))
				return ubx__fail(nd, p->name, UBX_EINVALID_ARG,
					"config '%s': a default needs a char or number type", pc->name);
			if (!is_char && (strtod(pc->def, &end), *end != '\0' || end == pc->def))
				return ubx__fail(nd, p->name, UBX_EINVALID_ARG, "config '%s': default \"%s\" is not a number",
					pc->name, pc->def);
		}
		for (const ubx_proto_check_t *ck = pc->checks; ck && ck->kind; ck++) {
			if (ck->kind < UBX_CHECK_RANGE || ck->kind > UBX_CHECK_UNIQUE ||
				(ck->kind == UBX_CHECK_ONE_OF && !ck->values) ||
				(ck->kind == UBX_CHECK_ORDER && !ck->not_above && !ck->not_below))
				return ubx__fail(nd, p->name, UBX_EINVALID_ARG, "config '%s': malformed check (kind %d)",
					pc->name, ck->kind);
			if (ck->kind == UBX_CHECK_LENGTH && ck->of &&
				(!(w = proto_config(p, ck->of)) || !w->type_name || !ubx__is_int_type_name(w->type_name)))
				return ubx__fail(nd, p->name, UBX_EINVALID_ARG,
					"config '%s': check of '%s' is not an integer config of the block", pc->name,
					ck->of);
			if ((ret = check_sibling(nd, p, pc, ck, "not_above", ck->not_above)) ||
				(ret = check_sibling(nd, p, pc, ck, "not_below", ck->not_below)))
				return ret;
			if (ck->like && !proto_config(p, ck->like))
				return ubx__fail(nd, p->name, UBX_ENOCONFIG,
					"config '%s': check like '%s' is not a config of the block", pc->name, ck->like);
			if (ck->when_config && (!ck->when_in || !(w = proto_config(p, ck->when_config)) || !w->type_name || strcmp(w->type_name, "char") != 0))
				return ubx__fail(nd, p->name, UBX_EINVALID_ARG,
					"config '%s': check when '%s' needs a char config of the block and a list",
					pc->name, ck->when_config);
		}
	}
	return UBX_OK;
}
