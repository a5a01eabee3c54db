/* step_ref.h: the step benchmark's reference loop (step_ref.c). */
#ifndef UBX_TRIG_STEP_REF_H
#define UBX_TRIG_STEP_REF_H

#include <stddef.h>

/* One "block" of the reference: a function and the 8 bytes it writes. */
struct step_ref {
	void (*fn)(double *dst);
	double *dst;
};

/* Fills r[0..n) with entries writing buf[0..n). */
void step_ref_init(struct step_ref *r, double *buf, size_t n);

/* Calls every entry of r[0..n) once per cycle, cycles times. */
void bench_ref_cycles(const struct step_ref *r, size_t n, long cycles);

#endif
