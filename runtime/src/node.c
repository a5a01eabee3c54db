/* node.c: a node (the container of modules, types and blocks), its module
 * path, log level and the detail of its last failure. */
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#define UBX_NODE_NAME_MAX 63

static bool node_has_dir(const ubx_node_t *nd, const char *dir, size_t n)
{
	size_t i;

	for (i = 0; i < nd->num_module_dirs; i++)
		if (strncmp(nd->module_dirs[i], dir, n) == 0 && nd->module_dirs[i][n] == '\0')
			return true;
	return false;
}

/* Appends every non-empty entry of a colon-separated list that is not on
 * the path yet (UBX_MODULES often names the build tree again). UBX_ENOMEM. */
static int node_add_dir_list(ubx_node_t *nd, const char *list)
{
	const char *p = list;

	while (p && *p) {
		const char *end = strchr(p, ':');
		size_t n = end ? (size_t)(end - p) : strlen(p);

		if (n > 0 && !node_has_dir(nd, p, n)) {
			char *dir = strndup(p, n);

			if (!dir || ubx__array_push(&nd->module_dirs, &nd->num_module_dirs, sizeof(dir), &dir)) {
				free(dir);
				return UBX_ENOMEM;
			}
		}
		p = end ? end + 1 : NULL;
	}
	return UBX_OK;
}

/* The module path is fixed here, in priority order: UBX_MODULES, then the
 * modules that come with libubx (beside it, found at run time: the build
 * tree's or an install's); ubx_node_add_module_dir prepends later. */
static int node_init_module_path(ubx_node_t *nd)
{
	char dir[PATH_MAX];
	int ret = node_add_dir_list(nd, getenv("UBX_MODULES"));

	if (!ret && ubx__module_dir_default(dir, sizeof(dir)) == 0)
		ret = node_add_dir_list(nd, dir);
	return ret;
}

/* On failure nothing is left behind: the partial node is destroyed. */
ubx_node_t *ubx_node_create(const char *name, int *err)
{
	ubx_node_t *nd;
	int ret;

	if (!name || !*name || strlen(name) > UBX_NODE_NAME_MAX) {
		ret = UBX_EINVALID_ARG;
		goto out;
	}
	nd = calloc(1, sizeof(*nd));
	if (!nd) {
		ret = UBX_ENOMEM;
		goto out;
	}
	atomic_init(&nd->loglevel, UBX_LOGLEVEL_INFO);
	nd->name = strdup(name);
	ret = nd->name ? node_init_module_path(nd) : UBX_ENOMEM;
	if (!ret)
		ret = ubx__log_open(nd);
	if (ret) {
		ubx_node_destroy(nd);
		goto out;
	}
	if (err)
		*err = UBX_OK;
	return nd;
out:
	if (err)
		*err = ret;
	return NULL;
}

/* Tears down in the order that keeps every block's assumptions: nothing is
 * stepped while it stops (active-attribute blocks, the threads, go first),
 * nothing is cleaned up while active, modules go after their blocks. */
void ubx_node_destroy(ubx_node_t *nd)
{
	size_t i;

	if (!nd)
		return;
	for (i = 0; i < nd->num_blocks; i++)
		if ((nd->blocks[i]->attrs & UBX_BLOCK_ATTR_ACTIVE) && nd->blocks[i]->state == UBX_STATE_ACTIVE)
			ubx_block_stop(nd->blocks[i]);
	for (i = 0; i < nd->num_blocks; i++)
		if (nd->blocks[i]->state == UBX_STATE_ACTIVE)
			ubx_block_stop(nd->blocks[i]);
	for (i = 0; i < nd->num_blocks; i++)
		if (nd->blocks[i]->state == UBX_STATE_INACTIVE)
			ubx_block_cleanup(nd->blocks[i]);
	ubx__blocks_free_all(nd); /* no checks: every block goes, connections with them */
	while (nd->num_modules > 0) {
		ubx_module_t *m = nd->modules[nd->num_modules - 1];

		ubx__module_unload(nd, m);
	}
	for (i = 0; i < nd->num_module_dirs; i++)
		free(nd->module_dirs[i]);
	free(nd->module_dirs);
	free(nd->types);
	free(nd->protos);
	ubx__name_index_free(&nd->type_index);
	ubx__name_index_free(&nd->proto_index);
	ubx__log_close(nd);
	free(nd->name);
	free(nd);
}

const char *ubx_node_name(const ubx_node_t *nd)
{
	return nd->name;
}

/* UBX_EINVALID_ARG for an empty dir, UBX_ENOMEM; the path is then unchanged. */
int ubx_node_add_module_dir(ubx_node_t *nd, const char *dir)
{
	char *copy;

	if (!nd || !dir || !*dir)
		return UBX_EINVALID_ARG;
	copy = strdup(dir);
	if (!copy || ubx__array_push(&nd->module_dirs, &nd->num_module_dirs, sizeof(copy), &copy)) {
		free(copy);
		return UBX_ENOMEM;
	}
	memmove(nd->module_dirs + 1, nd->module_dirs, (nd->num_module_dirs - 1) * sizeof(copy));
	nd->module_dirs[0] = copy;
	return UBX_OK;
}

size_t ubx_node_num_module_dirs(const ubx_node_t *nd)
{
	return nd->num_module_dirs;
}

/* NULL when i is out of range. */
const char *ubx_node_module_dir(const ubx_node_t *nd, size_t i)
{
	return i < nd->num_module_dirs ? nd->module_dirs[i] : NULL;
}

void ubx_node_set_loglevel(ubx_node_t *nd, int level)
{
	atomic_store_explicit(&nd->loglevel, level, memory_order_relaxed);
}

int ubx_node_loglevel(const ubx_node_t *nd)
{
	return atomic_load_explicit(&nd->loglevel, memory_order_relaxed);
}

const char *ubx_node_last_error(const ubx_node_t *nd)
{
	return nd->errmsg;
}

const char *ubx_node_last_error_config(const ubx_node_t *nd)
{
	return nd->err_config;
}

int ubx__fail_about(ubx_node_t *nd, const char *name, int code)
{
	if (nd && name && strlen(name) < sizeof(nd->err_config))
		strcpy(nd->err_config, name);
	return code;
}

int ubx__fail(ubx_node_t *nd, const char *src, int code, const char *fmt, ...)
{
	va_list ap;
	int n;

	if (!nd)
		return code;
	nd->err_config[0] = '\0';
	n = src ? snprintf(nd->errmsg, sizeof(nd->errmsg), "%s: ", src) : 0;
	if (n < 0 || (size_t)n >= sizeof(nd->errmsg))
		n = 0;
	va_start(ap, fmt);
	vsnprintf(nd->errmsg + n, sizeof(nd->errmsg) - (size_t)n, fmt, ap);
	va_end(ap);
	ubx_log(nd, UBX_LOGLEVEL_ERR, src ? src : "core", "%s", nd->errmsg + n);
	return code;
}
