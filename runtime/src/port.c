/* port.c: typed ports and their connections to iblocks, and the step-path
 * read and write through them. */
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "internal.h"

/* A prototype port (pp) borrows its name and doc from the prototype: it
 * outlives every block of it (modules unload after their blocks), and a
 * block holds many such strings. A port the block adds owns copies. */
struct ubx_port_impl *ubx__port_new(ubx_block_t *b, const char *name, const char *doc, const ubx_proto_port_t *pp)
{
	struct ubx_port_impl *pi = calloc(1, sizeof(*pi));

	if (!pi)
		return NULL;
	pi->pub.block = b;
	pi->proto = pp;
	if (pp) {
		pi->pub.name = (char *)pp->name;
		pi->pub.doc = (char *)(pp->doc ? pp->doc : "");
		return pi;
	}
	pi->pub.name = strdup(name);
	pi->pub.doc = ubx__strdup(doc ? doc : "");
	if (!pi->pub.name || !pi->pub.doc) {
		ubx__port_free(&pi->pub);
		return NULL;
	}
	return pi;
}

void ubx__port_free(ubx_port_t *p)
{
	if (!p)
		return;
	free(p->in_iblocks);
	free(p->out_iblocks);
	if (!((struct ubx_port_impl *)p)->proto) {
		free(p->name);
		free(p->doc);
	}
	free(p);
}

struct ubx_port_impl *ubx__port_attach(ubx_block_t *b, const char *name, const char *doc, const ubx_proto_port_t *pp)
{
	struct ubx_port_impl *pi = ubx__port_new(b, name, doc, pp);
	ubx_port_t *p = pi ? &pi->pub : NULL;

	if (p && ubx__array_push(&b->ports, &b->num_ports, sizeof(p), &p)) {
		ubx__port_free(p);
		return NULL;
	}
	return pi;
}

void ubx__port_detach(ubx_block_t *b, size_t i)
{
	ubx_port_t *p = b->ports[i];

	ubx__array_remove(&b->ports, &b->num_ports, sizeof(p), i);
	ubx__port_free(p);
}

bool ubx__port_connected(const ubx_port_t *p)
{
	return p->num_in_iblocks > 0 || p->num_out_iblocks > 0;
}

/* NULL when b has no such port. */
ubx_port_t *ubx_port_get(const ubx_block_t *b, const char *name)
{
	size_t i;

	for (i = 0; b && name && i < b->num_ports; i++)
		if (strcmp(b->ports[i]->name, name) == 0)
			return b->ports[i];
	return NULL;
}

/* UBX_EEXIST, UBX_ENOTYPE, UBX_EINVALID_STATE (active), UBX_EINVALID_ARG
 * (no direction, or a length of 0), UBX_ENOMEM; the block is unchanged then. */
int ubx_port_add(ubx_block_t *b, const char *name, const char *doc, const char *in_type_name,
	size_t in_len, const char *out_type_name, size_t out_len)
{
	const ubx_type_t *in_type = NULL, *out_type = NULL;
	struct ubx_port_impl *pi;

	if (!b || !name || !*name || (!in_type_name && !out_type_name))
		return UBX_EINVALID_ARG;
	if (b->state == UBX_STATE_ACTIVE)
		return ubx__fail(b->node, b->name, UBX_EINVALID_STATE, "port '%s': cannot add while active", name);
	if (ubx_port_get(b, name))
		return ubx__fail(b->node, b->name, UBX_EEXIST, "port '%s' exists already", name);
	if ((in_type_name && in_len == 0) || (out_type_name && out_len == 0))
		return ubx__fail(b->node, b->name, UBX_EINVALID_ARG, "port '%s': length 0", name);
	if (in_type_name && !(in_type = ubx_type_get(b->node, in_type_name)))
		return ubx__fail(b->node, b->name, UBX_ENOTYPE, "port '%s': unknown type '%s'", name, in_type_name);
	if (out_type_name && !(out_type = ubx_type_get(b->node, out_type_name)))
		return ubx__fail(b->node, b->name, UBX_ENOTYPE, "port '%s': unknown type '%s'", name, out_type_name);
	pi = ubx__port_attach(b, name, doc, NULL);
	if (!pi)
		return UBX_ENOMEM;
	pi->pub.in_type = in_type;
	pi->pub.in_len = in_type ? in_len : 0;
	pi->pub.out_type = out_type;
	pi->pub.out_len = out_type ? out_len : 0;
	return UBX_OK;
}

/* Only ports the block added itself: prototype ports follow the prototype.
 * UBX_ENOPORT, UBX_EINVALID_ARG (a prototype port), UBX_EINVALID_STATE
 * (active), UBX_EBUSY (connected). */
