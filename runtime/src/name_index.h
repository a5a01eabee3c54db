/* name_index.h: an open-addressing hash index from names to items, so the
 * node finds blocks, types and prototypes by name in constant time. */
#ifndef UBX_NAME_INDEX_H
#define UBX_NAME_INDEX_H

#include <stddef.h>
#include <stdint.h>

/* One slot: key NULL means empty. The key is not copied: it must stay
 * valid while it is in the index (it is the item's own name). */
struct ubx_name_slot {
	const char *key;
	void *item;
	uint32_t hash;
};

/* Linear probing over a power-of-two table kept at most half full;
 * removal shifts the following entries back (no tombstones), so any mix
 * of inserts and removes keeps probe sequences short. An index of all
 * zeroes is a valid empty index. */
struct ubx_name_index {
	struct ubx_name_slot *slots;
	size_t cap; /* 0 or a power of two */
	size_t num;
};

/* The hash of the first n bytes of key (FNV-1a, 32 bits). */
uint32_t ubx__name_hash(const char *key, size_t n);

/* Adds key -> item. UBX_EEXIST when key is there already, UBX_ENOMEM when
 * the table cannot grow; the index is unchanged then. */
int ubx__name_index_add(struct ubx_name_index *ix, const char *key, void *item);

/* The item of the key given by its first n bytes (need not be
 * NUL-terminated); NULL when absent. Never fails, never allocates. */
void *ubx__name_index_get_n(const struct ubx_name_index *ix, const char *key, size_t n);
/* The same for a C string; NULL for a NULL key. */
void *ubx__name_index_get(const struct ubx_name_index *ix, const char *key);

/* Removes key; returns its item, NULL when absent. Never allocates (the
 * table does not shrink). */
void *ubx__name_index_remove(struct ubx_name_index *ix, const char *key);

/* Frees the table; the index is empty again. */
void ubx__name_index_free(struct ubx_name_index *ix);

#endif
