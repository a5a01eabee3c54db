/* test_lifecycle.c: every life-cycle transition of a real block, the right
 * ones and every wrong one, and hooks that fail. */
#include <string.h>

#include "testutil.h"

/* All four transitions from the block's current state: those not listed
 * in `ok` (words separated by spaces) must fail and change nothing. */
static void check_refused_except(ubx_node_t *nd, ubx_block_t *b, const char *ok)
{
	int state = b->state;

	if (!strstr(ok, "init"))
		CHECK_RET(nd, ubx_block_init(b), UBX_EINVALID_STATE);
	if (!strstr(ok, "start"))
		CHECK_RET(nd, ubx_block_start(b), UBX_EINVALID_STATE);
	if (!strstr(ok, "stop"))
		CHECK_RET(nd, ubx_block_stop(b), UBX_EINVALID_STATE);
	if (!strstr(ok, "cleanup"))
		CHECK_RET(nd, ubx_block_cleanup(b), UBX_EINVALID_STATE);
	CHECK(b->state == state);
}

/* ---- ubx_node_destroy's order: a proto of this test records its hooks ---- */

static char order[64];

static void note(ubx_block_t *b, char what)
{
	size_t n = strlen(order);

	if (n + 3 < sizeof(order)) {
		order[n] = what;
		order[n + 1] = b->name[0];
		order[n + 2] = '\0';
	}
}
static int rec_start(ubx_block_t *b)
{
	return 0;
}
static void rec_stop(ubx_block_t *b)
{
	note(b, 's');
}
static void rec_cleanup(ubx_block_t *b)
{
	note(b, 'c');
}
static const ubx_proto_t rec_plain = { .name = "lifecycle/plain", .kind = UBX_BLOCK_CBLOCK, .start = rec_start, .stop = rec_stop, .cleanup = rec_cleanup };
static const ubx_proto_t rec_active = { .name = "lifecycle/active", .kind = UBX_BLOCK_CBLOCK, .attrs = UBX_BLOCK_ATTR_ACTIVE, .start = rec_start, .stop = rec_stop, .cleanup = rec_cleanup };

struct made {
	const ubx_proto_t *proto;
	const char *name;
	int start;
};

/* Makes the blocks (each initialised, started if asked), destroys the node
 * and compares the hooks' order with expected. */
static void destroy_order(const char *node, const struct made *made, size_t n, const char *expected)
{
	ubx_node_t *nd = test_node(node, 0);

	CHECK_RET(nd, ubx_proto_register(nd, &rec_plain), UBX_OK);
	CHECK_RET(nd, ubx_proto_register(nd, &rec_active), UBX_OK);
	for (size_t i = 0; i < n; i++) {
		ubx_block_t *b = ubx_block_create(nd, made[i].proto->name, made[i].name, NULL);

		CHECK(b);
		CHECK_RET(nd, ubx_block_init(b), UBX_OK);
		if (made[i].start)
			CHECK_RET(nd, ubx_block_start(b), UBX_OK);
	}
	order[0] = '\0';
	ubx_node_destroy(nd);
	if (strcmp(order, expected) != 0) {
		fprintf(stderr, "ubx_node_destroy: hooks %s, expected %s\n", order, expected);
		CHECK(0);
	}
}

/* Every block is stopped, active-attribute blocks (threads) first, then
 * every block cleaned up, each once, in the order they were made; a block
 * only initialised is cleaned up, not stopped. */
static void test_destroy_order(void)
{
	static const struct made threads_first[] = {
		{ &rec_active, "A", 1 }, { &rec_active, "B", 1 }, { &rec_plain, "C", 1 }, { &rec_plain, "D", 0 }
	};
	static const struct made plain_first[] = { { &rec_plain, "C", 1 }, { &rec_active, "A", 1 } };

	destroy_order("lifecycle_threads_first", threads_first, 4, "sAsBsCcAcBcCcD");
	destroy_order("lifecycle_plain_first", plain_first, 2, "sAsCcCcA");
}

