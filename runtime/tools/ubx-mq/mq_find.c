/* mq_find.c: listing our queues in the mqueue file system and loading the modules that define their types. */
#include "mq_find.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/vfs.h>

#include "../../blocks/mqueue/mq_name.h"

/* The f_type statfs reports for the mqueue file system (linux/magic.h). */
#define MQ_FIND_MQUEUE_MAGIC 0x19800202

const char *mq_find_dir(void)
{
	const char *dir = getenv("UBX_MQUEUE_DIR");

	return dir && dir[0] ? dir : "/dev/mqueue";
}

int mq_find_mounted(void)
{
	struct statfs st;

	return statfs(mq_find_dir(), &st) == 0 && st.f_type == MQ_FIND_MQUEUE_MAGIC;
}

/* qsort order of entries: by queue name. */
static int mq_find_cmp(const void *a, const void *b)
{
	return strcmp(((const struct mq_entry *)a)->name, ((const struct mq_entry *)b)->name);
}

struct mq_entry *mq_find_all(size_t *n)
{
	DIR *d = opendir(mq_find_dir());
	struct mq_entry *all = NULL;
	size_t cap = 0;
	struct dirent *de;

	*n = 0;
	if (!d)
		return NULL;
	while ((de = readdir(d))) {
		struct mq_entry e;

		if (mq_name_parse(de->d_name, e.type_name, sizeof(e.type_name), &e.data_len, e.mq_id,
			    sizeof(e.mq_id)))
			continue;
		snprintf(e.name, sizeof(e.name), "/%s", de->d_name);
		if (*n == cap) {
			size_t ncap = cap ? 2 * cap : 16;
			struct mq_entry *na = realloc(all, ncap * sizeof(*na));

			if (!na)
				break;
			all = na;
			cap = ncap;
		}
		all[(*n)++] = e;
	}
	closedir(d);
	if (all)
		qsort(all, *n, sizeof(*all), mq_find_cmp);
	return all;
}

int mq_find_queue(const char *arg, struct mq_entry *out, char *err, size_t errsize)
{
	struct mq_entry *all;
	size_t n, hits = 0;

	if (arg[0] == '/' || strncmp(arg, MQ_NAME_PREFIX, strlen(MQ_NAME_PREFIX)) == 0) {
		if (mq_name_parse(arg, out->type_name, sizeof(out->type_name), &out->data_len, out->mq_id,
			    sizeof(out->mq_id))) {
			snprintf(err, errsize, "%s: not a ubx queue name (expected /%s<type>:<data_len>:<mq_id>)",
				arg, MQ_NAME_PREFIX);
			return -1;
		}
		snprintf(out->name, sizeof(out->name), "%s%s", arg[0] == '/' ? "" : "/", arg);
		return 0;
	}
	if (!mq_find_mounted()) {
		snprintf(err, errsize,
			"%s: cannot look up an mq_id: the mqueue file system is not mounted at %s "
			"(mount it with: mount -t mqueue none /dev/mqueue), or give the full queue name",
			arg, mq_find_dir());
		return -1;
	}
	all = mq_find_all(&n);
	for (size_t i = 0; i < n; i++) {
		if (strcmp(all[i].mq_id, arg) == 0) {
			if (!hits)
				*out = all[i];
			hits++;
		}
	}
	free(all);
	if (hits == 1)
		return 0;
	if (hits)
		snprintf(err, errsize, "%s: %zu queues have this mq_id, give the full name (ubx-mq list)", arg,
			hits);
	else
		snprintf(err, errsize, "%s: no such queue (ubx-mq list shows the queues)", arg);
	return -1;
}

/* Loads every *.so of one module directory; failures are skipped. */
static void mq_find_load_dir(ubx_node_t *nd, const char *dir)
{
	DIR *d = opendir(dir);
	struct dirent *de;

	if (!d)
		return;
	while ((de = readdir(d))) {
		size_t len = strlen(de->d_name);
		char path[PATH_MAX];

		if (len < 4 || strcmp(de->d_name + len - 3, ".so") != 0)
			continue;
		if ((size_t)snprintf(path, sizeof(path), "%s/%s", dir, de->d_name) >= sizeof(path))
			continue;
		ubx_module_load(nd, path);
	}
	closedir(d);
}

const ubx_type_t *mq_find_type(ubx_node_t *nd, const char *type_name)
{
	const ubx_type_t *t;
	size_t before;

	ubx_module_load(nd, "stdtypes");
	t = ubx_type_get(nd, type_name);
	/* A module registering a struct needs the types of its fields first:
	 * load in rounds until a round adds no module. */
	do {
		before = ubx_num_modules(nd);
		for (size_t i = 0; !t && i < ubx_node_num_module_dirs(nd); i++)
			mq_find_load_dir(nd, ubx_node_module_dir(nd, i));
		t = ubx_type_get(nd, type_name);
	} while (!t && ubx_num_modules(nd) > before);
	return t;
}
