/* mq_find.h: finding ubx/mqueue queues in the mqueue file system and the modules that define their types. */
#ifndef UBX_MQ_FIND_H
#define UBX_MQ_FIND_H

#include <limits.h>
#include <stddef.h>

#include <ubx/ubx.h>

/* A queue of ours, its name split as mq_name.h describes: in our naming
 * (hash empty) or in microblx's (type_name empty until mq_find_type_of
 * finds the type whose name has that md5). */
struct mq_entry {
	char name[NAME_MAX + 2]; /* with the leading '/' */
	char type_name[NAME_MAX + 1];
	char hash[33]; /* microblx's: the md5 of the type name in hex; else "" */
	char mq_id[NAME_MAX + 1];
	long data_len;
};

/* Where the mqueue file system is looked for: $UBX_MQUEUE_DIR (tests) or
 * /dev/mqueue. */
const char *mq_find_dir(void);

/* 1 when an mqueue file system is mounted at mq_find_dir(). */
int mq_find_mounted(void);

/* All our queues in the mounted directory, sorted by name, in a malloc'ed
 * array (*n entries; free() it). Returns NULL with *n = 0 when there are
 * none or the directory cannot be read (errno tells). */
struct mq_entry *mq_find_all(size_t *n);

/* Resolves what the user typed: a queue name ("/ubx:...", "ubx:...", or
 * microblx's "/ubx_<md5>_<len>_<id>", "ubx_...") is taken as it is,
 * anything else is an mq_id looked up in the directory (both namings).
 * Returns 0, or -1 with a message in err (no such queue, several queues with
 * that id, file system not mounted). */
int mq_find_queue(const char *arg, struct mq_entry *out, char *err, size_t errsize);

/* The type of the queue e: the type called e->type_name, or for microblx's
 * names the type whose name has e->hash as md5 (whose name is then copied
 * into e->type_name). From stdtypes when it is basic, else after loading
 * every module on the node's module path (modules that fail to load are
 * skipped). NULL when no module registers it. */
const ubx_type_t *mq_find_type_of(ubx_node_t *nd, struct mq_entry *e);

#endif
