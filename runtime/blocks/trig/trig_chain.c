/* trig_chain.c: trigger chains shared by ubx/trig and ubx/ptrig (stepping, timing statistics). */
#include "trig_chain.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ubx/block.h>

#include "trig_config.h"
#include "trig_cycle.h"
#include "trig_tstats.h"


static const ubx_field_t triggee_fields[] = {
	UBX_FIELD(struct ubx_triggee, b, "ubx_block_t*"),
	UBX_FIELD(struct ubx_triggee, num_steps, "int"),
	UBX_FIELD(struct ubx_triggee, every, "int"),
};

static const ubx_type_t triggee_type = UBX_STRUCT_TYPE(
	struct ubx_triggee, TRIG_TRIGGEE_TYPE, triggee_fields,
	"a trigger chain entry: block, num_steps (-1 disables, 0/1 once), every (N-th cycle)");

int trig_types_register(ubx_node_t *nd)
{
	if (ubx_type_get(nd, TRIG_TRIGGEE_TYPE))
		return 0;
	return ubx_type_register(nd, &triggee_type);
}

/* Is t a block of b's node? Guards against a config written by C code
 * that names a block of another node (the launcher only writes blocks of
 * this one). The node's name index answers in constant time: a scan of
 * its blocks per entry made a launch quadratic (a trig per system). t must
 * be a live block of some node, as any ubx_block_t * given to the API. */
static int node_has_block(const ubx_block_t *b, const ubx_block_t *t)
{
	return t->node == b->node && ubx_block_get(b->node, t->name) == t;
}

/* Checks one configured entry; returns 1 when it is to be stepped, 0 when it
 * is disabled, or UBX_ECONFIG_VALUE after logging chainC[I] and the reason. */
static int triggee_check(const ubx_block_t *b, size_t c, size_t i, const struct ubx_triggee *t)
{
	if (t->num_steps == -1)
		return 0;
	if (t->b == NULL) {
		ubx_err(b, "config chain%zu[%zu]: b is unset (a block reference \"#name\" expected)", c, i);
		return UBX_ECONFIG_VALUE;
	}
	if (!node_has_block(b, t->b)) {
		ubx_err(b, "config chain%zu[%zu]: b is not a block of this node", c, i);
		return UBX_ECONFIG_VALUE;
	}
	if (t->b == b) {
		ubx_err(b, "config chain%zu[%zu]: a trigger cannot step itself", c, i);
		return UBX_ECONFIG_VALUE;
	}
	if (t->b->kind != UBX_BLOCK_CBLOCK) {
		ubx_err(b, "config chain%zu[%zu]: block %s is an iblock (only cblocks can be stepped)", c,
			i, t->b->name);
		return UBX_ECONFIG_VALUE;
	}
	if (t->num_steps < -1) {
		ubx_err(b, "config chain%zu[%zu]: num_steps %d (-1, 0 or more expected)", c, i,
			t->num_steps);
		return UBX_ECONFIG_VALUE;
	}
	if (t->every < 0) {
		ubx_err(b, "config chain%zu[%zu]: every %d (0 or more expected)", c, i, t->every);
		return UBX_ECONFIG_VALUE;
	}
	return 1;
}

/* The statistics row of block t: the one of an earlier entry stepping the
 * same block, else a new row after the existing ones. */
static struct ubx_tstat *tstat_row(struct trig_chains *tc, const ubx_block_t *t)
{
	for (size_t c = 0; c < tc->num_chains; c++)
		for (size_t i = 0; i < tc->chains[c].num_entries; i++)
			if (tc->chains[c].entries[i].b == t && tc->chains[c].entries[i].tstat)
				return tc->chains[c].entries[i].tstat;
	trig_tstat_init(&tc->tstats[tc->num_tstats], t->name);
	return &tc->tstats[tc->num_tstats++];
}

/* The hook of a cblock without one: stepping it only counts the step. */
static void step_none(ubx_block_t *b)
{
}

/* Sets `run` of the first entry of each row of plain entries (num_steps
 * 1, every 1) to the row's length; every other entry's run is 0. */
static void chain_mark_runs(struct trig_chain *ch)
{
	size_t i = 0;

	while (i < ch->num_entries) {
		size_t j = i;
		while (j < ch->num_entries && ch->entries[j].num_steps == 1 && ch->entries[j].every == 1)
			ch->entries[j++].run = 0;
		if (j == i)
			ch->entries[j++].run = 0;
		else
			ch->entries[i].run = (unsigned int)(j - i);
		i = j;
	}
}

/* The value of config chainC: its length (0: unset) or a negative ubx_err;
 * *name receives the config's name. */
