/* test_module.c: loading modules by import name along the module path,
 * and the failures: unknown module, no entry point, an init that fails
 * after registering (nothing may remain). */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

int main(void)
{
	ubx_node_t *nd = test_node("module", 0);
	char path[PATH_MAX], byfile[PATH_MAX + 8];
	size_t types, protos, mods;
	ubx_node_t *bare;
	int err;

	/* The test directory was prepended; UBX_MODULES comes next. */
	CHECK(strcmp(ubx_node_module_dir(nd, 0), UBX_TESTMOD_DIR) == 0);
	CHECK(ubx_node_num_module_dirs(nd) >= 2 && ubx_node_module_dir(nd, ubx_node_num_module_dirs(nd)) == NULL);
	CHECK(getenv("UBX_MODULES") && strcmp(ubx_node_module_dir(nd, 1), getenv("UBX_MODULES")) == 0);

	CHECK(ubx_num_modules(nd) == 1 && strcmp(ubx_module_name(nd, 0), "stdtypes") == 0);
	types = ubx_num_types(nd);
	protos = ubx_num_protos(nd);

	CHECK_RET(nd, ubx_module_find(nd, "testmod", path, sizeof(path)), UBX_OK);
	snprintf(byfile, sizeof(byfile), "%s/testmod.so", UBX_TESTMOD_DIR);
	CHECK(strcmp(path, byfile) == 0);
	CHECK_RET(nd, ubx_module_find(nd, "testmod", path, 4), UBX_EOVERFLOW);
	CHECK_RET(nd, ubx_module_find(nd, "no_such_module", path, sizeof(path)), UBX_EMODULE_NOTFOUND);

	CHECK_RET(nd, ubx_module_load(nd, "no_such_module"), UBX_EMODULE_NOTFOUND);
	CHECK(strstr(ubx_node_last_error(nd), "module 'no_such_module' not found") != NULL);
	CHECK_RET(nd, ubx_module_load(nd, "/no/such/file.so"), UBX_EMODULE_NOTFOUND);
	CHECK_RET(nd, ubx_module_load(nd, "noinit"), UBX_EMODULE_LOAD);
	CHECK(strstr(ubx_node_last_error(nd), "exports no ubx_module_init") != NULL);

	/* failmod registers a type and a prototype, then fails. */
	CHECK_RET(nd, ubx_module_load(nd, "failmod"), UBX_EMODULE_INIT);
	CHECK(strstr(ubx_node_last_error(nd), "module 'failmod': init failed") != NULL);
	CHECK(!ubx_type_get(nd, "struct fail_pair") && !ubx_proto_get(nd, "fail/block"));
	CHECK(ubx_num_types(nd) == types && ubx_num_protos(nd) == protos && ubx_num_modules(nd) == 1);

	CHECK_RET(nd, ubx_module_load(nd, "testmod"), UBX_OK);
	mods = ubx_num_modules(nd);
	CHECK(mods == 2 && ubx_proto_get(nd, "test/cblock") && ubx_type_get(nd, "struct test_point"));
	CHECK(strcmp(ubx_proto_module(nd, ubx_proto_get(nd, "test/cblock")), "testmod") == 0);
	CHECK(strcmp(ubx_type_module(nd, ubx_type_get(nd, "struct test_point")), "testmod") == 0);
	/* Again, by name or by file: a no-op. */
	CHECK_RET(nd, ubx_module_load(nd, "testmod"), UBX_OK);
	CHECK_RET(nd, ubx_module_load(nd, byfile), UBX_OK);
	CHECK(ubx_num_modules(nd) == mods);

	/* A module whose types need another module's: refused whole. */
	bare = ubx_node_create("module-bare", &err);
	CHECK(bare);
	CHECK_RET(bare, ubx_node_add_module_dir(bare, UBX_TESTMOD_DIR), UBX_OK);
	CHECK_RET(bare, ubx_module_load(bare, "testmod"), UBX_EMODULE_INIT);
	CHECK(strstr(ubx_node_last_error(bare), "module 'testmod': init failed: type 'struct test_point': field 'x' "
						"has unregistered type 'double'") != NULL);
	CHECK(ubx_num_types(bare) == 0 && ubx_num_protos(bare) == 0 && ubx_num_modules(bare) == 0);
	/* Nodes are independent: the same module loads in both. */
	CHECK_RET(bare, ubx_module_load(bare, "stdtypes"), UBX_OK);
	CHECK_RET(bare, ubx_module_load(bare, "testmod"), UBX_OK);
	ubx_node_destroy(bare);

	/* A module may load what it needs from its init; what it registers
	 * after that is still its own. */
	bare = ubx_node_create("module-dep", &err);
	CHECK(bare);
	CHECK_RET(bare, ubx_node_add_module_dir(bare, UBX_TESTMOD_DIR), UBX_OK);
	CHECK_RET(bare, ubx_module_load(bare, "depmod"), UBX_OK);
	CHECK(ubx_num_modules(bare) == 2 && strcmp(ubx_module_name(bare, 0), "depmod") == 0);
	CHECK(strcmp(ubx_type_module(bare, ubx_type_get(bare, "struct dep_pair")), "depmod") == 0);
	CHECK(strcmp(ubx_type_module(bare, ubx_type_get(bare, "int")), "stdtypes") == 0);
	ubx_node_destroy(bare);

	CHECK(ubx_node_create("", &err) == NULL && err == UBX_EINVALID_ARG);
	CHECK(strcmp(ubx_node_name(nd), "") != 0);
	ubx_node_destroy(nd);
	ubx_node_destroy(NULL);
	return 0;
}
