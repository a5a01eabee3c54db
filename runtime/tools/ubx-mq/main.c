/* main.c: ubx-mq, reading and writing the POSIX message queues of ubx/mqueue blocks from a shell.
 *
 *   ubx-mq list                  our queues: mq_id, type, data_len, messages,
 *                                the owner's PID
 *   ubx-mq read NAME [-n N]      each message as one line of JSON; ends
 *                                (exit 1) once the queue is empty and no
 *                                running process owns it any more
 *   ubx-mq write NAME VALUE [--allow-nonfinite]
 *                                VALUE as JSON: number, array, object, string
 *
 * NAME is an mq_id or a full queue name (docs/mqueue.md), in our naming or
 * in microblx's. Every error names the queue and exits 1. */
#include <errno.h>
#include <fcntl.h>
#include <mqueue.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <ubx/ubx.h>

#include "../../blocks/mqueue/mq_name.h"
#include "../../blocks/mqueue/mq_owner.h"
#include "json.h"
#include "mq_find.h"
#include "value_json.h"

static volatile sig_atomic_t mq_interrupted;

/* Only sets the flag: read ends after the interrupted mq_receive. */
static void mq_on_signal(int sig)
{
	mq_interrupted = 1;
}

/* Prints the usage; returns the exit status 1. */
static int mq_usage(void)
{
	fputs("usage: ubx-mq list\n"
	      "       ubx-mq read NAME [-n COUNT]\n"
	      "       ubx-mq write NAME VALUE [--allow-nonfinite]\n"
	      "NAME: an mq_id or a queue name /ubx:<type>:<data_len>:<mq_id> (or microblx's\n"
	      "      /ubx_<md5 of the type name>_<data_len>_<mq_id>); VALUE: JSON\n",
		stderr);
	return 1;
}

