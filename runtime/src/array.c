/* array.c: the growable arrays behind the node's registries and a block's
 * ports, configs and connections. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* The capacity an array of num elements has: exactly num while small
 * (a block's few ports and configs waste nothing), else the next power of
 * two, so that long arrays (the node's blocks) grow geometrically and n
 * pushes copy O(n) elements, not O(n^2). It is a function of num alone:
 * no capacity needs storing, and removal (which never reallocates) only
 * leaves more room than cap(num). */
static size_t array_cap(size_t num)
{
	size_t cap = 8;

	if (num <= cap)
		return num;
	while (cap < num && cap <= SIZE_MAX / 2)
		cap *= 2;
	return cap;
}

/* arr points at the array pointer (void **, typed by the caller). */
int ubx__array_push(void *arr, size_t *num, size_t elem_size, const void *elem)
{
	void **parr = arr;
	unsigned char *grown = *parr;

	if (*num + 1 > array_cap(*num)) {
		size_t cap = array_cap(*num + 1);

		if (cap < *num + 1 || cap > SIZE_MAX / elem_size)
			return UBX_ENOMEM;
		grown = realloc(*parr, cap * elem_size);
		if (!grown)
			return UBX_ENOMEM;
		*parr = grown;
	}
	memcpy(grown + *num * elem_size, elem, elem_size);
	(*num)++;
	return UBX_OK;
}

/* Shrinking never fails: the block keeps its size until the next push. */
void ubx__array_remove(void *arr, size_t *num, size_t elem_size, size_t i)
{
	unsigned char *base = *(void **)arr;

	memmove(base + i * elem_size, base + (i + 1) * elem_size, (*num - i - 1) * elem_size);
	(*num)--;
	if (*num == 0) {
		free(base);
		*(void **)arr = NULL;
	}
}

char *ubx__strdup(const char *s)
{
	return s ? strdup(s) : NULL;
}
