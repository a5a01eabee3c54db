/* block.c: block instances and their life cycle preinit -> inactive ->
 * active, each transition checking the current state first. */
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* Frees b alone: connections must have been undone already (ubx_block_rm),
 * or every block goes at once (ubx__blocks_free_all). */
static void block_free(ubx_block_t *b)
{
	while (b->num_ports > 0)
		ubx__port_detach(b, b->num_ports - 1);
	while (b->num_configs > 0)
		ubx__config_detach(b, b->num_configs - 1);
	free(((struct ubx_block_impl *)b)->users);
	free(b->name);
	free(b);
}

/* Failures (nothing created): UBX_EINVALID_ARG (empty name), UBX_ENOPROTO,
 * UBX_EEXIST (name taken), UBX_ENOTYPE (a port or config of a type not
 * registered), UBX_ENOMEM. */
ubx_block_t *ubx_block_create(ubx_node_t *nd, const char *type_name, const char *name, int *err)
{
	const ubx_proto_t *proto;
	ubx_block_t *b = NULL;
	int ret;

	if (!nd || !type_name || !name || !*name) {
		ret = UBX_EINVALID_ARG;
		goto fail;
	}
	proto = ubx_proto_get(nd, type_name);
	if (!proto) {
		ret = ubx__fail(nd, name, UBX_ENOPROTO, "unknown block type '%s' (is its module imported?)", type_name);
		goto fail;
	}
	if (ubx_block_get(nd, name)) {
		ret = ubx__fail(nd, name, UBX_EEXIST, "a block of this name exists already");
		goto fail;
	}
	b = calloc(1, sizeof(struct ubx_block_impl)); /* pub first: b points at the whole */
	if (!b || !(b->name = strdup(name))) {
		ret = UBX_ENOMEM;
		goto fail;
	}
	b->proto = proto;
	b->node = nd;
	b->kind = proto->kind;
	b->attrs = proto->attrs;
	b->state = UBX_STATE_PREINIT;
	b->loglevel = ubx_node_loglevel(nd);
	ret = ubx__block_shape(b);
	if (!ret)
		ret = ubx__array_push(&nd->blocks, &nd->num_blocks, sizeof(b), &b);
	if (ret)
		goto fail;
	/* The name is unique (checked above), so this fails only on ENOMEM. */
	ret = ubx__name_index_add(&nd->block_index, b->name, b);
	if (ret) {
		ubx__array_remove(&nd->blocks, &nd->num_blocks, sizeof(b), nd->num_blocks - 1);
		goto fail;
	}
	if (err)
		*err = UBX_OK;
	return b;
fail:
	if (b)
		block_free(b);
	if (err)
		*err = ret;
	return NULL;
}

void ubx__blocks_free_all(ubx_node_t *nd)
{
	ubx__name_index_free(&nd->block_index);
	while (nd->num_blocks > 0)
		block_free(nd->blocks[--nd->num_blocks]);
	free(nd->blocks);
	nd->blocks = NULL;
}

/* UBX_ENOBLOCK, UBX_EINVALID_STATE (not preinit), UBX_EBUSY (an iblock
 * connected to a port of an active block). Every connection of b goes
 * first, either side (the iblock's users, the block's own ports), so no
 * port or iblock keeps a pointer to freed memory. The cost is that of b's
 * connections plus one pass over the block array (its order is kept). */
int ubx_block_rm(ubx_node_t *nd, const char *name)
{
	ubx_block_t *b = ubx_block_get(nd, name);
	const struct ubx_block_impl *bi = (const struct ubx_block_impl *)b;
	size_t i;

	if (!b)
		return ubx__fail(nd, name, UBX_ENOBLOCK, "no such block");
	if (b->state != UBX_STATE_PREINIT)
		return ubx__fail(nd, name, UBX_EINVALID_STATE, "cannot remove a block in state %s (clean it up first)",
			ubx_block_state_name(b->state));
	for (i = 0; i < bi->num_users; i++) {
		const ubx_port_t *p = bi->users[i];

		if (p->block->state == UBX_STATE_ACTIVE)
			return ubx__fail(nd, name, UBX_EBUSY, "connected to %s.%s, which is active", p->block->name,
				p->name);
	}
	ubx__iblock_forget_users(b);
	for (i = 0; i < b->num_ports; i++)
		ubx__port_forget_iblocks(b->ports[i]);
	for (i = 0; nd->blocks[i] != b; i++)
		;
	ubx__name_index_remove(&nd->block_index, b->name);
	ubx__array_remove(&nd->blocks, &nd->num_blocks, sizeof(b), i);
	block_free(b);
	return UBX_OK;
}

/* NULL when there is none. A hash lookup (name_index.c), not a scan. */
ubx_block_t *ubx_block_get(const ubx_node_t *nd, const char *name)
{
	return nd ? ubx__name_index_get(&nd->block_index, name) : NULL;
}

size_t ubx_num_blocks(const ubx_node_t *nd)
{
	return nd->num_blocks;
}

/* NULL when i is out of range. */
ubx_block_t *ubx_block_at(const ubx_node_t *nd, size_t i)
{
	return i < nd->num_blocks ? nd->blocks[i] : NULL;
}

