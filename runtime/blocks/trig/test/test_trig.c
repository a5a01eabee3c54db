/* test_trig.c: ubx/trig: chain order, num_steps/every/-1, chain switching, tstats file and port, config errors, trigger cycles, empty chains. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "test_util.h"
#include "trig_chain.h"

static const char *const modules[] = { "trig", "lfds_cyclic", NULL };

/* The ids of the journal's records, as a string "1 2 2 3" (for readable failures). */
static void journal_ids(const struct probe_journal *j, char *buf, size_t size)
{
	size_t off = 0;
	long n = atomic_load(&j->count);

	buf[0] = '\0';
	for (long i = 0; i < n && i < PROBE_MAX_RECORDS && off + 12 < size; i++)
		off += (size_t)snprintf(buf + off, size - off, i ? " %d" : "%d", j->rec[i].id);
}

static void check_journal(const struct probe_journal *j, const char *want, int line)
{
	char got[4096];

	journal_ids(j, got, sizeof(got));
	if (strcmp(got, want) != 0) {
		fprintf(stderr, "test_trig.c:%d: stepped \"%s\", expected \"%s\"\n", line, got, want);
		exit(1);
	}
}
#define CHECK_JOURNAL(j, want) check_journal(j, want, __LINE__)

static void start_all(ubx_block_t **bs, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		CHECK_OK(ubx_block_init(bs[i]));
		CHECK_OK(ubx_block_start(bs[i]));
	}
}

/* Probes p1..p5 (ids 1..5) into p[1..5]. */
static void probes_new(ubx_node_t *nd, ubx_block_t *p[6])
{
	for (int i = 1; i <= 5; i++) {
		char name[8];
		snprintf(name, sizeof(name), "p%d", i);
		p[i] = tu_probe(nd, name, i);
	}
}

/* Entries step in order; num_steps 0/1 once, N times, -1 never; every N
 * from the first cycle on, every N-th. */
static void test_chain_semantics(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p[6];
	ubx_block_t *t = tu_block(nd, "ubx/trig", "t");
	struct probe_journal *j;

	probes_new(nd, p);
	struct ubx_triggee chain[] = {
		{ p[1], 0, 0 },
		{ p[2], 3, 1 },
		{ p[3], 1, 2 },
		{ p[4], -1, 0 },
		{ p[5], 1, 3 },
	};
	CHECK_OK(ubx_config_set(t, "chain0", chain, 5));
	start_all(&p[1], 5);
	start_all(&t, 1);
	j = tu_journal_reset();
	for (int c = 0; c < 4; c++)
		CHECK_OK(ubx_cblock_step(t));
	CHECK_JOURNAL(j, "1 2 2 2 3 5 "
			 "1 2 2 2 "
			 "1 2 2 2 3 "
			 "1 2 2 2 5");
	/* A restart begins the every-countdown again. */
	CHECK_OK(ubx_block_stop(t));
	CHECK_OK(ubx_block_start(t));
	j = tu_journal_reset();
	CHECK_OK(ubx_cblock_step(t));
	CHECK_JOURNAL(j, "1 2 2 2 3 5");
	ubx_node_destroy(nd);
}

/* Rows of plain entries (stepped two at a time) of odd and even length
 * between other entries; an inactive block is passed over. */
static void test_plain_runs(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p[6];
	ubx_block_t *t = tu_block(nd, "ubx/trig", "t");
	struct probe_journal *j;

	probes_new(nd, p);
	struct ubx_triggee chain[] = {
		{ p[1], 1, 0 },
		{ p[2], 0, 1 },
		{ p[3], 1, 0 },
		{ p[4], 1, 0 },
		{ p[5], 1, 0 },
		{ p[1], 2, 0 },
		{ p[2], 1, 0 },
		{ p[3], 1, 0 },
		{ p[4], -1, 0 },
		{ p[5], 1, 0 },
	};
	CHECK_OK(ubx_config_set(t, "chain0", chain, 10));
	start_all(&p[1], 5);
	start_all(&t, 1);
	j = tu_journal_reset();
	CHECK_OK(ubx_cblock_step(t));
	CHECK_JOURNAL(j, "1 2 3 4 5 1 1 2 3 5");
	CHECK_OK(ubx_block_stop(p[3]));
	j = tu_journal_reset();
	CHECK_OK(ubx_cblock_step(t));
	CHECK_JOURNAL(j, "1 2 4 5 1 1 2 5");
	CHECK(p[3]->stat_num_steps == 2 && p[1]->stat_num_steps == 6);
	ubx_node_destroy(nd);
}

