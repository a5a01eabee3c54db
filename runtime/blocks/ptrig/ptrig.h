/* ptrig.h: the period type of ubx/ptrig (struct ptrig_period, registered by module ptrig). */
#ifndef UBX_PTRIG_H
#define UBX_PTRIG_H

/* The thread's period: sec seconds plus usec microseconds (each >= 0; both
 * 0: free-running, the chain is stepped again as soon as it returns). */
struct ptrig_period {
	long sec;
	long usec;
};

#endif
