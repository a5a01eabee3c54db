/* mqueue.c: ubx/mqueue, an iblock over a POSIX message queue, for processes and tools outside the node.
 *
 * One message is one write: at most data_len elements of type_name. The
 * queue is named after type, length and mq_id (mq_name.h, docs/mqueue.md) so
 * that ubx-mq can decode it without being told; or, with mq_naming
 * "microblx" (or UBX_MQ_NAMING=microblx for every queue of the process), as
 * microblx names it, for microblx's tools and programs. Reads and writes are one
 * mq_receive/mq_send each: a system call that does not wait, or with
 * `blocking` waits at most MQUEUE_WAIT_NS, so that a trigger thread stuck
 * on a silent queue still sees its stop. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <mqueue.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"
#include "mq_name.h"
#include "mq_owner.h"

enum { MQUEUE_DEFAULT_BUFFER_LEN = 10 }; /* Linux's default fs.mqueue.msg_max */

/* The longest a blocking read or write waits (docs/mqueue.md). */
#define MQUEUE_WAIT_NS 100000000L

/* The queues this process uses, each with one descriptor of its own that
 * holds the owner lock (mq_owner.h) for all of the process's users: two
 * iblocks of one node may name the same queue (a loopback), which is not a
 * second instance. POSIX record locks belong to the process and go when
 * any of its descriptors of the queue is closed, so the lock is taken again
 * after every close while users remain. Only init and cleanup touch the
 * list (under the mutex): never the step path. */
struct mqueue_claim {
	struct mqueue_claim *next;
	mqd_t lock_q;
	int users;
	int unlinked; /* removed already: never again (the name may be another's by now) */
	char name[NAME_MAX + 2];
};

static struct mqueue_claim *mqueue_claims;
static pthread_mutex_t mqueue_claims_lock = PTHREAD_MUTEX_INITIALIZER;

struct mqueue_info {
	mqd_t mq;
	struct mqueue_claim *claim;
	const ubx_type_t *type;
	size_t data_len;
	size_t msg_size; /* data_len * type->size bytes */
	int unlink;
	int blocking;
	unsigned long dropped; /* writes lost to a full queue or a wrong type */
	unsigned long errors;  /* reads that failed */
	char name[NAME_MAX + 2];
	unsigned char buf[]; /* msg_size bytes: mq_receive needs a full-size buffer */
};

