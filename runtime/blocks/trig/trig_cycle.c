/* trig_cycle.c: finds trigger cycles, triggers that would step themselves again through the chains they step. */
#include "trig_cycle.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "trig_chain.h"

/* A block of the node and its index, for looking chain entries up (an entry
 * may hold any pointer when C code wrote the config). */
struct block_index {
	const ubx_block_t *b;
	size_t i;
};

static int by_pointer(const void *x, const void *y)
{
	const ubx_block_t *a = ((const struct block_index *)x)->b;
	const ubx_block_t *b = ((const struct block_index *)y)->b;

	return a < b ? -1 : a > b;
}

/* One trigger on the walk's path: its index, the chain and entry to look at next. */
struct frame {
	size_t block;
	size_t chain;
	long entry;
};

struct walk {
	const ubx_node_t *nd;
	struct block_index *index; /* sorted by pointer */
	size_t num_blocks;
	signed char *state; /* 0 not seen, 1 on the path, 2 done */
	struct frame *stack;
	size_t depth;
};

/* Does stepping b run its chains? A trigger without ACTIVE (an active one's
 * thread runs them; its step hook does not). */
static int passive_trigger(const ubx_block_t *b)
{
	return b->proto && (b->proto->attrs & UBX_BLOCK_ATTR_TRIGGER) &&
		!(b->proto->attrs & UBX_BLOCK_ATTR_ACTIVE);
}

/* The index of block b in the node, or -1 when b is none of its blocks. */
static long index_of(const struct walk *w, const ubx_block_t *b)
{
	struct block_index key = { b, 0 };
	const struct block_index *hit =
		bsearch(&key, w->index, w->num_blocks, sizeof(*w->index), by_pointer);

	return hit ? (long)hit->i : -1;
}

/* Number of chains of trigger b as configured (num_chains, default 1). */
static size_t chains_of(const ubx_block_t *b)
{
	const void *ptr;
	long len = ubx_config_data(b, "num_chains", "int", &ptr);
	int n = len >= 1 ? *(const int *)ptr : 1;

	return n >= 1 && n <= TRIG_MAX_CHAINS ? (size_t)n : 1;
}

/* The next enabled entry of the top frame naming a passive trigger: its
 * block's index, or -1 when the frame has none left. */
static long next_trigger(struct walk *w, struct frame *f)
{
	const ubx_block_t *b = ubx_block_at(w->nd, f->block);
	size_t num_chains = chains_of(b);

	for (; f->chain < num_chains; f->chain++, f->entry = -1) {
		char name[32];
		const void *ptr;
		long len;

		snprintf(name, sizeof(name), "chain%zu", f->chain);
		len = ubx_config_data(b, name, TRIG_TRIGGEE_TYPE, &ptr);
		while (++f->entry < len) {
			const struct ubx_triggee *t = (const struct ubx_triggee *)ptr + f->entry;
			long i;
			if (t->num_steps == -1 || !t->b)
				continue;
			i = index_of(w, t->b);
			if (i >= 0 && passive_trigger(ubx_block_at(w->nd, (size_t)i)))
				return i;
		}
	}
	return -1;
}

/* Writes "a -> b -> ... -> a" for the path stack[from..depth) into buf
 * (cut with "..." when it does not fit). */
static void cycle_text(const struct walk *w, size_t from, char *buf, size_t size)
{
	size_t off = 0;

	buf[0] = '\0';
	for (size_t k = from; k <= w->depth && off < size; k++) {
		size_t i = k < w->depth ? w->stack[k].block : w->stack[from].block;
		int n = snprintf(buf + off, size - off, k == from ? "%s" : " -> %s",
			ubx_block_at(w->nd, i)->name);
		off += n > 0 ? (size_t)n : 0;
	}
	if (off >= size && size > 4)
		strcpy(buf + size - 4, "...");
}

/* Walks from block `start` depth first; on the first edge back to a
 * trigger on the path, writes the cycle into buf and returns 1. */
static int walk_from(struct walk *w, size_t start, char *buf, size_t size)
{
	w->depth = 0;
	w->stack[w->depth++] = (struct frame){ start, 0, -1 };
	w->state[start] = 1;
	while (w->depth > 0) {
		struct frame *f = &w->stack[w->depth - 1];
		long next = next_trigger(w, f);
		if (next < 0) {
			w->state[f->block] = 2;
			w->depth--;
		} else if (w->state[next] == 1) {
			size_t from = 0;
			while (w->stack[from].block != (size_t)next)
				from++;
			cycle_text(w, from, buf, size);
			return 1;
		} else if (w->state[next] == 0) {
			w->state[next] = 1;
			w->stack[w->depth++] = (struct frame){ (size_t)next, 0, -1 };
		}
	}
	return 0;
}

int trig_cycle_find(const ubx_block_t *b, char *buf, size_t size)
{
	struct walk w = { .nd = b->node, .num_blocks = ubx_num_blocks(b->node) };
	long self;
	int r = UBX_ENOMEM;

	w.index = calloc(w.num_blocks ? w.num_blocks : 1, sizeof(*w.index));
	w.state = calloc(w.num_blocks ? w.num_blocks : 1, sizeof(*w.state));
	w.stack = calloc(w.num_blocks ? w.num_blocks : 1, sizeof(*w.stack));
	if (!w.index || !w.state || !w.stack)
		goto out;
	for (size_t i = 0; i < w.num_blocks; i++)
		w.index[i] = (struct block_index){ ubx_block_at(w.nd, i), i };
	qsort(w.index, w.num_blocks, sizeof(*w.index), by_pointer);
	r = 0;
	self = index_of(&w, b);
	if (self >= 0)
		r = walk_from(&w, (size_t)self, buf, size);
out:
	free(w.index);
	free(w.state);
	free(w.stack);
	return r;
}
