/* mq_owner.h: which running process owns a queue of ubx/mqueue (docs/mqueue.md, "Ownership").
 *
 * The owner holds a POSIX record lock (F_WRLCK) on the queue's descriptor:
 * the kernel drops it when the process ends, however it ends (SIGKILL, a
 * crash), so "no lock" means the queue was left by an instance that is no
 * longer running, and F_GETLK names the owner's PID (in the asking
 * process's PID namespace). Used by the block and by ubx-mq. */
#ifndef UBX_MQ_OWNER_H
#define UBX_MQ_OWNER_H

#include <mqueue.h>
#include <sys/types.h>

/* Takes the lock on q (opened for writing). Returns 0, or the PID (> 0) of
 * another running process that holds it, or -1 (errno) on failure. */
pid_t mq_owner_claim(mqd_t q);

/* The PID of the other running process that owns q, 0 when none does (a
 * queue left behind; a lock of this process does not count), -1 (errno). */
pid_t mq_owner_of(mqd_t q);

#endif
