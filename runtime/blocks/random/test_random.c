/* test_random.c: ubx/random stays in range, reseeds from its port, keeps per-block state; config errors. */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "../common/blocktest.h"

/* The layout the module registers (checked against its reflection below). */
struct random_config {
	int min;
	int max;
};

static const char *const modules[] = { "random", NULL };

struct rnd_rig {
	ubx_block_t *rnd, *seed, *out;
};

static struct rnd_rig rnd_rig(ubx_node_t *nd, const char *name, int min, int max)
{
	struct random_config mm = { min, max };
	char n[64];
	struct rnd_rig r;

	r.rnd = bt_block(nd, "ubx/random", name);
	snprintf(n, sizeof(n), "%s_seed", name);
	r.seed = bt_buffer(nd, n, "unsigned int", 1, 1);
	snprintf(n, sizeof(n), "%s_out", name);
	r.out = bt_buffer(nd, n, "unsigned int", 1, 1);
	BT_OK(ubx_config_set(r.rnd, "min_max_config", &mm, 1));
	bt_connect(r.rnd, "seed", r.seed);
	bt_connect(r.rnd, "rnd", r.out);
	bt_run(r.rnd);
	return r;
}

static unsigned int rnd_step(struct rnd_rig *r)
{
	unsigned int v = 0;

	BT_OK(ubx_cblock_step(r->rnd));
	BT_CHECK(bt_buffer_read(r->out, "unsigned int", &v, 1) == 1);
	return v;
}

static void rnd_seed(struct rnd_rig *r, unsigned int seed)
{
	bt_buffer_write(r->seed, "unsigned int", &seed, 1);
}

static void test_type(ubx_node_t *nd)
{
	const ubx_type_t *t = ubx_type_get(nd, "struct random_config");

	BT_CHECK(t && t->type_class == UBX_TYPE_STRUCT && t->size == sizeof(struct random_config));
	BT_CHECK(t->num_fields == 2 && strcmp(t->fields[0].name, "min") == 0 &&
		strcmp(t->fields[1].name, "max") == 0 &&
		t->fields[1].offset == offsetof(struct random_config, max));
}

/* [5, 8]: every draw in range, every value drawn. */
static void test_range(ubx_node_t *nd)
{
	struct rnd_rig r = rnd_rig(nd, "rnd_range", 5, 8);
	int seen[4] = { 0 };

	for (int i = 0; i < 1000; i++) {
		unsigned int v = rnd_step(&r);

		BT_CHECK(v >= 5 && v <= 8);
		seen[v - 5] = 1;
	}
	BT_CHECK(seen[0] && seen[1] && seen[2] && seen[3]);

	struct rnd_rig one = rnd_rig(nd, "rnd_one", 7, 7);

	for (int i = 0; i < 10; i++)
		BT_CHECK(rnd_step(&one) == 7);
}

/* The same seed gives the same sequence, in another block too, however the
 * two blocks' steps interleave: the state is the block's own. */
static void test_seed(ubx_node_t *nd)
{
	struct rnd_rig a = rnd_rig(nd, "rnd_a", 0, 1000000);
	struct rnd_rig b = rnd_rig(nd, "rnd_b", 0, 1000000);
	unsigned int seq[16], other = 0;

	rnd_seed(&a, 42);
	for (int i = 0; i < 16; i++)
		seq[i] = rnd_step(&a);
	rnd_seed(&a, 42);
	rnd_seed(&b, 42);
	for (int i = 0; i < 16; i++) {
		BT_CHECK(rnd_step(&b) == seq[i]);
		BT_CHECK(rnd_step(&a) == seq[i]);
	}
	rnd_seed(&a, 43);
	for (int i = 0; i < 16; i++)
		other += rnd_step(&a) != seq[i];
	BT_CHECK(other > 8);
}

static void test_config_errors(ubx_node_t *nd)
{
	struct random_config bad = { 10, 3 }, neg = { -1, 3 };
	ubx_block_t *b = bt_block(nd, "ubx/random", "rnd_err");

	BT_CHECK(ubx_block_init(b) != 0); /* min_max_config is required */
	BT_OK(ubx_config_set(b, "min_max_config", &bad, 1));
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'min_max_config': at min: 10, expected <= max (3)"));
	BT_OK(ubx_config_set(b, "min_max_config", &neg, 1));
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(b->state == UBX_STATE_PREINIT);
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_type(nd);
	test_range(nd);
	test_seed(nd);
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
