/* test_json.c: the JSON reader and printer of ubx-mq on valid, tricky and broken input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../blocks/common/blocktest.h"
#include "json.h"

static struct json *parse_ok(const char *s)
{
	char err[128] = "";
	struct json *v = json_parse(s, err, sizeof(err));

	if (!v)
		bt_fail(__FILE__, __LINE__, "parse '%s': %s", s, err);
	return v;
}

/* s must fail with a message containing `msg`. */
static void parse_err(const char *s, const char *msg)
{
	char err[128] = "";
	struct json *v = json_parse(s, err, sizeof(err));

	if (v || !strstr(err, msg))
		bt_fail(__FILE__, __LINE__, "parse '%s': got '%s', expected an error with '%s'", s, err, msg);
}

/* What the printer writes, as a string (static buffer). */
static const char *printed_double(double d)
{
	static char buf[64];
	FILE *f = fmemopen(buf, sizeof(buf), "w");

	json_print_double(f, d);
	fclose(f);
	return buf;
}

static const char *printed_string(const char *s, size_t n)
{
	static char buf[128];
	FILE *f = fmemopen(buf, sizeof(buf), "w");

	json_print_string(f, s, n);
	fclose(f);
	return buf;
}

int main(void)
{
	struct json *v = parse_ok(" { \"a\" : [1, -2.5e3, true, null], \"b\": \"x\\\"\\u00e9\\ud83d\\ude00\\n\" } ");

	BT_CHECK(v->kind == JSON_OBJECT && v->num_items == 2);
	BT_CHECK(strcmp(v->items[0].key, "a") == 0 && v->items[0].kind == JSON_ARRAY);
	BT_CHECK(v->items[0].num_items == 4 && strcmp(v->items[0].items[1].text, "-2.5e3") == 0);
	BT_CHECK(v->items[0].items[2].kind == JSON_TRUE && v->items[0].items[3].kind == JSON_NULL);
	BT_CHECK(strcmp(v->items[1].text, "x\"\xc3\xa9\xf0\x9f\x98\x80\n") == 0);
	json_free(v);
	v = parse_ok("[]");
	BT_CHECK(v->kind == JSON_ARRAY && v->num_items == 0);
	json_free(v);
	v = parse_ok("18446744073709551615");
	BT_CHECK(v->kind == JSON_NUMBER && strcmp(v->text, "18446744073709551615") == 0);
	json_free(v);

	parse_err("", "expected a value");
	parse_err("[1,]", "expected a value");
	parse_err("[1 2]", "at offset 3: expected ',' or ']'");
	parse_err("{\"a\" 1}", "expected ':'");
	parse_err("{1: 2}", "expected a member name");
	parse_err("\"abc", "unterminated string");
	parse_err("01", "unexpected text after the value");
	parse_err("1.", "expected a digit");
	parse_err("nul", "expected a value");
	parse_err("\"\\x\"", "bad escape");
	parse_err("1 2", "unexpected text");
	{
		char deep[200];

		memset(deep, '[', sizeof(deep) - 1);
		deep[sizeof(deep) - 1] = '\0';
		parse_err(deep, "nested deeper than 64");
	}

	BT_CHECK(strcmp(printed_double(0.1), "0.1") == 0);
	BT_CHECK(strcmp(printed_double(-2.0), "-2") == 0);
	BT_CHECK(strtod(printed_double(0.1 + 0.2), NULL) == 0.1 + 0.2);
	BT_CHECK(strcmp(printed_double(INFINITY), "null") == 0);
	BT_CHECK(strcmp(printed_string("a\"b\\\n\x01", 6), "\"a\\\"b\\\\\\n\\u0001\"") == 0);
	return 0;
}
