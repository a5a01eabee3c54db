/* spsc_ring.c: a lock-free single-producer single-consumer ring that overwrites its oldest sample. */
#include "spsc_ring.h"

#include <stdlib.h>
#include <string.h>

/* An entry: bit 0 full, bits 1..24 the buffer, bits 25..63 the sample's
 * sequence number (its position, modulo 2^39: a consumer would have to be
 * lapped 2^39 / cap times within one read for two to be confused). */
#define ENTRY_FULL 1ull
#define ENTRY_BUF_SHIFT 1
#define ENTRY_BUF_MASK ((1ull << 24) - 1)
#define ENTRY_SEQ_SHIFT 25

static inline uint64_t entry_make(uint32_t buf, uint64_t seq, uint64_t full)
{
	return (seq << ENTRY_SEQ_SHIFT) | ((uint64_t)buf << ENTRY_BUF_SHIFT) | full;
}

static inline uint32_t entry_buf(uint64_t e)
{
	return (uint32_t)((e >> ENTRY_BUF_SHIFT) & ENTRY_BUF_MASK);
}

/* Does entry e hold sample pos, unread? */
static inline int entry_holds(uint64_t e, uint64_t pos)
{
	return (e & ENTRY_FULL) && (e >> ENTRY_SEQ_SHIFT) == (pos & (UINT64_MAX >> ENTRY_SEQ_SHIFT));
}

/* A buffer: its sample's length, then the bytes. */
static inline unsigned char *buf_at(const struct spsc_ring *r, uint32_t i)
{
	return r->bufs + (size_t)i * r->stride;
}

#define BUF_HDR sizeof(size_t)

int spsc_ring_init(struct spsc_ring *r, size_t cap, size_t sample_max)
{
	size_t nbufs = cap + 2;

	memset(r, 0, sizeof(*r));
	if (cap == 0 || cap > SPSC_MAX_CAP || sample_max > SIZE_MAX / 2 / nbufs)
		return -1;
	r->cap = cap;
	r->sample_max = sample_max;
	/* Whole cache lines per buffer: the producer filling one buffer and the
	 * consumer emptying another never share a line. */
	r->stride = (BUF_HDR + sample_max + SPSC_CACHE_LINE - 1) & ~(size_t)(SPSC_CACHE_LINE - 1);
	r->bufs = aligned_alloc(SPSC_CACHE_LINE, nbufs * r->stride);
	r->entries = aligned_alloc(SPSC_CACHE_LINE,
				   (cap * sizeof(*r->entries) + SPSC_CACHE_LINE - 1) &
					   ~(size_t)(SPSC_CACHE_LINE - 1));
	if (!r->bufs || !r->entries) {
		spsc_ring_release(r);
		return -2;
	}
	memset(r->bufs, 0, nbufs * r->stride);
	for (size_t i = 0; i < cap; i++)
		atomic_init(&r->entries[i], entry_make((uint32_t)i, 0, 0));
	atomic_init(&r->head, 0);
	atomic_init(&r->cons_dropped, 0);
	r->prod.buf = (uint32_t)cap;
	r->cons.buf = (uint32_t)cap + 1;
	return 0;
}

void spsc_ring_release(struct spsc_ring *r)
{
	free(r->bufs);
	free((void *)r->entries);
	r->bufs = NULL;
	r->entries = NULL;
}

unsigned int spsc_ring_write(struct spsc_ring *r, const void *data, size_t len)
{
	unsigned char *buf = buf_at(r, r->prod.buf);
	uint64_t old;

	memcpy(buf, &len, BUF_HDR);
	memcpy(buf + BUF_HDR, data, len);
	/* release: the consumer that takes this entry sees the bytes; acquire:
	 * the buffer we get back was fully read by the consumer before it
	 * handed it over. */
	old = atomic_exchange_explicit(&r->entries[r->prod.idx],
				       entry_make(r->prod.buf, r->prod.pos, ENTRY_FULL),
				       memory_order_acq_rel);
	r->prod.buf = entry_buf(old);
	r->prod.pos++;
	if (++r->prod.idx == r->cap)
		r->prod.idx = 0;
	atomic_store_explicit(&r->head, r->prod.pos, memory_order_release);
	if (old & ENTRY_FULL) {
		r->prod.dropped++;
		spsc_ring_sync_dropped(r);
		return 1;
	}
	return spsc_ring_sync_dropped(r);
}

