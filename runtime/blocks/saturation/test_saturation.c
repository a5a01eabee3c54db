/* test_saturation.c: ubx/saturation_<type> clamps per element between real buffers, per element type
 * (built once per type, like saturation.c); partial reads; config errors. */
#include <stdint.h>
#include <string.h>

#include "../common/blocktest.h"

#ifndef SAT_T
#error "SAT_T (the element type) is not defined: built by CMakeLists.txt"
#endif

#define SAT_STR_(x) #x
#define SAT_STR(x) SAT_STR_(x)
#define TNAME SAT_STR(SAT_T)
#define BTYPE "ubx/" SAT_STR(SAT_BLOCK)

static const char *const modules[] = { SAT_STR(SAT_MODULE), NULL };

static void set(ubx_block_t *b, const char *config, const SAT_T *v, size_t n)
{
	int ret = ubx_config_set(b, config, v, n);

	if (ret)
		bt_fail(__FILE__, __LINE__, "%s.%s: %s", b->name, config, ubx_strerror(ret));
}

static void test_clamp(ubx_node_t *nd)
{
	static const SAT_T lower[] = { -1, 0, 5 };
	static const SAT_T upper[] = { 1, 2, 6 };
	static const SAT_T x[] = { -3, 1, 9 }, want[] = { -1, 1, 6 };
	static const SAT_T at[] = { 1, 0, 5 }; /* on the limits: passed as they are */
	ubx_block_t *s = bt_block(nd, BTYPE, "sat");
	ubx_block_t *in = bt_buffer(nd, "in", TNAME, 3, 4);
	ubx_block_t *out = bt_buffer(nd, "out", TNAME, 3, 4);
	SAT_T y[3];

	BT_CHECK(strcmp(ubx_port_get(s, "in")->in_type->name, TNAME) == 0);
	bt_set_int(s, "data_len", 3);
	set(s, "lower_limits", lower, 3);
	set(s, "upper_limits", upper, 3);
	bt_connect(s, "in", in);
	bt_connect(s, "out", out);
	bt_run(s);

	bt_buffer_write(in, TNAME, x, 3);
	BT_OK(ubx_cblock_step(s));
	BT_CHECK(bt_buffer_read(out, TNAME, y, 3) == 3);
	BT_CHECK(memcmp(y, want, sizeof(y)) == 0);
	bt_buffer_write(in, TNAME, at, 3);
	BT_OK(ubx_cblock_step(s));
	BT_CHECK(bt_buffer_read(out, TNAME, y, 3) == 3);
	BT_CHECK(memcmp(y, at, sizeof(y)) == 0);

	/* no new input: nothing is written */
	BT_OK(ubx_cblock_step(s));
	BT_CHECK(bt_buffer_read(out, TNAME, y, 3) == 0);
}

/* An lfds_cyclic buffer of data_len 3 that takes samples of fewer elements. */
static ubx_block_t *partial_buffer(ubx_node_t *nd, const char *name)
{
	ubx_block_t *b = bt_block(nd, "ubx/lfds_cyclic", name);

	bt_set_str(b, "type_name", TNAME);
	bt_set_int(b, "data_len", 3);
	bt_set_int(b, "buffer_len", 4);
	bt_set_int(b, "allow_partial", 1);
	bt_run(b);
	return b;
}

/* A read of fewer elements than data_len is clamped and passed on with its
 * own length: the element it did not bring is neither clamped nor written
 * (a full-length write would pass the previous sample's third element on).
 * One limit each stands for every element. */
