/* name_index.c: the open-addressing name -> item hash index behind the
 * node's block, type and prototype lookups (set-up paths only). */
#include <stdlib.h>
#include <string.h>

#include <ubx/ubx.h>

#include "name_index.h"

#define NAME_INDEX_MIN_CAP 16

uint32_t ubx__name_hash(const char *key, size_t n)
{
	uint32_t h = 2166136261u;
	size_t i;

	for (i = 0; i < n; i++) {
		h ^= (unsigned char)key[i];
		h *= 16777619u;
	}
	return h;
}

/* Whether slot s holds exactly the n bytes of key. */
static int slot_matches(const struct ubx_name_slot *s, uint32_t hash, const char *key, size_t n)
{
	return s->hash == hash && strncmp(s->key, key, n) == 0 && s->key[n] == '\0';
}

/* The slot holding key, or the empty slot where it would go. The table is
 * never full (at most half), so the probe always ends. */
static size_t index_find(const struct ubx_name_index *ix, uint32_t hash, const char *key, size_t n)
{
	size_t mask = ix->cap - 1, i = hash & mask;

	while (ix->slots[i].key && !slot_matches(&ix->slots[i], hash, key, n))
		i = (i + 1) & mask;
	return i;
}

/* Re-inserts every entry into a table of cap slots. UBX_ENOMEM, the old
 * table kept. */
static int index_resize(struct ubx_name_index *ix, size_t cap)
{
	struct ubx_name_slot *old = ix->slots;
	size_t old_cap = ix->cap, i;

	ix->slots = calloc(cap, sizeof(*ix->slots));
	if (!ix->slots) {
		ix->slots = old;
		return UBX_ENOMEM;
	}
	ix->cap = cap;
	for (i = 0; i < old_cap; i++) {
		if (old[i].key) {
			size_t mask = cap - 1, j = old[i].hash & mask;

			while (ix->slots[j].key)
				j = (j + 1) & mask;
			ix->slots[j] = old[i];
		}
	}
	free(old);
	return UBX_OK;
}

int ubx__name_index_add(struct ubx_name_index *ix, const char *key, void *item)
{
	size_t n = strlen(key), i;
	uint32_t hash = ubx__name_hash(key, n);

	if (ix->cap && ix->slots[index_find(ix, hash, key, n)].key)
		return UBX_EEXIST;
	/* Grow before the table passes half full: short probes, and a free slot
	 * always exists. A failed grow leaves the index as it was. */
	if ((ix->num + 1) * 2 > ix->cap) {
		size_t cap = ix->cap ? ix->cap * 2 : NAME_INDEX_MIN_CAP;

		if (cap < ix->cap || cap > SIZE_MAX / sizeof(*ix->slots) || index_resize(ix, cap))
			return UBX_ENOMEM;
	}
	i = index_find(ix, hash, key, n);
	ix->slots[i].key = key;
	ix->slots[i].item = item;
	ix->slots[i].hash = hash;
	ix->num++;
	return UBX_OK;
}

void *ubx__name_index_get_n(const struct ubx_name_index *ix, const char *key, size_t n)
{
	size_t i;

	if (!ix->cap)
		return NULL;
	i = index_find(ix, ubx__name_hash(key, n), key, n);
	return ix->slots[i].key ? ix->slots[i].item : NULL;
}

void *ubx__name_index_get(const struct ubx_name_index *ix, const char *key)
{
	return key ? ubx__name_index_get_n(ix, key, strlen(key)) : NULL;
}

/* Backward-shift deletion: every entry after the hole up to the next empty
 * slot moves into the hole unless its home slot lies cyclically within
 * (hole, entry], where moving it would put it before its home. */
void *ubx__name_index_remove(struct ubx_name_index *ix, const char *key)
{
	size_t n, mask, hole, j;
	void *item;

	if (!key || !ix->cap)
		return NULL;
	n = strlen(key);
	mask = ix->cap - 1;
	hole = index_find(ix, ubx__name_hash(key, n), key, n);
	if (!ix->slots[hole].key)
		return NULL;
	item = ix->slots[hole].item;
	for (j = (hole + 1) & mask; ix->slots[j].key; j = (j + 1) & mask) {
		size_t home = ix->slots[j].hash & mask;

		if (((j - home) & mask) >= ((j - hole) & mask)) {
			ix->slots[hole] = ix->slots[j];
			hole = j;
		}
	}
	memset(&ix->slots[hole], 0, sizeof(ix->slots[hole]));
	ix->num--;
	return item;
}

void ubx__name_index_free(struct ubx_name_index *ix)
{
	free(ix->slots);
	memset(ix, 0, sizeof(*ix));
}
