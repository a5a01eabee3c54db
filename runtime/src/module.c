/* module.c: modules, the shared objects that register types and block
 * prototypes, found by import name along the node's module path. */
#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "internal.h"

typedef int (*ubx_module_init_fn)(ubx_node_t *nd);

/* Copies src into dst of size bytes. UBX_EOVERFLOW when it does not fit. */
static int module_copy_path(char *dst, size_t size, const char *src)
{
	int n = snprintf(dst, size, "%s", src);

	return (n < 0 || (size_t)n >= size) ? UBX_EOVERFLOW : UBX_OK;
}

/* A name with a '/' is a file path; any other is NAME.so in the first
 * directory of the module path that has it. */
int ubx_module_find(const ubx_node_t *nd, const char *import_name, char *path, size_t size)
{
	char candidate[PATH_MAX];
	size_t i;

	if (!nd || !import_name || !*import_name || !path || size == 0)
		return UBX_EINVALID_ARG;
	if (strchr(import_name, '/'))
		return access(import_name, R_OK) == 0 ? module_copy_path(path, size, import_name)
						      : UBX_EMODULE_NOTFOUND;
	for (i = 0; i < nd->num_module_dirs; i++) {
		int n = snprintf(candidate, sizeof(candidate), "%s/%s.so", nd->module_dirs[i], import_name);

		if (n < 0 || (size_t)n >= sizeof(candidate))
			continue;
		if (access(candidate, R_OK) == 0)
			return module_copy_path(path, size, candidate);
	}
	return UBX_EMODULE_NOTFOUND;
}

/* A module loaded by path is named by its file ("dir/random.so" is
 * "random"), so the catalog does not depend on where it was built. */
static char *module_name_of(const char *import_name)
{
	const char *base = strrchr(import_name, '/');
	size_t n;

	if (!base)
		return strdup(import_name);
	base++;
	n = strlen(base);
	if (n > 3 && strcmp(base + n - 3, ".so") == 0)
		n -= 3;
	return strndup(base, n);
}

static ubx_module_t *module_by_name_or_path(const ubx_node_t *nd, const char *name, const char *path)
{
	size_t i;

	for (i = 0; i < nd->num_modules; i++)
		if (strcmp(nd->modules[i]->name, name) == 0 || (path && strcmp(nd->modules[i]->path, path) == 0))
			return nd->modules[i];
	return NULL;
}

static void module_free(ubx_module_t *m)
{
	if (m->handle)
		dlclose(m->handle);
	free(m->name);
	free(m->path);
	free(m);
}

/* Everything the module registered is dropped before its code is unmapped:
 * the registries point into the module's static data. */
void ubx__module_unload(ubx_node_t *nd, ubx_module_t *m)
{
	size_t i;

	if (m->cleanup)
		m->cleanup(nd);
	ubx__registry_drop(nd, m);
	for (i = 0; i < nd->num_modules; i++)
		if (nd->modules[i] == m) {
			ubx__array_remove(&nd->modules, &nd->num_modules, sizeof(m), i);
			break;
		}
	module_free(m);
}

/* A name with a '/' loads that file, named by its basename without ".so".
 * On failure (UBX_EMODULE_NOTFOUND, UBX_EMODULE_LOAD, UBX_EMODULE_INIT,
 * UBX_ENOMEM) the module is unloaded and nothing it registered remains;
 * the reason is in ubx_node_last_error. */
int ubx_module_load(ubx_node_t *nd, const char *import_name)
{
	char found[PATH_MAX], real[PATH_MAX];
	ubx_module_init_fn init;
	ubx_module_t *m, *outer;
	void *sym;
	int ret;

	if (!nd || !import_name || !*import_name)
		return UBX_EINVALID_ARG;
	if (module_by_name_or_path(nd, import_name, NULL))
		return UBX_OK;
	ret = ubx_module_find(nd, import_name, found, sizeof(found));
	if (ret == UBX_EMODULE_NOTFOUND) {
		char dir[PATH_MAX];

		if (ubx__module_dir_default(dir, sizeof(dir)))
			snprintf(dir, sizeof(dir), "LIBDIR/ubx/modules");
		return ubx__fail(nd, NULL, ret, "module '%s' not found on the module path (UBX_MODULES, %s)",
			import_name, dir);
	}
	if (ret)
		return ubx__fail(nd, NULL, ret, "module '%s': path too long", import_name);
	if (!realpath(found, real))
		return ubx__fail(nd, NULL, UBX_EMODULE_LOAD, "module '%s': cannot resolve %s", import_name, found);
	if (module_by_name_or_path(nd, import_name, real))
		return UBX_OK;

	m = calloc(1, sizeof(*m));
	if (!m || !(m->name = module_name_of(import_name)) || !(m->path = strdup(real))) {
		if (m)
			module_free(m);
		return ubx__fail(nd, NULL, UBX_ENOMEM, "module '%s': out of memory", import_name);
	}
	m->handle = dlopen(real, RTLD_NOW | RTLD_LOCAL);
	if (!m->handle) {
		ret = ubx__fail(nd, NULL, UBX_EMODULE_LOAD, "module '%s': %s", import_name, dlerror());
		module_free(m);
		return ret;
	}
	/* POSIX guarantees dlsym's object pointers convert to function pointers;
	 * memcpy says so without a cast ISO C forbids. */
	sym = dlsym(m->handle, "ubx_module_init");
	memcpy(&init, &sym, sizeof(init));
	sym = dlsym(m->handle, "ubx_module_cleanup");
	memcpy(&m->cleanup, &sym, sizeof(m->cleanup));
	if (!init) {
		ret = ubx__fail(nd, NULL, UBX_EMODULE_LOAD,
			"module '%s' (%s) exports no ubx_module_init (declare it UBX_MODULE_EXPORT)",
			import_name, real);
		module_free(m);
		return ret;
	}
	if (ubx__array_push(&nd->modules, &nd->num_modules, sizeof(m), &m)) {
		module_free(m);
		return ubx__fail(nd, NULL, UBX_ENOMEM, "module '%s': out of memory", import_name);
	}
	nd->errmsg[0] = '\0';
	outer = nd->loading; /* an init may load the modules it needs */
	nd->loading = m;
	ret = init(nd);
	nd->loading = outer;
	if (ret) {
		char why[sizeof(nd->errmsg)];

		/* What the init tripped over (a type it could not register, ...). */
		snprintf(why, sizeof(why), "%s", nd->errmsg[0] ? nd->errmsg : ubx_strerror(ret));
		m->cleanup = NULL; /* its init did not complete: nothing to clean up */
		ubx__module_unload(nd, m);
		return ubx__fail(nd, NULL, UBX_EMODULE_INIT, "module '%s': init failed: %s", import_name, why);
	}
	return UBX_OK;
}

size_t ubx_num_modules(const ubx_node_t *nd)
{
	return nd->num_modules;
}

/* NULL when i is out of range. */
const char *ubx_module_name(const ubx_node_t *nd, size_t i)
{
	return i < nd->num_modules ? nd->modules[i]->name : NULL;
}
