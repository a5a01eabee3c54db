/* test_constraint.c: declared config constraints (constraint.c): each kind
 * refuses init with its message (the text blockdiagram and shared-schema
 * give), holds an unset value to its default, and passes what it allows;
 * malformed declarations are refused at registration. (Numbers written as
 * JavaScript writes them: the catalog golden file, which node re-checks.) */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define CHECK_OK(call) CHECK((call) == 0)

/* A fresh test/checked block "c" with config k set to n values. */
static ubx_block_t *checked(ubx_node_t *nd, const char *k, const void *v, size_t n)
{
	ubx_block_t *b;

	ubx_block_rm(nd, "c");
	b = ubx_block_create(nd, "test/checked", "c", NULL);
	CHECK(b);
	if (k)
		CHECK_OK(ubx_config_set(b, k, v, n));
	return b;
}

static void expect_init(ubx_block_t *b, int code, const char *msg)
{
	int ret = ubx_block_init(b);

	if (ret != code || (msg && strcmp(ubx_node_last_error(b->node), msg) != 0)) {
		fprintf(stderr, "init: %d \"%s\", expected %d \"%s\"\n", ret, ubx_node_last_error(b->node), code,
			msg ? msg : "");
		CHECK(0);
	}
	if (ret == 0)
		CHECK_OK(ubx_block_cleanup(b));
}

static void test_kinds(ubx_node_t *nd)
{
	ubx_block_t *b;
	double d[4];
	int i3[4] = { 1, 2, 3, 4 };
	long two = 2, lvl = 5;
	struct {
		double x, y;
		int id;
		char tag[8];
	} pt[2] = { { 1, 2, 0, "a" }, { 3, 2, 0, "a" } };

	expect_init(checked(nd, NULL, NULL, 0), 0, NULL);
	expect_init(checked(nd, "policy", "C", 2), UBX_ECONFIG_VALUE, "c: config 'policy': \"C\", expected one of \"A\", \"B\"");
	b = checked(nd, "policy", "B", 2);
	expect_init(b, UBX_ECONFIG_VALUE, "c: config 'level': default 0, expected 1..9 (when policy is \"B\")");
	CHECK_OK(ubx_config_set(b, "level", &(int){ 10 }, 1));
	expect_init(b, UBX_ECONFIG_VALUE, "c: config 'level': 10, expected 1..9 (when policy is \"B\")");
	expect_init(checked(nd, "level", &(int){ (int)lvl }, 1), UBX_ECONFIG_VALUE, "c: config 'level': 5, expected 0..0 (when policy is \"A\")");
	d[0] = 0.1, d[1] = -0.5;
	expect_init(checked(nd, "ratio", d, 2), UBX_ECONFIG_VALUE, "c: config 'ratio': at [1]: 0.1, expected > -0.5 and < 2.5e-7");
	d[0] = 1e20;
	expect_init(checked(nd, "size", d, 1), UBX_ECONFIG_VALUE, "c: config 'size': 100000000000000000000, expected 0 or >= 1e+21");
	d[0] = 0;
	expect_init(checked(nd, "size", d, 1), 0, NULL);
	d[0] = 1, d[1] = 0;
	expect_init(checked(nd, "scale", d, 2), UBX_ECONFIG_VALUE, "c: config 'scale': at [2]: 0, expected a number other than 0");
	d[0] = 1, d[1] = 2, d[2] = 3;
	expect_init(checked(nd, "vals", d, 3), UBX_ECONFIG_LEN, "c: config 'vals': 3 values, expected 1 or n (2)");
	b = checked(nd, "n", &two, 1);
	d[0] = 1, d[1] = 1;
	CHECK_OK(ubx_config_set(b, "vals", d, 2));
	expect_init(b, UBX_ECONFIG_VALUE, "c: config 'vals': at [2]: 1, expected no value twice (also at [1])");
	d[1] = 2;
	CHECK_OK(ubx_config_set(b, "vals", d, 2));
	CHECK_OK(ubx_config_set(b, "hi", d, 1));
	expect_init(b, UBX_ECONFIG_VALUE, "c: config 'vals': at [2]: 2, expected <= hi (1)");
	d[2] = 5, d[3] = 0.5;
	CHECK_OK(ubx_config_set(b, "hi", d + 2, 2));
	expect_init(b, UBX_ECONFIG_VALUE, "c: config 'vals': at [2]: 2, expected <= hi[2] (0.5)");
	CHECK_OK(ubx_config_set(b, "hi", d + 2, 1));
	CHECK_OK(ubx_config_set(b, "vals", d, 1));
	CHECK_OK(ubx_config_set(b, "hi", d, 2));
	expect_init(b, UBX_ECONFIG_LEN, "c: config 'hi': 2 values, expected as many as vals (1)");
	expect_init(checked(nd, "triples", i3, 4), UBX_ECONFIG_LEN, "c: config 'triples': 4 values, expected a multiple of 3");
	expect_init(checked(nd, "triples", i3, 3), 0, NULL);
	expect_init(checked(nd, "pts", pt, 2), UBX_ECONFIG_VALUE, "c: config 'pts': at [2].x: 3, expected <= y (2)");
	pt[1].x = -1;
	expect_init(checked(nd, "pts", pt, 2), UBX_ECONFIG_VALUE, "c: config 'pts': at [2].x: -1, expected >= 0");
	pt[1].x = 0;
	snprintf(pt[0].tag, sizeof(pt[0].tag), "zz");
	expect_init(checked(nd, "pts", pt, 1), UBX_ECONFIG_VALUE, "c: config 'pts': at tag: \"zz\", expected one of \"a\", \"b\"");
	d[0] = NAN;
	expect_init(checked(nd, "scale", d, 1), UBX_ECONFIG_VALUE, "c: config 'scale': NaN, expected a number other than 0");
	ubx_block_rm(nd, "c");
}

