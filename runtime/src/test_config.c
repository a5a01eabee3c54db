/* test_config.c: config bounds, const configs while active, required ones
 * at init, the declarative dynamics and on_config's restore on failure. */
#include <string.h>

#include "testutil.h"

static ubx_block_t *new_block(ubx_node_t *nd, const char *name)
{
	int err;
	ubx_block_t *b = ubx_block_create(nd, "test/cblock", name, &err);

	CHECK(b && err == UBX_OK);
	return b;
}

static void set_long(ubx_node_t *nd, ubx_block_t *b, const char *name, long v, int want)
{
	CHECK_RET(nd, ubx_config_set(b, name, &v, 1), want);
}

static void set_int(ubx_node_t *nd, ubx_block_t *b, const char *name, int v, int want)
{
	CHECK_RET(nd, ubx_config_set(b, name, &v, 1), want);
}

static void set_str(ubx_node_t *nd, ubx_block_t *b, const char *name, const char *s, int want)
{
	CHECK_RET(nd, ubx_config_set(b, name, s, strlen(s)), want);
}

static void test_bounds_and_const(ubx_node_t *nd)
{
	ubx_block_t *b = new_block(nd, "bounds");
	const double two[2] = { 1, 2 }, gain = 3, gain2 = 4;
	const double *pg, *pg_before;
	const void *ptr;
	const int mode = 1, mode2 = 2;
	const int *pm;

	CHECK_RET(nd, ubx_config_set(b, "nope", &gain, 1), UBX_ENOCONFIG);
	CHECK(strstr(ubx_node_last_error(nd), "no config 'nope'") != NULL);
	CHECK_RET(nd, ubx_config_set(b, "gain", two, 2), UBX_ECONFIG_LEN);
	CHECK(strstr(ubx_node_last_error(nd), "'gain': 2 elements, expected 1..1") != NULL);
	CHECK_RET(nd, ubx_config_set(b, "gain", NULL, 0), UBX_ECONFIG_LEN);
	CHECK(ubx_config_data(b, "gain", "double", &ptr) == 0 && ptr == NULL);
	CHECK_RET(nd, ubx_config_set(b, "gain", &gain, 1), UBX_OK);
	CHECK(ubx_config_data(b, "gain", "double", &ptr) == 1 && *(const double *)ptr == 3);
	CHECK(ubx_config_data(b, "gain", "int", &ptr) == UBX_EINVALID_TYPE);
	CHECK(ubx_config_data(b, "nope", NULL, &ptr) == UBX_ENOCONFIG);
	CHECK(ubx_config_get_double(b, "gain", &pg) == 1 && *pg == 3);
	CHECK(ubx_config_get_int(b, "gain", &pm) == UBX_EINVALID_TYPE && pm == NULL);

	/* const: settable before start, refused while active, unchanged. */
	CHECK_RET(nd, ubx_config_set(b, "mode", &mode, 1), UBX_OK);
	CHECK_RET(nd, ubx_block_init(b), UBX_OK);
	CHECK_RET(nd, ubx_config_set(b, "mode", &mode, 1), UBX_OK);
	CHECK_RET(nd, ubx_block_start(b), UBX_OK);
	CHECK_RET(nd, ubx_config_set(b, "mode", &mode2, 1), UBX_ECONFIG_CONST);
	CHECK(ubx_config_get_int(b, "mode", &pm) == 1 && *pm == 1);
	/* Non-const while active: copied in place, pointers stay valid. */
	ubx_config_get_double(b, "gain", &pg_before);
	CHECK_RET(nd, ubx_config_set(b, "gain", &gain2, 1), UBX_OK);
	CHECK(ubx_config_get_double(b, "gain", &pg) == 1 && pg == pg_before && *pg == 4);
	/* Configs that shape the block are fixed after preinit. */
	set_long(nd, b, "data_len", 2, UBX_EINVALID_STATE);
	CHECK_RET(nd, ubx_block_stop(b), UBX_OK);
	set_long(nd, b, "data_len", 2, UBX_EINVALID_STATE);
	CHECK_RET(nd, ubx_block_cleanup(b), UBX_OK);
	set_long(nd, b, "data_len", 2, UBX_OK);
	CHECK_RET(nd, ubx_block_rm(nd, "bounds"), UBX_OK);
}

