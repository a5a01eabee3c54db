/* random.c: ubx/random, a cblock writing uniform random unsigned ints in [min, max], with its own PRNG state.
 *
 * Generator: xorshift64* (Vigna), 64 bits of state per block, so blocks in
 * different threads never share state (rand() does). A seed is spread over
 * the state with one splitmix64 round, which also maps seed 0 to a non-zero
 * state. The range is reduced without bias by Lemire's multiply-and-reject
 * method. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"

/* The config type this module registers. */
struct random_config {
	int min;
	int max;
};

/* The state of a block that never received a seed. */
#define RANDOM_DEFAULT_SEED 0x5eed5eedu

struct random_info {
	ubx_port_t *seed_port;
	ubx_port_t *rnd_port;
	uint64_t state;
	uint32_t min;
	uint32_t range; /* max - min + 1, at most 2^31 */
};

static const ubx_field_t random_config_fields[] = {
	UBX_FIELD(struct random_config, min, "int"),
	UBX_FIELD(struct random_config, max, "int"),
};

static const ubx_type_t random_config_type =
	UBX_STRUCT_TYPE(struct random_config, "struct random_config", random_config_fields,
		"inclusive bounds of ubx/random's output, 0 <= min <= max");

static const ubx_proto_config_t random_configs[] = {
	{ .name = "min_max_config", .doc = "inclusive bounds { min, max } of rnd (required)", .type_name = "struct random_config", .min = 1, .max = 1, .checks = UBX_CHECKS(UBX_AT_LEAST(0, .field = "min"), UBX_NOT_ABOVE("max", .field = "min")) },
	{ .name = "loglevel", .doc = "log level of this block (default: the node's)", .type_name = "int", .max = 1 },
	{ 0 },
};

static const ubx_proto_port_t random_ports[] = {
	{ .name = "seed", .doc = "reseeds the generator whenever a value arrives", .in_type_name = "unsigned int", .in_len = 1 },
	{ .name = "rnd", .doc = "one random number per step", .out_type_name = "unsigned int", .out_len = 1 },
	{ 0 },
};

/* Spreads seed over the 64-bit state (splitmix64 finaliser); never zero. */
static void random_seed(struct random_info *inf, uint32_t seed)
{
	uint64_t z = (uint64_t)seed + 0x9e3779b97f4a7c15ull;

	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	z ^= z >> 31;
	inf->state = z ? z : 0x9e3779b97f4a7c15ull; /* xorshift needs a non-zero state */
}

/* One xorshift64* step: the high 32 bits of the scrambled state. */
static uint32_t random_next(struct random_info *inf)
{
	uint64_t x = inf->state;

	x ^= x >> 12;
	x ^= x << 25;
	x ^= x >> 27;
	inf->state = x;
	return (uint32_t)((x * 0x2545f4914f6cdd1dull) >> 32);
}

/* Uniform in [0, range), range > 0, without modulo bias. */
static uint32_t random_below(struct random_info *inf, uint32_t range)
{
	uint64_t m;
	uint32_t low;

	m = (uint64_t)random_next(inf) * range;
	low = (uint32_t)m;
	if (low < range) {
		uint32_t threshold = (uint32_t)(-range) % range;

		while (low < threshold) {
			m = (uint64_t)random_next(inf) * range;
			low = (uint32_t)m;
		}
	}
	return (uint32_t)(m >> 32);
}

/* Checks the bounds (the core applies loglevel). Fails with UBX_ECONFIG_VALUE
 * (logged) unless 0 <= min <= max, or UBX_ENOMEM. */
static int random_init(ubx_block_t *b)
{
	const struct random_config *mm;
	struct random_info *inf;
	const void *ptr;
	long n = ubx_config_data(b, "min_max_config", "struct random_config", &ptr);

	if (n != 1) {
		ubx_err(b, "config min_max_config: required, not set");
		return n < 0 ? (int)n : UBX_ECONFIG_UNSET;
	}
	mm = ptr;
	if (mm->min < 0 || mm->min > mm->max) {
		ubx_err(b, "config min_max_config: { min = %d, max = %d }, expected 0 <= min <= max",
			mm->min, mm->max);
		return UBX_ECONFIG_VALUE;
	}
	inf = calloc(1, sizeof(*inf));
	if (!inf)
		return UBX_ENOMEM;
	inf->min = (uint32_t)mm->min;
	inf->range = (uint32_t)mm->max - (uint32_t)mm->min + 1u;
	inf->seed_port = ubx_port_get(b, "seed");
	inf->rnd_port = ubx_port_get(b, "rnd");
	random_seed(inf, RANDOM_DEFAULT_SEED);
	b->private_data = inf;
	return UBX_OK;
}

/* Step path: reseeds when a seed arrived, then writes one number. */
static void random_step(ubx_block_t *b)
{
	struct random_info *inf = b->private_data;
	unsigned int seed;
	unsigned int rnd;

	if (ubx_port_read(inf->seed_port, &seed, 1) > 0)
		random_seed(inf, seed);
	rnd = inf->min + random_below(inf, inf->range);
	ubx_port_write(inf->rnd_port, &rnd, 1);
}

static const ubx_proto_t random_proto = {
	.name = "ubx/random",
	.doc = "writes a uniform random number in [min, max] to rnd on every step; seed reseeds it",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = random_ports,
	.configs = random_configs,
	.init = random_init,
	.step = random_step,
	.cleanup = blkcfg_free_private,
};

/* Registers struct random_config (stdtypes must be loaded for its int
 * fields), then the block. */
UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	int ret = ubx_type_register(nd, &random_config_type);

	return ret ? ret : ubx_proto_register(nd, &random_proto);
}
