/* test_ramp_double.c: ubx/ramp_double writes start + k*slope through a real connection; config errors. */
#include "../common/blocktest.h"

static const char *const modules[] = { "ramp_double", NULL };

static void test_ramp(ubx_node_t *nd)
{
	static const double start[] = { 1.0, 10.0 };
	static const double slope = 0.5;
	ubx_block_t *r = bt_block(nd, "ubx/ramp_double", "ramp");
	ubx_block_t *buf = bt_buffer(nd, "buf", "double", 2, 8);
	double out[2];

	bt_set_int(r, "data_len", 2);
	bt_set_doubles(r, "start", start, 2);
	bt_set_doubles(r, "slope", &slope, 1); /* one slope for both elements */
	BT_CHECK(ubx_port_get(r, "out")->out_len == 2);
	bt_connect(r, "out", buf);
	bt_run(r);
	for (int k = 0; k < 4; k++) {
		BT_OK(ubx_cblock_step(r));
		BT_CHECK(bt_buffer_read(buf, "double", out, 2) == 2);
		BT_CHECK(out[0] == 1.0 + 0.5 * k && out[1] == 10.0 + 0.5 * k);
	}
	/* a restart begins at start again */
	BT_OK(ubx_block_stop(r));
	BT_OK(ubx_block_start(r));
	BT_OK(ubx_cblock_step(r));
	BT_CHECK(bt_buffer_read(buf, "double", out, 2) == 2 && out[0] == 1.0 && out[1] == 10.0);
}

static void test_config_errors(ubx_node_t *nd)
{
	static const double two[] = { 1, 2 };
	ubx_block_t *r = bt_block(nd, "ubx/ramp_double", "ramp_err");

	BT_CHECK(ubx_block_init(r) != 0); /* slope is required */
	bt_set_int(r, "data_len", 3);
	bt_set_doubles(r, "slope", two, 2);
	BT_ERR(ubx_block_init(r), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'slope': 2 values, expected 1 or data_len (3)"));
	BT_CHECK(r->state == UBX_STATE_PREINIT);
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_ramp(nd);
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
