/* test_block_index.c: thousands of blocks created and removed in a mixed
 * order: ubx_block_get, ubx_block_at and the duplicate check agree with
 * what exists after every round; types and prototypes of an unloaded
 * module are gone from their lookups. */
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define N 3000

static unsigned char alive[N];
static size_t order[N], num_order; /* the living, in creation order */

static void block_name(char *buf, size_t size, size_t i)
{
	snprintf(buf, size, "%s%zu", i % 2 ? "buf" : "c", i);
}

/* Every name is found exactly when alive, as the block of that name, and
 * ubx_block_at lists the living in creation order. */
static void check_blocks(ubx_node_t *nd)
{
	size_t i;
	char name[32];

	for (i = 0; i < N; i++) {
		ubx_block_t *b;

		block_name(name, sizeof(name), i);
		b = ubx_block_get(nd, name);
		CHECK(alive[i] ? b && strcmp(b->name, name) == 0 : b == NULL);
	}
	for (i = 0; i < num_order; i++) {
		block_name(name, sizeof(name), order[i]);
		CHECK(ubx_block_at(nd, i) == ubx_block_get(nd, name));
	}
	CHECK(ubx_num_blocks(nd) == num_order && ubx_block_at(nd, num_order) == NULL);
}

static void create(ubx_node_t *nd, size_t i)
{
	char name[32];
	int err;

	block_name(name, sizeof(name), i);
	CHECK(ubx_block_create(nd, i % 2 ? "test/buffer" : "test/cblock", name, &err) != NULL && err == UBX_OK);
	CHECK(ubx_block_create(nd, "test/cblock", name, &err) == NULL && err == UBX_EEXIST);
	alive[i] = 1;
	order[num_order++] = i;
}

static void rm(ubx_node_t *nd, size_t i)
{
	char name[32];
	size_t j;

	block_name(name, sizeof(name), i);
	CHECK_RET(nd, ubx_block_rm(nd, name), UBX_OK);
	CHECK_RET(nd, ubx_block_rm(nd, name), UBX_ENOBLOCK);
	alive[i] = 0;
	for (j = 0; order[j] != i; j++)
		;
	memmove(&order[j], &order[j + 1], (--num_order - j) * sizeof(order[0]));
}

int main(void)
{
	ubx_node_t *nd = test_node("block_index", 1);
	ubx_block_t *c, *ib;
	size_t i;

	for (i = 0; i < N; i++)
		create(nd, i);
	check_blocks(nd);
	/* Connected iblocks among the removed: their ports forget them. */
	c = ubx_block_get(nd, "c0");
	ib = ubx_block_get(nd, "buf3");
	CHECK_RET(nd, ubx_port_connect_out(ubx_port_get(c, "out"), ib), UBX_OK);
	for (i = 3; i < N; i += 3)
		rm(nd, i);
	check_blocks(nd);
	CHECK(ubx_port_get(c, "out")->num_out_iblocks == 0);
	for (i = 0; i < N; i += 4)
		if (alive[i])
			rm(nd, i);
	check_blocks(nd);
	/* Re-created names go to the end of the creation order. */
	for (i = 0; i < N; i += 2)
		if (!alive[i])
			create(nd, i);
	for (i = 0; i < N; i++)
		if (alive[i] && i % 5 == 0)
			rm(nd, i);
	check_blocks(nd);
	CHECK(ubx_block_get(nd, NULL) == NULL && ubx_block_get(nd, "") == NULL && ubx_block_get(NULL, "c0") == NULL);
	ubx_node_destroy(nd);

	/* Types and prototypes follow their module: loaded, found; a failing
	 * module's are not found (it is unloaded with everything it did). */
	nd = test_node("block_index2", 1);
	CHECK(ubx_proto_get(nd, "test/cblock") != NULL && ubx_type_get(nd, "struct test_point") != NULL);
	CHECK(ubx_proto_get(nd, "test/cblockx") == NULL && ubx_type_get(nd, "struct test_poin") == NULL);
	CHECK(ubx_module_load(nd, "failmod") == UBX_EMODULE_INIT);
	CHECK(ubx_proto_get(nd, "fail/block") == NULL && ubx_type_get(nd, "struct fail_pair") == NULL);
	/* and the same names can be registered again afterwards */
	{
		static const ubx_proto_t again = { .name = "fail/block", .kind = UBX_BLOCK_CBLOCK };
		static const ubx_type_t again_type = UBX_BASIC_TYPE(double, "struct fail_pair", "");

		CHECK_RET(nd, ubx_type_register(nd, &again_type), UBX_OK);
		CHECK_RET(nd, ubx_proto_register(nd, &again), UBX_OK);
		CHECK(ubx_proto_get(nd, "fail/block") == &again && ubx_type_get(nd, "struct fail_pair") == &again_type);
		CHECK_RET(nd, ubx_proto_register(nd, &again), UBX_EEXIST);
	}
	ubx_node_destroy(nd);
	printf("test_block_index: ok\n");
	return 0;
}