/* Port active_chain switches from the next cycle on; a bad index is ignored
 * with a warning. */
static void test_chain_switch(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p1 = tu_probe(nd, "p1", 1), *p2 = tu_probe(nd, "p2", 2),
		    *p3 = tu_probe(nd, "p3", 3), *src = tu_probe(nd, "src", 9);
	ubx_block_t *t = tu_block(nd, "ubx/trig", "t");
	ubx_block_t *q = tu_block(nd, "ubx/lfds_cyclic", "q");
	struct probe_journal *j;
	int two = 2, v;

	CHECK_OK(ubx_config_set(t, "num_chains", &two, 1));
	struct ubx_triggee c0[] = { { p1, 1, 0 } };
	struct ubx_triggee c1[] = { { p2, 1, 0 }, { p3, 1, 2 } };
	CHECK_OK(ubx_config_set(t, "chain0", c0, 1));
	CHECK_OK(ubx_config_set(t, "chain1", c1, 2));
	tu_set_str(q, "type_name", "int");
	CHECK_OK(ubx_block_init(q));
	CHECK_OK(ubx_block_start(q));
	CHECK_OK(ubx_ports_connect(ubx_port_get(src, "out"), ubx_port_get(t, "active_chain"), q));
	ubx_block_t *bs[] = { p1, p2, p3, src, t };
	start_all(bs, 5);
	j = tu_journal_reset();
	CHECK_OK(ubx_cblock_step(t));
	v = 1;
	ubx_port_write(ubx_port_get(src, "out"), &v, 1);
	CHECK_OK(ubx_cblock_step(t));
	CHECK_OK(ubx_cblock_step(t));
	v = 5; /* out of range: stays on chain1 */
	ubx_port_write(ubx_port_get(src, "out"), &v, 1);
	CHECK_OK(ubx_cblock_step(t));
	CHECK(tu_log_has(nd, "active_chain 5 ignored"));
	v = 0;
	ubx_port_write(ubx_port_get(src, "out"), &v, 1);
	CHECK_OK(ubx_cblock_step(t));
	v = 1; /* every counts the cycles its chain was active */
	ubx_port_write(ubx_port_get(src, "out"), &v, 1);
	CHECK_OK(ubx_cblock_step(t));
	CHECK_JOURNAL(j, "1 2 3 2 2 3 1 2");
	ubx_node_destroy(nd);
}

/* Both ends of active_chain: num_chains (one past the last) and -1 are
 * ignored like any bad index, the trig stays on its chain; the last
 * index, num_chains - 1, is taken. */
