/* spsc_ring.c: a lock-free single-producer single-consumer ring that overwrites its oldest sample. */
#include "spsc_ring.h"

#include <stdlib.h>
#include <string.h>

/* A slot: the sequence word, the sample's length (only in a ring of
 * variable-length samples), its bytes. seq is 2p + 2 when the slot holds
 * position p, odd while the producer writes it, 0 when it was never
 * written. */
#define SLOT_SEQ 0
#define SLOT_LEN 8

/* memcpy, with the small sizes of scalar samples (up to 16 bytes) done
 * inline: a call into libc would cost more than the copy. */
static inline void copy_bytes(void *dst, const void *src, size_t n)
{
	unsigned char *d = dst;
	const unsigned char *s = src;

	if (n > 16) {
		memcpy(d, s, n);
	} else if (n >= 8) { /* two overlapping 8-byte moves */
		memcpy(d, s, 8);
		memcpy(d + n - 8, s + n - 8, 8);
	} else if (n >= 4) {
		memcpy(d, s, 4);
		memcpy(d + n - 4, s + n - 4, 4);
	} else {
		for (size_t i = 0; i < n; i++)
			d[i] = s[i];
	}
}

static inline unsigned char *slot_at(const struct spsc_ring *r, size_t idx)
{
	return r->slots + idx * r->stride;
}

static inline _Atomic uint64_t *slot_seq(unsigned char *slot)
{
	return (_Atomic uint64_t *)(void *)(slot + SLOT_SEQ);
}

int spsc_ring_init(struct spsc_ring *r, size_t cap, size_t sample_max, int variable_len)
{
	size_t bytes;

	memset(r, 0, sizeof(*r));
	if (cap == 0 || cap > SPSC_MAX_CAP || sample_max > SIZE_MAX / 4 / cap)
		return -1;
	r->cap = cap;
	r->sample_max = sample_max;
	r->data_off = variable_len ? SLOT_LEN + sizeof(size_t) : SLOT_LEN;
	r->stride = (r->data_off + sample_max + 7) & ~(size_t)7;
	bytes = (cap * r->stride + SPSC_CACHE_LINE - 1) & ~(size_t)(SPSC_CACHE_LINE - 1);
	/* The consumer's staging copy follows the slots, on its own lines. */
	r->slots = aligned_alloc(SPSC_CACHE_LINE,
		bytes + ((sample_max + SPSC_CACHE_LINE) & ~(size_t)(SPSC_CACHE_LINE - 1)));
	if (!r->slots)
		return -2;
	memset(r->slots, 0, bytes);
	r->cons.staging = r->slots + bytes;
	for (size_t i = 0; i < cap; i++)
		atomic_init(slot_seq(slot_at(r, i)), 0);
	atomic_init(&r->head, 0);
	atomic_init(&r->dropped, 0);
	return 0;
}

void spsc_ring_release(struct spsc_ring *r)
{
	free(r->slots);
	r->slots = NULL;
}

int spsc_ring_write(struct spsc_ring *r, const void *data, size_t len)
{
	unsigned char *slot = slot_at(r, r->prod.idx);
	uint64_t p = r->prod.pos;

	/* Odd first, then the bytes: a reader that copies while we write
	 * sees seq changed when it looks again. */
	atomic_store_explicit(slot_seq(slot), 2 * p + 1, memory_order_relaxed);
	atomic_thread_fence(memory_order_release);
	if (r->data_off > SLOT_LEN)
		memcpy(slot + SLOT_LEN, &len, sizeof(len));
	copy_bytes(slot + r->data_off, data, len);
	atomic_store_explicit(slot_seq(slot), 2 * p + 2, memory_order_release);
	r->prod.pos = p + 1;
	if (++r->prod.idx == r->cap)
		r->prod.idx = 0;
	atomic_store_explicit(&r->head, p + 1, memory_order_release);
	return spsc_ring_sync_dropped(r);
}

/* Moves the consumer to position pos. */
static inline void cons_seek(struct spsc_ring *r, uint64_t pos)
{
	if (pos == r->cons.pos + 1) {
		if (++r->cons.idx == r->cap)
			r->cons.idx = 0;
	} else {
		r->cons.idx = (size_t)(pos % r->cap);
	}
	r->cons.pos = pos;
}

/* Sample cons.pos is gone (overwritten); passes it, and, if the producer
 * has lapped the consumer, every sample before the oldest, head - cap.
 * `racing`: the producer overwrote the oldest before we got it more than
 * once; continue half a ring behind it instead, out of its way, but never
 * past the newest sample (head - 1): with a ring of one, half a ring
 * rounded down would skip the newest too, and lose the last sample a
 * finished producer leaves. Returns the number of samples passed. */
static uint64_t cons_skip(struct spsc_ring *r, int racing)
{
	uint64_t head = atomic_load_explicit(&r->head, memory_order_acquire);
	uint64_t from = r->cons.pos, to = from + 1;

	if (head - from > r->cap)
		to = head - (racing ? (r->cap + 1) / 2 : r->cap);
	if (to > head)
		to = head;
	cons_seek(r, to);
	return to - from;
}

#define READ_ATTEMPTS 8

long spsc_ring_read(struct spsc_ring *r, void *out, size_t size, uint64_t *dropped)
{
	uint64_t lost = 0;
	long ret = -1;

	for (int attempt = 0; attempt < READ_ATTEMPTS; attempt++) {
		unsigned char *slot;
		uint64_t want, seq;
		size_t len;

		/* The slot's own sequence word says whether it holds the next
		 * sample: head is not needed (nor its cache line pulled over)
		 * until the consumer has been lapped. */
		slot = slot_at(r, r->cons.idx);
		want = 2 * r->cons.pos + 2;
		seq = atomic_load_explicit(slot_seq(slot), memory_order_acquire);
		if (seq != want && (seq == 0 || (seq - 1) / 2 <= r->cons.pos))
			break; /* not written yet, or being written: nothing new */
		if (seq == want) {
			len = r->sample_max;
			if (r->data_off > SLOT_LEN) {
				memcpy(&len, slot + SLOT_LEN, sizeof(len));
				if (len > r->sample_max) /* torn: checked below */
					len = r->sample_max;
			}
			/* Into staging, not out: a copy that turns out torn must not
			 * have touched the caller's buffer (it may hold a sample). */
			copy_bytes(r->cons.staging, slot + r->data_off, len);
			atomic_thread_fence(memory_order_acquire);
			if (atomic_load_explicit(slot_seq(slot), memory_order_relaxed) == want) {
				copy_bytes(out, r->cons.staging, len < size ? len : size);
				cons_seek(r, r->cons.pos + 1);
				ret = (long)len;
				break;
			}
		}
		lost += cons_skip(r, attempt > 0);
	}
	if (lost)
		atomic_store_explicit(&r->dropped,
			atomic_load_explicit(&r->dropped, memory_order_relaxed) + lost,
			memory_order_relaxed);
	*dropped = lost;
	return ret;
}
