/* test_random.c: ubx/random stays in range, reseeds from its port, keeps per-block state; config errors. */
#include <limits.h>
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

/* The widest range, [0, INT_MAX] (2^31 values): the draws reach its upper
 * half (a range computed in int would overflow to a negative or empty
 * one); [INT_MAX, INT_MAX] gives INT_MAX. */
static void test_extreme_ranges(ubx_node_t *nd)
{
	struct rnd_rig w = rnd_rig(nd, "rnd_wide", 0, INT_MAX);
	struct rnd_rig top = rnd_rig(nd, "rnd_top", INT_MAX, INT_MAX);
	int upper = 0;

	for (int i = 0; i < 200; i++) {
		unsigned int v = rnd_step(&w);

		BT_CHECK(v <= (unsigned int)INT_MAX);
		upper += v > (unsigned int)INT_MAX / 2;
	}
	BT_CHECK(upper > 60 && upper < 140);
	for (int i = 0; i < 5; i++)
		BT_CHECK(rnd_step(&top) == (unsigned int)INT_MAX);
}

/* Uniform: 12,000 draws over [0, 2] fall 4,000 in each value within 5 %
 * (a reduction taking the low bits, or a modulo of a small range, is not
 * caught by a range check); seed 0 and no seed at all give a sequence that
 * moves (an all-zero xorshift state would give min for ever). */
static void test_uniform_and_seeds(ubx_node_t *nd)
{
	struct rnd_rig u = rnd_rig(nd, "rnd_uniform", 0, 2);
	struct rnd_rig z = rnd_rig(nd, "rnd_zero_seed", 0, 1000000);
	struct rnd_rig n = rnd_rig(nd, "rnd_no_seed", 0, 1000000);
	int count[3] = { 0 }, moves = 0;
	unsigned int prev = 0;

	for (int i = 0; i < 12000; i++)
		count[rnd_step(&u)]++;
	for (int k = 0; k < 3; k++)
		if (count[k] < 3800 || count[k] > 4200)
			bt_fail(__FILE__, __LINE__, "value %d drawn %d times in 12000, expected ~4000", k, count[k]);
	rnd_seed(&z, 0);
	for (int i = 0; i < 16; i++) {
		unsigned int v = rnd_step(&z);

		moves += i > 0 && v != prev;
		prev = v;
	}
	BT_CHECK(moves >= 14);
	moves = 0;
	for (int i = 0; i < 16; i++) {
		unsigned int v = rnd_step(&n);

		moves += i > 0 && v != prev;
		prev = v;
	}
	BT_CHECK(moves >= 14);
}

/* Unconnected ports (no seed, no rnd) and an empty seed iblock: the block
 * steps, an empty seed port does not reseed (the sequence goes on). */
static void test_unconnected(ubx_node_t *nd)
{
	struct random_config mm = { 0, 1000000 };
	ubx_block_t *b = bt_block(nd, "ubx/random", "rnd_alone");
	struct rnd_rig r = rnd_rig(nd, "rnd_empty_seed", 0, 1000000);
	unsigned int first[4], again[4];

	BT_OK(ubx_config_set(b, "min_max_config", &mm, 1));
	bt_run(b);
	BT_OK(ubx_cblock_step(b));
	rnd_seed(&r, 7);
	for (int i = 0; i < 4; i++)
		first[i] = rnd_step(&r);
	rnd_seed(&r, 7);
	again[0] = rnd_step(&r);
	for (int i = 1; i < 4; i++)
		again[i] = rnd_step(&r); /* seed iblock empty: no reseed */
	BT_CHECK(memcmp(first, again, sizeof(first)) == 0);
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
	BT_CHECK(bt_log_contains(nd, "config 'min_max_config': at min: -1, expected >= 0"));
	BT_CHECK(b->state == UBX_STATE_PREINIT);
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_type(nd);
	test_range(nd);
	test_seed(nd);
	test_extreme_ranges(nd);
	test_uniform_and_seeds(nd);
	test_unconnected(nd);
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
