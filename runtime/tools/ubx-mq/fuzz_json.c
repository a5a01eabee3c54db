/* fuzz_json.c: libFuzzer harness of ubx-mq's JSON reader (json_parse): any
 * bytes give a value or an error message, never a crash, a leak or an
 * overflow; a value's strings print back (json_print_string). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Prints every string and key of v (exercises the decoded lengths). */
static void fuzz_print(FILE *f, const struct json *v)
{
	if (v->key)
		json_print_string(f, v->key, strlen(v->key));
	if (v->kind == JSON_STRING)
		json_print_string(f, v->text, v->text_len);
	for (size_t i = 0; i < v->num_items; i++)
		fuzz_print(f, &v->items[i]);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static FILE *sink;
	char *text = malloc(size + 1);
	char err[256];
	struct json *v;

	if (!sink)
		sink = fopen("/dev/null", "w");
	if (!text || !sink) {
		free(text);
		return 0;
	}
	memcpy(text, data, size);
	text[size] = '\0';
	v = json_parse(text, err, sizeof(err));
	if (v)
		fuzz_print(sink, v);
	else if (!err[0])
		abort(); /* an error without a message */
	json_free(v);
	free(text);
	return 0;
}
