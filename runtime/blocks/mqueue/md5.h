/* md5.h: the MD5 digest (RFC 1321), for microblx's queue names, which carry the md5 of the type name (mq_name.h). */
#ifndef UBX_MD5_H
#define UBX_MD5_H

#include <stddef.h>

enum { MD5_DIGEST_LEN = 16,
	MD5_HEX_LEN = 2 * MD5_DIGEST_LEN };

/* The 16-byte digest of data[0..len). Never fails. */
void md5_digest(const void *data, size_t len, unsigned char out[MD5_DIGEST_LEN]);

/* The digest of the string s as 32 lower-case hex digits and a NUL, as
 * microblx writes a type's hash. Never fails. */
void md5_hex(const char *s, char out[MD5_HEX_LEN + 1]);

#endif