int spsc_ring_sync_dropped(struct spsc_ring *r)
{
	/* Relaxed: a count, ordering nothing; the line changes only on laps. */
	uint64_t c = atomic_load_explicit(&r->cons_dropped, memory_order_relaxed);

	if (c == r->prod.cons_dropped_seen)
		return 0;
	r->prod.cons_dropped_seen = c;
	return 1;
}

static inline void cons_advance(struct spsc_ring *r)
{
	r->cons.pos++;
	if (++r->cons.idx == r->cap)
		r->cons.idx = 0;
}

/* Sample cons.pos is gone (overwritten: the producer counted it; or taken
 * out by an earlier resynchronisation: counted then). If the producer has
 * lapped the consumer, continue at the oldest sample, head - cap (those
 * before were all overwritten). `racing`: the producer keeps overwriting
 * the oldest before we get it; continue half a ring behind it instead,
 * taking the samples up to there out of the ring and counting them. */
static void cons_skip(struct spsc_ring *r, int racing)
{
	uint64_t head = atomic_load_explicit(&r->head, memory_order_acquire);
	uint64_t target, dropped = 0;

	r->cons.seen_head = head;
	if (head - r->cons.pos <= r->cap) {
		cons_advance(r);
		return;
	}
	r->cons.pos = head - r->cap;
	r->cons.idx = (size_t)(r->cons.pos % r->cap);
	target = racing ? head - (r->cap + 1) / 2 : r->cons.pos;
	for (; r->cons.pos < target; cons_advance(r)) {
		/* Swap our spare in, empty; the buffer that comes out is the
		 * next spare (its sample, if any, is dropped). */
		uint64_t e = atomic_exchange_explicit(&r->entries[r->cons.idx],
						      entry_make(r->cons.buf, 0, 0),
						      memory_order_acq_rel);
		r->cons.buf = entry_buf(e);
		dropped += e & ENTRY_FULL;
	}
	if (dropped)
		atomic_fetch_add_explicit(&r->cons_dropped, dropped, memory_order_relaxed);
}

#define READ_ATTEMPTS 8

long spsc_ring_read(struct spsc_ring *r, void *out, size_t size)
{
	int skips = 0;

	for (int attempt = 0; attempt < READ_ATTEMPTS; attempt++) {
		uint64_t e;
		unsigned char *buf;
		size_t len;

		/* head is loaded only when the last load says we caught up: the
		 * producer's cache line is not pulled over for every sample. */
		if (r->cons.pos == r->cons.seen_head) {
			r->cons.seen_head = atomic_load_explicit(&r->head, memory_order_acquire);
			if (r->cons.pos == r->cons.seen_head)
				return -1;
		}
		e = atomic_load_explicit(&r->entries[r->cons.idx], memory_order_acquire);
		if (!entry_holds(e, r->cons.pos)) {
			cons_skip(r, skips++ > 0);
			continue;
		}
		/* Take the buffer, giving ours back as an empty entry. acq_rel:
		 * we see the producer's bytes; it sees we are done with ours. */
		if (!atomic_compare_exchange_strong_explicit(
			    &r->entries[r->cons.idx], &e, entry_make(r->cons.buf, 0, 0),
			    memory_order_acq_rel, memory_order_acquire))
			continue; /* overwritten just now: look again */
		r->cons.buf = entry_buf(e);
		buf = buf_at(r, r->cons.buf);
		memcpy(&len, buf, BUF_HDR);
		memcpy(out, buf + BUF_HDR, len < size ? len : size);
		cons_advance(r);
		return (long)len;
	}
	return -1;
}