static long chain_config(const ubx_block_t *b, size_t c, char name[32], const void **ptr)
{
	snprintf(name, 32, "chain%zu", c);
	return ubx_config_data(b, name, TRIG_TRIGGEE_TYPE, ptr);
}

/* Reads config chainC into chain c. Returns 0 or a negative ubx_err (logged). */
static int chain_configure(struct trig_chains *tc, size_t c)
{
	const ubx_block_t *b = tc->owner;
	struct trig_chain *ch = &tc->chains[c];
	char name[32];
	const void *ptr;
	const struct ubx_triggee *t;
	long len;

	len = chain_config(b, c, name, &ptr);
	if (len < 0) {
		ubx_err(b, "config %s (%s expected): %s", name, TRIG_TRIGGEE_TYPE,
			ubx_strerror((int)len));
		return (int)len;
	}
	if (len == 0)
		return 0;
	t = ptr;
	ch->entries = calloc((size_t)len, sizeof(*ch->entries));
	if (!ch->entries)
		return UBX_ENOMEM;
	for (size_t i = 0; i < (size_t)len; i++) {
		int r = triggee_check(b, c, i, &t[i]);
		struct trig_entry *e;
		if (r < 0)
			return r;
		if (r == 0)
			continue;
		e = &ch->entries[ch->num_entries++];
		e->b = t[i].b;
		e->step = e->b->proto->step ? e->b->proto->step : step_none;
		e->num_steps = t[i].num_steps > 1 ? (unsigned int)t[i].num_steps : 1;
		e->every = t[i].every > 1 ? (unsigned int)t[i].every : 1;
		if (tc->tstats_mode == TRIG_TSTATS_BLOCK) {
			e->tstat = tstat_row(tc, e->b);
			e->entry_tstat = &tc->entry_tstats[tc->num_entry_tstats++];
			trig_tstat_init(e->entry_tstat, e->b->name);
		}
	}
	chain_mark_runs(ch);
	return 0;
}

/* Reads the scalar trigger configs. Returns 0 or a negative ubx_err (logged). */
static int scalars_configure(struct trig_chains *tc, int *num_chains)
{
	ubx_block_t *b = tc->owner;
	unsigned int skip_first = 0;
	double rate = 0.0;
	int r;
	char path[4096];

	*num_chains = 1;
	if ((r = trig_config_scalar(b, "num_chains", "int", num_chains, sizeof(int))) < 0)
		return r;
	if (*num_chains < 1 || *num_chains > TRIG_MAX_CHAINS) {
		ubx_err(b, "config 'num_chains': %d, expected 1..%d", *num_chains, TRIG_MAX_CHAINS);
		return UBX_ECONFIG_VALUE;
	}
	if ((r = trig_config_scalar(b, "tstats_mode", "int", &tc->tstats_mode, sizeof(int))) < 0)
		return r;
	if (tc->tstats_mode < TRIG_TSTATS_OFF || tc->tstats_mode > TRIG_TSTATS_BLOCK) {
		ubx_err(b, "config 'tstats_mode': %d, expected 0..2",
			tc->tstats_mode);
		return UBX_ECONFIG_VALUE;
	}
	if ((r = trig_config_scalar(b, "tstats_skip_first", "unsigned int", &skip_first,
		     sizeof(skip_first))) < 0)
		return r;
	tc->skip_first = skip_first;
	if ((r = trig_config_scalar(b, "tstats_output_rate", "double", &rate, sizeof(rate))) < 0)
		return r;
	if (!(rate >= 0.0 && rate < 1e9)) {
		ubx_err(b, "config tstats_output_rate: %g (seconds >= 0 expected)", rate);
		return UBX_ECONFIG_VALUE;
	}
	tc->output_period_ns = (int64_t)(rate * 1e9);
	if (rate > 0.0 && tc->output_period_ns < 1)
		tc->output_period_ns = 1;
	if ((r = (int)trig_config_string(b, "tstats_profile_path", path, sizeof(path))) < 0)
		return r;
	if (r > 0 && !(tc->profile_path = strdup(path)))
		return UBX_ENOMEM;
	if ((r = (int)trig_config_string(b, "tstats_format", path, sizeof(path))) < 0)
		return r;
	tc->tstats_microblx = r == 0 || strcmp(path, "microblx") == 0;
	if (r > 0 && !tc->tstats_microblx && strcmp(path, "ubx") != 0) {
		ubx_err(b, "config tstats_format: '%s', expected microblx or ubx", path);
		return UBX_ECONFIG_VALUE;
	}
	return 0;
}