int ubx_port_rm(ubx_block_t *b, const char *name)
{
	size_t i;

	if (!b || !name)
		return UBX_EINVALID_ARG;
	for (i = 0; i < b->num_ports; i++) {
		struct ubx_port_impl *pi = (struct ubx_port_impl *)b->ports[i];

		if (strcmp(pi->pub.name, name) != 0)
			continue;
		if (pi->proto)
			return ubx__fail(b->node, b->name, UBX_EINVALID_ARG,
				"port '%s' comes from the prototype and cannot be removed", name);
		if (b->state == UBX_STATE_ACTIVE)
			return ubx__fail(b->node, b->name, UBX_EINVALID_STATE, "port '%s': cannot remove while active",
				name);
		if (ubx__port_connected(&pi->pub))
			return ubx__fail(b->node, b->name, UBX_EBUSY, "port '%s' is connected", name);
		ubx__port_detach(b, i);
		return UBX_OK;
	}
	return ubx__fail(b->node, b->name, UBX_ENOPORT, "no port '%s'", name);
}

static ssize_t iblock_index(ubx_block_t *const *arr, size_t n, const ubx_block_t *ib)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (arr[i] == ib)
			return (ssize_t)i;
	return -1;
}

static struct ubx_block_impl *block_impl(ubx_block_t *b)
{
	return (struct ubx_block_impl *)b;
}

/* Removes one entry of p from the iblock's users (there is one per
 * connected direction). */
static void iblock_drop_user(ubx_block_t *iblock, const ubx_port_t *p)
{
	struct ubx_block_impl *bi = block_impl(iblock);
	size_t i;

	for (i = 0; i < bi->num_users; i++)
		if (bi->users[i] == p) {
			ubx__array_remove(&bi->users, &bi->num_users, sizeof(p), i);
			return;
		}
}

/* The checks both directions share: a port with that direction, an iblock,
 * a port block that is not active, a pair not connected yet. The iblock
 * records the port among its users; both or neither change. */
static int port_connect(ubx_port_t *p, ubx_block_t *iblock, bool out)
{
	ubx_block_t ***arr;
	size_t *num;
	const char *dir = out ? "output" : "input";

	if (!p || !iblock)
		return UBX_EINVALID_ARG;
	arr = out ? &p->out_iblocks : &p->in_iblocks;
	num = out ? &p->num_out_iblocks : &p->num_in_iblocks;
	if (!(out ? p->out_type : p->in_type))
		return ubx__fail(p->block->node, p->block->name, UBX_EPORT_DIR, "port '%s' is not an %s", p->name, dir);
	if (iblock->kind != UBX_BLOCK_IBLOCK)
		return ubx__fail(p->block->node, p->block->name, UBX_EWRONG_KIND,
			"port '%s': '%s' is not an iblock", p->name, iblock->name);
	if (p->block->state == UBX_STATE_ACTIVE)
		return ubx__fail(p->block->node, p->block->name, UBX_EINVALID_STATE,
			"port '%s': cannot connect while the block is active", p->name);
	if (iblock_index(*arr, *num, iblock) >= 0)
		return ubx__fail(p->block->node, p->block->name, UBX_EEXIST, "port '%s' is already connected to '%s'",
			p->name, iblock->name);
	if (ubx__array_push(arr, num, sizeof(iblock), &iblock))
		return UBX_ENOMEM;
	if (ubx__array_push(&block_impl(iblock)->users, &block_impl(iblock)->num_users, sizeof(p), &p)) {
		ubx__array_remove(arr, num, sizeof(iblock), *num - 1);
		return UBX_ENOMEM;
	}
	return UBX_OK;
}

static int port_disconnect(ubx_port_t *p, ubx_block_t *iblock, bool out)
{
	ubx_block_t ***arr;
	size_t *num;
	ssize_t i;

	if (!p || !iblock)
		return UBX_EINVALID_ARG;
	arr = out ? &p->out_iblocks : &p->in_iblocks;
	num = out ? &p->num_out_iblocks : &p->num_in_iblocks;
	if (p->block->state == UBX_STATE_ACTIVE)
		return ubx__fail(p->block->node, p->block->name, UBX_EINVALID_STATE,
			"port '%s': cannot disconnect while the block is active", p->name);
	i = iblock_index(*arr, *num, iblock);
	if (i < 0)
		return UBX_ENOENT;
	ubx__array_remove(arr, num, sizeof(iblock), (size_t)i);
	iblock_drop_user(iblock, p);
	return UBX_OK;
}

/* See port_connect for the failures; the port is unchanged then. */
int ubx_port_connect_out(ubx_port_t *p, ubx_block_t *iblock)
{
	return port_connect(p, iblock, true);
}

int ubx_port_connect_in(ubx_port_t *p, ubx_block_t *iblock)
{
	return port_connect(p, iblock, false);
}

/* UBX_ENOENT when not connected, UBX_EINVALID_STATE while active. */
int ubx_port_disconnect_out(ubx_port_t *p, ubx_block_t *iblock)
{
	return port_disconnect(p, iblock, true);
}

int ubx_port_disconnect_in(ubx_port_t *p, ubx_block_t *iblock)
{
	return port_disconnect(p, iblock, false);
}

