/* test_hexdump.c: ubx/hexdump prints what a real port writes into it, captured from stderr. */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "../common/blocktest.h"

static const char *const modules[] = { "cconst", "hexdump", NULL };

int main(void)
{
	/* 5 ints = 20 bytes: one full row and a partial one */
	static const int v[] = { 0x41424344, 1, -1, 0, 0x7e };
	ubx_node_t *nd = bt_node(modules);
	ubx_block_t *c = bt_block(nd, "ubx/cconst", "c");
	ubx_block_t *h = bt_block(nd, "ubx/hexdump", "dump");
	FILE *cap = tmpfile();
	char text[1024];
	size_t n;
	int saved;

	BT_CHECK(cap);
	bt_run(h);
	bt_set_str(c, "type_name", "int");
	bt_set_int(c, "data_len", 5);
	BT_OK(ubx_config_set(c, "value", v, 5));
	bt_connect(c, "out", h);
	bt_run(c);

	fflush(stderr);
	saved = dup(2);
	BT_CHECK(saved >= 0 && dup2(fileno(cap), 2) == 2);
	BT_OK(ubx_cblock_step(c));
	fflush(stderr);
	BT_CHECK(dup2(saved, 2) == 2);
	close(saved);

	rewind(cap);
	n = fread(text, 1, sizeof(text) - 1, cap);
	text[n] = '\0';
	fclose(cap);
	fputs(text, stderr);
	BT_CHECK(strstr(text, "dump: 5 x int (20 bytes)\n"));
	BT_CHECK(strstr(text, "00000000  44 43 42 41 01 00 00 00 ff ff ff ff 00 00 00 00  |DCBA............|\n"));
	BT_CHECK(strstr(text, "00000010  7e 00 00 00                                      |~...|\n"));
	/* exactly one row (16 bytes): no empty row after it */
	{
		static const int four[] = { 0x30313233, 0, 0, 0 };
		ubx_block_t *c4 = bt_block(nd, "ubx/cconst", "c4");

		bt_set_str(c4, "type_name", "int");
		bt_set_int(c4, "data_len", 4);
		BT_OK(ubx_config_set(c4, "value", four, 4));
		bt_connect(c4, "out", h);
		bt_run(c4);
		cap = tmpfile();
		BT_CHECK(cap);
		fflush(stderr);
		saved = dup(2);
		BT_CHECK(saved >= 0 && dup2(fileno(cap), 2) == 2);
		BT_OK(ubx_cblock_step(c4));
		fflush(stderr);
		BT_CHECK(dup2(saved, 2) == 2);
		close(saved);
		rewind(cap);
		n = fread(text, 1, sizeof(text) - 1, cap);
		text[n] = '\0';
		fclose(cap);
		fputs(text, stderr);
		BT_CHECK(strcmp(text, "dump: 4 x int (16 bytes)\n"
				      "00000000  33 32 31 30 00 00 00 00 00 00 00 00 00 00 00 00  |3210............|\n") == 0);
	}
	ubx_node_destroy(nd);
	return 0;
}
