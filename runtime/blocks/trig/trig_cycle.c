/* trig_cycle.c: finds trigger cycles, triggers that would step themselves again through the chains they step. */
#include "trig_cycle.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "trig_chain.h"

/* A trigger the walk has reached and its state: 1 on the path, 2 done. */
struct seen {
	const ubx_block_t *b; /* NULL: free slot */
	signed char state;
};

/* One trigger on the walk's path: the chain and entry to look at next. */
struct frame {
	const ubx_block_t *b;
	size_t chain;
	long entry;
};

/* The walk costs what it reaches (the triggers below b and their
 * entries), not the node's size: every trig of a launch runs it at init
 * and at start, so a cost per block of the node made launches quadratic. */
struct walk {
	const ubx_node_t *nd;
	struct seen *seen; /* open addressing by pointer, at most half full */
	size_t cap, num_seen;
	struct frame *stack;
	size_t depth, stack_cap;
};

static size_t ptr_slot(const struct walk *w, const ubx_block_t *b)
{
	uintptr_t h = (uintptr_t)b;

	h ^= h >> 17;
	h *= (uintptr_t)0x9e3779b97f4a7c15ull;
	return (size_t)(h >> 7) & (w->cap - 1);
}

/* The entry of b, or NULL when the walk has not reached it. */
static struct seen *seen_get(const struct walk *w, const ubx_block_t *b)
{
	for (size_t i = ptr_slot(w, b);; i = (i + 1) & (w->cap - 1)) {
		if (w->seen[i].b == b)
			return &w->seen[i];
		if (!w->seen[i].b)
			return NULL;
	}
}

/* Records b with state; 0 or UBX_ENOMEM. */
static int seen_add(struct walk *w, const ubx_block_t *b, signed char state)
{
	size_t i;

	if (2 * (w->num_seen + 1) > w->cap) {
		struct walk grown = *w;
		grown.cap = w->cap * 2;
		grown.num_seen = 0;
		if (!(grown.seen = calloc(grown.cap, sizeof(*grown.seen))))
			return UBX_ENOMEM;
		for (size_t k = 0; k < w->cap; k++)
			if (w->seen[k].b)
				seen_add(&grown, w->seen[k].b, w->seen[k].state);
		free(w->seen);
		*w = grown;
	}
	for (i = ptr_slot(w, b); w->seen[i].b; i = (i + 1) & (w->cap - 1))
		;
	w->seen[i] = (struct seen){ b, state };
	w->num_seen++;
	return 0;
}

/* Pushes a frame for b, on the path from now on; 0 or UBX_ENOMEM. */
static int push(struct walk *w, const ubx_block_t *b)
{
	if (w->depth == w->stack_cap) {
		size_t cap = w->stack_cap * 2;
		struct frame *st = realloc(w->stack, cap * sizeof(*st));
		if (!st)
			return UBX_ENOMEM;
		w->stack = st;
		w->stack_cap = cap;
	}
	w->stack[w->depth++] = (struct frame){ b, 0, -1 };
	return seen_add(w, b, 1);
}

/* Does stepping b run its chains? A trigger without ACTIVE (an active one's
 * thread runs them; its step hook does not). */
static int passive_trigger(const ubx_block_t *b)
{
	return b->proto && (b->proto->attrs & UBX_BLOCK_ATTR_TRIGGER) &&
		!(b->proto->attrs & UBX_BLOCK_ATTR_ACTIVE);
}

/* Is b one of the node's blocks? By the node's name index (constant
 * time); b must be a live block of some node (a config written by C code
 * may name one of another node). */
static int in_node(const struct walk *w, const ubx_block_t *b)
{
	return b->node == w->nd && ubx_block_get(w->nd, b->name) == b;
}

/* Number of chains of trigger b as configured (num_chains, default 1). */
static size_t chains_of(const ubx_block_t *b)
{
	const void *ptr;
	long len = ubx_config_data(b, "num_chains", "int", &ptr);
	int n = len >= 1 ? *(const int *)ptr : 1;

	return n >= 1 && n <= TRIG_MAX_CHAINS ? (size_t)n : 1;
}

/* The next enabled entry of frame f naming a passive trigger of the node,
 * or NULL when the frame has none left. */
static const ubx_block_t *next_trigger(const struct walk *w, struct frame *f)
{
	size_t num_chains = chains_of(f->b);

	for (; f->chain < num_chains; f->chain++, f->entry = -1) {
		char name[32];
		const void *ptr;
		long len;

		snprintf(name, sizeof(name), "chain%zu", f->chain);
		len = ubx_config_data(f->b, name, TRIG_TRIGGEE_TYPE, &ptr);
		while (++f->entry < len) {
			const struct ubx_triggee *t = (const struct ubx_triggee *)ptr + f->entry;
			if (t->num_steps == -1 || !t->b)
				continue;
			if (in_node(w, t->b) && passive_trigger(t->b))
				return t->b;
		}
	}
	return NULL;
}

/* Writes "a -> b -> ... -> a" for the path stack[from..depth) into buf
 * (cut with "..." when it does not fit). */
static void cycle_text(const struct walk *w, size_t from, char *buf, size_t size)
{
	size_t off = 0;

	buf[0] = '\0';
	for (size_t k = from; k <= w->depth && off < size; k++) {
		const ubx_block_t *b = k < w->depth ? w->stack[k].b : w->stack[from].b;
		int n = snprintf(buf + off, size - off, k == from ? "%s" : " -> %s", b->name);
		off += n > 0 ? (size_t)n : 0;
	}
	if (off >= size && size > 4)
		strcpy(buf + size - 4, "...");
}

/* Walks from block `start` depth first; on the first edge back to a
 * trigger on the path, writes the cycle into buf and returns 1. 0: no
 * cycle; UBX_ENOMEM. */
static int walk_from(struct walk *w, const ubx_block_t *start, char *buf, size_t size)
{
	int r;

	if ((r = push(w, start)) < 0)
		return r;
	while (w->depth > 0) {
		struct frame *f = &w->stack[w->depth - 1];
		const ubx_block_t *next = next_trigger(w, f);
		struct seen *s;
		if (!next) {
			seen_get(w, f->b)->state = 2;
			w->depth--;
		} else if (!(s = seen_get(w, next))) {
			if ((r = push(w, next)) < 0)
				return r;
		} else if (s->state == 1) {
			size_t from = 0;
			while (w->stack[from].b != next)
				from++;
			cycle_text(w, from, buf, size);
			return 1;
		}
	}
	return 0;
}

int trig_cycle_find(const ubx_block_t *b, char *buf, size_t size)
{
	struct walk w = { .nd = b->node, .cap = 16, .stack_cap = 8 };
	int r = UBX_ENOMEM;

	w.seen = calloc(w.cap, sizeof(*w.seen));
	w.stack = calloc(w.stack_cap, sizeof(*w.stack));
	if (w.seen && w.stack)
		r = in_node(&w, b) ? walk_from(&w, b, buf, size) : 0;
	free(w.seen);
	free(w.stack);
	return r;
}
