/* mqueue.c: ubx/mqueue, an iblock over a POSIX message queue, for processes and tools outside the node.
 *
 * One message is one write: at most data_len elements of type_name. The
 * queue is named after type, length and mq_id (mq_name.h, docs/mqueue.md) so
 * that ubx-mq can decode it without being told. Reads and writes are one
 * mq_receive/mq_send each: a system call that does not wait, or with
 * `blocking` waits at most MQUEUE_WAIT_NS, so that a trigger thread stuck
 * on a silent queue still sees its stop. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <mqueue.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"
#include "mq_name.h"

enum { MQUEUE_DEFAULT_BUFFER_LEN = 10 }; /* Linux's default fs.mqueue.msg_max */

/* The longest a blocking read or write waits (docs/mqueue.md). */
#define MQUEUE_WAIT_NS 100000000L

struct mqueue_info {
	mqd_t mq;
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
	{ .name = "data_len", .doc = "elements per message (default 1)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "buffer_len", .doc = "messages the queue holds (default 10)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "blocking", .doc = "1: reads wait for a message, writes for room, up to 100 ms (default 0)", .type_name = "uint32_t", .max = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "unlink", .doc = "1: remove the queue on cleanup (default 1)", .type_name = "uint32_t", .max = 1, .attrs = UBX_CONFIG_CONST },
	{ 0 },
};

static const ubx_proto_port_t mqueue_ports[] = { { 0 } };

/* Opens (creating when needed) the queue. Fails, logged, with
 * UBX_ENOTYPE for an unknown type_name, UBX_EOVERFLOW for a name beyond
 * NAME_MAX, UBX_ESYSTEM when mq_open fails (with the reason and the limits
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
	inf = calloc(1, sizeof(*inf) + data_len * type->size);
	if (!inf)
		return UBX_ENOMEM;
	inf->type = type;
	inf->data_len = data_len;
	inf->msg_size = data_len * type->size;
	inf->unlink = do_unlink;
	inf->blocking = blocking;
	if (mq_name_format(inf->name, sizeof(inf->name), type_name, (long)data_len, mq_id)) {
		ubx_err(b, "config mq_id: queue name for '%s' longer than %d characters", mq_id,
			NAME_MAX);
		free(inf);
		return UBX_EOVERFLOW;
	}
	attr.mq_maxmsg = (long)buffer_len;
	attr.mq_msgsize = (long)inf->msg_size;
	inf->mq = mq_open(inf->name, O_RDWR | O_CREAT | (blocking ? 0 : O_NONBLOCK), 0660, &attr);
	if (inf->mq == (mqd_t)-1) {
		int e = errno;

		ubx_err(b, "mq_open %s (buffer_len %zu, %zu-byte messages): %s%s", inf->name, buffer_len,
			inf->msg_size, strerror(e),
			e == EINVAL || e == EMFILE
				? " (limits: /proc/sys/fs/mqueue/msg_max, msgsize_max, ulimit -q)"
				: "");
		free(inf);
		return UBX_ESYSTEM;
	}
	if (mq_getattr(inf->mq, &attr) || (size_t)attr.mq_msgsize != inf->msg_size) {
		ubx_err(b, "queue %s exists with %ld-byte messages, expected %zu", inf->name,
			attr.mq_msgsize, inf->msg_size);
		mq_close(inf->mq);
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

/* Closes the queue and, with unlink, removes it (errors are moot here). */
static void mqueue_cleanup(ubx_block_t *b)
{
	struct mqueue_info *inf = b->private_data;

	mq_close(inf->mq);
	if (inf->unlink)
		mq_unlink(inf->name);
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
