/* trig_chain.h: trigger chains shared by ubx/trig and ubx/ptrig (stepping, timing statistics).
 *
 * A trigger owns `num_chains` chains (configs chain0..chainN-1, arrays of
 * struct ubx_triggee) and steps the active one each time it is stepped
 * itself. Everything the step path needs is precomputed by
 * trig_chains_configure(): the step path makes no allocation, takes no lock
 * and makes no system call (time comes from ubx_gettime, the vDSO).
 *
 * Both trigger blocks declare the same configs and ports through
 * TRIG_CHAIN_CONFIGS and TRIG_CHAIN_PORTS, so the interface cannot drift.
 */
#ifndef UBX_TRIG_CHAIN_H
#define UBX_TRIG_CHAIN_H

#include <stddef.h>
#include <stdint.h>

#include <ubx/block.h>

/* One entry of a chain as it is configured: `{ b = "#blk", num_steps, every }`.
 * num_steps: 0 or 1 step once per cycle, -1 disables the entry, N > 1 steps N
 * times. every: 0 or 1 every cycle, N > 1 only every N-th cycle. */
struct ubx_triggee {
	ubx_block_t *b;
	int num_steps;
	int every;
};

#define TRIG_TRIGGEE_TYPE "struct ubx_triggee"

/* Chains a trigger may have (num_chains). */
#define TRIG_MAX_CHAINS 1024

enum trig_tstats_mode {
	TRIG_TSTATS_OFF = 0,
	TRIG_TSTATS_CHAIN = 1, /* the duration of each whole cycle */
	TRIG_TSTATS_BLOCK = 2, /* and of each triggered block */
};

/* Config and port entries of every trigger (in prototype initialisers). */
#define TRIG_CHAIN_CONFIGS \
	{ .name = "num_chains", .type_name = "int", .max = 1, .def = "1", .checks = UBX_CHECKS(UBX_RANGE(1, TRIG_MAX_CHAINS)), .doc = "number of chains (chain0..chainN-1), default 1" }, \
		{ .name = "chain", .type_name = TRIG_TRIGGEE_TYPE, .count_config = "num_chains", .checks = UBX_CHECKS(UBX_AT_LEAST(-1, .field = "num_steps"), UBX_AT_LEAST(0, .field = "every")), .doc = "blocks to step in order: { b = \"#blk\", num_steps = 1, every = 1 }" }, \
		{ .name = "tstats_mode", .type_name = "int", .max = 1, .def = "0", .checks = UBX_CHECKS(UBX_RANGE(TRIG_TSTATS_OFF, TRIG_TSTATS_BLOCK)), .doc = "timing statistics: 0 off (default), 1 whole cycle, 2 per block and cycle" }, \
		{ .name = "tstats_profile_path", .type_name = "char", .doc = "directory for <block>.tstats (CSV), written on stop" }, \
		{ .name = "tstats_format", .type_name = "char", .def = "microblx", .checks = UBX_CHECKS(UBX_ONE_OF("microblx", "ubx")), .doc = "the .tstats file: microblx (default: chain<N>,<block> and chain<N>,#total# rows, whole microseconds) or ubx (a row per block and the trigger's, 3 decimals)" }, \
		{ .name = "tstats_output_rate", .type_name = "double", .max = 1, .checks = UBX_CHECKS({ .kind = UBX_CHECK_RANGE, .flags = UBX_CHECK_MIN | UBX_CHECK_MAX | UBX_CHECK_MAX_OPEN, .min = 0, .max = 1e9 }), .doc = "seconds between writes of the statistics to port tstats (0: never)" }, \
		{ .name = "tstats_skip_first", .type_name = "unsigned int", .max = 1, .doc = "number of first cycles left out of the statistics" }, \
	{ \
		.name = "loglevel", .type_name = "int", .max = 1, .doc = "log level of this block" \
	}