static void test_partial_read(ubx_node_t *nd)
{
	static const SAT_T lower = -1, upper = 1;
	static const SAT_T full[] = { 0, 1, -1 }, two[] = { 3, -3 };
	ubx_block_t *s = bt_block(nd, BTYPE, "sat_partial");
	ubx_block_t *in = partial_buffer(nd, "pin"), *out = partial_buffer(nd, "pout");
	SAT_T y[3] = { 0, 0, 0 };

	bt_set_int(s, "data_len", 3);
	set(s, "lower_limits", &lower, 1);
	set(s, "upper_limits", &upper, 1);
	bt_connect(s, "in", in);
	bt_connect(s, "out", out);
	bt_run(s);

	bt_buffer_write(in, TNAME, full, 3);
	BT_OK(ubx_cblock_step(s));
	BT_CHECK(bt_buffer_read(out, TNAME, y, 3) == 3 && y[2] == -1);
	bt_buffer_write(in, TNAME, two, 2);
	BT_OK(ubx_cblock_step(s));
	y[2] = 42;
	BT_CHECK(bt_buffer_read(out, TNAME, y, 3) == 2);
	BT_CHECK(y[0] == 1 && y[1] == -1 && y[2] == 42);
}

static void test_config_errors(ubx_node_t *nd)
{
	static const SAT_T lo = 1, hi = 0;
	static const SAT_T four[] = { 1, 2, 3, 4 };
	ubx_block_t *s = bt_block(nd, BTYPE, "sat_err");

	BT_CHECK(ubx_block_init(s) != 0); /* limits are required */
	set(s, "lower_limits", &lo, 1);
	BT_CHECK(ubx_block_init(s) != 0); /* both of them */
	set(s, "upper_limits", &hi, 1);
	BT_ERR(ubx_block_init(s), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'lower_limits': 1, expected <= upper_limits (0)"));
	bt_set_int(s, "data_len", 4);
	set(s, "upper_limits", four, 4);
	/* four upper limits for data_len 2: refused when set or at init */
	{
		long two = 2;

		BT_CHECK(ubx_config_set(s, "data_len", &two, 1) != 0 || ubx_block_init(s) != 0);
		BT_CHECK(s->state == UBX_STATE_PREINIT);
	}
}

#ifdef SAT_INTEGER
/* The type's extremes are clamped exactly (for int64 beyond the doubles'
 * 2^53, where the declared check, comparing doubles, cannot tell 2^53 + 1
 * from 2^53: the block's own init check does). */
static void test_extremes(ubx_node_t *nd)
{
	const int wide = sizeof(SAT_T) == 8;
	const SAT_T top = wide ? (SAT_T)INT64_MAX : (SAT_T)INT32_MAX;
	const SAT_T bottom = wide ? (SAT_T)INT64_MIN : (SAT_T)INT32_MIN;
	const SAT_T lower = (SAT_T)(bottom + 1), upper = (SAT_T)(top - 1);
	const SAT_T x[] = { top, bottom }, want[] = { upper, lower };
	ubx_block_t *s = bt_block(nd, BTYPE, "sat_ext");
	ubx_block_t *in = bt_buffer(nd, "ein", TNAME, 2, 4), *out = bt_buffer(nd, "eout", TNAME, 2, 4);
	SAT_T y[2];

	bt_set_int(s, "data_len", 2);
	set(s, "lower_limits", &lower, 1);
	set(s, "upper_limits", &upper, 1);
	bt_connect(s, "in", in);
	bt_connect(s, "out", out);
	bt_run(s);
	bt_buffer_write(in, TNAME, x, 2);
	BT_OK(ubx_cblock_step(s));
	BT_CHECK(bt_buffer_read(out, TNAME, y, 2) == 2 && memcmp(y, want, sizeof(y)) == 0);

	if (wide) {
		const SAT_T lo2 = (SAT_T)((1LL << 53) + 1), hi2 = (SAT_T)(1LL << 53);
		ubx_block_t *e = bt_block(nd, BTYPE, "sat_exact");

		set(e, "lower_limits", &lo2, 1);
		set(e, "upper_limits", &hi2, 1);
		BT_ERR(ubx_block_init(e), UBX_ECONFIG_VALUE);
		BT_CHECK(bt_log_contains(nd,
			"config lower_limits[0] (9007199254740993) > upper_limits[0] (9007199254740992)"));
	}
}
#endif

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_clamp(nd);
	test_partial_read(nd);
	test_config_errors(nd);
#ifdef SAT_INTEGER
	test_extremes(nd);
#endif
	ubx_node_destroy(nd);
	return 0;
}