/* Both sides go: the port's arrays lose iblock, iblock loses its users. */
void ubx__iblock_forget_users(ubx_block_t *iblock)
{
	struct ubx_block_impl *bi = block_impl(iblock);

	while (bi->num_users > 0) {
		ubx_port_t *p = bi->users[--bi->num_users];
		ssize_t j;

		if ((j = iblock_index(p->in_iblocks, p->num_in_iblocks, iblock)) >= 0)
			ubx__array_remove(&p->in_iblocks, &p->num_in_iblocks, sizeof(iblock), (size_t)j);
		if ((j = iblock_index(p->out_iblocks, p->num_out_iblocks, iblock)) >= 0)
			ubx__array_remove(&p->out_iblocks, &p->num_out_iblocks, sizeof(iblock), (size_t)j);
	}
	free(bi->users);
	bi->users = NULL;
}

void ubx__port_forget_iblocks(ubx_port_t *p)
{
	while (p->num_in_iblocks > 0) {
		ubx_block_t *ib = p->in_iblocks[p->num_in_iblocks - 1];

		ubx__array_remove(&p->in_iblocks, &p->num_in_iblocks, sizeof(ib), p->num_in_iblocks - 1);
		iblock_drop_user(ib, p);
	}
	while (p->num_out_iblocks > 0) {
		ubx_block_t *ib = p->out_iblocks[p->num_out_iblocks - 1];

		ubx__array_remove(&p->out_iblocks, &p->num_out_iblocks, sizeof(ib), p->num_out_iblocks - 1);
		iblock_drop_user(ib, p);
	}
}

/* Refuses mismatches with UBX_EPORT_DIR, UBX_EINVALID_TYPE, UBX_EPORT_LEN;
 * connects both ends or neither. */
int ubx_ports_connect(ubx_port_t *out, ubx_port_t *in, ubx_block_t *iblock)
{
	int ret;

	if (!out || !in || !iblock)
		return UBX_EINVALID_ARG;
	if (!out->out_type)
		return ubx__fail(out->block->node, out->block->name, UBX_EPORT_DIR, "port '%s' is not an output",
			out->name);
	if (!in->in_type)
		return ubx__fail(in->block->node, in->block->name, UBX_EPORT_DIR, "port '%s' is not an input",
			in->name);
	if (strcmp(out->out_type->name, in->in_type->name) != 0)
		return ubx__fail(out->block->node, out->block->name, UBX_EINVALID_TYPE,
			"cannot connect %s.%s (%s) to %s.%s (%s): type mismatch", out->block->name, out->name,
			out->out_type->name, in->block->name, in->name, in->in_type->name);
	if (out->out_len != in->in_len)
		return ubx__fail(out->block->node, out->block->name, UBX_EPORT_LEN,
			"cannot connect %s.%s (%s[%zu]) to %s.%s (%s[%zu]): length mismatch", out->block->name,
			out->name, out->out_type->name, out->out_len, in->block->name, in->name,
			in->in_type->name, in->in_len);
	ret = ubx_port_connect_out(out, iblock);
	if (ret)
		return ret;
	ret = ubx_port_connect_in(in, iblock);
	if (ret)
		ubx_port_disconnect_out(out, iblock);
	return ret;
}

/* Step path: no allocation, lock or system call. An iblock that is not
 * active is passed over (its buffer may not exist). The loops over the
 * iblocks are functions of their own, so that a port without any (often
 * an output nobody reads) costs a few instructions and no stack frame:
 * the unconnected write was 26 of a block step's 40. */
__attribute__((noinline)) static long port_read_iblocks(ubx_port_t *p, void *buf, size_t len)
{
	ubx_data_t d = { .type = p->in_type, .len = len < p->in_len ? len : p->in_len, .ptr = buf };

	for (size_t i = 0; i < p->num_in_iblocks; i++) {
		ubx_block_t *ib = p->in_iblocks[i];
		long n;

		if (ib->state != UBX_STATE_ACTIVE || !ib->proto->read)
			continue;
		n = ib->proto->read(ib, &d);
		if (n != 0)
			return n;
	}
	return 0;
}

long ubx_port_read(ubx_port_t *p, void *buf, size_t len)
{
	if (!p || !p->in_type)
		return UBX_EPORT_DIR;
	if (!buf)
		return UBX_EINVALID_ARG;
	p->stat_reads++;
	if (p->num_in_iblocks == 0)
		return 0;
	return port_read_iblocks(p, buf, len);
}

__attribute__((noinline)) static void port_write_iblocks(ubx_port_t *p, const void *buf, size_t len)
{
	/* ubx_data_t is shared with read; write never modifies it */
	ubx_data_t d = { .type = p->out_type,
		.len = len < p->out_len ? len : p->out_len,
		.ptr = (void *)(uintptr_t)buf };

	for (size_t i = 0; i < p->num_out_iblocks; i++) {
		ubx_block_t *ib = p->out_iblocks[i];

		if (ib->state == UBX_STATE_ACTIVE && ib->proto->write)
			ib->proto->write(ib, &d);
	}
}

/* Step path. At most the port's length is written; a port that is not an
 * output writes nothing. */
void ubx_port_write(ubx_port_t *p, const void *buf, size_t len)
{
	if (!p || !p->out_type || !buf)
		return;
	p->stat_writes++;
	if (p->num_out_iblocks != 0)
		port_write_iblocks(p, buf, len);
}
