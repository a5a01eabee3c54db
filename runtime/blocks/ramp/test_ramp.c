/* test_ramp.c: ubx/ramp_<type> writes start + k*slope through a real connection, per element type
 * (built once per type, like ramp.c); config errors; integer ramps wrap around modulo 2^N. */
#include <string.h>

#include "../common/blocktest.h"

#ifndef RAMP_T
#error "RAMP_T (the element type) is not defined: built by CMakeLists.txt"
#endif

#define RAMP_STR_(x) #x
#define RAMP_STR(x) RAMP_STR_(x)
#define TNAME RAMP_STR(RAMP_T)
#define BTYPE "ubx/ramp_" RAMP_STR(RAMP_SUFFIX)

static const char *const modules[] = { "ramp_" RAMP_STR(RAMP_SUFFIX), NULL };

static void set(ubx_block_t *b, const char *config, const RAMP_T *v, size_t n)
{
	int ret = ubx_config_set(b, config, v, n);

	if (ret)
		bt_fail(__FILE__, __LINE__, "%s.%s: %s", b->name, config, ubx_strerror(ret));
}

/* Steps r once and checks that buf received exactly want[0..n). */
static void expect_step(ubx_block_t *r, ubx_block_t *buf, const RAMP_T *want, size_t n)
{
	RAMP_T out[4];

	BT_OK(ubx_cblock_step(r));
	BT_CHECK(bt_buffer_read(buf, TNAME, out, n) == (long)n);
	BT_CHECK(memcmp(out, want, n * sizeof(RAMP_T)) == 0);
}

static void test_ramp(ubx_node_t *nd)
{
	static const RAMP_T start[] = { 1, 10 };
	static const RAMP_T slope = 2;
	ubx_block_t *r = bt_block(nd, BTYPE, "ramp");
	ubx_block_t *buf = bt_buffer(nd, "buf", TNAME, 2, 8);

	BT_CHECK(strcmp(ubx_port_get(r, "out")->out_type->name, TNAME) == 0);
	bt_set_int(r, "data_len", 2);
	set(r, "start", start, 2);
	set(r, "slope", &slope, 1); /* one slope for both elements */
	BT_CHECK(ubx_port_get(r, "out")->out_len == 2);
	bt_connect(r, "out", buf);
	bt_run(r);
	for (int k = 0; k < 4; k++) {
		RAMP_T want[2] = { (RAMP_T)(1 + 2 * k), (RAMP_T)(10 + 2 * k) };

		expect_step(r, buf, want, 2);
	}
	/* a restart begins at start again */
	BT_OK(ubx_block_stop(r));
	BT_OK(ubx_block_start(r));
	expect_step(r, buf, start, 2);
}

/* start unset: every element begins at 0; a slope per element. */
static void test_default_start(ubx_node_t *nd)
{
	static const RAMP_T slope[] = { 1, 3, 5 };
	ubx_block_t *r = bt_block(nd, BTYPE, "ramp_def");
	ubx_block_t *buf = bt_buffer(nd, "buf_def", TNAME, 3, 4);
	static const RAMP_T zero[3], one_step[3] = { 1, 3, 5 };

	bt_set_int(r, "data_len", 3);
	set(r, "slope", slope, 3);
	bt_connect(r, "out", buf);
	bt_run(r);
	expect_step(r, buf, zero, 3);
	expect_step(r, buf, one_step, 3);
}

#ifdef RAMP_WRAP_T
/* Integer ramps wrap around modulo 2^N: a signed one from its maximum to its
 * minimum, an unsigned one from its maximum to 0; slope 2^N - 1 counts an
 * unsigned ramp down. */
static void test_wrap(ubx_node_t *nd)
{
	const int is_signed = !((RAMP_T) ~(RAMP_T)0 > (RAMP_T)0); /* all bits set: negative when signed */
	const RAMP_T max = is_signed ? (RAMP_T)((RAMP_WRAP_T) ~(RAMP_WRAP_T)0 >> 1) : (RAMP_T) ~(RAMP_WRAP_T)0;
	const RAMP_T min = is_signed ? (RAMP_T)(-max - 1) : 0;
	const RAMP_T start = (RAMP_T)(max - 1), one = 1;
	const RAMP_T up[] = { (RAMP_T)(max - 1), max, min, (RAMP_T)(min + 1) };
	ubx_block_t *r = bt_block(nd, BTYPE, "ramp_wrap");
	ubx_block_t *buf = bt_buffer(nd, "buf_wrap", TNAME, 1, 8);

	set(r, "start", &start, 1);
	set(r, "slope", &one, 1);
	bt_connect(r, "out", buf);
	bt_run(r);
	for (size_t k = 0; k < UBX_ARRAY_LEN(up); k++)
		expect_step(r, buf, &up[k], 1);
	if (!is_signed) {
		const RAMP_T down[] = { 1, 0, max, (RAMP_T)(max - 1) };

		BT_OK(ubx_block_stop(r));
		BT_OK(ubx_block_cleanup(r));
		set(r, "start", &down[0], 1);
		set(r, "slope", &max, 1);
		bt_run(r);
		for (size_t k = 0; k < UBX_ARRAY_LEN(down); k++)
			expect_step(r, buf, &down[k], 1);
	}
}
#else
/* Floating point ramps add in their own precision. */
static void test_fraction(ubx_node_t *nd)
{
	const RAMP_T start = (RAMP_T)0.5, slope = (RAMP_T)0.25;
	const RAMP_T want[] = { (RAMP_T)0.5, (RAMP_T)0.75, (RAMP_T)1.0 };
	ubx_block_t *r = bt_block(nd, BTYPE, "ramp_frac");
	ubx_block_t *buf = bt_buffer(nd, "buf_frac", TNAME, 1, 8);

	set(r, "start", &start, 1);
	set(r, "slope", &slope, 1);
	bt_connect(r, "out", buf);
	bt_run(r);
	for (size_t k = 0; k < UBX_ARRAY_LEN(want); k++)
		expect_step(r, buf, &want[k], 1);
}
#endif

static void test_config_errors(ubx_node_t *nd)
{
	static const RAMP_T two[] = { 1, 2 };
	ubx_block_t *r = bt_block(nd, BTYPE, "ramp_err");
	const void *any = NULL;
	long bad_len = 0;

	BT_CHECK(ubx_block_init(r) != 0); /* slope is required */
	BT_CHECK(bt_log_contains(nd, "slope"));
	bt_set_int(r, "data_len", 3);
	set(r, "slope", two, 2);
	BT_ERR(ubx_block_init(r), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'slope': 2 values, expected 1 or data_len (3)"));
	set(r, "slope", two, 1);
	set(r, "start", two, 2);
	BT_ERR(ubx_block_init(r), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'start': 2 values, expected 1 or data_len (3)"));
	BT_CHECK(r->state == UBX_STATE_PREINIT);
	/* a data_len below 1 is refused when set or at init */
	BT_CHECK(ubx_config_set(r, "data_len", &bad_len, 1) != 0 || ubx_block_init(r) != 0);
	BT_CHECK(r->state == UBX_STATE_PREINIT);
	/* slope is of the ramp's element type, not another */
	BT_CHECK(ubx_config_data(r, "slope", strcmp(TNAME, "double") ? "double" : "float", &any) ==
		UBX_EINVALID_TYPE);
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_ramp(nd);
	test_default_start(nd);
#ifdef RAMP_WRAP_T
	test_wrap(nd);
#else
	test_fraction(nd);
#endif
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