int trig_chains_configure(struct trig_chains *tc, ubx_block_t *b)
{
	size_t max_rows = 1;
	int num_chains, r;

	memset(tc, 0, sizeof(*tc));
	tc->owner = b;
	tc->p_active_chain = ubx_port_get(b, "active_chain");
	tc->p_tstats = ubx_port_get(b, "tstats");
	if ((r = scalars_configure(tc, &num_chains)) < 0)
		goto fail;
	tc->num_chains = (size_t)num_chains;
	r = UBX_ENOMEM;
	if (!(tc->chains = calloc(tc->num_chains, sizeof(*tc->chains))))
		goto fail;
	/* Room for a row per entry (at most) plus the whole cycle. */
	for (size_t c = 0; c < tc->num_chains; c++) {
		char name[32];
		const void *ptr;
		long len = chain_config(b, c, name, &ptr);
		if (len > 0)
			max_rows += (size_t)len;
	}
	if (!(tc->tstats = calloc(max_rows, sizeof(*tc->tstats))) ||
		!(tc->entry_tstats = calloc(max_rows, sizeof(*tc->entry_tstats))))
		goto fail;
	for (size_t c = 0; c < tc->num_chains; c++)
		if ((r = chain_configure(tc, c)) < 0)
			goto fail;
	trig_tstat_init(&tc->tstats[tc->num_tstats++], b->name);
	if ((r = trig_chains_check_cycle(b)) < 0)
		goto fail;
	trig_chains_reset(tc);
	return 0;
fail:
	if (r == UBX_ENOMEM)
		ubx_err(b, "out of memory while reading the chains");
	trig_chains_release(tc);
	return r;
}

int trig_chains_check_cycle(ubx_block_t *b)
{
	char cycle[256];
	int r = trig_cycle_find(b, cycle, sizeof(cycle));

	if (r == 0)
		return 0;
	if (r < 0) {
		ubx_err(b, "out of memory while looking for trigger cycles");
		return r;
	}
	ubx_err(b, "trigger cycle %s: a trigger stepped while it steps would never return",
		cycle);
	return UBX_ECONFIG_VALUE;
}

void trig_chains_reset(struct trig_chains *tc)
{
	struct ubx_timespec now;

	tc->active = 0;
	tc->cycles = 0;
	tc->stepping = 0;
	tc->reentered = 0;
	for (size_t c = 0; c < tc->num_chains; c++)
		for (size_t i = 0; i < tc->chains[c].num_entries; i++)
			tc->chains[c].entries[i].countdown = 0;
	for (size_t i = 0; i < tc->num_tstats; i++)
		trig_tstat_reset(&tc->tstats[i]);
	for (size_t i = 0; i < tc->num_entry_tstats; i++)
		trig_tstat_reset(&tc->entry_tstats[i]);
	for (size_t c = 0; c < tc->num_chains; c++)
		trig_tstat_init(&tc->chains[c].total, "#total#");
	ubx_gettime(&now);
	tc->next_output_ns = ubx_ts_to_ns(&now) + tc->output_period_ns;
}

static int64_t now_ns(void)
{
	struct ubx_timespec ts;
	ubx_gettime(&ts);
	return ubx_ts_to_ns(&ts);
}

/* Takes a new active chain from port active_chain; an index out of range is
 * logged and ignored. */
static void chain_switch(struct trig_chains *tc)
{
	int idx;

	if (!tc->p_active_chain || ubx_port_read(tc->p_active_chain, &idx, 1) <= 0)
		return;
	if (idx < 0 || (size_t)idx >= tc->num_chains) {
		ubx_warn(tc->owner, "active_chain %d ignored (0..%zu expected)", idx, tc->num_chains - 1);
		return;
	}
	tc->active = (size_t)idx;
}

/* Steps the block of e once, as ubx_cblock_step does (an inactive block is
 * not stepped; each step is counted), without its argument checks (done
 * once in configure) and with the hook resolved: this is the innermost
 * loop of every trigger. */
static inline void entry_step(const struct trig_entry *e)
{
	ubx_block_t *b = e->b;

	if (b->state != UBX_STATE_ACTIVE)
		return;
	e->step(b);
	b->stat_num_steps++;
}

/* Is entry e due this cycle (every)? Counts its cycles down. */
static inline int entry_due(struct trig_entry *e)
{
	if (e->every > 1) {
		if (e->countdown) {
			e->countdown--;
			return 0;
		}
		e->countdown = e->every - 1;
	}
	return 1;
}

/* Steps the entries of chain ch that are due this cycle. */
static void chain_run(struct trig_chain *ch)
{
	struct trig_entry *e, *end;

	if (ch->num_entries == 0) /* entries is NULL: no pointer arithmetic on it */
		return;
	e = ch->entries;
	end = e + ch->num_entries;
	while (e < end) {
		if (e->run) {
			struct trig_entry *run_end = e + e->run;
			/* Four per iteration: the loop's own three instructions
			 * were a seventh of a block step, a quarter of them is
			 * worth the lines. */
			for (; run_end - e >= 4; e += 4) {
				entry_step(e);
				entry_step(e + 1);
				entry_step(e + 2);
				entry_step(e + 3);
			}
			while (e < run_end)
				entry_step(e++);
			continue;
		}
		if (entry_due(e))
			for (unsigned int n = 0; n < e->num_steps; n++)
				entry_step(e);
		e++;
	}
}

