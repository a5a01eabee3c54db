/* blocktest.h: helpers for the tests of the standard blocks: a node, configs, and real buffers around a block. */
#ifndef UBX_BLOCKTEST_H
#define UBX_BLOCKTEST_H

#include <stddef.h>

#include <ubx/block.h>

/* Each check that fails prints FILE:LINE and what failed, then exits 1. */
#define BT_CHECK(cond) \
	do { \
		if (!(cond)) \
			bt_fail(__FILE__, __LINE__, "check failed: %s", #cond); \
	} while (0)
#define BT_OK(expr) \
	do { \
		int bt_ret_ = (expr); \
		if (bt_ret_) \
			bt_fail(__FILE__, __LINE__, "%s: %s", #expr, ubx_strerror(bt_ret_)); \
	} while (0)
#define BT_ERR(expr, code) \
	do { \
		int bt_ret_ = (expr); \
		if (bt_ret_ != (code)) \
			bt_fail(__FILE__, __LINE__, "%s: got %d (%s), expected %s", #expr, \
				bt_ret_, ubx_strerror(bt_ret_), #code); \
	} while (0)
#define BT_NEAR(a, b, eps) \
	do { \
		double bt_a_ = (a), bt_b_ = (b); \
		if (!(bt_a_ - bt_b_ <= (eps) && bt_b_ - bt_a_ <= (eps))) \
			bt_fail(__FILE__, __LINE__, "%s = %.17g, expected %s = %.17g", #a, bt_a_, \
				#b, bt_b_); \
	} while (0)

void bt_fail(const char *file, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4), noreturn));

/* A node with stdtypes, lfds_cyclic and the NULL-terminated `modules`
 * loaded; exits on failure. */
ubx_node_t *bt_node(const char *const *modules);

/* A new block; exits on failure. */
ubx_block_t *bt_block(ubx_node_t *nd, const char *type, const char *name);

/* Config setters; each exits on failure. bt_set_int converts v to the
 * config's integer type (long, int, uint32_t, unsigned int, ...). */
void bt_set_str(ubx_block_t *b, const char *config, const char *s);
void bt_set_int(ubx_block_t *b, const char *config, long v);
void bt_set_doubles(ubx_block_t *b, const char *config, const double *v, size_t n);

/* Init and start; exits on failure. */
void bt_run(ubx_block_t *b);

/* A started buffer iblock (ubx/lfds_cyclic) of data_len elements of type,
 * holding `buffer_len` writes. */
ubx_block_t *bt_buffer(ubx_node_t *nd, const char *name, const char *type, long data_len,
	long buffer_len);

/* bt_buffer with allow_partial = 1: writes and reads of fewer than
 * data_len elements pass (what a short read of a port needs). */
ubx_block_t *bt_partial_buffer(ubx_node_t *nd, const char *name, const char *type, long data_len,
	long buffer_len);

/* Writes n elements of the buffer's type into it / reads at most n
 * (returns what the iblock's read returned). */
void bt_buffer_write(ubx_block_t *buf, const char *type, const void *src, size_t n);
long bt_buffer_read(ubx_block_t *buf, const char *type, void *dst, size_t n);

/* Connects port `port` of b: output ports write into iblock, input ports read from it. */
void bt_connect(ubx_block_t *b, const char *port, ubx_block_t *iblock);

/* Drains the node's log (printing it to stderr, so a failing test shows
 * it) and tells whether some message contained `needle`. */
int bt_log_contains(ubx_node_t *nd, const char *needle);

/* Checks that an mqueue file system is mounted at /dev/mqueue; exits
 * naming the set-up when not. The test does not mount one itself:
 * runtime/tests/isolated.sh, which CTest runs it through, gives each test
 * its own. */
void bt_mqueue_require(void);

#endif