static void test_chain_switch_limits(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p1 = tu_probe(nd, "p1", 1), *p2 = tu_probe(nd, "p2", 2), *src = tu_probe(nd, "src", 9);
	ubx_block_t *t = tu_block(nd, "ubx/trig", "t");
	ubx_block_t *q = tu_block(nd, "ubx/lfds_cyclic", "q");
	struct probe_journal *j;
	int two = 2, v;

	CHECK_OK(ubx_config_set(t, "num_chains", &two, 1));
	struct ubx_triggee c0[] = { { p1, 1, 0 } };
	struct ubx_triggee c1[] = { { p2, 1, 0 } };
	CHECK_OK(ubx_config_set(t, "chain0", c0, 1));
	CHECK_OK(ubx_config_set(t, "chain1", c1, 1));
	tu_set_str(q, "type_name", "int");
	CHECK_OK(ubx_block_init(q));
	CHECK_OK(ubx_block_start(q));
	CHECK_OK(ubx_ports_connect(ubx_port_get(src, "out"), ubx_port_get(t, "active_chain"), q));
	ubx_block_t *bs[] = { p1, p2, src, t };
	start_all(bs, 4);
	j = tu_journal_reset();
	v = 2;
	ubx_port_write(ubx_port_get(src, "out"), &v, 1);
	CHECK_OK(ubx_cblock_step(t));
	CHECK(tu_log_has(nd, "active_chain 2 ignored"));
	v = 1;
	ubx_port_write(ubx_port_get(src, "out"), &v, 1);
	CHECK_OK(ubx_cblock_step(t));
	v = -1;
	ubx_port_write(ubx_port_get(src, "out"), &v, 1);
	CHECK_OK(ubx_cblock_step(t));
	CHECK(tu_log_has(nd, "active_chain -1 ignored"));
	CHECK_JOURNAL(j, "1 2 2");
	ubx_node_destroy(nd);
}

/* Reads a whole file into buf (NUL-terminated). */
static void read_file(const char *path, char *buf, size_t size)
{
	FILE *f = fopen(path, "r");
	size_t n;

	if (!f) {
		fprintf(stderr, "cannot open %s\n", path);
		exit(1);
	}
	n = fread(buf, 1, size - 1, f);
	buf[n] = '\0';
	fclose(f);
}

/* Checks a CSV row "name, cnt, min, max, avg" of the tstats file. */
static void check_row(const char *csv, const char *name, unsigned long cnt)
{
	char prefix[80];
	const char *row;
	unsigned long got;
	double min, max, avg;

	snprintf(prefix, sizeof(prefix), "\n%s, ", name);
	row = strstr(csv, prefix);
	if (!row) {
		fprintf(stderr, "no row %s in:\n%s", name, csv);
		exit(1);
	}
	CHECK(sscanf(row + strlen(prefix), "%lu, %lf, %lf, %lf", &got, &min, &max, &avg) == 4);
	if (got != cnt) {
		fprintf(stderr, "row %s: cnt %lu, expected %lu\n", name, got, cnt);
		exit(1);
	}
	CHECK(min >= 0.0 && min <= avg && avg <= max);
}

/* tstats_mode 2: a row per block (a block in two entries has one row), then
 * the whole cycle; skip_first cycles are left out; the file is written on
 * stop; rows go to port tstats at the output rate. */