const char *ubx_block_state_name(int state)
{
	switch (state) {
	case UBX_STATE_PREINIT:
		return "preinit";
	case UBX_STATE_INACTIVE:
		return "inactive";
	case UBX_STATE_ACTIVE:
		return "active";
	default:
		return "unknown";
	}
}

/* Every transition starts here: UBX_EINVALID_STATE, naming both states,
 * unless the block is in state `from`. */
static int block_expect(ubx_block_t *b, int from, const char *op)
{
	if (!b)
		return UBX_EINVALID_ARG;
	if (b->state == from)
		return UBX_OK;
	return ubx__fail(b->node, b->name, UBX_EINVALID_STATE, "cannot %s in state %s (needs %s)", op,
		ubx_block_state_name(b->state), ubx_block_state_name(from));
}

/* Every config within its bounds: required ones (min >= 1) set, none longer
 * than its max (a len_config may have lowered it after the value was set). */
static int block_check_configs(ubx_block_t *b)
{
	size_t i;

	for (i = 0; i < b->num_configs; i++) {
		const ubx_config_t *c = b->configs[i];

		if (c->value.len == 0 && c->min > 0) {
			ubx__fail(b->node, b->name, UBX_ECONFIG_UNSET, "required config '%s' (%s) is not set", c->name,
				c->type->name);
			return ubx__fail_about(b->node, c->name, UBX_ECONFIG_UNSET);
		}
		if (ubx__config_check_len(c, c->value.len))
			return UBX_ECONFIG_LEN;
	}
	return UBX_OK;
}

/* Runs an init or start hook, noting the first error the block logs. */
static int block_run_hook(ubx_block_t *b, int (*hook)(ubx_block_t *))
{
	int ret;

	ubx__hook_begin(b);
	ret = hook(b);
	ubx__hook_end(b);
	return ret;
}

/* A failing hook's code is passed on when it is a ubx_err (the block knows
 * best what was wrong: UBX_ECONFIG_VALUE, ...), else `fallback`. The detail
 * is the first error the block logged in the hook, else the code's text. */
static int block_hook_failed(ubx_block_t *b, const char *op, int ret, int fallback)
{
	const char *why = b->node->hook_msg[0] ? b->node->hook_msg : ubx_strerror(ret);
	int code = ubx__fail(b->node, b->name, (ret > UBX__ERR_FIRST && ret < UBX__ERR_END) ? ret : fallback,
		"%s failed: %s", op, why);

	return b->node->hook_config[0] ? ubx__fail_about(b->node, b->node->hook_config, code) : code;
}

/* preinit -> inactive. UBX_EINVALID_STATE, UBX_ECONFIG_UNSET,
 * UBX_ECONFIG_LEN, UBX_ECONFIG_VALUE (a declared constraint), or the init hook's error (UBX_EBLOCK_INIT when it is not
 * a ubx_err); the detail is in ubx_node_last_error. */
int ubx_block_init(ubx_block_t *b)
{
	int ret = block_expect(b, UBX_STATE_PREINIT, "init");

	if (!ret)
		ret = block_check_configs(b);
	if (!ret)
		ret = ubx__block_check_constraints(b);
	if (ret)
		return ret;
	if (b->proto->init && (ret = block_run_hook(b, b->proto->init)) != 0)
		return block_hook_failed(b, "init", ret, UBX_EBLOCK_INIT);
	b->state = UBX_STATE_INACTIVE;
	return UBX_OK;
}

/* inactive -> active. UBX_EINVALID_STATE, the start hook's error
 * (UBX_EBLOCK_START when it is not a ubx_err). */
int ubx_block_start(ubx_block_t *b)
{
	int ret = block_expect(b, UBX_STATE_INACTIVE, "start");

	if (ret)
		return ret;
	if (b->proto->start && (ret = block_run_hook(b, b->proto->start)) != 0)
		return block_hook_failed(b, "start", ret, UBX_EBLOCK_START);
	b->state = UBX_STATE_ACTIVE;
	return UBX_OK;
}

/* active -> inactive. UBX_EINVALID_STATE. */
int ubx_block_stop(ubx_block_t *b)
{
	int ret = block_expect(b, UBX_STATE_ACTIVE, "stop");

	if (ret)
		return ret;
	if (b->proto->stop)
		b->proto->stop(b);
	b->state = UBX_STATE_INACTIVE;
	return UBX_OK;
}

/* inactive -> preinit. UBX_EINVALID_STATE. */
int ubx_block_cleanup(ubx_block_t *b)
{
	int ret = block_expect(b, UBX_STATE_INACTIVE, "cleanup");

	if (ret)
		return ret;
	if (b->proto->cleanup)
		b->proto->cleanup(b);
	b->state = UBX_STATE_PREINIT;
	return UBX_OK;
}

/* Step path: the checks are two compares, no logging (which would format). */
int ubx_cblock_step(ubx_block_t *b)
{
	if (!b)
		return UBX_EINVALID_ARG;
	if (b->kind != UBX_BLOCK_CBLOCK)
		return UBX_EWRONG_KIND;
	if (b->state != UBX_STATE_ACTIVE)
		return UBX_EINVALID_STATE;
	if (b->proto->step)
		b->proto->step(b);
	b->stat_num_steps++;
	return UBX_OK;
}