static int mq_fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int mq_fail(const char *fmt, ...)
{
	va_list ap;

	fputs("ubx-mq: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	return 1;
}

/* `list`: exit status 0, or 1 (printed) when the file system is missing. */
static int mq_cmd_list(void)
{
	struct mq_entry *all;
	ubx_node_t *nd = NULL;
	size_t n;

	if (!mq_find_mounted())
		return mq_fail("the mqueue file system is not mounted at %s; mount it with: "
			       "mount -t mqueue none /dev/mqueue",
			mq_find_dir());
	all = mq_find_all(&n);
	if (!all && errno)
		return mq_fail("%s: %s", mq_find_dir(), strerror(errno));
	printf("%-32s %-28s %8s %9s %7s  %s\n", "MQ_ID", "TYPE", "DATA_LEN", "MSGS", "OWNER", "QUEUE");
	for (size_t i = 0; i < n; i++) {
		/* microblx's names carry a hash: the type is looked up in the
		 * modules, and shown as md5:<hash> when none registers it */
		if (all[i].hash[0]) {
			int ret = 0;

			if (!nd)
				nd = ubx_node_create("ubx-mq", &ret);
			if (!nd || !mq_find_type_of(nd, &all[i]))
				snprintf(all[i].type_name, sizeof(all[i].type_name), "md5:%s", all[i].hash);
		}
		struct mq_attr attr;
		char msgs[32] = "?", owner[24] = "?";
		mqd_t q = mq_open(all[i].name, O_RDONLY | O_NONBLOCK);

		if (q != (mqd_t)-1) {
			pid_t pid = mq_owner_of(q);

			if (mq_getattr(q, &attr) == 0)
				snprintf(msgs, sizeof(msgs), "%ld/%ld", attr.mq_curmsgs, attr.mq_maxmsg);
			/* "none": left by an instance that ended (docs/mqueue.md) */
			if (pid > 0)
				snprintf(owner, sizeof(owner), "%d", (int)pid);
			else if (pid == 0)
				snprintf(owner, sizeof(owner), "none");
			mq_close(q);
		}
		printf("%-32s %-28s %8ld %9s %7s  %s\n", all[i].mq_id, all[i].type_name, all[i].data_len, msgs,
			owner, all[i].name);
	}
	free(all);
	if (nd)
		ubx_node_destroy(nd);
	return 0;
}

/* Opens the queue `arg` and the node that knows its type. Returns 0, or 1
 * after printing the error. */
static int mq_open_typed(const char *arg, int oflag, struct mq_entry *e, mqd_t *q, ubx_node_t **nd,
	const ubx_type_t **t, struct mq_attr *attr)
{
	char err[512];
	int ret = 0;

	if (mq_find_queue(arg, e, err, sizeof(err)))
		return mq_fail("%s", err);
	*q = mq_open(e->name, oflag);
	if (*q == (mqd_t)-1)
		return mq_fail("%s: %s", e->name, strerror(errno));
	*nd = ubx_node_create("ubx-mq", &ret);
	if (!*nd) {
		mq_close(*q);
		return mq_fail("%s: cannot create a node: %s", e->name, ubx_strerror(ret));
	}
	*t = mq_find_type_of(*nd, e);
	if (!*t && e->hash[0])
		ret = mq_fail("%s: no module on the module path registers a type whose name has the md5 %s "
			      "(set UBX_MODULES)",
			e->name, e->hash);
	else if (!*t)
		ret = mq_fail("%s: type '%s' is not registered by any module on the module path "
			      "(set UBX_MODULES)",
			e->name, e->type_name);
	/* data_len is at most MQ_NAME_MAX_MSG_SIZE (mq_name_parse): no wrap */
	else if ((*t)->size > MQ_NAME_MAX_MSG_SIZE / (size_t)e->data_len)
		ret = mq_fail("%s: %ld x %s is more than a queue's largest message (%d bytes)", e->name,
			e->data_len, e->type_name, MQ_NAME_MAX_MSG_SIZE);
	else if (mq_getattr(*q, attr) || (size_t)attr->mq_msgsize != (*t)->size * (size_t)e->data_len)
		ret = mq_fail("%s: messages of %ld bytes, but %ld x %s is %zu bytes", e->name, attr->mq_msgsize,
			e->data_len, e->type_name, (*t)->size * (size_t)e->data_len);
	if (ret) {
		ubx_node_destroy(*nd);
		mq_close(*q);
	}
	return ret;
}

/* Receives one message into buf, waiting in slices of MQ_READ_SLICE_NS;
 * between slices, a queue that no running process owns (a node killed
 * with SIGKILL left it) ends the wait, since no message can come: returns
 * the size, -2 for such a queue found empty, -1 (errno; EINTR for a
 * signal) on failure. */
#define MQ_READ_SLICE_NS 200000000L
static ssize_t mq_read_one(mqd_t q, char *buf, size_t size)
{
	for (;;) {
		struct timespec ts;
		ssize_t n;

		clock_gettime(CLOCK_REALTIME, &ts);
		ts.tv_nsec += MQ_READ_SLICE_NS;
		if (ts.tv_nsec >= 1000000000L) {
			ts.tv_sec++;
			ts.tv_nsec -= 1000000000L;
		}
		n = mq_timedreceive(q, buf, size, NULL, &ts);
		if (n >= 0 || errno != ETIMEDOUT)
			return n;
		if (mq_owner_of(q) == 0) {
			/* a last message may have come just before the owner ended */
			n = mq_timedreceive(q, buf, size, NULL, &ts);
			return n >= 0 ? n : -2;
		}
	}
}

/* `read`: prints count messages (count < 0: until a signal). Exit status 0,
 * or 1 after printing the error. */
static int mq_cmd_read(const char *arg, long count)
{
	struct sigaction sa = { .sa_handler = mq_on_signal };
	const ubx_type_t *t;
	struct mq_entry e;
	struct mq_attr attr;
	ubx_node_t *nd;
	char *buf;
	mqd_t q;
	int ret = 0;

	if (mq_open_typed(arg, O_RDONLY, &e, &q, &nd, &t, &attr))
		return 1;
	/* no SA_RESTART: a signal ends the blocking mq_receive */
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	buf = malloc((size_t)attr.mq_msgsize);
	if (!buf)
		ret = mq_fail("%s: out of memory", e.name);
	for (long i = 0; !ret && (count < 0 || i < count) && !mq_interrupted; i++) {
		char err[256];
		ssize_t n = mq_read_one(q, buf, (size_t)attr.mq_msgsize);

		if (n == -2) {
			ret = mq_fail("%s: no running process owns the queue any more (it was left by one "
				      "that ended; nothing more will come): remove it with rm /dev/mqueue%s",
				e.name, e.name);
			break;
		}
		if (n < 0) {
			if (errno != EINTR)
				ret = mq_fail("%s: %s", e.name, strerror(errno));
			break;
		}
		/* a queue of data_len 1 carries plain values, longer ones arrays */
		ret = value_json_print(stdout, nd, t, buf, (size_t)n / t->size, e.data_len > 1, err,
			sizeof(err));
		if (ret)
			ret = mq_fail("%s: %s", e.name, err);
		fputc('\n', stdout);
		fflush(stdout);
	}
	free(buf);
	ubx_node_destroy(nd);
	mq_close(q);
	return ret;
}

/* `write`: sends one message without waiting. Exit status 0, or 1 after
 * printing the error (bad JSON, value does not fit, queue full). */
static int mq_cmd_write(const char *arg, const char *text, int nonfinite)
{
	const ubx_type_t *t;
	struct mq_entry e;
	struct mq_attr attr;
	struct json *v;
	ubx_node_t *nd;
	char err[512];
	void *buf;
	long n = -1;
	mqd_t q;
	int ret = 0;

	if (mq_open_typed(arg, O_WRONLY | O_NONBLOCK, &e, &q, &nd, &t, &attr))
		return 1;
	v = json_parse(text, err, sizeof(err));
	buf = calloc((size_t)e.data_len, t->size);
	if (!v)
		ret = mq_fail("%s: VALUE is not JSON: %s", e.name, err);
	else if (!buf)
		ret = mq_fail("%s: out of memory", e.name);
	else if ((n = value_json_read(nd, t, v, buf, (size_t)e.data_len, nonfinite, err, sizeof(err))) < 0)
		ret = mq_fail("%s: %s (the queue holds %ld x %s)", e.name, err, e.data_len, e.type_name);
	else if (mq_send(q, buf, (size_t)n * t->size, 0))
		ret = mq_fail("%s: %s", e.name,
			errno == EAGAIN ? "queue is full (nobody reads it?)" : strerror(errno));
	free(buf);
	json_free(v);
	ubx_node_destroy(nd);
	mq_close(q);
	return ret;
}

int main(int argc, char **argv)
{
	if (argc == 2 && strcmp(argv[1], "list") == 0)
		return mq_cmd_list();
	if ((argc == 3 || argc == 5) && strcmp(argv[1], "read") == 0) {
		long count = -1;

		if (argc == 5) {
			char *end;

			if (strcmp(argv[3], "-n") != 0)
				return mq_usage();
			count = strtol(argv[4], &end, 10);
			if (*end || count < 1)
				return mq_fail("%s: -n expects a count >= 1, got '%s'", argv[2], argv[4]);
		}
		return mq_cmd_read(argv[2], count);
	}
	if (argc == 4 && strcmp(argv[1], "write") == 0)
		return mq_cmd_write(argv[2], argv[3], 0);
	if (argc == 5 && strcmp(argv[1], "write") == 0 && strcmp(argv[4], "--allow-nonfinite") == 0)
		return mq_cmd_write(argv[2], argv[3], 1);
	return mq_usage();
}
