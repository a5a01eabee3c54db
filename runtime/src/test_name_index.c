/* test_name_index.c: the name index on its own (built into this test, it
 * is internal to libubx): insert, lookup, remove, growth, many keys, keys
 * sharing a slot and keys sharing the whole hash. */
#include <stdio.h>
#include <string.h>

#include "name_index.h"
#include "testutil.h"

#define MANY 20000

static char keys[MANY][16];

/* Every key of keys[0..n) is present exactly when present[i], with item &keys[i]. */
static void check_all(const struct ubx_name_index *ix, size_t n, const unsigned char *present)
{
	size_t i, count = 0;

	for (i = 0; i < n; i++) {
		void *got = ubx__name_index_get(ix, keys[i]);

		CHECK(got == (present[i] ? keys[i] : NULL));
		count += present[i];
	}
	CHECK(ix->num == count);
}

/* Keys whose hash falls into the same slot of a 16-slot table: a chain of
 * probes that removal must keep intact whichever link goes. */
static void test_slot_collisions(void)
{
	struct ubx_name_index ix = { 0 };
	char same[6][16];
	size_t found = 0, i, gone;
	unsigned k;

	for (k = 0; found < 6; k++) {
		char name[16];

		snprintf(name, sizeof(name), "k%u", k);
		if ((ubx__name_hash(name, strlen(name)) & 15) == 3)
			memcpy(same[found++], name, sizeof(name));
	}
	/* Remove each of the six in turn from a full chain; the rest stay found. */
	for (gone = 0; gone < 6; gone++) {
		for (i = 0; i < 6; i++)
			CHECK_RET(NULL, ubx__name_index_add(&ix, same[i], same[i]), UBX_OK);
		CHECK(ix.cap == 16);
		CHECK(ubx__name_index_remove(&ix, same[gone]) == same[gone]);
		CHECK(ubx__name_index_get(&ix, same[gone]) == NULL);
		for (i = 0; i < 6; i++)
			if (i != gone)
				CHECK(ubx__name_index_get(&ix, same[i]) == same[i]);
		for (i = 0; i < 6; i++)
			if (i != gone)
				CHECK(ubx__name_index_remove(&ix, same[i]) == same[i]);
		CHECK(ix.num == 0);
	}
	ubx__name_index_free(&ix);
}

/* Pairs with equal FNV-1a 32-bit hashes: equality is by the bytes, never
 * by the hash alone. */
static void test_hash_collisions(void)
{
	static const char *const pairs[][2] = {
		{ "costarring", "liquid" },
		{ "declinate", "macallums" },
		{ "altarage", "zinke" },
	};
	struct ubx_name_index ix = { 0 };
	size_t i;

	for (i = 0; i < UBX_ARRAY_LEN(pairs); i++) {
		CHECK(ubx__name_hash(pairs[i][0], strlen(pairs[i][0])) ==
			ubx__name_hash(pairs[i][1], strlen(pairs[i][1])));
		CHECK_RET(NULL, ubx__name_index_add(&ix, pairs[i][0], (void *)(uintptr_t)pairs[i][0]), UBX_OK);
		CHECK(ubx__name_index_get(&ix, pairs[i][1]) == NULL);
		CHECK(ubx__name_index_remove(&ix, pairs[i][1]) == NULL);
		CHECK_RET(NULL, ubx__name_index_add(&ix, pairs[i][1], (void *)(uintptr_t)pairs[i][1]), UBX_OK);
		CHECK(ubx__name_index_get(&ix, pairs[i][0]) == pairs[i][0]);
		CHECK(ubx__name_index_get(&ix, pairs[i][1]) == pairs[i][1]);
	}
	for (i = 0; i < UBX_ARRAY_LEN(pairs); i++) {
		CHECK(ubx__name_index_remove(&ix, pairs[i][0]) == pairs[i][0]);
		CHECK(ubx__name_index_get(&ix, pairs[i][1]) == pairs[i][1]);
	}
	CHECK(ix.num == UBX_ARRAY_LEN(pairs));
	ubx__name_index_free(&ix);
}

