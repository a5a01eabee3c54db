/* test_cconst.c: ubx/cconst writes its value through a real connection; config errors are refused. */
#include "../common/blocktest.h"

static const char *const modules[] = { "cconst", NULL };

/* double x 3 through an lfds_cyclic buffer, on every step. */
static void test_doubles(ubx_node_t *nd)
{
	static const double v[] = { 1.5, -2.0, 3.25 };
	ubx_block_t *c = bt_block(nd, "ubx/cconst", "c_dbl");
	ubx_block_t *buf = bt_buffer(nd, "buf_dbl", "double", 3, 4);
	double out[3] = { 0 };
	ubx_port_t *p;

	bt_set_str(c, "type_name", "double");
	bt_set_int(c, "data_len", 3);
	bt_set_doubles(c, "value", v, 3);
	p = ubx_port_get(c, "out");
	BT_CHECK(p && p->out_type == ubx_type_get(nd, "double") && p->out_len == 3);
	bt_connect(c, "out", buf);
	bt_run(c);
	for (int k = 0; k < 2; k++) {
		BT_OK(ubx_cblock_step(c));
		BT_CHECK(bt_buffer_read(buf, "double", out, 3) == 3);
		for (int i = 0; i < 3; i++)
			BT_CHECK(out[i] == v[i]);
	}
	BT_OK(ubx_block_stop(c));
}

/* The port follows type_name: int x 1 by default length. */
static void test_int_default_len(ubx_node_t *nd)
{
	ubx_block_t *c = bt_block(nd, "ubx/cconst", "c_int");
	ubx_block_t *buf = bt_buffer(nd, "buf_int", "int", 1, 1);
	int v = -42, out = 0;

	bt_set_str(c, "type_name", "int");
	BT_OK(ubx_config_set(c, "value", &v, 1));
	BT_CHECK(ubx_port_get(c, "out")->out_type == ubx_type_get(nd, "int"));
	bt_connect(c, "out", buf);
	bt_run(c);
	BT_OK(ubx_cblock_step(c));
	BT_CHECK(bt_buffer_read(buf, "int", &out, 1) == 1 && out == -42);
}

/* While active, value, type_name and data_len are const (the step writes
 * from value's own storage): a change is refused and the output stays;
 * after stop the change is taken, at the next start. An unconnected out
 * is no error. */
static void test_const_while_active(ubx_node_t *nd)
{
	static const double v[] = { 1.0, 2.0 }, w[] = { 3.0, 4.0 };
	ubx_block_t *c = bt_block(nd, "ubx/cconst", "c_const");
	ubx_block_t *buf = bt_buffer(nd, "buf_const", "double", 2, 1);
	ubx_block_t *alone = bt_block(nd, "ubx/cconst", "c_alone");
	double out[2];
	long three = 3;

	bt_set_str(c, "type_name", "double");
	bt_set_int(c, "data_len", 2);
	bt_set_doubles(c, "value", v, 2);
	bt_connect(c, "out", buf);
	bt_run(c);
	BT_ERR(ubx_config_set(c, "value", w, 2), UBX_ECONFIG_CONST);
	BT_ERR(ubx_config_set(c, "data_len", &three, 1), UBX_ECONFIG_CONST);
	BT_CHECK(ubx_config_set(c, "type_name", "int", 4) == UBX_ECONFIG_CONST);
	BT_OK(ubx_cblock_step(c));
	BT_CHECK(bt_buffer_read(buf, "double", out, 2) == 2 && out[0] == 1.0 && out[1] == 2.0);
	BT_OK(ubx_block_stop(c));
	bt_set_doubles(c, "value", w, 2);
	BT_OK(ubx_block_start(c));
	BT_OK(ubx_cblock_step(c));
	BT_CHECK(bt_buffer_read(buf, "double", out, 2) == 2 && out[0] == 3.0 && out[1] == 4.0);

	bt_set_str(alone, "type_name", "double");
	bt_set_doubles(alone, "value", v, 1);
	bt_run(alone);
	BT_OK(ubx_cblock_step(alone));
}

static void test_config_errors(ubx_node_t *nd)
{
	static const double two[] = { 1, 2 };
	ubx_block_t *c = bt_block(nd, "ubx/cconst", "c_err");

	/* type_name missing */
	BT_CHECK(ubx_block_init(c) != 0 && c->state == UBX_STATE_PREINIT);
	/* value missing */
	bt_set_str(c, "type_name", "double");
	bt_set_int(c, "data_len", 3);
	BT_CHECK(ubx_block_init(c) != 0 && c->state == UBX_STATE_PREINIT);
	/* value shorter than data_len */
	bt_set_doubles(c, "value", two, 2);
	BT_ERR(ubx_block_init(c), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'value': 2 values, expected data_len (3)"));
	BT_CHECK(c->state == UBX_STATE_PREINIT);
	/* data_len < 1: refused by the core or by init */
	{
		long zero = 0;

		BT_CHECK(ubx_config_set(c, "data_len", &zero, 1) != 0 || ubx_block_init(c) != 0);
	}
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_doubles(nd);
	test_int_default_len(nd);
	test_const_while_active(nd);
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
