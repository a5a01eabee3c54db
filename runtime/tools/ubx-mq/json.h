/* json.h: the small JSON reader and the printing primitives ubx-mq uses for message values. */
#ifndef UBX_MQ_JSON_H
#define UBX_MQ_JSON_H

#include <stddef.h>
#include <stdio.h>

enum json_kind { JSON_NULL,
	JSON_FALSE,
	JSON_TRUE,
	JSON_NUMBER,
	JSON_STRING,
	JSON_ARRAY,
	JSON_OBJECT };

/* A parsed value. Numbers keep their literal, so that integers are converted
 * exactly (strtoll/strtoull) rather than through a double. */
struct json {
	enum json_kind kind;
	char *text;         /* NUMBER: the literal; STRING: the decoded UTF-8 */
	size_t text_len;    /* STRING: bytes in text (it may contain NUL) */
	char *key;          /* a member of an OBJECT: its name */
	struct json *items; /* ARRAY elements / OBJECT members */
	size_t num_items;
};

/* Parses the whole of s (one value, surrounding white space allowed).
 * Returns the value, or NULL with a message like "at offset 4: expected ','"
 * in err (errsize bytes) on a syntax error or when out of memory. */
struct json *json_parse(const char *s, char *err, size_t errsize);

/* Frees a value from json_parse; NULL is ignored. */
void json_free(struct json *v);

/* Name of a kind for messages ("number", "object", ...). */
const char *json_kind_name(enum json_kind kind);

/* Writes n bytes of s as a JSON string literal (quotes, escapes). */
void json_print_string(FILE *f, const char *s, size_t n);

/* Writes a double with the fewest digits that read back to the same value;
 * NaN and infinities, which JSON lacks, as null. */
void json_print_double(FILE *f, double v);

#endif
