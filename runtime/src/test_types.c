/* test_types.c: the type registry and struct reflection, with stdtypes and
 * testmod loaded for real (stdtypes' own types: blocks/stdtypes). */
#include <string.h>

#include <ubx/block.h>

#include "testutil.h"

struct pair {
	int a;
	double b[3];
};

static const ubx_field_t pair_fields[] = {
	UBX_FIELD(struct pair, a, "int"),
	UBX_FIELD_ARRAY(struct pair, b, "double"),
};

static const ubx_field_t bad_fields[] = {
	UBX_FIELD(struct pair, a, "no such type"),
};

static const ubx_field_t nameless_fields[] = { { .type_name = "int", .len = 1 } };
static const ubx_field_t empty_fields[] = { { .name = "a", .type_name = "int", .len = 0 } };
static const ubx_field_t past_end_fields[] = { { .name = "b", .type_name = "double", .offset = sizeof(struct pair), .len = 1 } };
static const ubx_field_t too_long_fields[] = { { .name = "b", .type_name = "double", .offset = offsetof(struct pair, b), .len = 4 } };
/* The array filling the struct to its last byte fits. */
static const ubx_field_t filling_fields[] = { { .name = "b", .type_name = "double", .offset = 0, .len = sizeof(struct pair) / sizeof(double) } };

/* Each malformed type is refused with the code and message; none registers. */
static void test_bad_types(ubx_node_t *nd)
{
	static const struct {
		ubx_type_t type;
		int code;
		const char *msg;
	} bad[] = {
		{ { .name = "struct s", .type_class = UBX_TYPE_STRUCT, .size = sizeof(struct pair), .num_fields = 1 },
			UBX_EINVALID_ARG, "type 'struct s': num_fields without fields" },
		{ UBX_STRUCT_TYPE(struct pair, "struct s", nameless_fields, ""), UBX_EINVALID_ARG,
			"type 'struct s': field 0 needs a name, a type and a len >= 1" },
		{ UBX_STRUCT_TYPE(struct pair, "struct s", empty_fields, ""), UBX_EINVALID_ARG,
			"type 'struct s': field 0 needs a name, a type and a len >= 1" },
		{ UBX_STRUCT_TYPE(struct pair, "struct s", past_end_fields, ""), UBX_EINVALID_ARG,
			"type 'struct s': field 'b' lies outside its 32 bytes" },
		{ UBX_STRUCT_TYPE(struct pair, "struct s", too_long_fields, ""), UBX_EINVALID_ARG,
			"type 'struct s': field 'b' lies outside its 32 bytes" },
		{ { .name = "t", .type_class = UBX_TYPE_BASIC, .size = 0 }, UBX_EINVALID_ARG,
			"type 't': needs a name, a size and a class" },
		{ { .name = "t", .type_class = 7, .size = 4 }, UBX_EINVALID_ARG, "type 't': needs a name, a size and a class" },
		{ { .name = "", .type_class = UBX_TYPE_BASIC, .size = 4 }, UBX_EINVALID_ARG,
			"type '': needs a name, a size and a class" },
		{ { .type_class = UBX_TYPE_BASIC, .size = 4 }, UBX_EINVALID_ARG,
			"type '(null)': needs a name, a size and a class" },
	};
	static const ubx_type_t filling = UBX_STRUCT_TYPE(struct pair, "struct filling", filling_fields, "");

	CHECK(sizeof(struct pair) == 32); /* the messages give it */
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		int ret = ubx_type_register(nd, &bad[i].type);

		if (ret != bad[i].code || strcmp(ubx_node_last_error(nd), bad[i].msg) != 0) {
			fprintf(stderr, "type %zu: %d \"%s\", expected %d \"%s\"\n", i, ret, ubx_node_last_error(nd),
				bad[i].code, bad[i].msg);
			CHECK(0);
		}
		CHECK(!bad[i].type.name || ubx_type_get(nd, bad[i].type.name) == NULL);
	}
	CHECK_RET(nd, ubx_type_register(nd, NULL), UBX_EINVALID_ARG);
	CHECK(strcmp(ubx_node_last_error(nd), "type '(null)': needs a name, a size and a class") == 0);
	CHECK_RET(nd, ubx_type_register(nd, &filling), UBX_OK);
}

int main(void)
{
	ubx_node_t *nd = test_node("types", 1);
	const ubx_type_t *t;
	static const ubx_type_t pair = UBX_STRUCT_TYPE(struct pair, "struct pair", pair_fields, "");
	static const ubx_type_t bad = UBX_STRUCT_TYPE(struct pair, "struct bad", bad_fields, "");
	static const ubx_type_t dup = UBX_BASIC_TYPE(int, "int", "");
	size_t i, n;

	/* Registering: a struct of registered types works, outside a module. */
	CHECK_RET(nd, ubx_type_register(nd, &pair), UBX_OK);
	t = ubx_type_get(nd, "struct pair");
	CHECK(t == &pair && strcmp(ubx_type_module(nd, t), "") == 0);
	CHECK(t->fields[1].len == 3 && t->fields[1].offset == offsetof(struct pair, b));
	CHECK_RET(nd, ubx_type_register(nd, &pair), UBX_EEXIST);
	CHECK_RET(nd, ubx_type_register(nd, &dup), UBX_EEXIST);
	CHECK_RET(nd, ubx_type_register(nd, &bad), UBX_ENOTYPE);
	CHECK(strstr(ubx_node_last_error(nd), "no such type") != NULL);
	CHECK(ubx_type_get(nd, "struct bad") == NULL);
	CHECK(ubx_type_get(nd, "struct nope") == NULL);

	test_bad_types(nd);

	/* Iteration sees each type once. */
	n = ubx_num_types(nd);
	for (i = 0; i < n; i++)
		CHECK(ubx_type_get(nd, ubx_type_at(nd, i)->name) == ubx_type_at(nd, i));
	CHECK(ubx_type_at(nd, n) == NULL);

	/* Error messages come from the table. */
	CHECK(strcmp(ubx_strerror(UBX_EINVALID_STATE), "invalid state for this operation") == 0);
	CHECK(strcmp(ubx_strerror(UBX_EOVERFLOW), "value does not fit") == 0);
	CHECK(strcmp(ubx_strerror(UBX__ERR_END), "unknown error") == 0);
	CHECK(strcmp(ubx_strerror(12345), "unknown error") == 0);

	ubx_node_destroy(nd);
	return 0;
}
