/* mq_owner.c: the owner lock of a queue (mq_owner.h). On Linux a mqd_t is
 * a file descriptor, so fcntl's record locks apply to it. */
#include "mq_owner.h"

#include <fcntl.h>
#include <string.h>
#include <unistd.h>

/* The lock: a write lock on byte 0 (queues have no bytes; the range only
 * names the lock). */
static void mq_owner_lock(struct flock *fl)
{
	memset(fl, 0, sizeof(*fl));
	fl->l_type = F_WRLCK;
	fl->l_whence = SEEK_SET;
	fl->l_start = 0;
	fl->l_len = 1;
}

pid_t mq_owner_claim(mqd_t q)
{
	struct flock fl;
	pid_t owner;

	mq_owner_lock(&fl);
	if (fcntl((int)q, F_SETLK, &fl) == 0)
		return 0;
	owner = mq_owner_of(q);
	return owner > 0 ? owner : -1;
}

pid_t mq_owner_of(mqd_t q)
{
	struct flock fl;

	mq_owner_lock(&fl);
	if (fcntl((int)q, F_GETLK, &fl) != 0)
		return -1;
	return fl.l_type == F_UNLCK ? 0 : fl.l_pid;
}