static void test_tstats_blocks(const char *dir)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p1 = tu_probe(nd, "p1", 1), *p2 = tu_probe(nd, "p2", 2),
		    *sink = tu_probe(nd, "sink", 9);
	ubx_block_t *t = tu_block(nd, "ubx/trig", "t");
	ubx_block_t *q = tu_block(nd, "ubx/lfds_cyclic", "q");
	int mode = 2;
	unsigned int skip = 2;
	double rate = 1e-9; /* every cycle */
	long qlen = 8;
	char path[512], csv[4096];
	struct ubx_tstat st[8];
	long n;

	struct ubx_triggee c0[] = { { p1, 1, 0 }, { p2, 2, 0 }, { p1, 1, 0 } };
	CHECK_OK(ubx_config_set(t, "chain0", c0, 3));
	CHECK_OK(ubx_config_set(t, "tstats_mode", &mode, 1));
	CHECK_OK(ubx_config_set(t, "tstats_skip_first", &skip, 1));
	CHECK_OK(ubx_config_set(t, "tstats_output_rate", &rate, 1));
	tu_set_str(t, "tstats_profile_path", dir);
	tu_set_str(t, "tstats_format", "ubx");
	tu_set_str(q, "type_name", "struct ubx_tstat");
	CHECK_OK(ubx_config_set(q, "buffer_len", &qlen, 1));
	CHECK_OK(ubx_block_init(q));
	CHECK_OK(ubx_block_start(q));
	CHECK_OK(ubx_ports_connect(ubx_port_get(t, "tstats"), ubx_port_get(sink, "tstat"), q));
	ubx_block_t *bs[] = { p1, p2, sink, t };
	start_all(bs, 4);
	for (int c = 0; c < 10; c++)
		CHECK_OK(ubx_cblock_step(t));
	/* The ring kept the last 8 rows written: the last cycle's three are at the end. */
	for (n = 0; n < 8 && ubx_port_read(ubx_port_get(sink, "tstat"), &st[n], 1) == 1; n++)
		;
	CHECK(n == 8);
	CHECK(strcmp(st[5].id, "p1") == 0 && st[5].cnt == 16);
	CHECK(strcmp(st[6].id, "p2") == 0 && st[6].cnt == 8);
	CHECK(strcmp(st[7].id, "t") == 0 && st[7].cnt == 8);
	CHECK(st[7].min_ns <= st[7].max_ns && st[7].sum_ns >= st[7].max_ns);

	snprintf(path, sizeof(path), "%s/t.tstats", dir);
	CHECK(access(path, F_OK) != 0); /* written on stop, not before */
	CHECK_OK(ubx_block_stop(t));
	read_file(path, csv, sizeof(csv));
	CHECK(strncmp(csv, "block, cnt, min_us, max_us, avg_us\n", 35) == 0);
	check_row(csv, "p1", 16);
	check_row(csv, "p2", 8);
	check_row(csv, "t", 8);
	CHECK(strstr(csv, "\np1, ") < strstr(csv, "\np2, ") && strstr(csv, "\np2, ") < strstr(csv, "\nt, "));
	ubx_node_destroy(nd);
}

/* tstats_mode 1: only the whole cycle; a block name with '/' makes a
 * subdirectory. */
static void test_tstats_chain(const char *dir)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p1 = tu_probe(nd, "p1", 1);
	ubx_block_t *t = tu_block(nd, "ubx/trig", "sub/t");
	int mode = 1;
	char path[512], csv[4096];

	struct ubx_triggee c0[] = { { p1, 1, 0 } };
	CHECK_OK(ubx_config_set(t, "chain0", c0, 1));
	CHECK_OK(ubx_config_set(t, "tstats_mode", &mode, 1));
	tu_set_str(t, "tstats_profile_path", dir);
	tu_set_str(t, "tstats_format", "ubx");
	ubx_block_t *bs[] = { p1, t };
	start_all(bs, 2);
	for (int c = 0; c < 5; c++)
		CHECK_OK(ubx_cblock_step(t));
	CHECK_OK(ubx_block_stop(t));
	snprintf(path, sizeof(path), "%s/sub/t.tstats", dir);
	read_file(path, csv, sizeof(csv));
	check_row(csv, "sub/t", 5);
	CHECK(strstr(csv, "\np1, ") == NULL);
	ubx_node_destroy(nd);
}

/* The row `prefix` of microblx's file: `prefix, cnt, min, max, avg` in
 * whole microseconds, cnt as expected. */
static void check_row_microblx(const char *csv, const char *prefix, unsigned long cnt)
{
	char key[96];
	const char *row;
	unsigned long got;
	long long min, max, avg;
	int end = 0;

	snprintf(key, sizeof(key), "\n%s, ", prefix);
	row = strstr(csv, key);
	if (!row) {
		fprintf(stderr, "no row %s in:\n%s", prefix, csv);
		exit(1);
	}
	CHECK(sscanf(row + strlen(key), "%lu, %lld, %lld, %lld\n%n", &got, &min, &max, &avg, &end) == 4 &&
		end > 0);
	if (got != cnt) {
		fprintf(stderr, "row %s: cnt %lu, expected %lu\n", prefix, got, cnt);
		exit(1);
	}
	CHECK(min >= 0 && min <= avg && avg <= max);
}

/* tstats_format microblx (the default), mode 2: per chain, one row per
 * entry (a block in two entries has two) as chain<N>,<block>, then the
 * chain's chain<N>,#total#; the file is <path>/<name, '/' made '-'>.tstats. */
