/* fuzz_value_json.c: libFuzzer harness of ubx-mq's value encoding
 * (value_json_read, value_json_print): the first byte picks a type of
 * stdtypes and a length, the rest is the JSON VALUE of `ubx-mq write`. A
 * value is refused with a message or fills the buffer within its length,
 * and prints back; never a crash or an overflow. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ubx/ubx.h>

#include "json.h"
#include "value_json.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char *const fuzz_types[] = { "double", "float", "int", "uint8_t", "int64_t", "uint64_t",
	"char", "struct ubx_tstat" };

static ubx_node_t *nd; /* one for every input, destroyed at exit (its log ring) */

static void fuzz_destroy(void)
{
	ubx_node_destroy(nd);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static FILE *sink;
	const ubx_type_t *t;
	struct json *v;
	char err[512], *text;
	size_t max;
	void *buf;
	long n;

	if (!nd) {
		int ret;

		nd = ubx_node_create("fuzz", &ret);
		if (!nd || ubx_module_load(nd, "stdtypes") < 0 || !(sink = fopen("/dev/null", "w")))
			abort();
		atexit(fuzz_destroy);
	}
	if (size < 1)
		return 0;
	t = ubx_type_get(nd, fuzz_types[data[0] % (sizeof(fuzz_types) / sizeof(fuzz_types[0]))]);
	if (!t)
		abort();
	max = 1 + data[0] / 8 % 16;
	text = malloc(size);
	buf = malloc(max * t->size);
	if (!text || !buf)
		abort();
	memcpy(text, data + 1, size - 1);
	text[size - 1] = '\0';
	v = json_parse(text, err, sizeof(err));
	if (v) {
		n = value_json_read(nd, t, v, buf, max, data[0] & 1, err, sizeof(err));
		if (n > (long)max)
			abort();
		if (n >= 0 && value_json_print(sink, nd, t, buf, (size_t)n, max > 1, err, sizeof(err)))
			abort(); /* what was read prints */
	}
	json_free(v);
	free(text);
	free(buf);
	return 0;
}