static void test_len_config(ubx_node_t *nd)
{
	ubx_block_t *b = new_block(nd, "len");
	const double vec[3] = { 1, 2, 3 }, gain = 1;
	ubx_config_t *c = ubx_config_get(b, "vec");
	ubx_port_t *vin = ubx_port_get(b, "vin");
	const long *dl;

	CHECK(c && c->max == 0 && vin && vin->in_len == 1);
	set_long(nd, b, "data_len", 2, UBX_OK);
	CHECK(c->max == 2 && vin->in_len == 2);
	CHECK_RET(nd, ubx_config_set(b, "vec", vec, 3), UBX_ECONFIG_LEN);
	CHECK_RET(nd, ubx_config_set(b, "vec", vec, 2), UBX_OK);
	/* A length below 1 is refused and changes nothing. */
	set_long(nd, b, "data_len", 0, UBX_ECONFIG_VALUE);
	CHECK(ubx_config_get_long(b, "data_len", &dl) == 1 && *dl == 2 && c->max == 2);
	/* Lowering the bound after the value was set: init catches it. */
	set_long(nd, b, "data_len", 1, UBX_OK);
	CHECK(c->max == 1 && vin->in_len == 1);
	CHECK_RET(nd, ubx_config_set(b, "gain", &gain, 1), UBX_OK);
	CHECK_RET(nd, ubx_block_init(b), UBX_ECONFIG_LEN);
	CHECK(strstr(ubx_node_last_error(nd), "'vec': 2 elements, expected 0..1") != NULL);
	CHECK_RET(nd, ubx_block_rm(nd, "len"), UBX_OK);
}

static void test_count_config(ubx_node_t *nd)
{
	ubx_block_t *b = new_block(nd, "count");
	const int v = 7;
	const int *pv;

	CHECK(ubx_config_get(b, "extra0") && !ubx_config_get(b, "extra1") && !ubx_config_get(b, "extra"));
	CHECK_RET(nd, ubx_config_set(b, "extra0", &v, 1), UBX_OK);
	set_int(nd, b, "num_extra", 3, UBX_OK);
	CHECK(ubx_config_get(b, "extra0") && ubx_config_get(b, "extra1") && ubx_config_get(b, "extra2"));
	CHECK(!ubx_config_get(b, "extra3"));
	CHECK(ubx_config_get_int(b, "extra0", &pv) == 1 && *pv == 7); /* kept */
	CHECK(ubx_config_get(b, "extra2")->max == 1 && ubx_config_get(b, "extra2")->dynamic == 0);
	set_int(nd, b, "num_extra", 1, UBX_OK);
	CHECK(ubx_config_get(b, "extra0") && !ubx_config_get(b, "extra1") && !ubx_config_get(b, "extra2"));
	set_int(nd, b, "num_extra", 0, UBX_OK);
	CHECK(!ubx_config_get(b, "extra0"));
	set_int(nd, b, "num_extra", -1, UBX_ECONFIG_VALUE);
	set_int(nd, b, "num_extra", 100000, UBX_ECONFIG_VALUE);
	CHECK(!ubx_config_get(b, "extra0"));
	CHECK_RET(nd, ubx_block_rm(nd, "count"), UBX_OK);
}