static void test_tstats_microblx(const char *dir)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *p1 = tu_probe(nd, "p1", 1), *p2 = tu_probe(nd, "p2", 2),
		    *src = tu_probe(nd, "src", 9);
	ubx_block_t *t = tu_block(nd, "ubx/trig", "sub/mt");
	ubx_block_t *q = tu_block(nd, "ubx/lfds_cyclic", "q");
	int mode = 2, two = 2, one = 1;
	char path[512], csv[4096];

	CHECK_OK(ubx_config_set(t, "num_chains", &two, 1));
	struct ubx_triggee c0[] = { { p1, 1, 0 }, { p2, 2, 0 }, { p1, 1, 0 } };
	struct ubx_triggee c1[] = { { p2, 1, 0 } };
	CHECK_OK(ubx_config_set(t, "chain0", c0, 3));
	CHECK_OK(ubx_config_set(t, "chain1", c1, 1));
	CHECK_OK(ubx_config_set(t, "tstats_mode", &mode, 1));
	/* A folder that does not exist yet: made on stop, as for our format. */
	snprintf(path, sizeof(path), "%s/new/dir", dir);
	tu_set_str(t, "tstats_profile_path", path);
	tu_set_str(q, "type_name", "int");
	CHECK_OK(ubx_block_init(q));
	CHECK_OK(ubx_block_start(q));
	CHECK_OK(ubx_ports_connect(ubx_port_get(src, "out"), ubx_port_get(t, "active_chain"), q));
	ubx_block_t *bs[] = { p1, p2, src, t };
	start_all(bs, 4);
	for (int c = 0; c < 4; c++)
		CHECK_OK(ubx_cblock_step(t));
	ubx_port_write(ubx_port_get(src, "out"), &one, 1);
	for (int c = 0; c < 3; c++)
		CHECK_OK(ubx_cblock_step(t));
	CHECK_OK(ubx_block_stop(t));
	snprintf(path, sizeof(path), "%s/new/dir/sub-mt.tstats", dir);
	read_file(path, csv, sizeof(csv));
	CHECK(strncmp(csv, "block, cnt, min_us, max_us, avg_us\n", 35) == 0);
	check_row_microblx(csv, "chain0,p1", 4);
	check_row_microblx(csv, "chain0,p2", 4);
	check_row_microblx(csv, "chain0,#total#", 4);
	check_row_microblx(csv, "chain1,p2", 3);
	check_row_microblx(csv, "chain1,#total#", 3);
	/* both p1 entries have their row, in order; chain0 before chain1 */
	CHECK(strstr(strstr(csv, "\nchain0,p1, ") + 1, "\nchain0,p1, ") > strstr(csv, "\nchain0,p2, "));
	CHECK(strstr(csv, "\nchain0,#total#, ") < strstr(csv, "\nchain1,p2, "));
	ubx_node_destroy(nd);
}

/* Sets chain0 = { e } on a fresh trig and expects init to fail with a log
 * message containing `msg`. */
static void expect_bad_entry(struct ubx_triggee e, int self, const char *msg)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *t = tu_block(nd, "ubx/trig", "t");

	if (self)
		e.b = t;
	else if (e.b == (ubx_block_t *)1)
		e.b = tu_block(nd, "ubx/lfds_cyclic", "q");
	else if (e.b)
		e.b = tu_probe(nd, "p", 1);
	CHECK_OK(ubx_config_set(t, "chain0", &e, 1));
	CHECK(ubx_block_init(t) != 0);
	CHECK(t->state == UBX_STATE_PREINIT);
	if (!tu_log_has(nd, msg)) {
		fprintf(stderr, "log has no \"%s\"\n", msg);
		exit(1);
	}
	ubx_node_destroy(nd);
}

