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
