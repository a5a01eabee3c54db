/* module_dir.c: the module directory that comes with libubx, found where
 * the library itself is (LIBDIR/ubx/modules beside LIBDIR/libubx.so.N) at
 * run time, so that an installed tree works wherever it was copied to and
 * the build tree (build/lib/libubx.so, build/lib/ubx/modules) is the same
 * layout. No path is fixed at configure time. */
#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

int ubx__module_dir_default(char *buf, size_t size)
{
	Dl_info info;
	char lib[PATH_MAX];
	char *slash;

	/* Any function of this library gives its file. */
	if (!dladdr((void *)(uintptr_t)ubx__module_dir_default, &info) || !info.dli_fname ||
		!realpath(info.dli_fname, lib))
		return -1;
	slash = strrchr(lib, '/');
	if (!slash)
		return -1;
	*slash = '\0';
	if ((size_t)snprintf(buf, size, "%s/ubx/modules", lib) >= size)
		return -1;
	return 0;
}
