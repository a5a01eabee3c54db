/* trig_cycle.h: finds trigger cycles (a trigger that, through the chains it steps, would step itself again). */
#ifndef UBX_TRIG_CYCLE_H
#define UBX_TRIG_CYCLE_H

#include <stddef.h>

#include <ubx/ubx.h>

/* Walks the configured chains from trigger b (its own, then those of every
 * passive trigger, TRIGGER without ACTIVE, they step, through enabled
 * entries). Returns 1 and writes the first cycle found into buf
 * ("t -> u -> t", cut to size), 0 when there is none, or UBX_ENOMEM. Not
 * step path: it allocates. */
int trig_cycle_find(const ubx_block_t *b, char *buf, size_t size);

#endif
