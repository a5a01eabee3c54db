/* test_proto.c: the prototype registry refuses malformed prototypes (with
 * a message naming the part) and registers well-formed ones. */
#include <string.h>

#include "testutil.h"

static const ubx_proto_config_t cfgs[] = {
	{ .name = "type_name", .type_name = "char" },
	{ .name = "n", .type_name = "int", .max = 1 },
	{ .name = "gain", .type_name = "double", .max = 1 },
	{ .name = "typed", .type_config = "type_name", .len_config = "n" },
	{ 0 },
};

/* Registers a cblock with these ports and configs; returns the result and
 * checks that a refused one is not registered. */
static int try_register(ubx_node_t *nd, const char *name, const ubx_proto_port_t *ports,
	const ubx_proto_config_t *configs, const char *want_msg)
{
	static ubx_proto_t protos[16];
	static size_t used;
	ubx_proto_t *p = &protos[used++];
	int ret;

	CHECK(used <= 16);
	p->name = name;
	p->kind = UBX_BLOCK_CBLOCK;
	p->ports = ports;
	p->configs = configs;
	ret = ubx_proto_register(nd, p);
	if (ret) {
		CHECK(ret == UBX_EEXIST || ubx_proto_get(nd, name) == NULL);
		if (want_msg && !strstr(ubx_node_last_error(nd), want_msg)) {
			fprintf(stderr, "last error '%s' lacks '%s'\n", ubx_node_last_error(nd), want_msg);
			exit(1);
		}
	} else {
		CHECK(ubx_proto_get(nd, name) == p);
	}
	return ret;
}

int main(void)
{
	ubx_node_t *nd = test_node("proto", 0);
	static const ubx_proto_port_t no_dir[] = { { .name = "p" }, { 0 } };
	static const ubx_proto_port_t twice[] = { { .name = "p", .in_type_name = "int" },
		{ .name = "p", .out_type_name = "int" }, { 0 } };
	static const ubx_proto_port_t dyn_alone[] = { { .name = "p", .in_type_name = "int", .flags = UBX_PORT_DYN },
		{ 0 } };
	static const ubx_proto_port_t bad_ref[] = { { .name = "p", .in_len = 1, .type_config = "nope" }, { 0 } };
	static const ubx_proto_port_t not_char[] = { { .name = "p", .in_len = 1, .type_config = "n" }, { 0 } };
	static const ubx_proto_port_t not_int[] = { { .name = "p", .in_type_name = "int", .len_config = "gain" },
		{ 0 } };
	static const ubx_proto_port_t dyn_ref[] = { { .name = "p", .in_type_name = "int", .len_config = "typed" },
		{ 0 } };
	static const ubx_proto_port_t good[] = { { .name = "p", .in_len = 1, .type_config = "type_name", .len_config = "n", .flags = UBX_PORT_DYN },
		{ 0 } };
	static const ubx_proto_config_t no_type[] = { { .name = "c" }, { 0 } };
	static const ubx_proto_config_t min_max[] = { { .name = "c", .type_name = "int", .min = 3, .max = 2 }, { 0 } };
	static const ubx_proto_config_t dup[] = { { .name = "c", .type_name = "int" }, { .name = "c", .type_name = "int" },
		{ 0 } };
	static const ubx_proto_config_t count_bad[] = { { .name = "c", .type_name = "int", .count_config = "d" },
		{ .name = "d", .type_name = "double" }, { 0 } };
	static const ubx_proto_t iblock_bad_kind = { .name = "bad/kind", .kind = 7 };
	int err;

	CHECK_RET(nd, try_register(nd, "bad/nodir", no_dir, NULL, "port 'p': neither input nor output"), UBX_EPORT_DIR);
	CHECK_RET(nd, try_register(nd, "bad/twice", twice, NULL, "port 'p' is declared twice"), UBX_EEXIST);
	CHECK_RET(nd, try_register(nd, "bad/dyn", dyn_alone, NULL, "UBX_PORT_DYN needs"), UBX_EINVALID_ARG);
	CHECK_RET(nd, try_register(nd, "bad/ref", bad_ref, cfgs, "type_config 'nope' is not a config"), UBX_ENOCONFIG);
	CHECK_RET(nd, try_register(nd, "bad/char", not_char, cfgs, "type_config 'n' has type 'int', expected char"),
		UBX_EINVALID_TYPE);
	CHECK_RET(nd, try_register(nd, "bad/int", not_int, cfgs, "expected an integer type"), UBX_EINVALID_TYPE);
	CHECK_RET(nd, try_register(nd, "bad/dynref", dyn_ref, cfgs, "must be a plain config"), UBX_EINVALID_ARG);
	CHECK_RET(nd, try_register(nd, "bad/notype", NULL, no_type, "no type_name nor type_config"), UBX_EINVALID_ARG);
	CHECK_RET(nd, try_register(nd, "bad/minmax", NULL, min_max, "min 3 above max 2"), UBX_EINVALID_ARG);
	CHECK_RET(nd, try_register(nd, "bad/dup", NULL, dup, "config 'c' is declared twice"), UBX_EEXIST);
	CHECK_RET(nd, try_register(nd, "bad/count", NULL, count_bad, "count_config 'd'"), UBX_EINVALID_TYPE);
	CHECK_RET(nd, ubx_proto_register(nd, &iblock_bad_kind), UBX_EINVALID_ARG);

	CHECK_RET(nd, try_register(nd, "good/one", good, cfgs, NULL), UBX_OK);
	CHECK_RET(nd, try_register(nd, "good/one", good, cfgs, "already registered"), UBX_EEXIST);
	CHECK(ubx_num_protos(nd) == 1 && strcmp(ubx_proto_module(nd, ubx_proto_at(nd, 0)), "") == 0);
	CHECK(ubx_proto_at(nd, 1) == NULL && ubx_proto_get(nd, "nope") == NULL);

	/* A port or config type nobody registered: refused at block creation. */
	{
		static const ubx_proto_port_t unknown[] = { { .name = "p", .in_type_name = "struct later" }, { 0 } };
		ubx_block_t *b;

		CHECK_RET(nd, try_register(nd, "good/later", unknown, NULL, NULL), UBX_OK);
		b = ubx_block_create(nd, "good/later", "b", &err);
		CHECK(!b && err == UBX_ENOTYPE && ubx_num_blocks(nd) == 0);
		CHECK(strstr(ubx_node_last_error(nd), "port 'p': unknown type 'struct later'"));
	}
	ubx_node_destroy(nd);
	return 0;
}
