/* json_parse.c: a recursive-descent JSON reader (RFC 8259) building a struct json tree. */
#include "json.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Values nest at most this deep: bounds the recursion on hostile input. */
enum { JSON_MAX_DEPTH = 64 };

struct json_parser {
	const char *s;
	size_t pos;
	char *err;
	size_t errsize;
	int failed;
};

/* Records the first error only; returns -1 for the callers to pass on. */
static int json_fail(struct json_parser *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int json_fail(struct json_parser *p, const char *fmt, ...)
{
	va_list ap;
	int n;

	if (p->failed)
		return -1;
	p->failed = 1;
	n = snprintf(p->err, p->errsize, "at offset %zu: ", p->pos);
	if (n >= 0 && (size_t)n < p->errsize) {
		va_start(ap, fmt);
		vsnprintf(p->err + n, p->errsize - (size_t)n, fmt, ap);
		va_end(ap);
	}
	return -1;
}

/* Skips JSON white space (space, tab, CR, LF). */
static void json_skip_ws(struct json_parser *p)
{
	while (strchr(" \t\r\n", p->s[p->pos]) && p->s[p->pos])
		p->pos++;
}

static int json_parse_value(struct json_parser *p, struct json *v, int depth);

/* Appends one element to the items of v (amortised doubling). */
static struct json *json_push(struct json_parser *p, struct json *v, size_t *cap)
{
	if (v->num_items == *cap) {
		size_t ncap = *cap ? 2 * *cap : 4;
		struct json *n = realloc(v->items, ncap * sizeof(*n));

		if (!n) {
			json_fail(p, "out of memory");
			return NULL;
		}
		v->items = n;
		*cap = ncap;
	}
	memset(&v->items[v->num_items], 0, sizeof(v->items[0]));
	return &v->items[v->num_items++];
}

/* Four hex digits of a \u escape; -1 (error recorded) on anything else. */
static int json_hex4(struct json_parser *p, unsigned *out)
{
	unsigned u = 0;

	for (int i = 0; i < 4; i++) {
		char c = p->s[p->pos++];

		u <<= 4;
		if (c >= '0' && c <= '9')
			u |= (unsigned)(c - '0');
		else if (c >= 'a' && c <= 'f')
			u |= (unsigned)(c - 'a' + 10);
		else if (c >= 'A' && c <= 'F')
			u |= (unsigned)(c - 'A' + 10);
		else
			return json_fail(p, "bad \\u escape");
	}
	*out = u;
	return 0;
}

/* Encodes code point u as UTF-8 at out; returns the bytes written. */
static size_t json_utf8(unsigned u, char *out)
{
	if (u < 0x80) {
		out[0] = (char)u;
		return 1;
	}
	if (u < 0x800) {
		out[0] = (char)(0xc0 | u >> 6);
		out[1] = (char)(0x80 | (u & 0x3f));
		return 2;
	}
	if (u < 0x10000) {
		out[0] = (char)(0xe0 | u >> 12);
		out[1] = (char)(0x80 | ((u >> 6) & 0x3f));
		out[2] = (char)(0x80 | (u & 0x3f));
		return 3;
	}
	out[0] = (char)(0xf0 | u >> 18);
	out[1] = (char)(0x80 | ((u >> 12) & 0x3f));
	out[2] = (char)(0x80 | ((u >> 6) & 0x3f));
	out[3] = (char)(0x80 | (u & 0x3f));
	return 4;
}

/* A string literal at p->pos (on the opening quote) into a new buffer. The
 * decoded text is never longer than the literal, which sizes the buffer. */
static int json_parse_string(struct json_parser *p, char **out, size_t *out_len)
{
	const char *end;
	size_t n = 0;
	char *buf;

	p->pos++;
	end = p->s + p->pos;
	while (*end && *end != '"')
		end += end[0] == '\\' && end[1] ? 2 : 1;
	if (!*end)
		return json_fail(p, "unterminated string");
	buf = malloc((size_t)(end - (p->s + p->pos)) + 1);
	if (!buf)
		return json_fail(p, "out of memory");
	while (p->s[p->pos] != '"') {
		unsigned char c = (unsigned char)p->s[p->pos++];
		unsigned u = 0, lo = 0; /* set by json_hex4; zeroed for gcc -O3, which cannot see that */

		if (c < 0x20) {
			p->pos--;
			free(buf);
			return json_fail(p, "control character in string");
		}
		if (c != '\\') {
			buf[n++] = (char)c;
			continue;
		}
		c = (unsigned char)p->s[p->pos++];
		switch (c) {
		case '"':
		case '\\':
		case '/':
			buf[n++] = (char)c;
			break;
		case 'b':
			buf[n++] = '\b';
			break;
		case 'f':
			buf[n++] = '\f';
			break;
		case 'n':
			buf[n++] = '\n';
			break;
		case 'r':
			buf[n++] = '\r';
			break;
		case 't':
			buf[n++] = '\t';
			break;
		case 'u':
			if (json_hex4(p, &u)) {
				free(buf);
				return -1;
			}
			/* a surrogate pair is one code point in 12 bytes, which fit */
			if (u >= 0xd800 && u < 0xdc00 && p->s[p->pos] == '\\' && p->s[p->pos + 1] == 'u') {
				p->pos += 2;
				if (json_hex4(p, &lo)) {
					free(buf);
					return -1;
				}
				if (lo < 0xdc00 || lo > 0xdfff) {
					free(buf);
					return json_fail(p, "bad surrogate pair");
				}
				u = 0x10000 + ((u - 0xd800) << 10) + (lo - 0xdc00);
			}
			n += json_utf8(u, buf + n);
			break;
		default:
			p->pos--;
			free(buf);
			return json_fail(p, "bad escape '\\%c'", c);
		}
	}
	p->pos++;
	buf[n] = '\0';
	*out = buf;
	*out_len = n;
	return 0;
}

/* A number literal: checked against the JSON grammar, kept as text. */
static int json_parse_number(struct json_parser *p, struct json *v)
{
	size_t start = p->pos;
	const char *s = p->s;

	if (s[p->pos] == '-')
		p->pos++;
	if (s[p->pos] == '0')
		p->pos++;
	else if (s[p->pos] >= '1' && s[p->pos] <= '9')
		while (s[p->pos] >= '0' && s[p->pos] <= '9')
			p->pos++;
	else
		return json_fail(p, "expected a value");
	if (s[p->pos] == '.') {
		p->pos++;
		if (!(s[p->pos] >= '0' && s[p->pos] <= '9'))
			return json_fail(p, "expected a digit");
		while (s[p->pos] >= '0' && s[p->pos] <= '9')
			p->pos++;
	}
	if (s[p->pos] == 'e' || s[p->pos] == 'E') {
		p->pos++;
		if (s[p->pos] == '+' || s[p->pos] == '-')
			p->pos++;
		if (!(s[p->pos] >= '0' && s[p->pos] <= '9'))
			return json_fail(p, "expected a digit");
		while (s[p->pos] >= '0' && s[p->pos] <= '9')
			p->pos++;
	}
	v->kind = JSON_NUMBER;
	v->text = strndup(s + start, p->pos - start);
	if (!v->text)
		return json_fail(p, "out of memory");
	v->text_len = p->pos - start;
	return 0;
}

/* '[' or '{' at p->pos: elements (with names for objects) until the close. */
static int json_parse_container(struct json_parser *p, struct json *v, int depth)
{
	int is_obj = p->s[p->pos] == '{';
	char close = is_obj ? '}' : ']';
	size_t cap = 0;

	v->kind = is_obj ? JSON_OBJECT : JSON_ARRAY;
	p->pos++;
	json_skip_ws(p);
	if (p->s[p->pos] == close) {
		p->pos++;
		return 0;
	}
	for (;;) {
		struct json *item = json_push(p, v, &cap);
		size_t key_len;

		if (!item)
			return -1;
		json_skip_ws(p);
		if (is_obj) {
			if (p->s[p->pos] != '"')
				return json_fail(p, "expected a member name");
			if (json_parse_string(p, &item->key, &key_len))
				return -1;
			json_skip_ws(p);
			if (p->s[p->pos] != ':')
				return json_fail(p, "expected ':'");
			p->pos++;
		}
		if (json_parse_value(p, item, depth + 1))
			return -1;
		json_skip_ws(p);
		if (p->s[p->pos] == close) {
			p->pos++;
			return 0;
		}
		if (p->s[p->pos] != ',')
			return json_fail(p, "expected ',' or '%c'", close);
		p->pos++;
	}
}

/* One of the literals true, false, null; -1 (error recorded) otherwise. */
static int json_parse_word(struct json_parser *p, struct json *v, const char *word, enum json_kind kind)
{
	size_t n = strlen(word);

	if (strncmp(p->s + p->pos, word, n) != 0)
		return json_fail(p, "expected a value");
	p->pos += n;
	v->kind = kind;
	return 0;
}

/* Any value into v; -1 with the error recorded in p. */
static int json_parse_value(struct json_parser *p, struct json *v, int depth)
{
	if (depth > JSON_MAX_DEPTH)
		return json_fail(p, "nested deeper than %d", JSON_MAX_DEPTH);
	json_skip_ws(p);
	switch (p->s[p->pos]) {
	case '{':
	case '[':
		return json_parse_container(p, v, depth);
	case '"':
		v->kind = JSON_STRING;
		return json_parse_string(p, &v->text, &v->text_len);
	case 't':
		return json_parse_word(p, v, "true", JSON_TRUE);
	case 'f':
		return json_parse_word(p, v, "false", JSON_FALSE);
	case 'n':
		return json_parse_word(p, v, "null", JSON_NULL);
	default:
		return json_parse_number(p, v);
	}
}

/* Frees what v owns, not v itself. */
static void json_clear(struct json *v)
{
	for (size_t i = 0; i < v->num_items; i++)
		json_clear(&v->items[i]);
	free(v->items);
	free(v->text);
	free(v->key);
}

struct json *json_parse(const char *s, char *err, size_t errsize)
{
	struct json_parser p = { .s = s, .err = err, .errsize = errsize };
	struct json *v = calloc(1, sizeof(*v));

	if (!v) {
		snprintf(err, errsize, "out of memory");
		return NULL;
	}
	if (json_parse_value(&p, v, 0) == 0) {
		json_skip_ws(&p);
		if (p.s[p.pos] == '\0')
			return v;
		json_fail(&p, "unexpected text after the value");
	}
	json_free(v);
	return NULL;
}

void json_free(struct json *v)
{
	if (!v)
		return;
	json_clear(v);
	free(v);
}

const char *json_kind_name(enum json_kind kind)
{
	static const char *const names[] = { "null", "false", "true", "number", "string", "array", "object" };

	return names[kind];
}