static const ubx_proto_config_t mqueue_configs[] = {
	{ .name = "mq_id", .doc = "queue id, the last part of the queue name (required)", .type_name = "char", .min = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "type_name", .doc = "registered type of the messages (required)", .type_name = "char", .min = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "data_len", .doc = "elements per message (default 1)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1", .checks = UBX_CHECKS(UBX_AT_LEAST(1)) },
	{ .name = "buffer_len", .doc = "messages the queue holds (default 10)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "10", .checks = UBX_CHECKS(UBX_AT_LEAST(1)) },
	{ .name = "blocking", .doc = "1: reads wait for a message, writes for room, up to 100 ms (default 0)", .type_name = "uint32_t", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "0", .checks = UBX_CHECKS(UBX_RANGE(0, 1)) },
	{ .name = "unlink", .doc = "1: remove the queue on cleanup (default 1)", .type_name = "uint32_t", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1", .checks = UBX_CHECKS(UBX_RANGE(0, 1)) },
	{ .name = "mq_naming", .doc = "queue name: ubx (/ubx:<type>:<len>:<mq_id>) or microblx (/ubx_<md5 of type>_<len>_<mq_id>); unset: $UBX_MQ_NAMING, else ubx", .type_name = "char", .attrs = UBX_CONFIG_CONST, .checks = UBX_CHECKS(UBX_ONE_OF("ubx", "microblx")) },
	{ 0 },
};

static const ubx_proto_port_t mqueue_ports[] = { { 0 } };

/* This process's claim of the queue `name`, or NULL. Under the mutex. */
static struct mqueue_claim *mqueue_claim_find(const char *name)
{
	for (struct mqueue_claim *c = mqueue_claims; c; c = c->next) {
		if (strcmp(c->name, name) == 0)
			return c;
	}
	return NULL;
}

/* Logs mq_open's failure with the reason and the limits that apply. */
static void mqueue_open_error(ubx_block_t *b, const struct mqueue_info *inf, size_t buffer_len, int e)
{
	ubx_err(b, "mq_open %s (buffer_len %zu, %zu-byte messages): %s%s", inf->name, buffer_len,
		inf->msg_size, strerror(e),
		e == EINVAL || e == EMFILE
			? " (limits: /proc/sys/fs/mqueue/msg_max, msgsize_max, ulimit -q)"
			: "");
}

/* Opens the queue for the first user in this process and claims it:
 * creates it, or opens the one that exists when no other running process
 * owns it. One left by an instance no longer running is removed and made
 * anew (unlink = 1: its owner would have removed it, had it ended
 * cleanly), or taken over with its messages (unlink = 0). Returns the
 * descriptor and sets *claim_q (the lock's own descriptor), or -1 after
 * logging why: another running process owns it (*ret UBX_EEXIST, its PID
 * named), mq_open failed (UBX_ESYSTEM). */
static mqd_t mqueue_open_claimed(ubx_block_t *b, const struct mqueue_info *inf, struct mq_attr *attr,
	int flags, size_t buffer_len, mqd_t *claim_q, int *ret)
{
	mqd_t q = mq_open(inf->name, O_RDWR | O_CREAT | O_EXCL | flags, 0660, attr);
	pid_t owner;

	*ret = UBX_ESYSTEM;
	if (q == (mqd_t)-1 && errno == EEXIST) {
		q = mq_open(inf->name, O_RDWR | flags);
		owner = q == (mqd_t)-1 ? -1 : mq_owner_of(q);
		if (owner > 0) {
			ubx_err(b, "queue %s is owned by the running process %d (another instance of this "
				   "system?): stop it, or give this one other mq_ids",
				inf->name, (int)owner);
			mq_close(q);
			*ret = UBX_EEXIST;
			return (mqd_t)-1;
		}
		if (q != (mqd_t)-1 && inf->unlink) {
			mq_close(q);
			mq_unlink(inf->name);
			q = mq_open(inf->name, O_RDWR | O_CREAT | O_EXCL | flags, 0660, attr);
			ubx_notice(b, "removed queue %s, left by an instance that is no longer running",
				inf->name);
		} else if (q != (mqd_t)-1) {
			ubx_notice(b, "took over queue %s and its messages, left by an instance that is no "
				      "longer running (unlink = 0)",
				inf->name);
		}
	}
	if (q == (mqd_t)-1) {
		mqueue_open_error(b, inf, buffer_len, errno);
		return (mqd_t)-1;
	}
	*claim_q = mq_open(inf->name, O_RDWR | O_NONBLOCK);
	owner = *claim_q == (mqd_t)-1 ? -1 : mq_owner_claim(*claim_q);
	if (owner != 0) {
		if (owner > 0)
			ubx_err(b, "queue %s is owned by the running process %d (another instance of this "
				   "system?): stop it, or give this one other mq_ids",
				inf->name, (int)owner);
		else
			ubx_err(b, "queue %s: cannot lock it: %s", inf->name, strerror(errno));
		if (*claim_q != (mqd_t)-1)
			mq_close(*claim_q);
		mq_close(q);
		*ret = owner > 0 ? UBX_EEXIST : UBX_ESYSTEM;
		return (mqd_t)-1;
	}
	*ret = UBX_OK;
	return q;
}

/* Opens the queue for this block: the process's claim when it has one,
 * else a new one (mqueue_open_claimed). Returns UBX_OK with inf->mq and
 * inf->claim set, or the error (logged). */
static int mqueue_open(ubx_block_t *b, struct mqueue_info *inf, struct mq_attr *attr, size_t buffer_len)
{
	int flags = inf->blocking ? 0 : O_NONBLOCK;
	struct mqueue_claim *c;
	mqd_t claim_q = (mqd_t)-1;
	int ret = UBX_OK;

	pthread_mutex_lock(&mqueue_claims_lock);
	c = mqueue_claim_find(inf->name);
	if (c) {
		inf->mq = mq_open(inf->name, O_RDWR | flags);
		if (inf->mq == (mqd_t)-1) {
			mqueue_open_error(b, inf, buffer_len, errno);
			ret = UBX_ESYSTEM;
		}
	} else {
		inf->mq = mqueue_open_claimed(b, inf, attr, flags, buffer_len, &claim_q, &ret);
		c = ret ? NULL : calloc(1, sizeof(*c));
		if (!ret && !c) {
			mq_close(inf->mq);
			mq_close(claim_q);
			ret = UBX_ENOMEM;
		}
		if (c) {
			c->lock_q = claim_q;
			snprintf(c->name, sizeof(c->name), "%s", inf->name);
			c->next = mqueue_claims;
			mqueue_claims = c;
		}
	}
	if (!ret) {
		c->users++;
		inf->claim = c;
	}
	pthread_mutex_unlock(&mqueue_claims_lock);
	return ret;
}

/* Closes this block's descriptor and, with unlink, removes the queue (the
 * process's other users keep what they have open); the last user of the
 * process drops the claim. Only an owner ever unlinks, and once. */
static void mqueue_close(struct mqueue_info *inf, int do_unlink)
{
	struct mqueue_claim *c = inf->claim, **pp;

	pthread_mutex_lock(&mqueue_claims_lock);
	mq_close(inf->mq);
	if (do_unlink && !c->unlinked) {
		mq_unlink(c->name);
		c->unlinked = 1;
	}
	if (--c->users > 0) {
		mq_owner_claim(c->lock_q); /* the close dropped the process's lock */
	} else {
		for (pp = &mqueue_claims; *pp != c; pp = &(*pp)->next)
			;
		*pp = c->next;
		mq_close(c->lock_q);
		free(c);
	}
	pthread_mutex_unlock(&mqueue_claims_lock);
}

/* The queue name for this block into inf->name: in the naming its
 * mq_naming config asks for, else the one $UBX_MQ_NAMING names, else ours.
 * Returns UBX_OK, or logs and returns UBX_ECONFIG_VALUE for an unknown
 * naming or an mq_id microblx's naming cannot carry, UBX_EOVERFLOW for a
 * name beyond NAME_MAX, or the error reading the config. */
static int mqueue_name(ubx_block_t *b, struct mqueue_info *inf, const char *type_name, const char *mq_id)
{
	char naming[16];
	const char *from = "config mq_naming";
	long n = blkcfg_string(b, "mq_naming", naming, sizeof(naming));
	const char *env = getenv("UBX_MQ_NAMING");

	if (n < 0)
		return (int)n; /* logged */
	if (n == 0 && env && env[0]) {
		from = "UBX_MQ_NAMING";
		n = (long)snprintf(naming, sizeof(naming), "%s", env);
	}
	if (n == 0 || strcmp(naming, "ubx") == 0) {
		if (mq_name_format(inf->name, sizeof(inf->name), type_name, (long)inf->data_len, mq_id)) {
			ubx_err(b, "config mq_id: queue name for '%s' longer than %d characters", mq_id,
				NAME_MAX);
			return UBX_EOVERFLOW;
		}
		return UBX_OK;
	}
	if (strcmp(naming, "microblx") != 0) {
		ubx_err(b, "%s: unknown queue naming '%s' (expected ubx or microblx)", from, naming);
		return UBX_ECONFIG_VALUE;
	}
	if (strchr(mq_id, '/')) {
		ubx_err(b, "config mq_id: '%s' holds a '/', which microblx's queue names (%s) cannot carry: "
			   "give an mq_id without it",
			mq_id, from);
		return UBX_ECONFIG_VALUE;
	}
	if (mq_name_format_microblx(inf->name, sizeof(inf->name), type_name, (long)inf->data_len, mq_id)) {
		ubx_err(b, "config mq_id: microblx's queue name for '%s' longer than %d characters", mq_id,
			NAME_MAX);
		return UBX_EOVERFLOW;
	}
	return UBX_OK;
}

/* Opens (creating when needed) the queue and claims it for this process
 * (docs/mqueue.md, "Ownership"). Fails, logged, with UBX_ENOTYPE for an
 * unknown type_name, UBX_EOVERFLOW for a name beyond NAME_MAX or a message
 * beyond MQ_NAME_MAX_MSG_SIZE, UBX_EEXIST when another running process owns
 * the queue, UBX_ESYSTEM when mq_open fails (with the reason and the limits
 * that apply) or an existing queue has another message size, and the config
 * errors of blkcfg. Nothing stays open on failure. */
static int mqueue_init(ubx_block_t *b)
{
	struct mqueue_info *inf;
	struct mq_attr attr = { 0 };
	char type_name[128], mq_id[NAME_MAX + 1];
	const ubx_type_t *type;
	size_t data_len, buffer_len;
	int blocking, do_unlink;
	int ret;

	if (blkcfg_string(b, "mq_id", mq_id, sizeof(mq_id)) < 0 ||
		blkcfg_string(b, "type_name", type_name, sizeof(type_name)) < 0)
		return UBX_ECONFIG_VALUE;
	ret = blkcfg_count(b, "data_len", 1, &data_len);
	if (!ret)
		ret = blkcfg_count(b, "buffer_len", MQUEUE_DEFAULT_BUFFER_LEN, &buffer_len);
	if (!ret)
		ret = blkcfg_flag(b, "blocking", 0, &blocking);
	if (!ret)
		ret = blkcfg_flag(b, "unlink", 1, &do_unlink);
	if (ret)
		return ret;
	type = ubx_type_get(b->node, type_name);
	if (!type) {
		ubx_err(b, "config type_name: unknown type '%s' (is its module imported?)", type_name);
		return UBX_ENOTYPE;
	}
	/* checked before it is multiplied: data_len near 2^61 would wrap */
	if (type->size == 0 || data_len > MQ_NAME_MAX_MSG_SIZE / type->size) {
		ubx_err(b, "config data_len: %zu x %s is more than a queue's largest message (%d bytes)",
			data_len, type_name, MQ_NAME_MAX_MSG_SIZE);
		return UBX_EOVERFLOW;
	}
	inf = calloc(1, sizeof(*inf) + data_len * type->size);
	if (!inf)
		return UBX_ENOMEM;
	inf->type = type;
	inf->data_len = data_len;
	inf->msg_size = data_len * type->size;
	inf->unlink = do_unlink;
	inf->blocking = blocking;
	ret = mqueue_name(b, inf, type_name, mq_id);
	if (ret) {
		free(inf);
		return ret;
	}
	attr.mq_maxmsg = (long)buffer_len;
	attr.mq_msgsize = (long)inf->msg_size;
	ret = mqueue_open(b, inf, &attr, buffer_len);
	if (ret) {
		free(inf);
		return ret;
	}
	if (mq_getattr(inf->mq, &attr) || (size_t)attr.mq_msgsize != inf->msg_size) {
		ubx_err(b, "queue %s exists with %ld-byte messages, expected %zu", inf->name,
			attr.mq_msgsize, inf->msg_size);
		mqueue_close(inf, 0); /* not ours to remove */
		free(inf);
		return UBX_ESYSTEM;
	}
	b->private_data = inf;
	return UBX_OK;
}

/* Counters count per run. Never fails. */
static int mqueue_start(ubx_block_t *b)
{
	struct mqueue_info *inf = b->private_data;

	inf->dropped = 0;
	inf->errors = 0;
	return UBX_OK;
}

/* Reports what was lost while running. */
static void mqueue_stop(ubx_block_t *b)
{
	struct mqueue_info *inf = b->private_data;

	if (inf->dropped || inf->errors)
		ubx_warn(b, "%s: %lu writes dropped, %lu reads failed",
			inf->name, inf->dropped, inf->errors);
}

/* Closes the queue and, when this process owns it and no other block of
 * it uses it, with unlink removes it (errors are moot here). */
static void mqueue_cleanup(ubx_block_t *b)
{
	struct mqueue_info *inf = b->private_data;

	mqueue_close(inf, inf->unlink);
	free(inf);
	b->private_data = NULL;
}

/* The deadline of a blocking call: MQUEUE_WAIT_NS from now, on the clock
 * mq_timed* use. */
static struct timespec mqueue_deadline(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_REALTIME, &ts);
	ts.tv_nsec += MQUEUE_WAIT_NS;
	if (ts.tv_nsec >= 1000000000L) {
		ts.tv_sec++;
		ts.tv_nsec -= 1000000000L;
	}
	return ts;
}

/* One message per read: UBX_EINVALID_TYPE for a reader of another type,
 * UBX_ESYSTEM when mq_receive fails for another reason than an empty queue
 * (or, blocking, one that stayed empty for MQUEUE_WAIT_NS). */
static long mqueue_read(ubx_block_t *i, ubx_data_t *d)
{
	struct mqueue_info *inf = i->private_data;
	ssize_t n;
	size_t elems;

	if (!inf)
		return 0;
	if (d->type != inf->type)
		return UBX_EINVALID_TYPE;
	if (inf->blocking) {
		struct timespec ts = mqueue_deadline();

		n = mq_timedreceive(inf->mq, (char *)inf->buf, inf->msg_size, NULL, &ts);
	} else {
		n = mq_receive(inf->mq, (char *)inf->buf, inf->msg_size, NULL);
	}
	if (n < 0) {
		if (errno == EAGAIN || errno == ETIMEDOUT || errno == EINTR)
			return 0;
		inf->errors++;
		return UBX_ESYSTEM;
	}
	elems = (size_t)n / inf->type->size;
	if (elems > d->len)
		elems = d->len;
	memcpy(d->ptr, inf->buf, elems * inf->type->size);
	return (long)elems;
}

/* One message per write (at most data_len elements); a full queue (for
 * MQUEUE_WAIT_NS when blocking) or a writer of another type drops the
 * write and counts it. */
static void mqueue_write(ubx_block_t *i, const ubx_data_t *d)
{
	struct mqueue_info *inf = i->private_data;
	size_t size;
	int ret;

	if (!inf)
		return;
	if (d->type != inf->type) {
		inf->dropped++;
		return;
	}
	size = d->len * inf->type->size;
	if (size > inf->msg_size)
		size = inf->msg_size;
	if (inf->blocking) {
		struct timespec ts = mqueue_deadline();

		ret = mq_timedsend(inf->mq, d->ptr, size, 0, &ts);
	} else {
		ret = mq_send(inf->mq, d->ptr, size, 0);
	}
	if (ret)
		inf->dropped++;
}

static const ubx_proto_t mqueue_proto = {
	.name = "ubx/mqueue",
	.doc = "POSIX message queue /ubx:<type>:<data_len>:<mq_id>, one message per write; see ubx-mq",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_IBLOCK,
	.ports = mqueue_ports,
	.configs = mqueue_configs,
	.init = mqueue_init,
	.start = mqueue_start,
	.stop = mqueue_stop,
	.cleanup = mqueue_cleanup,
	.read = mqueue_read,
	.write = mqueue_write,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &mqueue_proto);
}
