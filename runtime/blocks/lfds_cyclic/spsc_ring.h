/* spsc_ring.h: a lock-free single-producer single-consumer ring that overwrites its oldest sample.
 *
 * Layout. The ring has `cap` positions; each holds a 64-bit atomic entry
 * naming a buffer and the sequence number of the sample in it (or "empty").
 * There are cap + 2 buffers: one per position, one owned by the producer
 * (filled before it is published) and one owned by the consumer (emptied
 * after it was taken). Buffers change hands only through the entries, so
 * no buffer is ever read and written at the same time: a sample is copied
 * exactly once in and once out, and never torn.
 *
 *   write: copy into the producer's buffer; exchange it into the entry of
 *          position head; the buffer that comes back is the producer's next
 *          one. If it still held an unread sample, that sample is dropped
 *          (counted: the producer is the only one who can know).
 *   read:  position tail; if its entry holds sample `tail`, swap the
 *          consumer's buffer in (compare-and-swap, so an overwrite in between
 *          is noticed) and copy out. If the producer lapped the consumer,
 *          the consumer resynchronises half a ring behind the producer:
 *          the overwritten samples were counted by the producer, the unread
 *          ones it passes it takes out of the ring and counts itself
 *          (restarting at the oldest, which the producer is about to
 *          overwrite next, would lose the race to it again and again).
 *
 * Every sample written is therefore either read, in order, exactly once, or
 * counted once as dropped. Shared state: `head` (written by the producer),
 * the entries (exchanged by both) and nothing else; the producer's and the
 * consumer's private state lie on their own cache lines.
 */
#ifndef UBX_SPSC_RING_H
#define UBX_SPSC_RING_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#define SPSC_CACHE_LINE 64
#define SPSC_MAX_CAP ((1ul << 24) - 3) /* buffer index: 24 bits of an entry */

struct spsc_ring {
	/* Set in spsc_ring_init, read-only afterwards. */
	size_t cap;        /* positions */
	size_t sample_max; /* bytes per buffer */
	size_t stride;     /* bytes between buffers (cache-line multiple) */
	unsigned char *bufs;
	_Atomic uint64_t *entries;

	/* Producer: the next position to write, published for the consumer. */
	_Alignas(SPSC_CACHE_LINE) _Atomic uint64_t head;

	_Alignas(SPSC_CACHE_LINE) struct {
		uint64_t pos;    /* == head, without the atomic load */
		size_t idx;      /* pos % cap */
		uint32_t buf;    /* the buffer it fills next */
		uint64_t dropped; /* samples it overwrote before they were read */
		uint64_t cons_dropped_seen; /* the consumer's count when last looked at */
	} prod;

	_Alignas(SPSC_CACHE_LINE) struct {
		uint64_t pos;       /* the next position to read */
		size_t idx;         /* pos % cap */
		uint32_t buf;       /* the buffer it gives back next */
		uint64_t seen_head; /* the last head it loaded */
	} cons;

	/* Samples the consumer took out unread while resynchronising. */
	_Alignas(SPSC_CACHE_LINE) _Atomic uint64_t cons_dropped;
};

/* Prepares r for cap samples of at most sample_max bytes (allocates).
 * Returns 0, -1 for a cap of 0 or above SPSC_MAX_CAP, -2 when out of
 * memory (r is then empty). */
int spsc_ring_init(struct spsc_ring *r, size_t cap, size_t sample_max);

/* Frees what init allocated. */
void spsc_ring_release(struct spsc_ring *r);

/* Producer side, step path (no lock, allocation or system call; wait-free):
 * appends a sample of len bytes (len <= sample_max), overwriting the oldest
 * unread sample when the ring is full. Returns 1 when spsc_ring_dropped()
 * changed (this write overwrote a sample, or the consumer dropped some
 * since the last write), else 0. */
unsigned int spsc_ring_write(struct spsc_ring *r, const void *data, size_t len);

/* Consumer side, step path: takes the oldest unread sample, copying at most
 * size bytes of it to out. Returns its length in bytes (which may exceed
 * size: the rest is cut off), or -1 when there is none. A consumer lapped
 * over and over by a producer gives up after a few attempts and returns -1
 * rather than spinning (bounded time). */
long spsc_ring_read(struct spsc_ring *r, void *out, size_t size);

/* Samples dropped so far, as the producer's side knows it (exact once both
 * sides are idle and spsc_ring_sync_dropped ran). */
static inline uint64_t spsc_ring_dropped(const struct spsc_ring *r)
{
	return r->prod.dropped + r->prod.cons_dropped_seen;
}

/* Producer side, or with both sides idle: takes in the consumer's count.
 * Returns 1 when spsc_ring_dropped() changed. */
int spsc_ring_sync_dropped(struct spsc_ring *r);

#endif
