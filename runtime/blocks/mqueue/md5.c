/* md5.c: MD5 as RFC 1321 specifies it, written from the specification.
 *
 * The message is padded with one 0x80 byte, zeros up to 56 bytes modulo
 * 64, and its length in bits as a little-endian 64-bit number; each 64-byte
 * block (sixteen little-endian words) goes through four rounds of sixteen
 * steps that update the state words a, b, c, d. Not used for security: only
 * to name queues as microblx does. */
#include "md5.h"

#include <stdint.h>
#include <string.h>

/* T[i] = floor(|sin(i + 1)| * 2^32) (RFC 1321 section 3.4). */
static const uint32_t md5_t[64] = {
	0xd76aa478,
	0xe8c7b756,
	0x242070db,
	0xc1bdceee,
	0xf57c0faf,
	0x4787c62a,
	0xa8304613,
	0xfd469501,
	0x698098d8,
	0x8b44f7af,
	0xffff5bb1,
	0x895cd7be,
	0x6b901122,
	0xfd987193,
	0xa679438e,
	0x49b40821,
	0xf61e2562,
	0xc040b340,
	0x265e5a51,
	0xe9b6c7aa,
	0xd62f105d,
	0x02441453,
	0xd8a1e681,
	0xe7d3fbc8,
	0x21e1cde6,
	0xc33707d6,
	0xf4d50d87,
	0x455a14ed,
	0xa9e3e905,
	0xfcefa3f8,
	0x676f02d9,
	0x8d2a4c8a,
	0xfffa3942,
	0x8771f681,
	0x6d9d6122,
	0xfde5380c,
	0xa4beea44,
	0x4bdecfa9,
	0xf6bb4b60,
	0xbebfbc70,
	0x289b7ec6,
	0xeaa127fa,
	0xd4ef3085,
	0x04881d05,
	0xd9d4d039,
	0xe6db99e5,
	0x1fa27cf8,
	0xc4ac5665,
	0xf4292244,
	0x432aff97,
	0xab9423a7,
	0xfc93a039,
	0x655b59c3,
	0x8f0ccc92,
	0xffeff47d,
	0x85845dd1,
	0x6fa87e4f,
	0xfe2ce6e0,
	0xa3014314,
	0x4e0811a1,
	0xf7537e82,
	0xbd3af235,
	0x2ad7d2bb,
	0xeb86d391,
};

/* The left rotations of each round's four steps, repeated four times. */
static const unsigned md5_shift[4][4] = {
	{ 7, 12, 17, 22 },
	{ 5, 9, 14, 20 },
	{ 4, 11, 16, 23 },
	{ 6, 10, 15, 21 },
};

static uint32_t md5_rotl(uint32_t x, unsigned n)
{
	return x << n | x >> (32 - n);
}

/* One 64-byte block into the state. */
static void md5_block(uint32_t st[4], const unsigned char *p)
{
	uint32_t x[16], a = st[0], b = st[1], c = st[2], d = st[3];

	for (int i = 0; i < 16; i++)
		x[i] = (uint32_t)p[4 * i] | (uint32_t)p[4 * i + 1] << 8 | (uint32_t)p[4 * i + 2] << 16 |
			(uint32_t)p[4 * i + 3] << 24;
	for (int i = 0; i < 64; i++) {
		int round = i / 16;
		uint32_t f;
		int k;

		switch (round) {
		case 0: /* F(b, c, d), words in order */
			f = (b & c) | (~b & d);
			k = i;
			break;
		case 1: /* G: words 1, 6, 11, ... */
			f = (b & d) | (c & ~d);
			k = (5 * i + 1) % 16;
			break;
		case 2: /* H: words 5, 8, 11, ... */
			f = b ^ c ^ d;
			k = (3 * i + 5) % 16;
			break;
		default: /* I: words 0, 7, 14, ... */
			f = c ^ (b | ~d);
			k = (7 * i) % 16;
			break;
		}
		f += a + md5_t[i] + x[k];
		a = d;
		d = c;
		c = b;
		b += md5_rotl(f, md5_shift[round][i % 4]);
	}
	st[0] += a;
	st[1] += b;
	st[2] += c;
	st[3] += d;
}

void md5_digest(const void *data, size_t len, unsigned char out[MD5_DIGEST_LEN])
{
	uint32_t st[4] = { 0x67452301, 0xefcdab89, 0x98badcfe, 0x10325476 };
	const unsigned char *p = data;
	unsigned char tail[128] = { 0 };
	uint64_t bits = (uint64_t)len * 8;
	size_t full = len / 64 * 64, rest = len - full, tail_len;

	for (size_t off = 0; off < full; off += 64)
		md5_block(st, p + off);
	if (rest)
		memcpy(tail, p + full, rest);
	tail[rest] = 0x80;
	tail_len = rest < 56 ? 64 : 128;
	for (int i = 0; i < 8; i++)
		tail[tail_len - 8 + i] = (unsigned char)(bits >> (8 * i));
	for (size_t off = 0; off < tail_len; off += 64)
		md5_block(st, tail + off);
	for (int i = 0; i < 4; i++) {
		for (int j = 0; j < 4; j++)
			out[4 * i + j] = (unsigned char)(st[i] >> (8 * j));
	}
}

void md5_hex(const char *s, char out[MD5_HEX_LEN + 1])
{
	static const char hex[] = "0123456789abcdef";
	unsigned char d[MD5_DIGEST_LEN];

	md5_digest(s, strlen(s), d);
	for (int i = 0; i < MD5_DIGEST_LEN; i++) {
		out[2 * i] = hex[d[i] >> 4];
		out[2 * i + 1] = hex[d[i] & 0xf];
	}
	out[MD5_HEX_LEN] = '\0';
}