static void test_type_config(ubx_node_t *nd)
{
	ubx_block_t *b = new_block(nd, "typed");
	ubx_block_t *buf;
	ubx_config_t *value;
	ubx_port_t *dyn;
	const int ints[2] = { 5, 6 };
	const char *s;
	int err;

	CHECK(!ubx_config_get(b, "value") && !ubx_port_get(b, "dyn"));
	set_str(nd, b, "type_name", "int", UBX_OK);
	CHECK(ubx_config_get_char(b, "type_name", &s) == 3 && strcmp(s, "int") == 0); /* NUL-terminated */
	value = ubx_config_get(b, "value");
	dyn = ubx_port_get(b, "dyn");
	CHECK(value && strcmp(value->type->name, "int") == 0 && value->max == 0);
	CHECK(dyn && dyn->out_type == ubx_type_get(nd, "int") && dyn->out_len == 1 && !dyn->in_type);
	set_long(nd, b, "data_len", 2, UBX_OK);
	CHECK(value->max == 2 && dyn->out_len == 2);
	CHECK_RET(nd, ubx_config_set(b, "value", ints, 2), UBX_OK);

	/* An unknown type is refused and the previous shape stays. */
	set_str(nd, b, "type_name", "no such type", UBX_ENOTYPE);
	CHECK(strstr(ubx_node_last_error(nd), "unknown type 'no such type'") != NULL);
	CHECK(ubx_config_get_char(b, "type_name", &s) == 3 && strcmp(s, "int") == 0);
	CHECK(ubx_config_get(b, "value") == value && value->value.len == 2);

	/* Another type: the value (bytes of the old type) is dropped. */
	set_str(nd, b, "type_name", "struct test_point", UBX_OK);
	CHECK(value->type == ubx_type_get(nd, "struct test_point") && value->value.len == 0);
	CHECK(dyn->out_type == ubx_type_get(nd, "struct test_point"));

	/* A connected port cannot change shape. */
	buf = ubx_block_create(nd, "test/buffer", "tbuf", &err);
	CHECK(buf);
	CHECK_RET(nd, ubx_port_connect_out(dyn, buf), UBX_OK);
	set_str(nd, b, "type_name", "double", UBX_EBUSY);
	CHECK(dyn->out_type == ubx_type_get(nd, "struct test_point"));
	CHECK_RET(nd, ubx_port_disconnect_out(dyn, buf), UBX_OK);

	/* Unsetting the type config removes value and the dynamic port. */
	CHECK_RET(nd, ubx_config_set(b, "type_name", NULL, 0), UBX_OK);
	CHECK(!ubx_config_get(b, "value") && !ubx_port_get(b, "dyn"));
	CHECK_RET(nd, ubx_block_rm(nd, "typed"), UBX_OK);
	CHECK_RET(nd, ubx_block_rm(nd, "tbuf"), UBX_OK);
}

static void test_on_config(ubx_node_t *nd)
{
	ubx_block_t *b = new_block(nd, "hooked");
	const int *pv;

	test_log_contains(nd, ""); /* drain what came before */
	set_int(nd, b, "reject", 5, UBX_OK);
	CHECK(test_log_contains(nd, "hook on_config reject"));
	set_int(nd, b, "reject", 13, UBX_ECONFIG_VALUE);
	CHECK(strcmp(ubx_node_last_error(nd), "hooked: config 'reject': refused by the block: reject: 13 is refused") == 0);
	CHECK(ubx_config_get_int(b, "reject", &pv) == 1 && *pv == 5);
	CHECK_RET(nd, ubx_block_rm(nd, "hooked"), UBX_OK);
}

static void test_required_and_added(ubx_node_t *nd)
{
	ubx_block_t *b = new_block(nd, "added");
	const int level = UBX_LOGLEVEL_DEBUG;
	const double gain = 1;

	CHECK_RET(nd, ubx_config_add(b, "own", "mine", "int", 1, 2, 0), UBX_OK);
	CHECK(ubx_config_get(b, "own")->dynamic == 1);
	CHECK_RET(nd, ubx_config_add(b, "own", "", "int", 0, 0, 0), UBX_EEXIST);
	CHECK_RET(nd, ubx_config_add(b, "own2", "", "no type", 0, 0, 0), UBX_ENOTYPE);
	CHECK_RET(nd, ubx_config_set(b, "gain", &gain, 1), UBX_OK);
	CHECK_RET(nd, ubx_block_init(b), UBX_ECONFIG_UNSET); /* own has min 1 */
	CHECK(strstr(ubx_node_last_error(nd), "required config 'own' (int)") != NULL);
	CHECK_RET(nd, ubx_config_rm(b, "gain"), UBX_EINVALID_ARG);
	CHECK_RET(nd, ubx_config_rm(b, "own"), UBX_OK);
	CHECK_RET(nd, ubx_config_rm(b, "own"), UBX_ENOCONFIG);

	/* The loglevel config is the block's log level. */
	set_int(nd, b, "loglevel", level, UBX_OK);
	CHECK(b->loglevel == UBX_LOGLEVEL_DEBUG);
	CHECK_RET(nd, ubx_block_init(b), UBX_OK);
	CHECK_RET(nd, ubx_block_cleanup(b), UBX_OK);
	CHECK_RET(nd, ubx_block_rm(nd, "added"), UBX_OK);
}

int main(void)
{
	ubx_node_t *nd = test_node("config", 1);

	test_bounds_and_const(nd);
	test_len_config(nd);
	test_count_config(nd);
	test_type_config(nd);
	test_on_config(nd);
	test_required_and_added(nd);
	ubx_node_destroy(nd);
	return 0;
}
