/* mq_name.c: formatting and parsing the self-describing queue names of ubx/mqueue. */
#include "mq_name.h"

#include "md5.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Characters that stand for themselves in an escaped field. */
static int mq_name_plain(char c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
		c == '.' || c == '-';
}

/* Appends the escaped s at buf[*pos]; -1 when it does not fit in size. */
static int mq_name_escape(char *buf, size_t size, size_t *pos, const char *s)
{
	static const char hex[] = "0123456789ABCDEF";

	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;
		size_t need = mq_name_plain((char)c) || c == ' ' ? 1 : 3;

		if (*pos + need >= size)
			return -1;
		if (need == 1) {
			buf[(*pos)++] = c == ' ' ? '+' : (char)c;
		} else {
			buf[(*pos)++] = '%';
			buf[(*pos)++] = hex[c >> 4];
			buf[(*pos)++] = hex[c & 0xf];
		}
	}
	buf[*pos] = '\0';
	return 0;
}

int mq_name_format(char *buf, size_t size, const char *type_name, long data_len, const char *mq_id)
{
	size_t pos;
	int n = snprintf(buf, size, "/" MQ_NAME_PREFIX);

	if (n < 0 || (size_t)n >= size)
		return -1;
	pos = (size_t)n;
	if (mq_name_escape(buf, size, &pos, type_name))
		return -1;
	if (data_len < 1 || data_len > MQ_NAME_MAX_MSG_SIZE)
		return -1;
	n = snprintf(buf + pos, size - pos, ":%ld:", data_len);
	if (n < 0 || (size_t)n >= size - pos)
		return -1;
	pos += (size_t)n;
	if (mq_name_escape(buf, size, &pos, mq_id))
		return -1;
	return pos - 1 > NAME_MAX ? -1 : 0;
}

/* The value of an upper-case hex digit, -1 for anything else. */
static int mq_name_hexval(char c)
{
	if (c >= '0' && c <= '9')
		return c - '0';
	if (c >= 'A' && c <= 'F')
		return c - 'A' + 10;
	return -1;
}

/* Unescapes s[0..n) into out; -1 on a malformed escape, a separator or
 * overflow. */
static int mq_name_unescape(const char *s, size_t n, char *out, size_t size)
{
	size_t o = 0;

	for (size_t i = 0; i < n; i++) {
		char c = s[i];

		if (o + 1 >= size)
			return -1;
		if (c == '+') {
			out[o++] = ' ';
		} else if (c == '%') {
			int hi = i + 2 < n ? mq_name_hexval(s[i + 1]) : -1;
			int lo = i + 2 < n ? mq_name_hexval(s[i + 2]) : -1;

			if (hi < 0 || lo < 0)
				return -1;
			out[o++] = (char)(hi << 4 | lo);
			i += 2;
		} else if (mq_name_plain(c)) {
			out[o++] = c;
		} else {
			return -1;
		}
	}
	out[o] = '\0';
	return 0;
}

int mq_name_parse(const char *name, char *type_name, size_t type_size, long *data_len, char *mq_id,
	size_t id_size)
{
	const char *type, *len, *id;
	char *end;

	if (name[0] == '/')
		name++;
	if (strncmp(name, MQ_NAME_PREFIX, strlen(MQ_NAME_PREFIX)) != 0)
		return -1;
	type = name + strlen(MQ_NAME_PREFIX);
	len = strchr(type, ':');
	if (!len)
		return -1;
	id = strchr(len + 1, ':');
	if (!id || mq_name_unescape(type, (size_t)(len - type), type_name, type_size) ||
		mq_name_unescape(id + 1, strlen(id + 1), mq_id, id_size))
		return -1;
	if (len[1] < '0' || len[1] > '9')
		return -1; /* strtol would take a sign or spaces */
	errno = 0;
	*data_len = strtol(len + 1, &end, 10);
	return end == id && errno == 0 && *data_len > 0 && *data_len <= MQ_NAME_MAX_MSG_SIZE && type_name[0] && mq_id[0] ? 0 : -1;
}

int mq_name_format_microblx(char *buf, size_t size, const char *type_name, long data_len, const char *mq_id)
{
	char hash[MD5_HEX_LEN + 1];
	int n;

	if (!mq_id[0] || strchr(mq_id, '/') || data_len < 1 || data_len > MQ_NAME_MAX_MSG_SIZE)
		return -1;
	md5_hex(type_name, hash);
	n = snprintf(buf, size, "/" MQ_NAME_MICROBLX_PREFIX "%s_%ld_%s", hash, data_len, mq_id);
	return n < 0 || (size_t)n >= size || n - 1 > NAME_MAX ? -1 : 0;
}

int mq_name_parse_microblx(const char *name, char *hash, long *data_len, char *mq_id, size_t id_size)
{
	const char *p, *id;
	char *end;

	if (name[0] == '/')
		name++;
	if (strncmp(name, MQ_NAME_MICROBLX_PREFIX, strlen(MQ_NAME_MICROBLX_PREFIX)) != 0)
		return -1;
	p = name + strlen(MQ_NAME_MICROBLX_PREFIX);
	for (int i = 0; i < MD5_HEX_LEN; i++) {
		if (!((p[i] >= '0' && p[i] <= '9') || (p[i] >= 'a' && p[i] <= 'f')))
			return -1;
	}
	if (p[MD5_HEX_LEN] != '_' || p[MD5_HEX_LEN + 1] < '0' || p[MD5_HEX_LEN + 1] > '9')
		return -1;
	errno = 0;
	*data_len = strtol(p + MD5_HEX_LEN + 1, &end, 10);
	if (errno || *end != '_' || *data_len < 1 || *data_len > MQ_NAME_MAX_MSG_SIZE)
		return -1;
	id = end + 1;
	if (!id[0] || strchr(id, '/') || strlen(id) >= id_size)
		return -1;
	memcpy(hash, p, MD5_HEX_LEN);
	hash[MD5_HEX_LEN] = '\0';
	strcpy(mq_id, id);
	return 0;
}
