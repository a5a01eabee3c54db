/* log.c: real-time safe logging through a lock-free multi-producer ring of
 * fixed-size slots in POSIX shared memory, drained in order by readers in
 * this process (ubx_log_drain) or in others (ubx-log).
 *
 * Layout of the mapping (docs/runtime-core.md has the rationale):
 *
 *   struct log_header            magic, version, geometry, creator pid,
 *                                node name, and `head`, the next ticket
 *   struct log_slot[num_slots]   num_slots a power of two
 *
 * A writer takes ticket t = head++ (fetch_add) and owns slot t % num_slots
 * once it moves the slot's seq from an older complete state to 2t+1
 * (writing); it fills the slot and publishes seq = 2t+2 (complete). A slot
 * still being written by an older ticket is never waited for: the new
 * writer gives up, records its ticket in `abandoned` and counts as dropped.
 * Readers keep their own position: a slot whose seq is 2t+2 holds message
 * t; a seq beyond it means the writers lapped the reader (dropped); a copy
 * is kept only if seq did not change while copying (a seqlock).
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <ubx/block.h>

#include "internal.h"

#define LOG_MAGIC 0x55425847u /* "UBXG" */
#define LOG_VERSION 1u
#define LOG_NUM_SLOTS 1024u
#define LOG_SLOT_SIZE 512u
#define LOG_SRC_LEN 48
#define LOG_NODE_LEN 64
#define LOG_SHM_PREFIX "/ubx-log-"

_Static_assert(ATOMIC_LLONG_LOCK_FREE == 2, "the log ring needs address-free 64-bit atomics");

struct log_slot {
	_Atomic uint64_t seq;       /* 0 never written; 2t+1 ticket t writing; 2t+2 ticket t complete */
	_Atomic uint64_t abandoned; /* t+1 of the last writer that gave this slot up */
	int32_t level;
	uint32_t reserved;
	int64_t sec, nsec; /* CLOCK_REALTIME: the log is read by people */
	char src[LOG_SRC_LEN];
	char msg[LOG_SLOT_SIZE - 40 - LOG_SRC_LEN];
};
_Static_assert(sizeof(struct log_slot) == LOG_SLOT_SIZE, "log slot size is part of the format");

struct log_header {
	uint32_t magic;
	uint32_t version;
	uint32_t slot_size;
	uint32_t num_slots;
	int32_t pid; /* the creating process, for people (liveness is the lock) */
	uint32_t reserved;
	char node[LOG_NODE_LEN];
	_Alignas(64) _Atomic uint64_t head; /* its own cache line: every writer hits it */
	char pad[56];
};

struct ubx_log_ring {
	/* The shm object stays open: its creator holds flock(LOCK_EX) on it for
	 * the node's life, so a ring is live exactly while that lock is held,
	 * whatever PID namespace either side runs in; -1 for a private ring. */
	int fd;
	struct log_header *hdr;
	struct log_slot *slots;
	size_t map_size;
	char shm_name[LOG_NODE_LEN + 32]; /* "" for a private mapping */
	/* The reader side: position and drop count, behind a mutex so that a
	 * drainer thread and a final drain at shutdown cannot interleave (drains
	 * are never on the step path; writers take no lock). */
	pthread_mutex_t reader_lock;
	uint64_t tail;        /* this reader's next ticket */
	atomic_ulong dropped; /* messages this reader missed (read without the lock) */
};

static size_t log_map_size(void)
{
	return sizeof(struct log_header) + (size_t)LOG_NUM_SLOTS * sizeof(struct log_slot);
}

/* Whether someone (the creating node) holds the ring's lock. */
static bool log_fd_locked(int fd)
{
	if (flock(fd, LOCK_SH | LOCK_NB) == 0) {
		flock(fd, LOCK_UN);
		return false;
	}
	return errno == EWOULDBLOCK;
}

/* Node names may hold characters shm names may not ('/'): those become '_'.
 * attempt 0 is "/ubx-log-NODE", 1 adds "-PID", further ones "-PID-N". */
