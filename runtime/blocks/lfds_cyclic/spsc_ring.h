/* spsc_ring.h: a lock-free single-producer single-consumer ring that overwrites its oldest sample.
 *
 * Layout. `cap` slots side by side, each a sequence word, the sample's
 * length (when samples may be shorter than sample_max) and its bytes (small samples share cache lines, so a line moving
 * between the two cores carries several of them). The producer's position
 * `head` and the consumer's state lie on cache lines of their own.
 *
 *   write: position p goes to slot p % cap, overwriting whatever is there
 *          (the producer never waits and never looks at the consumer):
 *          seq = 2p + 1 (writing), the bytes, seq = 2p + 2 (holds p,
 *          release), head = p + 1 (release).
 *   read:  position c: seq must be 2c + 2 before and after copying the
 *          bytes out (a sequence lock: if the producer overwrote the slot
 *          meanwhile, the copy is thrown away); a smaller seq means
 *          nothing new (the consumer never needs head for that). A sample
 *          the consumer has to pass (overwritten; if it was lapped, it
 *          continues at the oldest sample, head - cap) counts as dropped.
 *
 * The consumer alone decides what it read, so counting is exact without
 * any read-modify-write: every sample written is either read, in order,
 * exactly once, or counted once as dropped when the consumer passes it;
 * the samples it has not reached yet are still readable. The count lives
 * on the consumer's side; the producer picks it up (spsc_ring_write's
 * return value), for the iblock's `overruns` port, written by the producer.
 *
 * A note on C11: the consumer's copy of the bytes can overlap the
 * producer's overwrite of them; that copy is detected by the sequence word
 * and discarded, never returned (the sequence-lock pattern of Linux's
 * seqcount). The bytes are copied with memcpy, not as atomics, so that a
 * 1 KiB sample costs a memcpy.
 */
#ifndef UBX_SPSC_RING_H
#define UBX_SPSC_RING_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#define SPSC_CACHE_LINE 64
#define SPSC_MAX_CAP (1ul << 30)

struct spsc_ring {
	/* Set in spsc_ring_init, read-only afterwards. */
	size_t cap;        /* slots */
	size_t sample_max; /* bytes per sample */
	size_t stride;     /* bytes between slots (a multiple of 8) */
	size_t data_off;   /* of the bytes in a slot */
	unsigned char *slots;

	/* Producer: the next position to write, published for the consumer. */
	_Alignas(SPSC_CACHE_LINE) _Atomic uint64_t head;

	_Alignas(SPSC_CACHE_LINE) struct {
		uint64_t pos;          /* == head, without the atomic load */
		size_t idx;            /* pos % cap */
		uint64_t dropped_seen; /* the consumer's count when last looked at */
	} prod;

	_Alignas(SPSC_CACHE_LINE) struct {
		uint64_t pos;           /* the next position to read */
		size_t idx;             /* pos % cap */
		unsigned char *staging; /* sample_max bytes: a copy checked before it is handed out */
	} cons;

	/* Samples the consumer passed without reading them. */
	_Alignas(SPSC_CACHE_LINE) _Atomic uint64_t dropped;
};

/* Prepares r for cap samples of sample_max bytes (allocates);
 * variable_len: or fewer (each write says how many; without, every write
 * must be of sample_max bytes). Returns 0, -1 for a cap of 0 or above SPSC_MAX_CAP or a size that does not
 * fit, -2 when out of memory (r is then empty). */
int spsc_ring_init(struct spsc_ring *r, size_t cap, size_t sample_max, int variable_len);

/* Frees what init allocated. */
void spsc_ring_release(struct spsc_ring *r);

/* Producer side, step path (no lock, allocation, system call or
 * read-modify-write; wait-free): appends a sample of len bytes
 * (len <= sample_max), overwriting the oldest when the ring is full.
 * Returns 1 when spsc_ring_dropped() changed since the last write. */
int spsc_ring_write(struct spsc_ring *r, const void *data, size_t len);

/* Consumer side, step path: takes the oldest unread sample, copying at most
 * size bytes of it to out. Returns its length in bytes (which may exceed
 * size: the rest is cut off), or -1 when there is none. *dropped is set to
 * the number of samples it had to pass. A consumer lapped over and over by
 * a faster producer gives up after a few attempts and returns -1 rather
 * than spinning (bounded time). */
long spsc_ring_read(struct spsc_ring *r, void *out, size_t size, uint64_t *dropped);

/* Samples dropped so far, as the producer side last saw the count (exact
 * once both sides are idle and spsc_ring_sync_dropped ran). */
static inline uint64_t spsc_ring_dropped(const struct spsc_ring *r)
{
	return r->prod.dropped_seen;
}

/* Producer side, or with both sides idle: takes in the consumer's count.
 * Returns 1 when spsc_ring_dropped() changed. */
static inline int spsc_ring_sync_dropped(struct spsc_ring *r)
{
	/* Relaxed: a count that orders nothing; its line changes only on drops. */
	uint64_t d = atomic_load_explicit(&r->dropped, memory_order_relaxed);

	if (d == r->prod.dropped_seen)
		return 0;
	r->prod.dropped_seen = d;
	return 1;
}

#endif
