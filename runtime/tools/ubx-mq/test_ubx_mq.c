/* test_ubx_mq.c: ubx-mq list/read/write against real queues held by ubx/mqueue blocks in this process. */
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../../blocks/common/blocktest.h"

static const char *const modules[] = { "mqueue", "cconst", "random", NULL };

static char out[8192];

/* Runs `ubx-mq ARGS` (a shell word list), stdout and stderr into out;
 * returns the exit status. */
static int run(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int run(const char *fmt, ...)
{
	char cmd[1024], args[768];
	va_list ap;
	size_t n = 0, r;
	FILE *p;
	int st;

	va_start(ap, fmt);
	vsnprintf(args, sizeof(args), fmt, ap);
	va_end(ap);
	snprintf(cmd, sizeof(cmd), "'%s' %s 2>&1", UBX_MQ_BIN, args);
	p = popen(cmd, "r");
	BT_CHECK(p);
	while ((r = fread(out + n, 1, sizeof(out) - 1 - n, p)) > 0)
		n += r;
	out[n] = '\0';
	st = pclose(p);
	fprintf(stderr, "$ ubx-mq %s -> %d\n%s", args, WIFEXITED(st) ? WEXITSTATUS(st) : -1, out);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static ubx_block_t *mq_block(ubx_node_t *nd, const char *name, const char *mq_id, const char *type,
	long len)
{
	ubx_block_t *b = bt_block(nd, "ubx/mqueue", name);

	bt_set_str(b, "mq_id", mq_id);
	bt_set_str(b, "type_name", type);
	bt_set_int(b, "data_len", len);
	bt_set_int(b, "buffer_len", 2);
	bt_run(b);
	return b;
}

/* doubles: block -> tool read; tool write -> block; list shows the queue. */
static void test_doubles(ubx_node_t *nd, int pid)
{
	static const double v[] = { 1.5, -2.0, 3.0 };
	ubx_block_t *c = bt_block(nd, "ubx/cconst", "c");
	char id[64], line[256];
	double got[3];
	ubx_block_t *q;

	snprintf(id, sizeof(id), "cli%d.dbl", pid);
	q = mq_block(nd, "q_dbl", id, "double", 3);
	bt_set_str(c, "type_name", "double");
	bt_set_int(c, "data_len", 3);
	bt_set_doubles(c, "value", v, 3);
	bt_connect(c, "out", q);
	bt_run(c);
	BT_OK(ubx_cblock_step(c));
	BT_OK(ubx_cblock_step(c));
	BT_CHECK(run("read %s -n 2", id) == 0);
	BT_CHECK(strcmp(out, "[1.5,-2,3]\n[1.5,-2,3]\n") == 0);

	BT_CHECK(run("write %s '[4, 5.5, -6e-3]'", id) == 0 && out[0] == '\0');
	BT_CHECK(bt_buffer_read(q, "double", got, 3) == 3);
	BT_CHECK(got[0] == 4.0 && got[1] == 5.5 && got[2] == -6e-3);
	/* fewer elements than data_len make a shorter message */
	BT_CHECK(run("write %s '[7]'", id) == 0);
	BT_CHECK(bt_buffer_read(q, "double", got, 3) == 1 && got[0] == 7.0);

	BT_CHECK(run("list") == 0);
	snprintf(line, sizeof(line), "/ubx:double:3:%s", id);
	BT_CHECK(strstr(out, line) && strstr(out, "MQ_ID") && strstr(out, "OWNER"));
	/* the blocks of this process own the queue */
	snprintf(line, sizeof(line), " %d  /ubx:double:3:%s", (int)getpid(), id);
	BT_CHECK(strstr(out, line));

	/* errors name the queue and exit 1 */
	BT_CHECK(run("write %s '{\"min\": 1}'", id) == 1 && strstr(out, id) && strstr(out, "expected a number"));
	BT_CHECK(run("write %s '[1, 2, 3, 4]'", id) == 1 && strstr(out, "4 elements, room for 3"));
	BT_CHECK(run("write %s '[1, 2'", id) == 1 && strstr(out, "not JSON"));
	BT_CHECK(run("write %s 1", id) == 0 && run("write %s 2", id) == 0);
	BT_CHECK(run("write %s 3", id) == 1 && strstr(out, "queue is full"));
	BT_OK(ubx_block_stop(c));
}

/* A struct type, decoded through the reflection of the random module. */
static void test_struct(ubx_node_t *nd, int pid)
{
	struct {
		int min, max;
	} mm = { 5, 6 }, got = { 0, 0 };
	char id[64];
	ubx_block_t *q;

	snprintf(id, sizeof(id), "cli%d.cfg", pid);
	q = mq_block(nd, "q_cfg", id, "struct random_config", 1);
	bt_buffer_write(q, "struct random_config", &mm, 1);
	BT_CHECK(run("read /ubx:struct+random_config:1:%s -n 1", id) == 0);
	BT_CHECK(strcmp(out, "{\"min\":5,\"max\":6}\n") == 0);
	BT_CHECK(run("write %s '{\"max\": 7, \"min\": -2}'", id) == 0);
	BT_CHECK(bt_buffer_read(q, "struct random_config", &got, 1) == 1 && got.min == -2 && got.max == 7);
	BT_CHECK(run("write %s '{\"mid\": 7}'", id) == 1 && strstr(out, "no field mid"));
}

/* unsigned int at its limits: exact, range-checked. */
static void test_uint(ubx_node_t *nd, int pid)
{
	unsigned int u = 0;
	char id[64];
	ubx_block_t *q;

	snprintf(id, sizeof(id), "cli%d.u", pid);
	q = mq_block(nd, "q_u", id, "unsigned int", 1);
	BT_CHECK(run("write %s 4294967295", id) == 0);
	BT_CHECK(bt_buffer_read(q, "unsigned int", &u, 1) == 1 && u == UINT_MAX);
	BT_CHECK(run("write %s 4294967296", id) == 1 && strstr(out, "not a 32-bit unsigned integer"));
	BT_CHECK(run("write %s -1", id) == 1);
	u = 123;
	bt_buffer_write(q, "unsigned int", &u, 1);
	BT_CHECK(run("read %s -n 1", id) == 0 && strcmp(out, "123\n") == 0);
}

/* char arrays travel as JSON strings. */
static void test_string(ubx_node_t *nd, int pid)
{
	char got[16] = "", id[64];
	ubx_block_t *q;

	snprintf(id, sizeof(id), "cli%d.str", pid);
	q = mq_block(nd, "q_str", id, "char", 16);
	BT_CHECK(run("write %s '\"hi \\\"there\\\"\"'", id) == 0);
	BT_CHECK(bt_buffer_read(q, "char", got, 16) == 11 && strcmp(got, "hi \"there\"") == 0);
	bt_buffer_write(q, "char", "abc", 4);
	BT_CHECK(run("read %s -n 1", id) == 0 && strcmp(out, "\"abc\"\n") == 0);
	BT_CHECK(run("write %s '\"0123456789abcdefX\"'", id) == 1 && strstr(out, "room for 16"));
}

/* microblx's queue names (mq_naming "microblx"): listed with the type found
 * by its md5, read and written by mq_id and by full name, a struct too. */
static void test_microblx_names(ubx_node_t *nd, int pid)
{
	struct {
		int min, max;
	} mm = { 3, 4 }, got_mm = { 0, 0 };
	char id[64], sid[64], line[256];
	double got = 0, v = 2.25;
	ubx_block_t *q, *s;

	snprintf(id, sizeof(id), "mbx%d_dbl", pid);
	snprintf(sid, sizeof(sid), "mbx%d_cfg", pid);
	q = bt_block(nd, "ubx/mqueue", "q_mbx");
	bt_set_str(q, "mq_id", id);
	bt_set_str(q, "type_name", "double");
	bt_set_str(q, "mq_naming", "microblx");
	bt_run(q);
	s = bt_block(nd, "ubx/mqueue", "q_mbx_cfg");
	bt_set_str(s, "mq_id", sid);
	bt_set_str(s, "type_name", "struct random_config");
	bt_set_str(s, "mq_naming", "microblx");
	bt_run(s);

	BT_CHECK(run("list") == 0);
	/* md5("double") = e8cd7da078a86726031ad64f35f5a6c0 */
	snprintf(line, sizeof(line), "/ubx_e8cd7da078a86726031ad64f35f5a6c0_1_%s", id);
	BT_CHECK(strstr(out, line) && strstr(out, "double"));
	snprintf(line, sizeof(line), "struct random_config");
	BT_CHECK(strstr(out, line) && strstr(out, sid));

	bt_buffer_write(q, "double", &v, 1);
	BT_CHECK(run("read %s -n 1", id) == 0 && strcmp(out, "2.25\n") == 0);
	BT_CHECK(run("write ubx_e8cd7da078a86726031ad64f35f5a6c0_1_%s -1.5", id) == 0);
	BT_CHECK(bt_buffer_read(q, "double", &got, 1) == 1 && got == -1.5);
	BT_CHECK(run("write %s '{\"min\": 1}'", id) == 1 && strstr(out, "expected a number"));

	bt_buffer_write(s, "struct random_config", &mm, 1);
	BT_CHECK(run("read %s -n 1", sid) == 0 && strcmp(out, "{\"min\":3,\"max\":4}\n") == 0);
	BT_CHECK(run("write %s '{\"min\": 8, \"max\": 9}'", sid) == 0);
	BT_CHECK(bt_buffer_read(s, "struct random_config", &got_mm, 1) == 1 && got_mm.min == 8 && got_mm.max == 9);

	/* a hash no registered type has: named, exit 1 */
	BT_CHECK(run("read /ubx_00000000000000000000000000000000_1_nosuch%d -n 1", pid) == 1 &&
		strstr(out, "No such file"));
	BT_CHECK(run("read /ubx_e8cd7da078a8672_1_x -n 1") == 1 && strstr(out, "not a ubx queue name"));
	/* an mq_id that only looks like the prefix is still an mq_id */
	BT_CHECK(run("read ubx_nosuch%d -n 1", pid) == 1 && strstr(out, "no such queue"));
	BT_OK(ubx_block_stop(q));
	BT_OK(ubx_block_stop(s));
}

static void test_lookup_errors(int pid)
{
	BT_CHECK(run("read nosuch%d -n 1", pid) == 1 && strstr(out, "no such queue"));
	BT_CHECK(run("read /notours -n 1") == 1 && strstr(out, "/notours: not a ubx queue name"));
	BT_CHECK(run("read /ubx:double:1:nosuch%d -n 1", pid) == 1 && strstr(out, "No such file"));
	BT_CHECK(run("frobnicate") == 1 && strstr(out, "usage"));
	/* without the mqueue file system, list says how to mount it */
	BT_CHECK(run("list") == 0);
	setenv("UBX_MQUEUE_DIR", "/tmp", 1);
	BT_CHECK(run("list") == 1 && strstr(out, "mount -t mqueue none /dev/mqueue"));
	BT_CHECK(run("read x%d", pid) == 1 && strstr(out, "not mounted"));
	unsetenv("UBX_MQUEUE_DIR");
}

int main(void)
{
	int pid = (int)getpid();
	ubx_node_t *nd;

	bt_mqueue_require();
	nd = bt_node(modules);
	test_doubles(nd, pid);
	test_struct(nd, pid);
	test_uint(nd, pid);
	test_string(nd, pid);
	test_microblx_names(nd, pid);
	test_lookup_errors(pid);
	ubx_node_destroy(nd); /* unlinks the queues (unlink defaults to 1) */
	return 0;
}