#define TRIG_CHAIN_PORTS \
	{ .name = "active_chain", .in_type_name = "int", .in_len = 1, .doc = "switches to chain N (0..num_chains-1) from the next cycle on" }, \
	{ \
		.name = "tstats", .out_type_name = "struct ubx_tstat", .out_len = 1, \
		.doc = "timing statistics, every tstats_output_rate seconds" \
	}

/* A chain entry as the step path uses it: disabled entries are gone, the
 * defaults resolved, the block's step hook looked up once. `run` > 0 marks
 * the first of `run` consecutive plain entries (num_steps 1, every 1),
 * which the step path steps in a tight loop without looking at their
 * num_steps and every. */
struct trig_entry {
	ubx_block_t *b;
	void (*step)(ubx_block_t *b); /* b's hook (a no-op when it has none) */
	unsigned int num_steps;       /* >= 1 */
	unsigned int every;           /* >= 1 */
	unsigned int countdown;       /* cycles to skip before the next step */
	unsigned int run;
	struct ubx_tstat *tstat;       /* this block's statistics (mode 2) or NULL */
	struct ubx_tstat *entry_tstat; /* this entry's own (mode 2, microblx's rows) or NULL */
};

struct trig_chain {
	struct trig_entry *entries;
	size_t num_entries;
	struct ubx_tstat total; /* the cycles of this chain (microblx's #total# row) */
};

struct trig_chains {
	ubx_block_t *owner;
	struct trig_chain *chains;
	size_t num_chains;
	size_t active;

	int tstats_mode;
	/* Rows of the statistics: one per distinct triggered block (mode 2) in
	 * order of first appearance, then the whole cycle (last row). */
	struct ubx_tstat *tstats;
	size_t num_tstats;
	/* Rows of microblx's file (mode 2): one per chain entry, in order. */
	struct ubx_tstat *entry_tstats;
	size_t num_entry_tstats;
	int tstats_microblx; /* tstats_format: 1 microblx (default), 0 ubx */
	uint64_t skip_first;
	uint64_t cycles;
	int64_t output_period_ns; /* 0: no output on the tstats port */
	int64_t next_output_ns;
	char *profile_path; /* NULL: the statistics are logged, not written */

	ubx_port_t *p_active_chain;
	ubx_port_t *p_tstats;

	/* Set while a cycle steps: a cycle entered again (a trigger cycle the
	 * checks at init and start could not see) returns at once and is
	 * counted, instead of recursing until the stack overflows. */
	int stepping;
	uint64_t reentered;
};

/* Registers struct ubx_triggee unless the node has it already (trig and
 * ptrig both need it and either may be loaded first). Fails with the
 * error of ubx_type_register. */
int trig_types_register(ubx_node_t *nd);

/* Reads the trigger configs of block b (see TRIG_CHAIN_CONFIGS) and
 * precomputes the chains. On failure logs what is wrong (naming the config
 * and entry), returns a negative ubx_err and leaves tc empty. */
int trig_chains_configure(struct trig_chains *tc, ubx_block_t *b);

/* Refuses a trigger cycle reachable from trigger b (trig_cycle.h): returns
 * 0, or UBX_ECONFIG_VALUE after logging the cycle (UBX_ENOMEM). Called by
 * trig_chains_configure and by each trigger's start. Not step path. */
int trig_chains_check_cycle(ubx_block_t *b);

/* Resets the per-run state: chain 0 active, every countdown, statistics.
 * Cannot fail. */
void trig_chains_reset(struct trig_chains *tc);

/* One cycle: reads port active_chain, steps the active chain, accounts the
 * time and writes port tstats when due. A call while a cycle of tc is
 * still stepping (a trigger cycle) returns at once. Step path safe. */
void trig_chains_step(struct trig_chains *tc);

/* Writes the statistics of the run to <tstats_profile_path>/<block>.tstats
 * in the tstats_format (docs/triggers.md), or logs them when no path is set. Not step path. Returns 0, or
 * UBX_ESYSTEM after logging why the file could not be written. */
int trig_chains_write_tstats(const struct trig_chains *tc);

/* Frees what configure allocated; tc is empty afterwards. */
void trig_chains_release(struct trig_chains *tc);

#endif
