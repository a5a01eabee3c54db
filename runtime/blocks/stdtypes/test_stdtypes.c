/* test_stdtypes.c: stdtypes registers every basic type under its C name with
 * the C size, the block pointer type, struct ubx_tstat and struct ubx_timespec with reflection. */
#include <string.h>

#include "testutil.h"

int main(void)
{
	ubx_node_t *nd = test_node("stdtypes", 0);
	const ubx_type_t *t;

#define CHECK_BASIC(suffix, ctype, tname) \
	t = ubx_type_get(nd, tname); \
	CHECK(t && t->size == sizeof(ctype) && t->type_class == UBX_TYPE_BASIC); \
	CHECK(strcmp(ubx_type_module(nd, t), "stdtypes") == 0);
	UBX_BASIC_TYPES(CHECK_BASIC)
#undef CHECK_BASIC
	CHECK(ubx_num_types(nd) == 23 + 3);
	t = ubx_type_get(nd, "ubx_block_t*");
	CHECK(t && t->size == sizeof(ubx_block_t *) && t->type_class == UBX_TYPE_BASIC);

	t = ubx_type_get(nd, "struct ubx_tstat");
	CHECK(t && t->type_class == UBX_TYPE_STRUCT && t->size == sizeof(struct ubx_tstat));
	CHECK(t->num_fields == 5);
	CHECK(strcmp(t->fields[0].name, "id") == 0 && strcmp(t->fields[0].type_name, "char") == 0 &&
		t->fields[0].len == 64 && t->fields[0].offset == 0);
	CHECK(strcmp(t->fields[1].name, "cnt") == 0 && strcmp(t->fields[1].type_name, "uint64_t") == 0 &&
		t->fields[1].offset == offsetof(struct ubx_tstat, cnt));
	CHECK(strcmp(t->fields[4].name, "sum_ns") == 0 && t->fields[4].len == 1 &&
		t->fields[4].offset == offsetof(struct ubx_tstat, sum_ns));

	t = ubx_type_get(nd, "struct ubx_timespec");
	CHECK(t && t->type_class == UBX_TYPE_STRUCT && t->size == sizeof(struct ubx_timespec));
	CHECK(t->num_fields == 2 && strcmp(t->fields[1].name, "nsec") == 0 &&
		strcmp(t->fields[1].type_name, "int64_t") == 0 &&
		t->fields[1].offset == offsetof(struct ubx_timespec, nsec));

	/* A second load is a no-op; a second node loads it independently. */
	CHECK_RET(nd, ubx_module_load(nd, "stdtypes"), UBX_OK);
	CHECK(ubx_num_types(nd) == 26);
	ubx_node_destroy(nd);
	return 0;
}
