/* simple_fifo.c: ubx/simple_fifo, an iblock passing data first in, first out through a byte ring, lock-free.
 *
 * microblx's simple_fifo (configs fifo_size in bytes, overrun_policy 1 drop
 * new / 2 drop old; the element type taken from the first write) without
 * its mutex: one writer and one reader, in the same thread or two, never
 * wait for each other.
 *
 * head and tail count bytes written and consumed since init (64 bits: they
 * never wrap); the ring holds [tail, head) at offsets modulo size. The
 * writer alone moves head. The reader moves tail, and so does the writer
 * when it drops old data: both by compare-and-swap. A reader copies, then
 * commits its copy by moving tail from where it read; if a dropping writer
 * moved tail in between, it may have overwritten what was copied, the
 * commit fails and the reader copies again from the new tail. Every write
 * and read moves whole elements, so tail and head stay element-aligned
 * relative to each other. */
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <ubx/block.h>

enum {
	FIFO_DROP_NEW = 1,
	FIFO_DROP_OLD = 2,
	FIFO_READ_TRIES = 8, /* a read's copies before it gives up (a writer dropping old data overtook each) */
};

struct fifo_info {
	unsigned char *ring;
	size_t size; /* bytes */
	uint32_t policy;
	_Atomic uint64_t head;
	_Atomic uint64_t tail;
	const ubx_type_t *_Atomic type; /* set by the first write */
	atomic_ulong overruns;          /* writes dropped (full, or too large) */
	atomic_ulong wrong_type;        /* writes dropped for their type */
	atomic_int told;                /* the first wrong write was logged */
};

