/* mq_name.h: the queue names of ubx/mqueue, which carry type name, data_len and mq_id (docs/mqueue.md).
 *
 *   /ubx:<type>:<data_len>:<mq_id>     e.g. /ubx:unsigned+int:1:rnd.rnd
 *   /ubx_<md5 of type>_<data_len>_<mq_id>   microblx's (mq_naming "microblx")
 *
 * <type> and <mq_id> are escaped: letters, digits and "_.-" stay, a space
 * becomes '+', every other byte %XX (two upper-case hex digits). So the
 * separator ':' and the '/' POSIX forbids never appear inside a field. Used
 * by the mqueue block and by ubx-mq, so both agree by construction. */
#ifndef UBX_MQ_NAME_H
#define UBX_MQ_NAME_H

#include <stddef.h>

/* The prefix of our queues, without the leading '/' (as in /dev/mqueue). */
#define MQ_NAME_PREFIX "ubx:"

/* The largest message of a queue (Linux's hard limit of msgsize_max,
 * 16 MiB): data_len * the type's size never exceeds it, so a data_len in a
 * name is at most this too; a larger one (a forged name near 2^61, where
 * data_len * size would wrap) is not one of our names. */
#define MQ_NAME_MAX_MSG_SIZE (16 * 1024 * 1024)

/* Writes the queue name (with the leading '/') to buf. Returns 0, or -1 when
 * it needs more than size bytes or more than NAME_MAX characters after the
 * '/' (the limit of mq_open). */
int mq_name_format(char *buf, size_t size, const char *type_name, long data_len, const char *mq_id);

/* Splits a queue name (with or without the leading '/') into its unescaped
 * type name and mq_id and its data_len (1 .. MQ_NAME_MAX_MSG_SIZE). Returns
 * 0, or -1 for a name that is not ours or does not fit the buffers (outputs
 * are then undefined). */
int mq_name_parse(const char *name, char *type_name, size_t type_size, long *data_len, char *mq_id,
	size_t id_size);

/* microblx's queue names: the prefix (without the '/'), then the type
 * name's md5 as 32 lower-case hex digits, data_len and the mq_id as it is. */
#define MQ_NAME_MICROBLX_PREFIX "ubx_"

/* Writes microblx's name of the queue to buf: /ubx_<md5 hex>_<data_len>_<mq_id>.
 * Returns 0, or -1 when mq_id is empty or holds a '/' (microblx does not
 * escape it, and POSIX forbids it), data_len is out of range, or the name
 * needs more than size bytes or NAME_MAX characters. */
int mq_name_format_microblx(char *buf, size_t size, const char *type_name, long data_len, const char *mq_id);

/* Splits microblx's queue name (with or without the '/') into the type
 * hash (33 bytes: 32 hex digits and a NUL), data_len and mq_id. Returns 0,
 * or -1 for a name that is not of this form or whose mq_id does not fit. */
int mq_name_parse_microblx(const char *name, char *hash, long *data_len, char *mq_id, size_t id_size);

#endif