int main(void)
{
	ubx_node_t *nd = test_node("lifecycle", 1);
	const double gain = 2.0;
	const int fail_init = 1, fail_start = 2, no_fail = 0;
	ubx_block_t *b, *buf;
	int err;

	CHECK(ubx_block_create(nd, "test/nope", "x", &err) == NULL && err == UBX_ENOPROTO);
	CHECK(ubx_block_create(nd, "test/cblock", "", &err) == NULL && err == UBX_EINVALID_ARG);
	b = ubx_block_create(nd, "test/cblock", "c", &err);
	CHECK(b && err == UBX_OK && b->state == UBX_STATE_PREINIT && b->kind == UBX_BLOCK_CBLOCK);
	CHECK(ubx_block_create(nd, "test/cblock", "c", &err) == NULL && err == UBX_EEXIST);
	CHECK(ubx_block_get(nd, "c") == b && ubx_num_blocks(nd) == 1 && ubx_block_at(nd, 0) == b);

	/* preinit: only init; and init needs the required config gain. */
	check_refused_except(nd, b, "init");
	CHECK_RET(nd, ubx_cblock_step(b), UBX_EINVALID_STATE);
	CHECK_RET(nd, ubx_block_init(b), UBX_ECONFIG_UNSET);
	CHECK(strstr(ubx_node_last_error(nd), "c: required config 'gain' (double) is not set") != NULL);
	CHECK(strcmp(ubx_node_last_error_config(nd), "gain") == 0);
	CHECK(b->state == UBX_STATE_PREINIT);
	CHECK_RET(nd, ubx_config_set(b, "gain", &gain, 1), UBX_OK);

	/* A failing init hook: its ubx_err comes back, the block stays preinit. */
	CHECK_RET(nd, ubx_config_set(b, "fail", &fail_init, 1), UBX_OK);
	CHECK_RET(nd, ubx_block_init(b), UBX_EINVALID_ARG);
	CHECK(b->state == UBX_STATE_PREINIT);
	/* The detail is the block's own first error. */
	CHECK(strcmp(ubx_node_last_error(nd), "c: init failed: init asked to fail (fail = 1)") == 0);
	CHECK(strcmp(ubx_node_last_error_config(nd), "") == 0);
	/* A hook's error that begins "config NAME" is about that config, when the block has it. */
	{
		const int about_gain = 3, about_none = 4;

		CHECK_RET(nd, ubx_config_set(b, "fail", &about_gain, 1), UBX_OK);
		CHECK_RET(nd, ubx_block_init(b), UBX_ECONFIG_VALUE);
		CHECK(strcmp(ubx_node_last_error_config(nd), "gain") == 0);
		CHECK_RET(nd, ubx_config_set(b, "fail", &about_none, 1), UBX_OK);
		CHECK_RET(nd, ubx_block_init(b), UBX_ECONFIG_VALUE);
		CHECK(strcmp(ubx_node_last_error_config(nd), "") == 0);
	}
	CHECK_RET(nd, ubx_config_set(b, "fail", &fail_start, 1), UBX_OK);
	CHECK(test_log_contains(nd, "hook init"));

	CHECK_RET(nd, ubx_block_init(b), UBX_OK);
	CHECK(b->state == UBX_STATE_INACTIVE);
	check_refused_except(nd, b, "start cleanup");
	CHECK_RET(nd, ubx_cblock_step(b), UBX_EINVALID_STATE);
	CHECK_RET(nd, ubx_block_rm(nd, "c"), UBX_EINVALID_STATE);

	/* A failing start hook leaves it inactive. */
	CHECK_RET(nd, ubx_block_start(b), UBX_EINVALID_ARG);
	CHECK(b->state == UBX_STATE_INACTIVE);
	CHECK(strcmp(ubx_node_last_error(nd), "c: start failed: invalid argument") == 0);
	CHECK_RET(nd, ubx_config_set(b, "fail", &no_fail, 1), UBX_OK);
	CHECK_RET(nd, ubx_block_start(b), UBX_OK);
	CHECK(b->state == UBX_STATE_ACTIVE);
	check_refused_except(nd, b, "stop");
	CHECK_RET(nd, ubx_block_rm(nd, "c"), UBX_EINVALID_STATE);
	CHECK_RET(nd, ubx_cblock_step(b), UBX_OK);
	CHECK_RET(nd, ubx_cblock_step(b), UBX_OK);
	CHECK(b->stat_num_steps == 2);
	CHECK(test_log_contains(nd, "hook start"));

	CHECK_RET(nd, ubx_block_stop(b), UBX_OK);
	CHECK(b->state == UBX_STATE_INACTIVE && test_log_contains(nd, "hook stop"));
	CHECK_RET(nd, ubx_block_start(b), UBX_OK); /* restart after stop */
	CHECK_RET(nd, ubx_block_stop(b), UBX_OK);
	CHECK_RET(nd, ubx_block_cleanup(b), UBX_OK);
	CHECK(b->state == UBX_STATE_PREINIT && test_log_contains(nd, "hook cleanup"));
	check_refused_except(nd, b, "init");
	CHECK_RET(nd, ubx_block_rm(nd, "c"), UBX_OK);
	CHECK(ubx_block_get(nd, "c") == NULL && ubx_num_blocks(nd) == 0);
	CHECK_RET(nd, ubx_block_rm(nd, "c"), UBX_ENOBLOCK);

	/* iblocks have the same life cycle but cannot be stepped. */
	buf = ubx_block_create(nd, "test/buffer", "buf", &err);
	CHECK(buf && buf->kind == UBX_BLOCK_IBLOCK);
	CHECK_RET(nd, ubx_config_set(buf, "type_name", "double", strlen("double")), UBX_OK);
	CHECK_RET(nd, ubx_block_init(buf), UBX_OK);
	CHECK_RET(nd, ubx_block_start(buf), UBX_OK);
	CHECK_RET(nd, ubx_cblock_step(buf), UBX_EWRONG_KIND);

	CHECK(strcmp(ubx_block_state_name(UBX_STATE_PREINIT), "preinit") == 0);
	CHECK(strcmp(ubx_block_state_name(UBX_STATE_INACTIVE), "inactive") == 0);
	CHECK(strcmp(ubx_block_state_name(UBX_STATE_ACTIVE), "active") == 0);
	CHECK(strcmp(ubx_block_state_name(42), "unknown") == 0);

	/* Destroying a node with an active block stops and cleans it up
	 * (buf's cleanup frees its buffer: ASan's leak check sees it). */
	b = ubx_block_create(nd, "test/cblock", "c2", &err);
	CHECK_RET(nd, ubx_config_set(b, "gain", &gain, 1), UBX_OK);
	CHECK_RET(nd, ubx_block_init(b), UBX_OK);
	CHECK_RET(nd, ubx_block_start(b), UBX_OK);
	ubx_node_destroy(nd);
	test_destroy_order();
	return 0;
}
