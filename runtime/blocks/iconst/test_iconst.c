/* test_iconst.c: ubx/iconst feeds an input port through a real connection; config errors are refused. */
#include "../common/blocktest.h"

static const char *const modules[] = { "iconst", "saturation_double", NULL };

/* iconst -> saturation_double.in (limits wide open) -> out -> buffer. */
static void test_read_through_port(ubx_node_t *nd)
{
	static const double v[] = { 0.5, -7.0 };
	static const double wide = 1e9, low = -1e9;
	ubx_block_t *k = bt_block(nd, "ubx/iconst", "k");
	ubx_block_t *sat = bt_block(nd, "ubx/saturation_double", "sat");
	ubx_block_t *buf = bt_buffer(nd, "buf", "double", 2, 4);
	double out[2] = { 0 };

	bt_set_str(k, "type_name", "double");
	bt_set_int(k, "data_len", 2);
	bt_set_doubles(k, "value", v, 2);
	bt_run(k);
	bt_set_int(sat, "data_len", 2);
	bt_set_doubles(sat, "lower_limits", &low, 1);
	bt_set_doubles(sat, "upper_limits", &wide, 1);
	bt_connect(sat, "in", k);
	bt_connect(sat, "out", buf);
	bt_run(sat);
	for (int step = 0; step < 3; step++) {
		BT_OK(ubx_cblock_step(sat));
		BT_CHECK(bt_buffer_read(buf, "double", out, 2) == 2);
		BT_CHECK(out[0] == 0.5 && out[1] == -7.0);
	}
	/* a reader asking for fewer elements gets fewer; another type is refused */
	BT_CHECK(bt_buffer_read(k, "double", out, 1) == 1 && out[0] == 0.5);
	{
		int i;

		BT_CHECK(bt_buffer_read(k, "int", &i, 1) == UBX_EINVALID_TYPE);
	}
}

/* Reads before init and after cleanup bring nothing (not the config's
 * storage); a reader asking for more than data_len gets data_len; a value
 * set after init does not change what reads return (a private copy) until
 * the next init. */
static void test_reads_off_path(ubx_node_t *nd)
{
	static const double v[] = { 0.25, -0.5 }, w[] = { 9.0, 9.0 };
	ubx_block_t *k = bt_block(nd, "ubx/iconst", "k_off");
	double out[5] = { 0, 0, 0, 0, 7.0 };

	bt_set_str(k, "type_name", "double");
	bt_set_int(k, "data_len", 2);
	bt_set_doubles(k, "value", v, 2);
	BT_CHECK(bt_buffer_read(k, "double", out, 2) == 0);
	BT_OK(ubx_block_init(k));
	BT_CHECK(bt_buffer_read(k, "double", out, 5) == 2);
	BT_CHECK(out[0] == 0.25 && out[1] == -0.5 && out[2] == 0.0 && out[4] == 7.0);
	BT_CHECK(ubx_config_set(k, "value", w, 2) == 0);
	BT_CHECK(bt_buffer_read(k, "double", out, 2) == 2 && out[0] == 0.25 && out[1] == -0.5);
	BT_OK(ubx_block_cleanup(k));
	BT_CHECK(bt_buffer_read(k, "double", out, 2) == 0);
	BT_OK(ubx_block_init(k));
	BT_CHECK(bt_buffer_read(k, "double", out, 2) == 2 && out[0] == 9.0 && out[1] == 9.0);
}

static void test_config_errors(ubx_node_t *nd)
{
	static const double v[] = { 1, 2, 3 };
	ubx_block_t *k = bt_block(nd, "ubx/iconst", "k_err");

	BT_CHECK(ubx_block_init(k) != 0); /* no type_name */
	bt_set_str(k, "type_name", "double");
	BT_CHECK(ubx_block_init(k) != 0); /* no value */
	bt_set_int(k, "data_len", 4);
	bt_set_doubles(k, "value", v, 3);
	BT_ERR(ubx_block_init(k), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'value': 3 values, expected data_len (4)"));
	BT_CHECK(k->state == UBX_STATE_PREINIT);
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_read_through_port(nd);
	test_reads_off_path(nd);
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
