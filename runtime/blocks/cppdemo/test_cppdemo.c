/* test_cppdemo.c: ubx/cppdemo (a C++ block) between real buffers: bar = foo * gain, rounded and capped; its struct output; restart; config errors. */
#include <stdio.h>
#include <string.h>

#include "../common/blocktest.h"
#include "cpp_demo_type.h"

static const char *const modules[] = { "cppdemo", NULL };

struct rig {
	ubx_block_t *c, *foo, *bar, *demo;
};

static struct rig rig(ubx_node_t *nd, const char *name, const double *gain)
{
	struct rig r = { .c = bt_block(nd, "ubx/cppdemo", name) };
	char n[64];

	snprintf(n, sizeof(n), "%s_foo", name);
	r.foo = bt_buffer(nd, n, "unsigned int", 1, 8);
	snprintf(n, sizeof(n), "%s_bar", name);
	r.bar = bt_buffer(nd, n, "unsigned int", 1, 8);
	snprintf(n, sizeof(n), "%s_demo", name);
	r.demo = bt_buffer(nd, n, "struct cpp_demo_type", 1, 2);
	if (gain)
		bt_set_doubles(r.c, "test_conf", gain, 1);
	bt_connect(r.c, "foo", r.foo);
	bt_connect(r.c, "bar", r.bar);
	bt_connect(r.c, "demo", r.demo);
	bt_run(r.c);
	return r;
}

/* Feeds x, steps, returns bar. */
static unsigned int feed(struct rig *r, unsigned int x)
{
	unsigned int y = 0;

	bt_buffer_write(r->foo, "unsigned int", &x, 1);
	BT_OK(ubx_cblock_step(r->c));
	BT_CHECK(bt_buffer_read(r->bar, "unsigned int", &y, 1) == 1);
	return y;
}

static void test_gain(ubx_node_t *nd)
{
	static const double gain = 2.5;
	struct rig r = rig(nd, "a_cppdemo_with_a_long_name", &gain);
	struct cpp_demo_type d;
	unsigned int y;

	BT_CHECK(feed(&r, 4) == 10);
	BT_CHECK(feed(&r, 3) == 8);                     /* 7.5 rounds away from zero */
	BT_CHECK(feed(&r, 4000000000u) == 4294967295u); /* capped at the type's maximum */
	while (bt_buffer_read(r.demo, "struct cpp_demo_type", &d, 1) > 0)
		;
	BT_CHECK(feed(&r, 9) == 23); /* 22.5 rounds to 23 */
	BT_CHECK(bt_buffer_read(r.demo, "struct cpp_demo_type", &d, 1) == 1);
	BT_CHECK(strcmp(d.id, "a_cppdemo_with_") == 0); /* cut to 15 characters */
	BT_CHECK(d.data[0] == 4 && d.data[1] == 3 && d.data[2] == 4000000000u && d.data[3] == 9 && d.data[4] == 0);
	/* no input: nothing written */
	BT_OK(ubx_cblock_step(r.c));
	BT_CHECK(bt_buffer_read(r.bar, "unsigned int", &y, 1) == 0);
	/* a restart forgets the inputs */
	BT_OK(ubx_block_stop(r.c));
	BT_OK(ubx_block_start(r.c));
	BT_CHECK(feed(&r, 1) == 3);
	BT_CHECK(bt_buffer_read(r.demo, "struct cpp_demo_type", &d, 1) == 1 && d.data[0] == 1 && d.data[1] == 0);
}

static void test_default_and_errors(ubx_node_t *nd)
{
	static const double negative = -1.0, inf = 1.0 / 0.0;
	struct rig r = rig(nd, "cpp_def", NULL);
	ubx_block_t *bad = bt_block(nd, "ubx/cppdemo", "cpp_bad");

	BT_CHECK(feed(&r, 7) == 7); /* gain 1 by default */
	bt_set_doubles(bad, "test_conf", &negative, 1);
	BT_ERR(ubx_block_init(bad), UBX_ECONFIG_VALUE); /* the declared check */
	BT_CHECK(bt_log_contains(nd, "config 'test_conf': -1, expected >= 0"));
	bt_set_doubles(bad, "test_conf", &inf, 1);
	BT_CHECK(ubx_block_init(bad) == UBX_ECONFIG_VALUE); /* the core or the C++ constructor refuses it */
	BT_CHECK(bad->state == UBX_STATE_PREINIT && bad->private_data == NULL);
	BT_CHECK(ubx_type_get(nd, "struct cpp_demo_type")->size == sizeof(struct cpp_demo_type));
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_gain(nd);
	test_default_and_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