static void log_shm_name(char *dst, size_t size, const char *node, int attempt)
{
	size_t i, n = (size_t)snprintf(dst, size, "%s", LOG_SHM_PREFIX);

	for (i = 0; node[i] && n + 1 < size; i++, n++) {
		char c = node[i];

		dst[n] = (c == '/' || c == ' ' || c == '\\') ? '_' : c;
	}
	dst[n] = '\0';
	if (attempt == 1)
		snprintf(dst + n, size - n, "-%d", (int)getpid());
	else if (attempt > 1)
		snprintf(dst + n, size - n, "-%d-%d", (int)getpid(), attempt);
}

/* Whether an existing ring may still be in use: its node holds the lock,
 * or its header is not complete (someone is creating it right now). */
static bool log_shm_in_use(const char *name)
{
	struct log_header hdr;
	int fd = shm_open(name, O_RDONLY, 0);
	bool locked;
	ssize_t n;

	if (fd < 0)
		return false;
	locked = log_fd_locked(fd);
	n = read(fd, &hdr, sizeof(hdr));
	close(fd);
	return locked || n != (ssize_t)sizeof(hdr) || hdr.magic != LOG_MAGIC;
}

/* Creates the shm object exclusively. A stale one (its creator gone) is
 * replaced; a live one (a node of this name, here or in another process)
 * is left alone and the next name tried. Returns the fd or -1 (errno). */
static int log_shm_create(struct ubx_log_ring *r, const char *node)
{
	int attempt, retried = 0;

	for (attempt = 0; attempt < 8; attempt++) {
		int fd;

		log_shm_name(r->shm_name, sizeof(r->shm_name), node, attempt);
		fd = shm_open(r->shm_name, O_CREAT | O_EXCL | O_RDWR, 0644);
		if (fd >= 0)
			flock(fd, LOCK_EX | LOCK_NB); /* new and ours: cannot be held */
		if (fd >= 0 || errno != EEXIST)
			return fd;
		if (!log_shm_in_use(r->shm_name) && !retried) {
			shm_unlink(r->shm_name);
			retried = 1;
			attempt--;
		}
	}
	errno = EEXIST;
	return -1;
}

