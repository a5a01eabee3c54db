/* hexdump.c: ubx/hexdump, a write-only iblock printing every write as a hex dump to stderr.
 *
 * A debugging aid: each write calls stdio (a lock and a system call), so it
 * does not belong on a real-time step path. */
#include <ctype.h>
#include <stdio.h>

#include <ubx/block.h>

enum { HEXDUMP_COLS = 16 };

/* One dump: a header naming block, type and length, then rows of offset,
 * HEXDUMP_COLS hex bytes and their printable characters. flockfile keeps the
 * lines of concurrent writers together. */
static void hexdump_write(ubx_block_t *i, const ubx_data_t *d)
{
	const unsigned char *p = d->ptr;
	size_t size = d->len * d->type->size;

	flockfile(stderr);
	fprintf(stderr, "%s: %zu x %s (%zu bytes)\n", i->name, d->len, d->type->name, size);
	for (size_t row = 0; row < size; row += HEXDUMP_COLS) {
		fprintf(stderr, "%08zx ", row);
		for (size_t c = row; c < row + HEXDUMP_COLS; c++) {
			if (c < size)
				fprintf(stderr, " %02x", p[c]);
			else
				fputs("   ", stderr);
		}
		fputs("  |", stderr);
		for (size_t c = row; c < row + HEXDUMP_COLS && c < size; c++)
			fputc(isprint(p[c]) ? p[c] : '.', stderr);
		fputs("|\n", stderr);
	}
	funlockfile(stderr);
}

static const ubx_proto_port_t hexdump_ports[] = { { 0 } };
static const ubx_proto_config_t hexdump_configs[] = { { 0 } };

static const ubx_proto_t hexdump_proto = {
	.name = "ubx/hexdump",
	.doc = "write-only: prints each write as a hex dump to stderr (debugging, not real-time safe)",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_IBLOCK,
	.ports = hexdump_ports,
	.configs = hexdump_configs,
	.write = hexdump_write,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &hexdump_proto);
}
