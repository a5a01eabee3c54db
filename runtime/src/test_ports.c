/* test_ports.c: typed ports and connections through real iblocks: refused
 * mismatches, write fan-out, read from the first iblock with data. */
#include <string.h>

#include "testutil.h"

static ubx_block_t *cblock(ubx_node_t *nd, const char *name)
{
	const double gain = 2;
	int err;
	ubx_block_t *b = ubx_block_create(nd, "test/cblock", name, &err);

	CHECK(b);
	CHECK_RET(nd, ubx_config_set(b, "gain", &gain, 1), UBX_OK);
	return b;
}

/* An active test/buffer of one element of type. */
static ubx_block_t *buffer(ubx_node_t *nd, const char *name, const char *type)
{
	int err;
	ubx_block_t *i = ubx_block_create(nd, "test/buffer", name, &err);

	CHECK(i);
	CHECK_RET(nd, ubx_config_set(i, "type_name", type, strlen(type)), UBX_OK);
	CHECK_RET(nd, ubx_block_init(i), UBX_OK);
	CHECK_RET(nd, ubx_block_start(i), UBX_OK);
	return i;
}

static void start(ubx_node_t *nd, ubx_block_t *b)
{
	CHECK_RET(nd, ubx_block_init(b), UBX_OK);
	CHECK_RET(nd, ubx_block_start(b), UBX_OK);
}

static void test_refused(ubx_node_t *nd)
{
	ubx_block_t *a = cblock(nd, "ra"), *b = cblock(nd, "rb");
	ubx_block_t *i = buffer(nd, "ri", "double");
	long len3 = 3;

	CHECK_RET(nd, ubx_config_set(b, "data_len", &len3, 1), UBX_OK);
	CHECK_RET(nd, ubx_ports_connect(ubx_port_get(a, "out"), ubx_port_get(b, "pt"), i), UBX_EINVALID_TYPE);
	CHECK(strstr(ubx_node_last_error(nd), "ra.out (double) to rb.pt (struct test_point): type mismatch"));
	CHECK_RET(nd, ubx_ports_connect(ubx_port_get(a, "out"), ubx_port_get(b, "vin"), i), UBX_EPORT_LEN);
	CHECK(strstr(ubx_node_last_error(nd), "(double[1]) to rb.vin (double[3]): length mismatch"));
	CHECK_RET(nd, ubx_ports_connect(ubx_port_get(a, "in"), ubx_port_get(b, "in"), i), UBX_EPORT_DIR);
	CHECK_RET(nd, ubx_ports_connect(ubx_port_get(a, "out"), ubx_port_get(b, "out"), i), UBX_EPORT_DIR);
	CHECK_RET(nd, ubx_port_connect_out(ubx_port_get(a, "in"), i), UBX_EPORT_DIR);
	CHECK_RET(nd, ubx_port_connect_in(ubx_port_get(a, "out"), i), UBX_EPORT_DIR);
	CHECK_RET(nd, ubx_port_connect_out(ubx_port_get(a, "out"), b), UBX_EWRONG_KIND);
	/* Refused connections leave nothing behind. */
	CHECK(ubx_port_get(a, "out")->num_out_iblocks == 0 && ubx_port_get(b, "vin")->num_in_iblocks == 0);

	CHECK_RET(nd, ubx_ports_connect(ubx_port_get(a, "out"), ubx_port_get(b, "in"), i), UBX_OK);
	CHECK_RET(nd, ubx_port_connect_out(ubx_port_get(a, "out"), i), UBX_EEXIST);
	CHECK_RET(nd, ubx_ports_connect(ubx_port_get(a, "out"), ubx_port_get(b, "in"), i), UBX_EEXIST);

	/* Not while the port's block is active. */
	start(nd, a);
	CHECK_RET(nd, ubx_port_disconnect_out(ubx_port_get(a, "out"), i), UBX_EINVALID_STATE);
	CHECK_RET(nd, ubx_port_connect_in(ubx_port_get(a, "in"), i), UBX_EINVALID_STATE);
	/* An iblock connected to an active block's port cannot go. */
	CHECK_RET(nd, ubx_block_stop(i), UBX_OK);
	CHECK_RET(nd, ubx_block_cleanup(i), UBX_OK);
	CHECK_RET(nd, ubx_block_rm(nd, "ri"), UBX_EBUSY);
	CHECK_RET(nd, ubx_block_stop(a), UBX_OK);
	/* Otherwise removing it disconnects it everywhere. */
	CHECK_RET(nd, ubx_block_rm(nd, "ri"), UBX_OK);
	CHECK(ubx_port_get(a, "out")->num_out_iblocks == 0 && ubx_port_get(b, "in")->num_in_iblocks == 0);
	CHECK_RET(nd, ubx_port_disconnect_out(ubx_port_get(a, "out"), b), UBX_ENOENT);
}

