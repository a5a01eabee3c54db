/* testutil.h: the checks and fixtures the core's unit tests share. */
#ifndef UBX_TESTUTIL_H
#define UBX_TESTUTIL_H

#include <stdio.h>
#include <stdlib.h>

#include <ubx/block.h>

/* Fails the test (exit 1) with file, line and the expression. */
#define CHECK(cond) \
	do { \
		if (!(cond)) { \
			fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
			exit(1); \
		} \
	} while (0)

/* An ubx call's result must be `want`; prints both codes' messages and the
 * node's last error otherwise. */
#define CHECK_RET(nd, call, want) \
	do { \
		int ret_ = (int)(call); \
		if (ret_ != (want)) { \
			fprintf(stderr, "%s:%d: %s returned %d (%s), expected %d (%s); last error: %s\n", \
				__FILE__, __LINE__, #call, ret_, ubx_strerror(ret_), (int)(want), \
				ubx_strerror(want), (nd) ? ubx_node_last_error(nd) : ""); \
			exit(1); \
		} \
	} while (0)

/* A node named after the test (unique per process) with stdtypes loaded and
 * the test module directory on its path; with_testmod also loads testmod. */
ubx_node_t *test_node(const char *name, int with_testmod);

/* Drains the node's log and returns whether some message contains needle
 * (the messages are consumed). */
int test_log_contains(ubx_node_t *nd, const char *needle);

#endif