static int log_map(struct ubx_log_ring *r, const char *node)
{
	int fd = log_shm_create(r, node);
	void *map = MAP_FAILED;

	r->map_size = log_map_size();
	if (fd >= 0) {
		if (ftruncate(fd, (off_t)r->map_size) == 0)
			map = mmap(NULL, r->map_size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
		if (map == MAP_FAILED) {
			close(fd);
			shm_unlink(r->shm_name);
		} else {
			r->fd = fd;
		}
	}
	if (map == MAP_FAILED) {
		/* No shared memory (a sandbox without /dev/shm): the node still
		 * logs and drains in-process; ubx-log just cannot see it. */
		r->shm_name[0] = '\0';
		map = mmap(NULL, r->map_size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
		if (map == MAP_FAILED)
			return UBX_ESYSTEM;
	}
	r->hdr = map;
	r->slots = (struct log_slot *)(r->hdr + 1);
	return UBX_OK;
}

static struct ubx_log_ring *log_ring_new(void)
{
	struct ubx_log_ring *r = calloc(1, sizeof(*r));

	if (r && pthread_mutex_init(&r->reader_lock, NULL) != 0) {
		free(r);
		return NULL;
	}
	if (r)
		r->fd = -1;
	return r;
}

int ubx__log_open(ubx_node_t *nd)
{
	struct ubx_log_ring *r = log_ring_new();
	int ret;

	if (!r)
		return UBX_ENOMEM;
	ret = log_map(r, nd->name);
	if (ret) {
		free(r);
		return ret;
	}
	r->hdr->version = LOG_VERSION;
	r->hdr->slot_size = LOG_SLOT_SIZE;
	r->hdr->num_slots = LOG_NUM_SLOTS;
	r->hdr->pid = (int32_t)getpid();
	snprintf(r->hdr->node, sizeof(r->hdr->node), "%s", nd->name);
	atomic_store_explicit(&r->hdr->head, 0, memory_order_relaxed);
	/* The magic goes last: a reader that sees it sees a complete header. */
	atomic_thread_fence(memory_order_release);
	r->hdr->magic = LOG_MAGIC;
	nd->log = r;
	return UBX_OK;
}

static void log_ring_unmap(struct ubx_log_ring *r)
{
	if (r->hdr)
		munmap(r->hdr, r->map_size);
	if (r->fd >= 0)
		close(r->fd);
	pthread_mutex_destroy(&r->reader_lock);
	free(r);
}

void ubx__log_close(ubx_node_t *nd)
{
	struct ubx_log_ring *r = nd->log;

	if (!r)
		return;
	if (r->shm_name[0])
		shm_unlink(r->shm_name);
	log_ring_unmap(r);
	nd->log = NULL;
}

/* Never fails visibly: without a ring, or when the slot is taken, the
 * message is dropped (and counted by readers). */
void ubx__log_write(const ubx_node_t *nd, int level, const char *src, const char *fmt, va_list ap)
{
	struct ubx_log_ring *r = nd ? nd->log : NULL;
	struct log_slot *s;
	struct timespec now;
	uint64_t t, cur;

	if (!r)
		return;
	t = atomic_fetch_add_explicit(&r->hdr->head, 1, memory_order_relaxed);
	s = &r->slots[t & (LOG_NUM_SLOTS - 1)];
	cur = atomic_load_explicit(&s->seq, memory_order_relaxed);
	do {
		/* Odd: a lapped writer is still in there. At or past 2t+1: we were
		 * lapped ourselves. Either way, never wait. */
		if ((cur & 1) || cur >= 2 * t + 1) {
			atomic_store_explicit(&s->abandoned, t + 1, memory_order_release);
			return;
		}
	} while (!atomic_compare_exchange_weak_explicit(&s->seq, &cur, 2 * t + 1, memory_order_acquire,
		memory_order_relaxed));
	clock_gettime(CLOCK_REALTIME, &now); /* vDSO: no system call */
	s->level = level;
	s->sec = now.tv_sec;
	s->nsec = now.tv_nsec;
	snprintf(s->src, sizeof(s->src), "%s", src ? src : "");
	vsnprintf(s->msg, sizeof(s->msg), fmt, ap);
	atomic_store_explicit(&s->seq, 2 * t + 2, memory_order_release);
}

/* Step path safe; drops what is above the node's level or cannot be placed. */
void ubx_vlog(const ubx_node_t *nd, int level, const char *src, const char *fmt, va_list ap)
{
	if (nd && level <= ubx_node_loglevel(nd))
		ubx__log_write(nd, level, src, fmt, ap);
}

void ubx_log(const ubx_node_t *nd, int level, const char *src, const char *fmt, ...)
{
	va_list ap;

	if (!nd || level > ubx_node_loglevel(nd))
		return;
	va_start(ap, fmt);
	ubx__log_write(nd, level, src, fmt, ap);
	va_end(ap);
}

void ubx__hook_begin(ubx_block_t *b)
{
	ubx_node_t *nd = b->node;

	nd->hook_msg[0] = '\0';
	nd->hook_config[0] = '\0';
	nd->hook_thread = pthread_self();
	atomic_store_explicit(&nd->hook_block, b, memory_order_release);
}

void ubx__hook_end(ubx_block_t *b)
{
	atomic_store_explicit(&b->node->hook_block, NULL, memory_order_relaxed);
}

/* The config a block's hook error msg is about, into out ("" none): msg
 * begins "config NAME" or "config 'NAME'", then ':', '[', ' ' or the end,
 * and NAME is a config of b (ubx_node_last_error_config). */
static void hook_note_config(const ubx_block_t *b, const char *msg, char *out, size_t size)
{
	static const char lead[] = "config ";
	const char *name = msg + sizeof(lead) - 1;
	size_t n;

	out[0] = '\0';
	if (strncmp(msg, lead, sizeof(lead) - 1) != 0)
		return;
	if (*name == '\'') {
		const char *end = strchr(++name, '\'');

		if (!end)
			return;
		n = (size_t)(end - name);
	} else {
		n = strcspn(name, ":[ ");
	}
	if (n == 0 || n >= size)
		return;
	memcpy(out, name, n);
	out[n] = '\0';
	if (!ubx_config_get(b, out))
		out[0] = '\0';
}

/* Keeps the first error a block logs from its own hook in the control
 * thread: the reason its init/start failed, in its own words. Other
 * threads (a trigger's, stepping) never touch hook_msg. */
static void log_note_hook_error(const ubx_block_t *b, const char *fmt, va_list ap)
	__attribute__((format(printf, 2, 0)));

static void log_note_hook_error(const ubx_block_t *b, const char *fmt, va_list ap)
{
	ubx_node_t *nd = b->node;

	if (atomic_load_explicit(&nd->hook_block, memory_order_acquire) == b &&
		pthread_equal(nd->hook_thread, pthread_self()) && nd->hook_msg[0] == '\0') {
		vsnprintf(nd->hook_msg, sizeof(nd->hook_msg), fmt, ap);
		hook_note_config(b, nd->hook_msg, nd->hook_config, sizeof(nd->hook_config));
	}
}

void ubx_block_log(const ubx_block_t *b, int level, const char *fmt, ...)
{
	va_list ap, note;

	if (!b || level > b->loglevel)
		return;
	va_start(ap, fmt);
	if (level <= UBX_LOGLEVEL_ERR) {
		va_copy(note, ap);
		log_note_hook_error(b, fmt, note);
		va_end(note);
	}
	ubx__log_write(b->node, level, b->name, fmt, ap);
	va_end(ap);
}

/* Delivers every message from the reader's position up to the head seen on
 * entry, in ticket order; stops early at a message still being written. */
static size_t log_ring_drain(struct ubx_log_ring *r, ubx_log_sink_fn fn, void *ctx)
{
	uint64_t head;
	size_t delivered = 0;

	pthread_mutex_lock(&r->reader_lock);
	head = atomic_load_explicit(&r->hdr->head, memory_order_acquire);

	if (head - r->tail > LOG_NUM_SLOTS) {
		atomic_fetch_add_explicit(&r->dropped, (unsigned long)(head - LOG_NUM_SLOTS - r->tail),
			memory_order_relaxed);
		r->tail = head - LOG_NUM_SLOTS;
	}
	while (r->tail < head) {
		uint64_t t = r->tail, done = 2 * t + 2;
		const struct log_slot *s = &r->slots[t & (LOG_NUM_SLOTS - 1)];
		uint64_t seq = atomic_load_explicit(&s->seq, memory_order_acquire);
		struct log_slot copy;

		if (seq == done) {
			memcpy(&copy, s, sizeof(copy));
			atomic_thread_fence(memory_order_acquire);
			if (atomic_load_explicit(&s->seq, memory_order_relaxed) == done) {
				struct ubx_timespec ts = { copy.sec, copy.nsec };

				copy.src[sizeof(copy.src) - 1] = '\0';
				copy.msg[sizeof(copy.msg) - 1] = '\0';
				if (fn)
					fn(ctx, copy.level, copy.src, copy.msg, &ts);
				delivered++;
			} else {
				atomic_fetch_add_explicit(&r->dropped, 1, memory_order_relaxed);
			}
		} else if (seq > done ||
			atomic_load_explicit(&s->abandoned, memory_order_acquire) == t + 1) {
			atomic_fetch_add_explicit(&r->dropped, 1, memory_order_relaxed);
		} else {
			break; /* ticket t is still being written */
		}
		r->tail++;
	}
	pthread_mutex_unlock(&r->reader_lock);
	return delivered;
}

/* Returns the number of messages delivered; 0 for a NULL node. */
size_t ubx_log_drain(ubx_node_t *nd, ubx_log_sink_fn fn, void *ctx)
{
	return nd && nd->log ? log_ring_drain(nd->log, fn, ctx) : 0;
}

unsigned long ubx_log_dropped(const ubx_node_t *nd)
{
	return nd && nd->log ? atomic_load_explicit(&nd->log->dropped, memory_order_relaxed) : 0;
}

const char *ubx_node_log_shm(const ubx_node_t *nd)
{
	return nd->log ? nd->log->shm_name : "";
}

/* Where shm_open keeps its objects (glibc: a tmpfs at /dev/shm). */
#define LOG_SHM_DIR "/dev/shm"

/* The creator's PID of the ring `name` (its header), or 0 when unreadable. */
static int log_shm_pid(const char *name)
{
	struct log_header hdr;
	int fd = shm_open(name, O_RDONLY, 0);
	ssize_t n;

	if (fd < 0)
		return 0;
	n = read(fd, &hdr, sizeof(hdr));
	close(fd);
	return n == (ssize_t)sizeof(hdr) && hdr.magic == LOG_MAGIC ? hdr.pid : 0;
}

size_t ubx_log_remove_stale(ubx_log_stale_fn fn, void *ctx)
{
	DIR *d = opendir(LOG_SHM_DIR);
	struct dirent *de;
	size_t removed = 0;

	if (!d)
		return 0;
	while ((de = readdir(d))) {
		char name[NAME_MAX + 2];
		int pid;

		/* LOG_SHM_PREFIX without its '/' */
		if (strncmp(de->d_name, &LOG_SHM_PREFIX[1], sizeof(LOG_SHM_PREFIX) - 2) != 0)
			continue;
		snprintf(name, sizeof(name), "/%s", de->d_name);
		pid = log_shm_pid(name);
		/* a ring whose header is not complete is being created: in use */
		if (!pid || log_shm_in_use(name) || shm_unlink(name) != 0)
			continue;
		removed++;
		if (fn)
			fn(ctx, name, pid);
	}
	closedir(d);
	return removed;
}

/* Attaches read-only to a ring. On failure returns NULL with *err set:
 * UBX_ENOENT (no such ring), UBX_EINVALID_TYPE (not a ring of this
 * format), UBX_ESYSTEM, UBX_ENOMEM. */
ubx_log_ring_t *ubx_log_ring_open(const char *name, int *err)
{
	struct ubx_log_ring *r = log_ring_new();
	struct stat st;
	int ret = UBX_ENOMEM, fd;
	void *map;

	if (!r)
		goto fail;
	if (name[0] == '/')
		snprintf(r->shm_name, sizeof(r->shm_name), "%s", name);
	else
		log_shm_name(r->shm_name, sizeof(r->shm_name), name, 0);
	fd = shm_open(r->shm_name, O_RDONLY, 0);
	ret = fd < 0 ? (errno == ENOENT ? UBX_ENOENT : UBX_ESYSTEM) : UBX_OK;
	if (ret)
		goto fail;
	r->fd = fd; /* kept: ubx_log_ring_alive tests its lock */
	if (fstat(fd, &st) != 0 || (size_t)st.st_size < sizeof(struct log_header)) {
		ret = UBX_EINVALID_TYPE;
		goto fail;
	}
	r->map_size = (size_t)st.st_size;
	map = mmap(NULL, r->map_size, PROT_READ, MAP_SHARED, fd, 0);
	if (map == MAP_FAILED) {
		ret = UBX_ESYSTEM;
		goto fail;
	}
	r->hdr = map;
	r->slots = (struct log_slot *)(r->hdr + 1);
	if (r->hdr->magic != LOG_MAGIC || r->hdr->version != LOG_VERSION || r->hdr->slot_size != LOG_SLOT_SIZE ||
		r->hdr->num_slots != LOG_NUM_SLOTS || r->map_size < log_map_size()) {
		ret = UBX_EINVALID_TYPE;
		goto fail;
	}
	/* A new reader starts at the oldest message the ring still holds. */
	r->tail = atomic_load_explicit(&r->hdr->head, memory_order_acquire);
	r->tail = r->tail > LOG_NUM_SLOTS ? r->tail - LOG_NUM_SLOTS : 0;
	if (err)
		*err = UBX_OK;
	return r;
fail:
	if (r)
		log_ring_unmap(r);
	if (err)
		*err = ret;
	return NULL;
}

/* As ubx_log_drain, with the reader's own position. Never fails. */
size_t ubx_log_ring_drain(ubx_log_ring_t *r, ubx_log_sink_fn fn, void *ctx)
{
	return log_ring_drain(r, fn, ctx);
}

unsigned long ubx_log_ring_dropped(const ubx_log_ring_t *r)
{
	return atomic_load_explicit(&r->dropped, memory_order_relaxed);
}

const char *ubx_log_ring_node(const ubx_log_ring_t *r)
{
	return r->hdr->node;
}

/* 1 while the ring's node exists (it holds the ring's lock), else 0. */
int ubx_log_ring_alive(const ubx_log_ring_t *r)
{
	return r->fd >= 0 && log_fd_locked(r->fd);
}

void ubx_log_ring_close(ubx_log_ring_t *r)
{
	if (r)
		log_ring_unmap(r);
}
