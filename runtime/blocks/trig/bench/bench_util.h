/* bench_util.h: what the trigger and ring benchmark programs share: dying with a message, node set-up. */
#ifndef UBX_TRIG_BENCH_UTIL_H
#define UBX_TRIG_BENCH_UTIL_H

#include <ubx/ubx.h>

/* Prints the message (printf format) and a newline to stderr, exits 1. */
void bench_die(const char *fmt, ...) __attribute__((format(printf, 1, 2), noreturn));

/* Exits with what and the error unless r is 0. */
void bench_must(int r, const char *what);

/* A node with the given modules (NULL-terminated) loaded; exits on failure. */
ubx_node_t *bench_node(const char *const *modules);

/* A new block; exits on failure. */
ubx_block_t *bench_block(ubx_node_t *nd, const char *type, const char *name);

#endif