static void test_fan_out_and_first_with_data(ubx_node_t *nd)
{
	ubx_block_t *src = cblock(nd, "src"), *dst = cblock(nd, "dst");
	ubx_block_t *i1 = buffer(nd, "i1", "double"), *i2 = buffer(nd, "i2", "double");
	ubx_port_t *out = ubx_port_get(src, "out"), *in = ubx_port_get(dst, "in");
	ubx_port_t *vin = ubx_port_get(dst, "vin");
	double v = 1.5, r = 0;
	double many[2] = { 7, 8 };

	CHECK_RET(nd, ubx_port_connect_out(out, i1), UBX_OK);
	CHECK_RET(nd, ubx_port_connect_out(out, i2), UBX_OK);
	CHECK_RET(nd, ubx_port_connect_in(in, i1), UBX_OK);
	CHECK_RET(nd, ubx_port_connect_in(in, i2), UBX_OK);

	/* Nothing written yet. */
	CHECK(ubx_port_read(in, &r, 1) == 0);
	/* One write reaches both iblocks: two reads take one each, in order. */
	ubx_port_write(out, &v, 1);
	CHECK(out->stat_writes == 1);
	CHECK(ubx_port_read(in, &r, 1) == 1 && r == 1.5);
	r = 0;
	CHECK(ubx_port_read(in, &r, 1) == 1 && r == 1.5);
	CHECK(ubx_port_read(in, &r, 1) == 0);
	/* Only i2 has data: the read passes over i1. */
	CHECK_RET(nd, ubx_port_connect_out(vin, i2), UBX_EPORT_DIR);
	CHECK_RET(nd, ubx_port_disconnect_out(out, i1), UBX_OK);
	v = 2.5;
	ubx_port_write(out, &v, 1);
	CHECK(ubx_port_read(in, &r, 1) == 1 && r == 2.5);
	CHECK(ubx_port_read(in, &r, 1) == 0);
	/* An iblock that is not active is passed over on write and read. */
	CHECK_RET(nd, ubx_block_stop(i2), UBX_OK);
	ubx_port_write(out, &v, 1);
	CHECK(ubx_port_read(in, &r, 1) == 0);
	CHECK_RET(nd, ubx_block_start(i2), UBX_OK);
	/* Writes never exceed the port's length. */
	ubx_port_write(out, many, 2);
	CHECK(ubx_port_read(in, many + 1, 2) == 1 && many[1] == 7);
	/* Wrong directions. */
	CHECK(ubx_port_read(out, &r, 1) == UBX_EPORT_DIR);
	ubx_port_write(in, &v, 1); /* ignored */
	CHECK(ubx_port_read(in, &r, 1) == 0);
}

/* Two iblocks holding different values: a read takes the first iblock's
 * (in the order they were connected), the next read the second's. Written
 * by two sources so that the order of the reads is observable. */
static void test_first_iblock_first(ubx_node_t *nd)
{
	ubx_block_t *sa = cblock(nd, "fa"), *sb = cblock(nd, "fb"), *dst = cblock(nd, "fdst");
	ubx_block_t *i1 = buffer(nd, "fi1", "double"), *i2 = buffer(nd, "fi2", "double");
	ubx_port_t *in = ubx_port_get(dst, "in");
	double one = 1, two = 2, r = 0;

	CHECK_RET(nd, ubx_port_connect_out(ubx_port_get(sa, "out"), i1), UBX_OK);
	CHECK_RET(nd, ubx_port_connect_out(ubx_port_get(sb, "out"), i2), UBX_OK);
	CHECK_RET(nd, ubx_port_connect_in(in, i1), UBX_OK);
	CHECK_RET(nd, ubx_port_connect_in(in, i2), UBX_OK);
	/* Written in the other order: the read order follows the connections. */
	ubx_port_write(ubx_port_get(sb, "out"), &two, 1);
	ubx_port_write(ubx_port_get(sa, "out"), &one, 1);
	CHECK(ubx_port_read(in, &r, 1) == 1 && r == 1);
	CHECK(ubx_port_read(in, &r, 1) == 1 && r == 2);
	CHECK(ubx_port_read(in, &r, 1) == 0);
}