/* chain_run, accounting each entry's steps in its block's row (t0: the
 * cycle's start time). */
static void chain_run_timed(struct trig_chain *ch, int64_t t0)
{
	struct trig_entry *e, *end;

	if (ch->num_entries == 0)
		return;
	e = ch->entries;
	end = e + ch->num_entries;
	for (; e < end; e++) {
		int64_t t1;
		if (!entry_due(e))
			continue;
		for (unsigned int n = 0; n < e->num_steps; n++)
			entry_step(e);
		t1 = now_ns();
		trig_tstat_add(e->tstat, t1 - t0);
		trig_tstat_add(e->entry_tstat, t1 - t0);
		t0 = t1;
	}
}

/* Writes every row to port tstats. */
static void tstats_output(struct trig_chains *tc)
{
	for (size_t i = 0; i < tc->num_tstats; i++)
		ubx_port_write(tc->p_tstats, &tc->tstats[i], 1);
}

/* One cycle of tc, not entered twice (trig_chains_step). */
static void chains_step(struct trig_chains *tc)
{
	struct trig_chain *ch;
	int64_t t0, t1;
	int counted;

	chain_switch(tc);
	ch = &tc->chains[tc->active];
	if (tc->tstats_mode == TRIG_TSTATS_OFF) {
		chain_run(ch);
		return;
	}
	counted = tc->cycles++ >= tc->skip_first;
	t0 = now_ns();
	if (tc->tstats_mode == TRIG_TSTATS_BLOCK && counted)
		chain_run_timed(ch, t0);
	else
		chain_run(ch);
	t1 = now_ns();
	if (counted) {
		trig_tstat_add(&tc->tstats[tc->num_tstats - 1], t1 - t0);
		trig_tstat_add(&ch->total, t1 - t0);
	}
	if (tc->output_period_ns > 0 && tc->p_tstats && t1 >= tc->next_output_ns) {
		tstats_output(tc);
		tc->next_output_ns += tc->output_period_ns;
		if (tc->next_output_ns <= t1) /* fell behind: no burst of outputs */
			tc->next_output_ns = t1 + tc->output_period_ns;
	}
}

void trig_chains_step(struct trig_chains *tc)
{
	if (tc->stepping) {
		tc->reentered++;
		return;
	}
	tc->stepping = 1;
	chains_step(tc);
	tc->stepping = 0;
}

/* microblx's file: per chain, its entries' rows (mode 2), then its total. */
static int write_tstats_microblx(const struct trig_chains *tc)
{
	size_t n = tc->num_chains + tc->num_entry_tstats, k = 0;
	struct trig_tstats_row *rows = calloc(n, sizeof(*rows));
	int r;

	if (!rows) {
		ubx_err(tc->owner, "tstats: out of memory");
		return UBX_ENOMEM;
	}
	for (size_t c = 0; c < tc->num_chains; c++) {
		const struct trig_chain *ch = &tc->chains[c];

		for (size_t i = 0; i < ch->num_entries; i++)
			if (ch->entries[i].entry_tstat)
				rows[k++] = (struct trig_tstats_row){ c, ch->entries[i].entry_tstat };
		rows[k++] = (struct trig_tstats_row){ c, &ch->total };
	}
	r = trig_tstats_write_microblx(tc->owner, tc->profile_path, tc->owner->name, rows, k);
	free(rows);
	return r;
}

int trig_chains_write_tstats(const struct trig_chains *tc)
{
	if (tc->reentered)
		ubx_warn(tc->owner,
			"stepped %llu times while stepping (a trigger cycle): those steps were skipped",
			(unsigned long long)tc->reentered);
	if (tc->tstats_mode == TRIG_TSTATS_OFF)
		return 0;
	if (!tc->profile_path) {
		trig_tstats_log(tc->owner, tc->tstats, tc->num_tstats);
		return 0;
	}
	if (tc->tstats_microblx)
		return write_tstats_microblx(tc);
	return trig_tstats_write(tc->owner, tc->profile_path, tc->owner->name, tc->tstats,
		tc->num_tstats);
}

void trig_chains_release(struct trig_chains *tc)
{
	if (tc->chains)
		for (size_t c = 0; c < tc->num_chains; c++)
			free(tc->chains[c].entries);
	free(tc->chains);
	free(tc->tstats);
	free(tc->entry_tstats);
	free(tc->profile_path);
	memset(tc, 0, sizeof(*tc));
}
