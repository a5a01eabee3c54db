/* test_catalog.c: the block catalog JSON of stdtypes + testmod against a
 * golden file. Only `test_catalog --write-golden` (the build target
 * catalog-golden, never CTest) rewrites it, after a deliberate change. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define GOLDEN UBX_TEST_SRC_DIR "/testmod/catalog.golden.json"

static char *read_file(const char *path)
{
	FILE *f = fopen(path, "rb");
	char *buf;
	long n;

	if (!f)
		return NULL;
	fseek(f, 0, SEEK_END);
	n = ftell(f);
	fseek(f, 0, SEEK_SET);
	buf = calloc(1, (size_t)n + 1);
	if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
		free(buf);
		buf = NULL;
	}
	fclose(f);
	return buf;
}

int main(int argc, char **argv)
{
	ubx_node_t *nd = test_node("catalog", 1);
	char *json = ubx_node_catalog_json(nd), *golden;
	size_t i;

	CHECK(json);
	if (argc == 2 && strcmp(argv[1], "--write-golden") == 0) {
		FILE *f = fopen(GOLDEN, "wb");

		CHECK(f && fputs(json, f) >= 0 && fclose(f) == 0);
		printf("test_catalog: wrote %s\n", GOLDEN);
	} else if (argc != 1) {
		fprintf(stderr, "usage: test_catalog [--write-golden]\n");
		return 2;
	}
	golden = read_file(GOLDEN);
	CHECK(golden);
	if (strcmp(json, golden) != 0) {
		for (i = 0; json[i] && json[i] == golden[i]; i++)
			;
		fprintf(stderr, "catalog differs from %s at byte %zu:\n got: %.80s\nwant: %.80s\n", GOLDEN, i,
			json + i, golden + i);
		return 1;
	}
	/* The same node gives the same bytes (stable order). */
	free(golden);
	golden = ubx_node_catalog_json(nd);
	CHECK(golden && strcmp(json, golden) == 0);
	free(golden);
	free(json);
	ubx_node_destroy(nd);
	return 0;
}
