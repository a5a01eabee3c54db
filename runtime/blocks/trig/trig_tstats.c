/* trig_tstats.c: timing statistics of a trigger (accumulating, CSV file). */
#include "trig_tstats.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include <ubx/block.h>

void trig_tstat_init(struct ubx_tstat *s, const char *id)
{
	snprintf(s->id, sizeof(s->id), "%s", id);
	trig_tstat_reset(s);
}

void trig_tstat_reset(struct ubx_tstat *s)
{
	s->cnt = 0;
	s->min_ns = 0;
	s->max_ns = 0;
	s->sum_ns = 0;
}

/* Microseconds of a duration row: min, max, average (0 for an empty row). */
static void tstat_us(const struct ubx_tstat *s, double *min, double *max, double *avg)
{
	*min = (double)s->min_ns / 1e3;
	*max = (double)s->max_ns / 1e3;
	*avg = s->cnt ? (double)s->sum_ns / (double)s->cnt / 1e3 : 0.0;
}

/* mkdir -p of every directory before the last '/' of path (modified in
 * place, restored). Returns 0 or -1 with errno set. */
static int mkdir_parents(char *path)
{
	for (char *p = strchr(path + 1, '/'); p; p = strchr(p + 1, '/')) {
		*p = '\0';
		int r = mkdir(path, 0777);
		int e = errno;
		*p = '/';
		if (r != 0 && e != EEXIST) {
			errno = e;
			return -1;
		}
	}
	return 0;
}

int trig_tstats_write(const ubx_block_t *b, const char *dir, const char *name,
	const struct ubx_tstat *rows, size_t num_rows)
{
	char path[4096];
	FILE *f;
	int ok;

	if (snprintf(path, sizeof(path), "%s/%s.tstats", dir, name) >= (int)sizeof(path)) {
		ubx_err(b, "tstats: path %s/%s.tstats too long", dir,
			name);
		return UBX_ESYSTEM;
	}
	if (mkdir_parents(path) != 0 || (f = fopen(path, "w")) == NULL) {
		ubx_err(b, "tstats: cannot write %s: %s", path,
			strerror(errno));
		return UBX_ESYSTEM;
	}
	ok = fprintf(f, "block, cnt, min_us, max_us, avg_us\n") > 0;
	for (size_t i = 0; i < num_rows && ok; i++) {
		double min, max, avg;
		tstat_us(&rows[i], &min, &max, &avg);
		ok = fprintf(f, "%s, %llu, %.3f, %.3f, %.3f\n", rows[i].id,
			     (unsigned long long)rows[i].cnt, min, max, avg) > 0;
	}
	if (fclose(f) != 0)
		ok = 0;
	if (!ok) {
		ubx_err(b, "tstats: writing %s failed: %s", path,
			strerror(errno));
		return UBX_ESYSTEM;
	}
	return 0;
}

int trig_tstats_write_microblx(const ubx_block_t *b, const char *dir, const char *name,
	const struct trig_tstats_row *rows, size_t num_rows)
{
	char path[4096];
	FILE *f;
	int ok;

	if (snprintf(path, sizeof(path), "%s/%s.tstats", dir, name) >= (int)sizeof(path)) {
		ubx_err(b, "tstats: path %s/%s.tstats too long", dir, name);
		return UBX_ESYSTEM;
	}
	for (char *p = path + strlen(dir) + 1; *p; p++)
		if (*p == '/')
			*p = '-';
	/* The directory is made as for our format (a path not there yet). */
	if (mkdir_parents(path) != 0 || (f = fopen(path, "w")) == NULL) {
		ubx_err(b, "tstats: cannot write %s: %s", path, strerror(errno));
		return UBX_ESYSTEM;
	}
	ok = fprintf(f, "block, cnt, min_us, max_us, avg_us\n") > 0;
	for (size_t i = 0; i < num_rows && ok; i++) {
		const struct ubx_tstat *s = rows[i].stat;
		int64_t avg = s->cnt ? s->sum_ns / (int64_t)s->cnt : 0;

		ok = fprintf(f, "chain%zu,%s, %llu, %lld, %lld, %lld\n", rows[i].chain, s->id,
			     (unsigned long long)s->cnt, (long long)(s->min_ns / 1000),
			     (long long)(s->max_ns / 1000), (long long)(avg / 1000)) > 0;
	}
	if (fclose(f) != 0)
		ok = 0;
	if (!ok) {
		ubx_err(b, "tstats: writing %s failed: %s", path, strerror(errno));
		return UBX_ESYSTEM;
	}
	return 0;
}

void trig_tstats_log(const ubx_block_t *b, const struct ubx_tstat *rows, size_t num_rows)
{
	for (size_t i = 0; i < num_rows; i++) {
		double min, max, avg;
		tstat_us(&rows[i], &min, &max, &avg);
		ubx_info(b, "tstats %s: cnt %llu, min %.3f us, max %.3f us, avg %.3f us", rows[i].id,
			(unsigned long long)rows[i].cnt, min, max, avg);
	}
}
