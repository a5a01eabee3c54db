/* trig_tstats.h: timing statistics of a trigger (accumulating, CSV file). */
#ifndef UBX_TRIG_TSTATS_H
#define UBX_TRIG_TSTATS_H

#include <stddef.h>
#include <stdint.h>

#include <ubx/ubx.h>

/* Empties s and names it id (truncated to fit). Cannot fail. */
void trig_tstat_init(struct ubx_tstat *s, const char *id);

/* Forgets the durations, keeps the id. Cannot fail. */
void trig_tstat_reset(struct ubx_tstat *s);

/* Accounts one duration. Step path safe. */
static inline void trig_tstat_add(struct ubx_tstat *s, int64_t ns)
{
	if (s->cnt == 0 || ns < s->min_ns)
		s->min_ns = ns;
	if (s->cnt == 0 || ns > s->max_ns)
		s->max_ns = ns;
	s->sum_ns += ns;
	s->cnt++;
}

/* Writes the rows as CSV `block, cnt, min_us, max_us, avg_us` (a header
 * line, then one line per row) to DIR/NAME.tstats, creating the directories
 * a '/' in NAME implies. Returns 0, or UBX_ESYSTEM after logging the file
 * and the reason as block b. */
int trig_tstats_write(const ubx_block_t *b, const char *dir, const char *name,
	const struct ubx_tstat *rows, size_t num_rows);

/* A row of microblx's file: the chain it belongs to and its statistics
 * (whose id is the block's name, or #total#). */
struct trig_tstats_row {
	size_t chain;
	const struct ubx_tstat *stat;
};

/* Writes microblx's file: DIR/NAME.tstats with every '/' of NAME made '-'
 * (one flat directory, as microblx names it), the header line `block, cnt,
 * min_us, max_us, avg_us`, then `chain<N>,<id>, cnt, min, max, avg` per
 * row in whole microseconds (truncated, an empty row all 0). Returns 0, or
 * UBX_ESYSTEM after logging the file and the reason as block b. */
int trig_tstats_write_microblx(const ubx_block_t *b, const char *dir, const char *name,
	const struct trig_tstats_row *rows, size_t num_rows);

/* Logs the rows at level info as block b (when no directory is set). */
void trig_tstats_log(const ubx_block_t *b, const struct ubx_tstat *rows, size_t num_rows);

#endif
