/* mq_find.c: listing our queues in the mqueue file system and loading the modules that define their types. */
#include "mq_find.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/vfs.h>

#include "../../blocks/mqueue/md5.h"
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

/* Splits a queue name (with or without '/') of either naming into e.
 * Returns 0, or -1 when it is neither. */
static int mq_find_parse(const char *name, struct mq_entry *e)
{
	const char *bare = name[0] == '/' ? name + 1 : name;

	if (mq_name_parse(bare, e->type_name, sizeof(e->type_name), &e->data_len, e->mq_id,
		    sizeof(e->mq_id)) == 0) {
		e->hash[0] = '\0';
	} else if (mq_name_parse_microblx(bare, e->hash, &e->data_len, e->mq_id, sizeof(e->mq_id)) == 0) {
		e->type_name[0] = '\0';
	} else {
		return -1;
	}
	snprintf(e->name, sizeof(e->name), "/%s", bare);
	return 0;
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

		if (mq_find_parse(de->d_name, &e))
			continue;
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

	/* a full name; "ubx_..." that is not one of microblx's names may be an mq_id */
	if (arg[0] == '/' || strncmp(arg, MQ_NAME_PREFIX, strlen(MQ_NAME_PREFIX)) == 0 ||
		strncmp(arg, MQ_NAME_MICROBLX_PREFIX, strlen(MQ_NAME_MICROBLX_PREFIX)) == 0) {
		if (mq_find_parse(arg, out) == 0)
			return 0;
		if (arg[0] == '/' || strncmp(arg, MQ_NAME_PREFIX, strlen(MQ_NAME_PREFIX)) == 0) {
			snprintf(err, errsize,
				"%s: not a ubx queue name (expected /%s<type>:<data_len>:<mq_id>, or "
				"microblx's /%s<md5 of the type name>_<data_len>_<mq_id>)",
				arg, MQ_NAME_PREFIX, MQ_NAME_MICROBLX_PREFIX);
			return -1;
		}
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

/* The registered type called name, or (name NULL) whose name's md5 is hash. */
static const ubx_type_t *mq_find_registered(ubx_node_t *nd, const char *name, const char *hash)
{
	char h[MD5_HEX_LEN + 1];

	if (name)
		return ubx_type_get(nd, name);
	for (size_t i = 0; i < ubx_num_types(nd); i++) {
		const ubx_type_t *t = ubx_type_at(nd, i);

		md5_hex(t->name, h);
		if (strcmp(h, hash) == 0)
			return t;
	}
	return NULL;
}

/* The type by name or by hash: stdtypes first, then the module path. */
static const ubx_type_t *mq_find_search(ubx_node_t *nd, const char *name, const char *hash)
{
	const ubx_type_t *t;
	size_t before;

	ubx_module_load(nd, "stdtypes");
	t = mq_find_registered(nd, name, hash);
	/* A module registering a struct needs the types of its fields first:
	 * load in rounds until a round adds no module. */
	while (!t) {
		before = ubx_num_modules(nd);
		for (size_t i = 0; i < ubx_node_num_module_dirs(nd); i++)
			mq_find_load_dir(nd, ubx_node_module_dir(nd, i));
		t = mq_find_registered(nd, name, hash);
		if (ubx_num_modules(nd) == before)
			break;
	}
	return t;
}

const ubx_type_t *mq_find_type_of(ubx_node_t *nd, struct mq_entry *e)
{
	const ubx_type_t *t;

	if (!e->hash[0])
		return mq_find_search(nd, e->type_name, NULL);
	t = mq_find_search(nd, NULL, e->hash);
	if (t)
		snprintf(e->type_name, sizeof(e->type_name), "%s", t->name);
	return t;
}