static void test_config_errors(void)
{
	/* num_chains: both limits (1 and TRIG_MAX_CHAINS pass, 0 and one more
	 * are refused, naming the range); tstats_output_rate below 0 */
	{
		static const int counts[] = { 0, 1, TRIG_MAX_CHAINS, TRIG_MAX_CHAINS + 1 };
		double rate = -1.0;

		for (int k = 0; k < 4; k++) {
			ubx_node_t *nd = tu_node(modules);
			ubx_block_t *t = tu_block(nd, "ubx/trig", "t");
			int ok = counts[k] >= 1 && counts[k] <= TRIG_MAX_CHAINS;
			char want[64];

			snprintf(want, sizeof(want), "config 'num_chains': %d, expected 1..%d", counts[k], TRIG_MAX_CHAINS);
			if (ok) {
				CHECK_OK(ubx_config_set(t, "num_chains", &counts[k], 1));
				CHECK_OK(ubx_block_init(t));
			} else {
				CHECK(ubx_config_set(t, "num_chains", &counts[k], 1) != 0 || ubx_block_init(t) != 0);
				CHECK(t->state == UBX_STATE_PREINIT);
				if (!tu_log_has(nd, want)) {
					fprintf(stderr, "log has no \"%s\"\n", want);
					exit(1);
				}
			}
			ubx_node_destroy(nd);
		}
		ubx_node_t *nd = tu_node(modules);
		ubx_block_t *t = tu_block(nd, "ubx/trig", "t");

		CHECK_OK(ubx_config_set(t, "tstats_output_rate", &rate, 1));
		CHECK(ubx_block_init(t) != 0);
		CHECK(tu_log_has(nd, "tstats_output_rate"));
		ubx_node_destroy(nd);
	}

	ubx_block_t *some = (ubx_block_t *)2; /* replaced by a real probe */
	ubx_block_t *iblock = (ubx_block_t *)1;

	expect_bad_entry((struct ubx_triggee){ NULL, 1, 0 }, 0, "chain0[0]: b is unset");
	expect_bad_entry((struct ubx_triggee){ some, -2, 0 }, 0, "config 'chain0': at num_steps: -2, expected >= -1");
	expect_bad_entry((struct ubx_triggee){ some, 1, -1 }, 0, "config 'chain0': at every: -1, expected >= 0");
	expect_bad_entry((struct ubx_triggee){ NULL, 1, 0 }, 1, "cannot step itself");
	expect_bad_entry((struct ubx_triggee){ iblock, 1, 0 }, 0, "is an iblock");

	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *t = tu_block(nd, "ubx/trig", "t");
	int mode = 3;
	CHECK_OK(ubx_config_set(t, "tstats_mode", &mode, 1));
	CHECK(ubx_block_init(t) != 0);
	CHECK(tu_log_has(nd, "config 'tstats_mode': 3, expected 0..2"));
	ubx_node_destroy(nd);

	/* A block of another node is refused, also when this node has a
	 * block of the same name (found by name, compared by pointer). */
	nd = tu_node(modules);
	ubx_node_t *other = tu_node(modules);
	t = tu_block(nd, "ubx/trig", "t");
	ubx_block_t *mine = tu_probe(nd, "p", 1);
	struct ubx_triggee foreign[] = { { mine, 1, 0 }, { tu_probe(other, "p", 2), 1, 0 } };
	CHECK_OK(ubx_config_set(t, "chain0", foreign, 2));
	CHECK(ubx_block_init(t) != 0);
	CHECK(tu_log_has(nd, "config chain0[1]: b is not a block of this node"));
	CHECK_OK(ubx_config_set(t, "chain0", foreign, 1));
	CHECK_OK(ubx_block_init(t));
	ubx_node_destroy(other);
	ubx_node_destroy(nd);

	/* -1 disables an entry: its block is not even looked at. */
	nd = tu_node(modules);
	t = tu_block(nd, "ubx/trig", "t");
	struct ubx_triggee off = { NULL, -1, 0 };
	CHECK_OK(ubx_config_set(t, "chain0", &off, 1));
	CHECK_OK(ubx_block_init(t));
	CHECK_OK(ubx_block_start(t));
	CHECK_OK(ubx_cblock_step(t));
	ubx_node_destroy(nd);
}