static const ubx_proto_config_t no_of[] = {
	{ .name = "v", .type_name = "double", .checks = UBX_CHECKS(UBX_LEN_OF("nosuch")) },
	{ 0 },
};
static const ubx_proto_config_t bad_def[] = { { .name = "v", .type_name = "int", .def = "zero" }, { 0 } };
static const ubx_proto_config_t bad_when[] = {
	{ .name = "v", .type_name = "int", .checks = UBX_CHECKS(UBX_AT_LEAST(0, .when_config = "v", .when_in = UBX_VALUES("x"))) },
	{ 0 },
};

/* Each malformed declaration with the code and the message that refuse it. */
static const struct bad_declaration {
	const ubx_proto_config_t *configs;
	int code;
	const char *msg;
} bad_declarations[] = {
	{ no_of, UBX_EINVALID_ARG, "config 'v': check of 'nosuch' is not an integer config of the block" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "double", .checks = UBX_CHECKS(UBX_LEN_OF("w")) },
		  { .name = "w", .type_name = "double" }, { 0 } },
		UBX_EINVALID_ARG, "config 'v': check of 'w' is not an integer config of the block" },
	{ bad_def, UBX_EINVALID_ARG, "config 'v': default \"zero\" is not a number" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "int", .def = "" }, { 0 } }, UBX_EINVALID_ARG,
		"config 'v': default \"\" is not a number" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "int", .def = "1x" }, { 0 } }, UBX_EINVALID_ARG,
		"config 'v': default \"1x\" is not a number" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "struct test_point", .def = "1" }, { 0 } },
		UBX_EINVALID_ARG, "config 'v': a default needs a char or number type" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_config = "t", .def = "1" }, { .name = "t", .type_name = "char" }, { 0 } }, UBX_EINVALID_ARG,
		"config 'v': a default needs a char or number type" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "int", .checks = UBX_CHECKS({ .kind = 6 }) }, { 0 } },
		UBX_EINVALID_ARG, "config 'v': malformed check (kind 6)" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "char", .checks = UBX_CHECKS({ .kind = UBX_CHECK_ONE_OF }) },
		  { 0 } },
		UBX_EINVALID_ARG, "config 'v': malformed check (kind 2)" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "int", .checks = UBX_CHECKS({ .kind = UBX_CHECK_ORDER }) },
		  { 0 } },
		UBX_EINVALID_ARG, "config 'v': malformed check (kind 4)" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "int", .checks = UBX_CHECKS(UBX_NOT_ABOVE("hi")) }, { 0 } },
		UBX_ENOCONFIG, "config 'v': check not_above 'hi' is not a config of the block" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "int", .checks = UBX_CHECKS(UBX_NOT_BELOW("lo")) }, { 0 } },
		UBX_ENOCONFIG, "config 'v': check not_below 'lo' is not a config of the block" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "struct test_point", .checks = UBX_CHECKS(UBX_NOT_ABOVE("z", .field = "x")) },
		  { 0 } },
		UBX_EINVALID_ARG, "config 'v': check not_above 'z' is not a field of struct test_point" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "int", .checks = UBX_CHECKS(UBX_LEN_LIKE("u")) }, { 0 } },
		UBX_ENOCONFIG, "config 'v': check like 'u' is not a config of the block" },
	{ bad_when, UBX_EINVALID_ARG, "config 'v': check when 'v' needs a char config of the block and a list" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "int", .checks = UBX_CHECKS(UBX_AT_LEAST(0, .when_config = "mode")) },
		  { .name = "mode", .type_name = "char" }, { 0 } },
		UBX_EINVALID_ARG, "config 'v': check when 'mode' needs a char config of the block and a list" },
	{ (const ubx_proto_config_t[]){ { .name = "v", .type_name = "int", .checks = UBX_CHECKS(UBX_AT_LEAST(0, .when_config = "nosuch", .when_in = UBX_VALUES("x"))) },
		  { 0 } },
		UBX_EINVALID_ARG, "config 'v': check when 'nosuch' needs a char config of the block and a list" },
};

