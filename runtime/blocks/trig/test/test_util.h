/* test_util.h: what the trigger and ring tests share: checks, node set-up, the probe journal, the log. */
#ifndef UBX_TRIG_TEST_UTIL_H
#define UBX_TRIG_TEST_UTIL_H

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#include <ubx/ubx.h>

#include "probe.h"

/* Fails the test (exit 1) with file, line and the condition. */
#define CHECK(cond) \
	do { \
		if (!(cond)) { \
			fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, \
				#cond); \
			exit(1); \
		} \
	} while (0)

/* Fails the test unless the ubx call returned 0. */
#define CHECK_OK(call) \
	do { \
		int r_ = (call); \
		if (r_ != 0) { \
			fprintf(stderr, "%s:%d: %s: %s\n", __FILE__, __LINE__, #call, \
				ubx_strerror(r_)); \
			exit(1); \
		} \
	} while (0)

/* A node with stdtypes, the given modules (NULL-terminated) and the probe
 * module loaded; exits on failure. */
ubx_node_t *tu_node(const char *const *modules);

/* A new block; exits on failure. */
ubx_block_t *tu_block(ubx_node_t *nd, const char *type, const char *name);

/* A probe named name with config id. */
ubx_block_t *tu_probe(ubx_node_t *nd, const char *name, int id);

/* Sets a char config to the string s. */
void tu_set_str(ubx_block_t *b, const char *name, const char *s);

/* The probes' journal, emptied. */
struct probe_journal *tu_journal_reset(void);

/* Drains the node's log to stderr; returns 1 when some message contains
 * needle (NULL: just drain). */
int tu_log_has(ubx_node_t *nd, const char *needle);

#endif
