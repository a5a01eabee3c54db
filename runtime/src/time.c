/* time.c: the monotonic clock blocks and triggers measure with. */
#include <time.h>

#include <ubx/ubx.h>

/* clock_gettime(CLOCK_MONOTONIC) goes through the vDSO on Linux: no system
 * call, so it is step path safe. UBX_ESYSTEM if the clock fails. */
int ubx_gettime(struct ubx_timespec *ts)
{
	struct timespec t;

	if (clock_gettime(CLOCK_MONOTONIC, &t) != 0)
		return UBX_ESYSTEM;
	ts->sec = t.tv_sec;
	ts->nsec = t.tv_nsec;
	return UBX_OK;
}

int64_t ubx_ts_to_ns(const struct ubx_timespec *ts)
{
	return ts->sec * 1000000000LL + ts->nsec;
}
