/* trig.c: ubx/trig, a passive trigger: each step steps its active chain of blocks. */
#include <stdlib.h>

#include <ubx/block.h>

#include "trig_chain.h"

static const ubx_proto_config_t trig_configs[] = {
	TRIG_CHAIN_CONFIGS,
	{ .name = NULL },
};

static const ubx_proto_port_t trig_ports[] = {
	TRIG_CHAIN_PORTS,
	{ .name = NULL },
};

/* Reads and checks the chains; fails (logged) on a bad config. */
static int trig_init(ubx_block_t *b)
{
	struct trig_chains *tc = calloc(1, sizeof(*tc));
	int r;

	if (!tc)
		return UBX_ENOMEM;
	if ((r = trig_chains_configure(tc, b)) < 0) {
		free(tc);
		return r;
	}
	b->private_data = tc;
	return 0;
}

/* Refuses a trigger cycle (chains may have changed since init). */
static int trig_start(ubx_block_t *b)
{
	int r = trig_chains_check_cycle(b);

	if (r < 0)
		return r;
	trig_chains_reset(b->private_data);
	return 0;
}

static void trig_step(ubx_block_t *b)
{
	trig_chains_step(b->private_data);
}

/* Writes the statistics; a file that cannot be written is logged. */
static void trig_stop(ubx_block_t *b)
{
	trig_chains_write_tstats(b->private_data);
}

static void trig_cleanup(ubx_block_t *b)
{
	trig_chains_release(b->private_data);
	free(b->private_data);
	b->private_data = NULL;
}

static const ubx_proto_t trig_proto = {
	.name = "ubx/trig",
	.doc = "passive trigger: each step steps the blocks of the active chain in order",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.attrs = UBX_BLOCK_ATTR_TRIGGER,
	.ports = trig_ports,
	.configs = trig_configs,
	.init = trig_init,
	.start = trig_start,
	.stop = trig_stop,
	.cleanup = trig_cleanup,
	.step = trig_step,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	int r = trig_types_register(nd);

	if (r < 0)
		return r;
	return ubx_proto_register(nd, &trig_proto);
}
