/* fuzz_urdf.c: libFuzzer harness of the URDF reader (urdf_load): any file
 * gives a model or a one-line error naming the file, never a crash, a
 * leak or an overflow; a model's joints name links that exist. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "urdf.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char path[64]; /* the file each input is written to */

static void fuzz_remove(void)
{
	unlink(path);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct urdf_model m;
	char err[512];
	FILE *f;

	if (!path[0]) {
		int fd;

		snprintf(path, sizeof(path), "/tmp/fuzz_urdf.XXXXXX");
		fd = mkstemp(path);
		if (fd < 0)
			abort();
		close(fd);
		atexit(fuzz_remove);
	}
	f = fopen(path, "wb");
	if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0)
		abort();
	err[0] = '\0';
	if (urdf_load(&m, path, err, sizeof(err)) == 0) {
		for (size_t i = 0; i < m.num_joints; i++) {
			if (m.joints[i].parent < 0 || (size_t)m.joints[i].parent >= m.num_links ||
				m.joints[i].child < 0 || (size_t)m.joints[i].child >= m.num_links)
				abort();
		}
		urdf_free(&m);
	} else if (strncmp(err, path, strlen(path)) != 0 || strchr(err, '\n')) {
		abort(); /* every message names the file, on one line */
	}
	return 0;
}