/* Two trigs stepping each other (set by C code, no Lua check in front):
 * init refuses each, naming the cycle; a cycle formed after init is
 * refused at start; one the checks cannot see (a config changed without
 * a new init) is stepped once and returns, never recursing. */
static void test_trigger_cycles(void)
{
	ubx_node_t *nd = tu_node(modules);
	ubx_block_t *t = tu_block(nd, "ubx/trig", "t");
	ubx_block_t *u = tu_block(nd, "ubx/trig", "u");
	ubx_block_t *p = tu_probe(nd, "p1", 1);
	struct ubx_triggee to_u = { u, 1, 0 }, to_t = { t, 1, 0 }, to_p = { p, 1, 0 };
	struct probe_journal *j;

	CHECK_OK(ubx_config_set(t, "chain0", &to_u, 1));
	CHECK_OK(ubx_config_set(u, "chain0", &to_t, 1));
	CHECK(ubx_block_init(t) != 0);
	CHECK(tu_log_has(nd, "trigger cycle t -> u -> t"));
	CHECK(ubx_block_init(u) != 0);
	CHECK(tu_log_has(nd, "trigger cycle u -> t -> u"));
	CHECK(t->state == UBX_STATE_PREINIT);

	/* A disabled entry closes no cycle. */
	to_t.num_steps = -1;
	CHECK_OK(ubx_config_set(u, "chain0", &to_t, 1));
	CHECK_OK(ubx_block_init(t));
	CHECK_OK(ubx_block_init(u));
	/* Enabled after init: start refuses it, nothing runs. */
	to_t.num_steps = 1;
	CHECK_OK(ubx_config_set(u, "chain0", &to_t, 1));
	CHECK(ubx_block_start(u) != 0);
	CHECK(tu_log_has(nd, "trigger cycle u -> t -> u"));

	/* t's config no longer steps u (t keeps the chain it read at init), u
	 * re-read with its chain to t: the configs have no cycle, the chains
	 * do. Stepping t steps u, whose step of t returns at once. */
	CHECK_OK(ubx_config_set(t, "chain0", &to_p, 1));
	CHECK_OK(ubx_block_cleanup(u));
	CHECK_OK(ubx_block_init(u));
	start_all(&p, 1);
	CHECK_OK(ubx_block_start(u));
	CHECK_OK(ubx_block_start(t));
	CHECK_OK(ubx_cblock_step(t));
	CHECK(u->stat_num_steps == 1);
	CHECK(t->stat_num_steps == 2); /* the step from u counted, its chain not run again */
	CHECK_OK(ubx_block_stop(t));
	CHECK(tu_log_has(nd, "stepped 1 times while stepping (a trigger cycle)"));
	ubx_node_destroy(nd);

	/* An empty chain (unset or {}) is valid and steps nothing, also timed. */
	nd = tu_node(modules);
	t = tu_block(nd, "ubx/trig", "t");
	int mode = 2;
	CHECK_OK(ubx_config_set(t, "tstats_mode", &mode, 1));
	start_all(&t, 1);
	j = tu_journal_reset();
	for (int c = 0; c < 3; c++)
		CHECK_OK(ubx_cblock_step(t));
	CHECK_JOURNAL(j, "");
	ubx_node_destroy(nd);
}

int main(void)
{
	char dir[] = "/tmp/test_trig_XXXXXX";

	CHECK(mkdtemp(dir) != NULL);
	test_chain_semantics();
	test_plain_runs();
	test_chain_switch();
	test_chain_switch_limits();
	test_tstats_blocks(dir);
	test_tstats_chain(dir);
	test_tstats_microblx(dir);
	test_config_errors();
	test_trigger_cycles();
	{
		char cmd[64];
		snprintf(cmd, sizeof(cmd), "rm -rf %s", dir);
		CHECK(system(cmd) == 0);
	}
	printf("test_trig: ok\n");
	return 0;
}