/* The same kinds, well formed. */
static const ubx_proto_config_t good_checks[] = {
	{ .name = "n", .type_name = "long", .def = "2" },
	{ .name = "s", .type_name = "char", .def = "not a number" },
	{ .name = "mode", .type_name = "char", .checks = UBX_CHECKS(UBX_ONE_OF("a", "b")) },
	{ .name = "v", .type_name = "double", .def = "-1.5e3", .checks = UBX_CHECKS(UBX_LEN_OF("n"), UBX_NOT_ABOVE("w"), UBX_AT_LEAST(0, .when_config = "mode", .when_in = UBX_VALUES("a"))) },
	{ .name = "w", .type_name = "double", .checks = UBX_CHECKS(UBX_LEN_LIKE("v"), UBX_NOT_BELOW("v")) },
	{ .name = "pt", .type_name = "struct test_point", .checks = UBX_CHECKS(UBX_NOT_ABOVE("y", .field = "x")) },
	{ 0 },
};

/* Declarations naming what does not exist, or malformed, are refused at
 * registration with the reason; well-formed ones of the same kinds register. */
static void test_declarations(ubx_node_t *nd)
{
	ubx_proto_t p = { .name = "test/bad_checks", .kind = UBX_BLOCK_CBLOCK };
	char expected[256];

	for (size_t i = 0; i < sizeof(bad_declarations) / sizeof(bad_declarations[0]); i++) {
		const struct bad_declaration *bad = &bad_declarations[i];
		int ret;

		p.configs = bad->configs;
		ret = ubx_proto_register(nd, &p);
		snprintf(expected, sizeof(expected), "%s: %s", p.name, bad->msg);
		if (ret != bad->code || strcmp(ubx_node_last_error(nd), expected) != 0) {
			fprintf(stderr, "declaration %zu: %d \"%s\", expected %d \"%s\"\n", i, ret,
				ubx_node_last_error(nd), bad->code, expected);
			CHECK(0);
		}
		CHECK(!ubx_proto_get(nd, "test/bad_checks"));
	}
	p.name = "test/good_checks";
	p.configs = good_checks;
	CHECK_OK(ubx_proto_register(nd, &p));
	CHECK(ubx_proto_get(nd, "test/good_checks"));
}

int main(void)
{
	ubx_node_t *nd = test_node("constraint", 1);

	test_kinds(nd);
	test_declarations(nd);
	ubx_node_destroy(nd);
	printf("test_constraint: ok\n");
	return 0;
}
