/* lfds_cyclic.c: ubx/lfds_cyclic, an iblock buffering samples in a lock-free SPSC ring. */
#include <stdlib.h>
#include <string.h>

#include <ubx/block.h>

#include "spsc_ring.h"
#include "trig_config.h"

static const ubx_proto_config_t lfds_configs[] = {
	{ .name = "type_name", .type_name = "char", .min = 1, .attrs = UBX_CONFIG_CONST, .doc = "name of the registered type of the samples" },
	{ .name = "data_len", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1", .checks = UBX_CHECKS(UBX_AT_LEAST(1)), .doc = "elements per sample (default 1)" },
	{ .name = "buffer_len", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1", .checks = UBX_CHECKS(UBX_RANGE(1, SPSC_MAX_CAP)), .doc = "samples the ring holds (default 1); when full, a write overwrites the oldest" },
	{ .name = "allow_partial", .type_name = "int", .max = 1, .attrs = UBX_CONFIG_CONST, .doc = "1: accept writes and reads of fewer than data_len elements (default 0: refuse)" },
	{ .name = "loglevel_overruns", .type_name = "int", .max = 1, .doc = "log level of the message for dropped samples (default 7, debug)" },
	{ .name = NULL },
};

static const ubx_proto_port_t lfds_ports[] = {
	{ .name = "overruns", .out_type_name = "unsigned long", .out_len = 1, .doc = "samples dropped so far (overwritten unread, or refused), written when it grows" },
	{ .name = NULL },
};

struct lfds_info {
	struct spsc_ring ring;
	const ubx_type_t *type;
	size_t data_len;
	int allow_partial;
	int loglevel_overruns;
	ubx_port_t *p_overruns;
	unsigned long overruns;         /* producer side: samples dropped or refused */
	unsigned long overruns_refused; /* of which refused writes */
	unsigned long refused_reads;    /* consumer side */
};

/* Integer config `name` of type long into *out (def when unset), at least
 * 1 and at most max. Fails with UBX_ECONFIG_VALUE or the config's error
 * (logged). */
static int config_count(ubx_block_t *b, const char *name, long def, long max, long *out)
{
	int r;

	*out = def;
	if ((r = trig_config_scalar(b, name, "long", out, sizeof(*out))) < 0)
		return r;
	if (*out < 1 || *out > max) {
		ubx_err(b, "config '%s': %ld, expected 1..%ld", name, *out, max);
		return UBX_ECONFIG_VALUE;
	}
	return 0;
}

/* Resolves the type and allocates the ring. Fails (logged) for an unknown
 * type, a length out of range or no memory; nothing stays allocated. */
static int lfds_init(ubx_block_t *b)
{
	struct lfds_info *inf;
	char type_name[256];
	long len = trig_config_string(b, "type_name", type_name, sizeof(type_name));
	long data_len, buffer_len;
	int r;

	if (len <= 0) {
		ubx_err(b, "config type_name: a registered type name expected");
		return len < 0 ? (int)len : UBX_ECONFIG_UNSET;
	}
	if (!(inf = calloc(1, sizeof(*inf))))
		return UBX_ENOMEM;
	inf->loglevel_overruns = UBX_LOGLEVEL_DEBUG;
	r = UBX_ENOTYPE;
	if (!(inf->type = ubx_type_get(b->node, type_name))) {
		ubx_err(b, "config type_name: type \"%s\" is not registered", type_name);
		goto fail;
	}
	if ((r = config_count(b, "data_len", 1, (long)(SIZE_MAX / 4 / inf->type->size), &data_len)) < 0 ||
		(r = config_count(b, "buffer_len", 1, (long)SPSC_MAX_CAP, &buffer_len)) < 0 ||
		(r = trig_config_scalar(b, "allow_partial", "int", &inf->allow_partial, sizeof(int))) < 0 ||
		(r = trig_config_scalar(b, "loglevel_overruns", "int", &inf->loglevel_overruns,
			 sizeof(int))) < 0)
		goto fail;
	inf->data_len = (size_t)data_len;
	r = spsc_ring_init(&inf->ring, (size_t)buffer_len, inf->data_len * inf->type->size,
		inf->allow_partial);
	if (r < 0) {
		ubx_err(b, "cannot allocate %ld samples of %zu x %s", buffer_len, inf->data_len,
			type_name);
		r = r == -2 ? UBX_ENOMEM : UBX_ECONFIG_VALUE;
		goto fail;
	}
	inf->p_overruns = ubx_port_get(b, "overruns");
	b->private_data = inf;
	return 0;
fail:
	free(inf);
	return r;
}

/* Reports the number of samples that never reach a reader (refused, or
 * passed by the reader) on port overruns. Producer side: the port has one
 * writer, like every port. */
static void lfds_overruns_report(struct lfds_info *inf)
{
	inf->overruns = inf->overruns_refused + (unsigned long)spsc_ring_dropped(&inf->ring);
	if (inf->p_overruns)
		ubx_port_write(inf->p_overruns, &inf->overruns, 1);
}

/* May a write store len elements? Fewer than data_len only when partial
 * samples are allowed; more never fit. */
static inline int write_len_ok(const struct lfds_info *inf, size_t len)
{
	return len == inf->data_len || (inf->allow_partial && len > 0 && len < inf->data_len);
}

/* May a read take into a buffer of len elements? Any size when partial
 * samples are allowed (a longer sample is cut off). */
static inline int read_len_ok(const struct lfds_info *inf, size_t len)
{
	return len == inf->data_len || (inf->allow_partial && len > 0);
}

static void lfds_write(ubx_block_t *b, const ubx_data_t *d)
{
	struct lfds_info *inf = b->private_data;

	if (d->type != inf->type || !write_len_ok(inf, d->len)) {
		if (inf->overruns_refused++ == 0)
			ubx_err(b, "write of %zu x %s refused (%zu x %s expected)", d->len,
				d->type ? d->type->name : "?", inf->data_len, inf->type->name);
		lfds_overruns_report(inf);
		return;
	}
	if (spsc_ring_write(&inf->ring, d->ptr, d->len * inf->type->size))
		lfds_overruns_report(inf);
}

static long lfds_read(ubx_block_t *b, ubx_data_t *d)
{
	struct lfds_info *inf = b->private_data;
	size_t size = inf->type->size;
	uint64_t dropped;
	long n;

	if (d->type != inf->type || !read_len_ok(inf, d->len)) {
		if (inf->refused_reads++ == 0)
			ubx_err(b, "read of %zu x %s refused (%zu x %s expected)", d->len,
				d->type ? d->type->name : "?", inf->data_len, inf->type->name);
		return d->type != inf->type ? UBX_EINVALID_TYPE : UBX_EPORT_LEN;
	}
	n = spsc_ring_read(&inf->ring, d->ptr, d->len * size, &dropped);
	if (dropped)
		ubx_block_log(b, inf->loglevel_overruns, "%llu samples overwritten before they were read",
			(unsigned long long)dropped);
	if (n < 0)
		return 0;
	if ((size_t)n != inf->data_len * size) /* a partial sample: divide only then */
		n /= (long)size;
	else
		n = (long)inf->data_len;
	return n < (long)d->len ? n : (long)d->len;
}

/* Reports what went wrong in the run (not step path; both sides idle):
 * drops the reader made after the last write reach port overruns too. */
static void lfds_stop(ubx_block_t *b)
{
	struct lfds_info *inf = b->private_data;

	if (spsc_ring_sync_dropped(&inf->ring))
		lfds_overruns_report(inf);
	if (inf->overruns || inf->refused_reads)
		ubx_info(b, "%lu samples dropped (%lu writes refused), %lu reads refused", inf->overruns,
			inf->overruns_refused, inf->refused_reads);
}

static void lfds_cleanup(ubx_block_t *b)
{
	struct lfds_info *inf = b->private_data;

	spsc_ring_release(&inf->ring);
	free(inf);
	b->private_data = NULL;
}

static const ubx_proto_t lfds_proto = {
	.name = "ubx/lfds_cyclic",
	.doc = "lock-free single-producer single-consumer ring of buffer_len samples; "
	       "a read returns the oldest unread sample, a write to a full ring drops the oldest",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_IBLOCK,
	.ports = lfds_ports,
	.configs = lfds_configs,
	.init = lfds_init,
	.stop = lfds_stop,
	.cleanup = lfds_cleanup,
	.read = lfds_read,
	.write = lfds_write,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &lfds_proto);
}