static const ubx_proto_config_t fifo_configs[] = {
	{ .name = "fifo_size", .doc = "capacity in bytes (default 16, microblx's)", .type_name = "uint32_t", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "16", .checks = UBX_CHECKS(UBX_AT_LEAST(1)) },
	{ .name = "overrun_policy", .doc = "when a write does not fit: 1 drop it (default), 2 drop the oldest data", .type_name = "uint32_t", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1", .checks = UBX_CHECKS(UBX_RANGE(1, 2)) },
	{ 0 },
};

/* A uint32_t config: def when unset. */
static uint32_t config_u32(const ubx_block_t *b, const char *name, uint32_t def)
{
	const uint32_t *v;

	return ubx_config_get_uint32(b, name, &v) > 0 ? *v : def;
}

/* Fails with UBX_ENOMEM (the declared checks keep the values in range). */
static int fifo_init(ubx_block_t *b)
{
	struct fifo_info *inf = calloc(1, sizeof(*inf));

	if (!inf)
		return UBX_ENOMEM;
	inf->size = config_u32(b, "fifo_size", 16);
	inf->policy = config_u32(b, "overrun_policy", FIFO_DROP_NEW);
	inf->ring = malloc(inf->size);
	if (!inf->ring) {
		free(inf);
		return UBX_ENOMEM;
	}
	atomic_init(&inf->head, 0);
	atomic_init(&inf->tail, 0);
	atomic_init(&inf->type, NULL);
	b->private_data = inf;
	return UBX_OK;
}

static void fifo_cleanup(ubx_block_t *b)
{
	struct fifo_info *inf = b->private_data;
	unsigned long over = atomic_load(&inf->overruns), wrong = atomic_load(&inf->wrong_type);

	if (over || wrong)
		ubx_info(b, "%lu writes dropped: %lu did not fit, %lu of another type", over + wrong, over,
			wrong);
	free(inf->ring);
	free(inf);
	b->private_data = NULL;
}

/* Logs the first dropped write of a kind only (the step path must not
 * flood the log). */
static void fifo_tell_once(ubx_block_t *b, struct fifo_info *inf, const char *what, const ubx_data_t *d)
{
	if (atomic_exchange(&inf->told, 1) == 0)
		ubx_err(b, "write of %zu %s dropped: %s (further ones are counted, not logged)", d->len,
			d->type->name, what);
}

/* Copies n bytes between the ring at position pos and p, in two pieces
 * when they wrap around the end. */
static void ring_put(struct fifo_info *inf, uint64_t pos, const unsigned char *p, size_t n)
{
	size_t off = (size_t)(pos % inf->size), first = n < inf->size - off ? n : inf->size - off;

	memcpy(inf->ring + off, p, first);
	memcpy(inf->ring, p + first, n - first);
}

static void ring_get(const struct fifo_info *inf, uint64_t pos, unsigned char *p, size_t n)
{
	size_t off = (size_t)(pos % inf->size), first = n < inf->size - off ? n : inf->size - off;

	memcpy(p, inf->ring + off, first);
	memcpy(p + first, inf->ring, n - first);
}

/* Step path. Makes room by dropping whole old elements (policy 2) or drops
 * the write (policy 1, or a write larger than the fifo, or of another type
 * than the first). */
static void fifo_write(ubx_block_t *b, const ubx_data_t *d)
{
	struct fifo_info *inf = b->private_data;
	const ubx_type_t *expected = NULL;
	size_t esz = d->type->size, len = d->len * esz;
	uint64_t head = atomic_load_explicit(&inf->head, memory_order_relaxed);

	if (!atomic_compare_exchange_strong(&inf->type, &expected, d->type) && expected != d->type) {
		atomic_fetch_add(&inf->wrong_type, 1);
		fifo_tell_once(b, inf, "the fifo holds another type", d);
		return;
	}
	if (len > inf->size) {
		atomic_fetch_add(&inf->overruns, 1);
		fifo_tell_once(b, inf, "larger than fifo_size", d);
		return;
	}
	for (;;) {
		uint64_t tail = atomic_load_explicit(&inf->tail, memory_order_acquire);
		size_t room = inf->size - (size_t)(head - tail), drop;

		if (room >= len)
			break;
		if (inf->policy == FIFO_DROP_NEW) {
			atomic_fetch_add(&inf->overruns, 1);
			return;
		}
		/* the ring holds whole elements: dropping whole ones frees enough */
		drop = (len - room + esz - 1) / esz * esz;
		if (atomic_compare_exchange_weak_explicit(&inf->tail, &tail, tail + drop, memory_order_acq_rel,
			    memory_order_acquire)) {
			atomic_fetch_add(&inf->overruns, 1);
			break;
		}
	}
	ring_put(inf, head, d->ptr, len);
	atomic_store_explicit(&inf->head, head + len, memory_order_release);
}

/* Step path. At most d->len elements, oldest first; 0 when empty (or nothing
 * was ever written), UBX_EINVALID_TYPE for a reader of another type. */
static long fifo_read(ubx_block_t *b, ubx_data_t *d)
{
	struct fifo_info *inf = b->private_data;
	const ubx_type_t *type = atomic_load_explicit(&inf->type, memory_order_acquire);

	if (!type)
		return 0;
	if (type != d->type)
		return UBX_EINVALID_TYPE;
	for (int i = 0; i < FIFO_READ_TRIES; i++) {
		uint64_t tail = atomic_load_explicit(&inf->tail, memory_order_acquire);
		uint64_t head = atomic_load_explicit(&inf->head, memory_order_acquire);
		size_t n = (size_t)(head - tail) / type->size;

		if (n == 0)
			return 0;
		if (n > d->len)
			n = d->len;
		ring_get(inf, tail, d->ptr, n * type->size);
		if (atomic_compare_exchange_strong_explicit(&inf->tail, &tail, tail + n * type->size,
			    memory_order_acq_rel, memory_order_acquire))
			return (long)n;
	}
	return 0; /* a writer dropping old data kept overtaking the copy */
}

static const ubx_proto_t fifo_proto = {
	.name = "ubx/simple_fifo",
	.doc = "first in, first out buffer of fifo_size bytes, of the type of its first write; lock-free, one writer and one reader",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_IBLOCK,
	.configs = fifo_configs,
	.init = fifo_init,
	.cleanup = fifo_cleanup,
	.read = fifo_read,
	.write = fifo_write,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &fifo_proto);
}
