/* test_saturation_double.c: ubx/saturation_double clamps per element between real buffers; config errors. */
#include "../common/blocktest.h"

static const char *const modules[] = { "saturation_double", NULL };

static void test_clamp(ubx_node_t *nd)
{
	static const double lower[] = { -1.0, 0.0, 5.0 };
	static const double upper[] = { 1.0, 2.0, 6.0 };
	static const double x[] = { -3.0, 1.5, 9.0 };
	ubx_block_t *s = bt_block(nd, "ubx/saturation_double", "sat");
	ubx_block_t *in = bt_buffer(nd, "in", "double", 3, 4);
	ubx_block_t *out = bt_buffer(nd, "out", "double", 3, 4);
	double y[3];

	bt_set_int(s, "data_len", 3);
	bt_set_doubles(s, "lower_limits", lower, 3);
	bt_set_doubles(s, "upper_limits", upper, 3);
	bt_connect(s, "in", in);
	bt_connect(s, "out", out);
	bt_run(s);

	bt_buffer_write(in, "double", x, 3);
	BT_OK(ubx_cblock_step(s));
	BT_CHECK(bt_buffer_read(out, "double", y, 3) == 3);
	BT_CHECK(y[0] == -1.0 && y[1] == 1.5 && y[2] == 6.0);

	/* no new input: nothing is written */
	BT_OK(ubx_cblock_step(s));
	BT_CHECK(bt_buffer_read(out, "double", y, 3) == 0);
}

/* An lfds_cyclic buffer of data_len 3 that takes samples of fewer elements. */
static ubx_block_t *partial_buffer(ubx_node_t *nd, const char *name)
{
	ubx_block_t *b = bt_block(nd, "ubx/lfds_cyclic", name);

	bt_set_str(b, "type_name", "double");
	bt_set_int(b, "data_len", 3);
	bt_set_int(b, "buffer_len", 4);
	bt_set_int(b, "allow_partial", 1);
	bt_run(b);
	return b;
}

/* A read of fewer elements than data_len is clamped and passed on with its
 * own length: the element it did not bring is neither clamped nor written
 * (a full-length write would pass the previous sample's third element on). */
static void test_partial_read(ubx_node_t *nd)
{
	static const double lower[] = { -1.0, -1.0, -1.0 }, upper[] = { 1.0, 1.0, 1.0 };
	static const double full[] = { 0.5, 0.5, 0.75 }, two[] = { 3.0, -3.0 };
	ubx_block_t *s = bt_block(nd, "ubx/saturation_double", "sat_partial");
	ubx_block_t *in = partial_buffer(nd, "pin"), *out = partial_buffer(nd, "pout");
	double y[3] = { 0, 0, 0 };

	bt_set_int(s, "data_len", 3);
	bt_set_doubles(s, "lower_limits", lower, 3);
	bt_set_doubles(s, "upper_limits", upper, 3);
	bt_connect(s, "in", in);
	bt_connect(s, "out", out);
	bt_run(s);

	bt_buffer_write(in, "double", full, 3);
	BT_OK(ubx_cblock_step(s));
	BT_CHECK(bt_buffer_read(out, "double", y, 3) == 3 && y[2] == 0.75);
	bt_buffer_write(in, "double", two, 2);
	BT_OK(ubx_cblock_step(s));
	y[2] = 42.0;
	BT_CHECK(bt_buffer_read(out, "double", y, 3) == 2);
	BT_CHECK(y[0] == 1.0 && y[1] == -1.0 && y[2] == 42.0);
}

static void test_config_errors(ubx_node_t *nd)
{
	static const double lo = 1.0, hi = 0.0;
	static const double four[] = { 1, 2, 3, 4 };
	ubx_block_t *s = bt_block(nd, "ubx/saturation_double", "sat_err");

	BT_CHECK(ubx_block_init(s) != 0); /* limits are required */
	bt_set_doubles(s, "lower_limits", &lo, 1);
	bt_set_doubles(s, "upper_limits", &hi, 1);
	BT_ERR(ubx_block_init(s), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'lower_limits': 1, expected <= upper_limits (0)"));
	bt_set_int(s, "data_len", 4);
	bt_set_doubles(s, "upper_limits", four, 4);
	/* four upper limits for data_len 2: refused when set or at init */
	{
		long two = 2;

		BT_CHECK(ubx_config_set(s, "data_len", &two, 1) != 0 || ubx_block_init(s) != 0);
		BT_CHECK(s->state == UBX_STATE_PREINIT);
	}
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_clamp(nd);
	test_partial_read(nd);
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
