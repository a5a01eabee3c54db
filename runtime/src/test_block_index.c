/* test_block_index.c: thousands of blocks created and removed in a mixed
 * order: ubx_block_get, ubx_block_at and the duplicate check agree with
 * what exists after every round; types and prototypes of an unloaded
 * module are gone from their lookups; the strings of ports and configs. */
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
	/* Either side of a connection may go first. A cblock removed first
	 * leaves its iblocks without it (removing them later touches no freed
	 * port: ASan checks); a port connected both ways to one iblock loses
	 * both connections when the iblock goes. */
	{
		ubx_block_t *c1 = ubx_block_create(nd, "test/cblock", "side1", NULL);
		ubx_block_t *c2 = ubx_block_create(nd, "test/cblock", "side2", NULL);
		ubx_block_t *ib1 = ubx_block_create(nd, "test/buffer", "sideib1", NULL);
		ubx_block_t *ib2 = ubx_block_create(nd, "test/buffer", "sideib2", NULL);
		ubx_port_t *pt;
		char name_buf[32];

		CHECK(c1 && c2 && ib1 && ib2);
		CHECK_RET(nd, ubx_port_connect_out(ubx_port_get(c1, "out"), ib1), UBX_OK);
		CHECK_RET(nd, ubx_port_connect_in(ubx_port_get(c2, "in"), ib1), UBX_OK);
		CHECK_RET(nd, ubx_port_connect_in(ubx_port_get(c1, "in"), ib2), UBX_OK);
		pt = ubx_port_get(c2, "pt");
		CHECK_RET(nd, ubx_port_connect_in(pt, ib2), UBX_OK);
		CHECK_RET(nd, ubx_port_connect_out(pt, ib2), UBX_OK);
		CHECK_RET(nd, ubx_port_disconnect_in(pt, ib2), UBX_OK);
		CHECK_RET(nd, ubx_port_connect_in(pt, ib2), UBX_OK);
		CHECK_RET(nd, ubx_block_rm(nd, "side1"), UBX_OK);
		CHECK_RET(nd, ubx_block_rm(nd, "sideib1"), UBX_OK);
		CHECK(ubx_port_get(c2, "in")->num_in_iblocks == 0);
		CHECK_RET(nd, ubx_block_rm(nd, "sideib2"), UBX_OK);
		CHECK(pt->num_in_iblocks == 0 && pt->num_out_iblocks == 0);
		/* an active user keeps its iblock; once stopped it may go */
		ib1 = ubx_block_create(nd, "test/buffer", "sideib1", NULL);
		CHECK(ib1);
		CHECK_RET(nd, ubx_port_connect_out(ubx_port_get(c2, "out"), ib1), UBX_OK);
		CHECK_RET(nd, ubx_config_set(c2, "gain", (const double[]){ 1.0 }, 1), UBX_OK);
		CHECK_RET(nd, ubx_block_init(c2), UBX_OK);
		CHECK_RET(nd, ubx_block_start(c2), UBX_OK);
		CHECK_RET(nd, ubx_block_rm(nd, "sideib1"), UBX_EBUSY);
		CHECK(strcmp(ubx_node_last_error(nd), "sideib1: connected to side2.out, which is active") == 0);
		CHECK_RET(nd, ubx_block_stop(c2), UBX_OK);
		CHECK_RET(nd, ubx_block_rm(nd, "sideib1"), UBX_OK);
		CHECK(ubx_port_get(c2, "out")->num_out_iblocks == 0);
		/* One port fanning out to 20 iblocks (its array past 8 elements,
		 * shrinking and growing across 8 and 16), each knowing the port. */
		{
			ubx_block_t *fan[20];
			ubx_port_t *out = ubx_port_get(c2, "out");
			size_t k;

			for (k = 0; k < 20; k++) {
				snprintf(name_buf, sizeof(name_buf), "fan%zu", k);
				fan[k] = ubx_block_create(nd, "test/buffer", name_buf, NULL);
				CHECK(fan[k]);
				CHECK_RET(nd, ubx_port_connect_out(out, fan[k]), UBX_OK);
				CHECK_RET(nd, ubx_port_connect_out(out, fan[k]), UBX_EEXIST);
			}
			for (k = 0; k < 20; k += 2)
				CHECK_RET(nd, ubx_port_disconnect_out(out, fan[k]), UBX_OK);
			CHECK(out->num_out_iblocks == 10 && out->out_iblocks[0] == fan[1] && out->out_iblocks[9] == fan[19]);
			for (k = 0; k < 20; k += 2)
				CHECK_RET(nd, ubx_port_connect_out(out, fan[k]), UBX_OK);
			CHECK(out->num_out_iblocks == 20 && out->out_iblocks[19] == fan[18]);
			for (k = 0; k < 20; k++) {
				snprintf(name_buf, sizeof(name_buf), "fan%zu", k);
				CHECK_RET(nd, ubx_block_rm(nd, name_buf), UBX_OK);
			}
			CHECK(out->num_out_iblocks == 0);
		}
		/* left connected (c2.out -> ib2) for the node's teardown to free */
		ib2 = ubx_block_create(nd, "test/buffer", "sideib2", NULL);
		CHECK(ib2);
		CHECK_RET(nd, ubx_block_cleanup(c2), UBX_OK);
		CHECK_RET(nd, ubx_port_connect_out(ubx_port_get(c2, "out"), ib2), UBX_OK);
	}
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

	/* Names and docs: a prototype's ports and configs share the
	 * prototype's strings (memory per block), NAME<i> of a count_config and
	 * what the block adds are copies that outlive the caller's buffers. */
	nd = test_node("block_index3", 1);
	{
		const ubx_proto_t *proto = ubx_proto_get(nd, "test/cblock");
		ubx_block_t *x = ubx_block_create(nd, "test/cblock", "x", NULL);
		const int two = 2;
		char buf[32];

		CHECK(proto && x);
		CHECK(ubx_port_get(x, "in")->name == proto->ports[0].name);
		CHECK(ubx_port_get(x, "in")->doc == proto->ports[0].doc);
		CHECK(ubx_config_get(x, "gain")->name == proto->configs[0].name);
		CHECK_RET(nd, ubx_config_set(x, "num_extra", &two, 1), UBX_OK);
		CHECK(ubx_config_get(x, "extra0") && ubx_config_get(x, "extra1") && !ubx_config_get(x, "extra2"));
		CHECK(strcmp(ubx_config_get(x, "extra1")->doc, "repeated") == 0);
		snprintf(buf, sizeof(buf), "mine");
		CHECK_RET(nd, ubx_port_add(x, buf, buf, "double", 1, NULL, 0), UBX_OK);
		CHECK_RET(nd, ubx_config_add(x, buf, buf, "int", 0, 1, 0), UBX_OK);
		snprintf(buf, sizeof(buf), "other");
		CHECK(ubx_port_get(x, "mine") && strcmp(ubx_port_get(x, "mine")->doc, "mine") == 0);
		CHECK(ubx_config_get(x, "mine") && strcmp(ubx_config_get(x, "mine")->doc, "mine") == 0);
		CHECK_RET(nd, ubx_port_rm(x, "mine"), UBX_OK);
		CHECK_RET(nd, ubx_config_rm(x, "mine"), UBX_OK);
		CHECK_RET(nd, ubx_config_set(x, "num_extra", (const int[]){ 0 }, 1), UBX_OK);
		CHECK(!ubx_config_get(x, "extra0"));
	}
	ubx_node_destroy(nd);
	printf("test_block_index: ok\n");
	return 0;
}