int main(void)
{
	static unsigned char present[MANY];
	struct ubx_name_index ix = { 0 };
	const char buf[] = "alphabet";
	size_t i, cap;

	/* The empty index: every call is safe. */
	CHECK(ubx__name_index_get(&ix, "a") == NULL && ubx__name_index_get(&ix, NULL) == NULL);
	CHECK(ubx__name_index_remove(&ix, "a") == NULL && ubx__name_index_remove(&ix, NULL) == NULL);

	/* Insert, duplicate, lookup by prefix length, remove. */
	CHECK_RET(NULL, ubx__name_index_add(&ix, "alpha", (void *)(uintptr_t) "A"), UBX_OK);
	CHECK_RET(NULL, ubx__name_index_add(&ix, "alpha", (void *)(uintptr_t) "B"), UBX_EEXIST);
	CHECK(ix.num == 1 && strcmp(ubx__name_index_get(&ix, "alpha"), "A") == 0);
	CHECK(ubx__name_index_get_n(&ix, buf, 5) != NULL); /* "alpha" out of "alphabet" */
	CHECK(ubx__name_index_get_n(&ix, buf, 4) == NULL && ubx__name_index_get_n(&ix, buf, 8) == NULL);
	CHECK(ubx__name_index_get(&ix, "alph") == NULL && ubx__name_index_get(&ix, "") == NULL);
	CHECK(strcmp(ubx__name_index_remove(&ix, "alpha"), "A") == 0);
	CHECK(ix.num == 0 && ubx__name_index_get(&ix, "alpha") == NULL);
	CHECK_RET(NULL, ubx__name_index_add(&ix, "", (void *)(uintptr_t) "E"), UBX_OK); /* any string is a key */
	CHECK(ubx__name_index_get(&ix, "") != NULL && ubx__name_index_remove(&ix, "") != NULL);

	/* Many keys: the table grows in powers of two, at most half full,
	 * and every key stays found through each growth. */
	for (i = 0; i < MANY; i++) {
		snprintf(keys[i], sizeof(keys[i]), "b%zu", i);
		cap = ix.cap;
		CHECK_RET(NULL, ubx__name_index_add(&ix, keys[i], keys[i]), UBX_OK);
		present[i] = 1;
		CHECK(ix.num * 2 <= ix.cap && (ix.cap & (ix.cap - 1)) == 0);
		if (ix.cap != cap)
			check_all(&ix, i + 1, present);
	}
	check_all(&ix, MANY, present);

	/* Remove every third, then every other of the rest, re-add some: the
	 * index matches the set after each round (backward shifts keep probes
	 * intact). */
	for (i = 0; i < MANY; i += 3) {
		CHECK(ubx__name_index_remove(&ix, keys[i]) == keys[i]);
		present[i] = 0;
	}
	check_all(&ix, MANY, present);
	for (i = 1; i < MANY; i += 2)
		if (present[i]) {
			CHECK(ubx__name_index_remove(&ix, keys[i]) == keys[i]);
			CHECK(ubx__name_index_remove(&ix, keys[i]) == NULL);
			present[i] = 0;
		}
	check_all(&ix, MANY, present);
	cap = ix.cap;
	for (i = 0; i < MANY; i += 6) {
		CHECK_RET(NULL, ubx__name_index_add(&ix, keys[i], keys[i]), UBX_OK);
		present[i] = 1;
	}
	check_all(&ix, MANY, present);
	CHECK(ix.cap == cap); /* fewer entries than before: no growth */
	for (i = 0; i < MANY; i++)
		if (present[i])
			CHECK(ubx__name_index_remove(&ix, keys[i]) == keys[i]);
	CHECK(ix.num == 0);
	for (i = 0; i < ix.cap; i++)
		CHECK(ix.slots[i].key == NULL);
	ubx__name_index_free(&ix);
	CHECK(ix.cap == 0 && ix.num == 0 && ix.slots == NULL);

	test_slot_collisions();
	test_hash_collisions();
	printf("test_name_index: ok\n");
	return 0;
}