/* src.out -> a -> mid.in, mid.out = gain * in -> b -> dst.in */
static void test_step_chain(ubx_node_t *nd)
{
	ubx_block_t *src = cblock(nd, "csrc"), *mid = cblock(nd, "cmid"), *dst = cblock(nd, "cdst");
	ubx_block_t *a = buffer(nd, "ca", "double"), *b = buffer(nd, "cb", "double");
	double v = 3, r = 0;

	CHECK_RET(nd, ubx_ports_connect(ubx_port_get(src, "out"), ubx_port_get(mid, "in"), a), UBX_OK);
	CHECK_RET(nd, ubx_ports_connect(ubx_port_get(mid, "out"), ubx_port_get(dst, "in"), b), UBX_OK);
	start(nd, mid);
	ubx_port_write(ubx_port_get(src, "out"), &v, 1);
	CHECK_RET(nd, ubx_cblock_step(mid), UBX_OK);
	CHECK(ubx_port_read(ubx_port_get(dst, "in"), &r, 1) == 1 && r == 6);
	CHECK(ubx_port_get(mid, "in")->stat_reads == 1 && ubx_port_get(mid, "out")->stat_writes == 1);
	/* No new input: mid writes nothing. */
	CHECK_RET(nd, ubx_cblock_step(mid), UBX_OK);
	CHECK(ubx_port_read(ubx_port_get(dst, "in"), &r, 1) == 0);
}

/* block.h's ubx_port_write handles a port without iblocks itself and
 * agrees with the library's (called as (ubx_port_write), no macro): a
 * write is counted on an output, not on an input nor without a buffer. */
static void test_unconnected_write(ubx_node_t *nd)
{
	ubx_block_t *b = cblock(nd, "unconn");
	ubx_port_t *out = ubx_port_get(b, "out"), *in = ubx_port_get(b, "in");
	double v = 1;

	CHECK(out->num_out_iblocks == 0 && out->stat_writes == 0);
	ubx_port_write(out, &v, 1);
	(ubx_port_write)(out, &v, 1);
	CHECK(out->stat_writes == 2);
	ubx_port_write(out, NULL, 1);
	(ubx_port_write)(out, NULL, 1);
	ubx_port_write(in, &v, 1);
	(ubx_port_write)(in, &v, 1);
	ubx_port_write(NULL, &v, 1);
	(ubx_port_write)(NULL, &v, 1);
	CHECK(out->stat_writes == 2 && in->stat_writes == 0);
}

static void test_own_ports(ubx_node_t *nd)
{
	ubx_block_t *b = cblock(nd, "own");
	ubx_block_t *i = buffer(nd, "owni", "int");
	ubx_port_t *p;

	CHECK_RET(nd, ubx_port_add(b, "extra", "mine", "int", 2, NULL, 0), UBX_OK);
	p = ubx_port_get(b, "extra");
	CHECK(p && p->in_type == ubx_type_get(nd, "int") && p->in_len == 2 && !p->out_type);
	CHECK_RET(nd, ubx_port_add(b, "extra", "", "int", 1, NULL, 0), UBX_EEXIST);
	CHECK_RET(nd, ubx_port_add(b, "bad", "", "no such type", 1, NULL, 0), UBX_ENOTYPE);
	CHECK_RET(nd, ubx_port_add(b, "none", "", NULL, 0, NULL, 0), UBX_EINVALID_ARG);
	CHECK_RET(nd, ubx_port_rm(b, "in"), UBX_EINVALID_ARG);
	CHECK_RET(nd, ubx_port_connect_in(p, i), UBX_OK);
	CHECK_RET(nd, ubx_port_rm(b, "extra"), UBX_EBUSY);
	CHECK_RET(nd, ubx_port_disconnect_in(p, i), UBX_OK);
	CHECK_RET(nd, ubx_port_rm(b, "extra"), UBX_OK);
	CHECK(!ubx_port_get(b, "extra"));
	CHECK_RET(nd, ubx_port_rm(b, "extra"), UBX_ENOPORT);
}

int main(void)
{
	ubx_node_t *nd = test_node("ports", 1);

	test_refused(nd);
	test_fan_out_and_first_with_data(nd);
	test_first_iblock_first(nd);
	test_step_chain(nd);
	test_unconnected_write(nd);
	test_own_ports(nd);
	ubx_node_destroy(nd);
	return 0;
}
