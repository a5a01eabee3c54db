/* array.c: the growable arrays behind the node's registries and a block's
 * ports, configs and connections. */
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* arr points at the array pointer (void **, typed by the caller). Grows by
 * one element at a time: registries are built once, at load and create. */
int ubx__array_push(void *arr, size_t *num, size_t elem_size, const void *elem)
{
	void **parr = arr;
	unsigned char *grown = realloc(*parr, (*num + 1) * elem_size);

	if (!grown)
		return UBX_ENOMEM;
	memcpy(grown + *num * elem_size, elem, elem_size);
	*parr = grown;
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
