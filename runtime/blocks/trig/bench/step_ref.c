/* step_ref.c: the reference of the step benchmark, the physical floor of
 * "step N blocks": a plain C loop calling N function pointers that each
 * write 8 bytes to a buffer. A file of its own, so that the compiler cannot
 * see through the pointers (a block's step hook is in another module). */
#include "step_ref.h"

static void ref_write(double *dst)
{
	*dst = 1.0;
}

void step_ref_init(struct step_ref *r, double *buf, size_t n)
{
	for (size_t i = 0; i < n; i++)
		r[i] = (struct step_ref){ ref_write, &buf[i] };
}

__attribute__((noinline)) void bench_ref_cycles(const struct step_ref *r, size_t n, long cycles)
{
	for (long c = 0; c < cycles; c++)
		for (size_t i = 0; i < n; i++)
			r[i].fn(r[i].dst);
}
