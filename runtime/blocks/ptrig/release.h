/* release.h: when a periodic thread releases next (a pure function, so its
 * phase rule is tested without timing: test/test_ptrig.c). */
#ifndef UBX_PTRIG_RELEASE_H
#define UBX_PTRIG_RELEASE_H

#include <stdint.h>

/* The release after `prev` for a thread that is done at `now`: the next
 * period boundary, or, after an overrun, the first boundary still ahead
 * (keeping the phase; missed releases are skipped, not run in a burst).
 * Adds the number skipped to *skipped. */
static inline int64_t ptrig_release_next(int64_t prev, int64_t period, int64_t now, long *skipped)
{
	int64_t next = prev + period;

	if (next < now) {
		int64_t missed = (now - next) / period + 1;
		*skipped += (long)missed;
		next += missed * period;
	}
	return next;
}

#endif
