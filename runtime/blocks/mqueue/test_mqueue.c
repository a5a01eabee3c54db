/* test_mqueue.c: ubx/mqueue round trip through a real POSIX queue, its naming, limits and config errors. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <mqueue.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../common/blocktest.h"
#include "md5.h"
#include "mq_name.h"

static const char *const modules[] = { "mqueue", "cconst", NULL };

/* Queue names are global: ids carry the pid so that concurrent runs of this
 * test (build/ and build-asan/) do not meet. */
static char rt_id[32], rt_name[64], rt_file[96], st_id[32], st_file[96];

/* An mqueue block for mq_id/type/len; buffer_len and unlink as given. */
static ubx_block_t *mq_block(ubx_node_t *nd, const char *name, const char *mq_id, const char *type,
	long len, long buffer_len, int unlink_on_cleanup)
{
	ubx_block_t *b = bt_block(nd, "ubx/mqueue", name);

	bt_set_str(b, "mq_id", mq_id);
	bt_set_str(b, "type_name", type);
	bt_set_int(b, "data_len", len);
	bt_set_int(b, "buffer_len", buffer_len);
	bt_set_int(b, "unlink", unlink_on_cleanup);
	return b;
}

static void test_names(void)
{
	char buf[NAME_MAX + 2], type[64], id[64];
	char longid[300];
	long len;

	BT_OK(mq_name_format(buf, sizeof(buf), "unsigned int", 1, "rnd.rnd"));
	BT_CHECK(strcmp(buf, "/ubx:unsigned+int:1:rnd.rnd") == 0);
	BT_OK(mq_name_format(buf, sizeof(buf), "struct random_config", 12, "sub/blk.out:x"));
	BT_CHECK(strcmp(buf, "/ubx:struct+random_config:12:sub%2Fblk.out%3Ax") == 0);
	BT_OK(mq_name_parse(buf, type, sizeof(type), &len, id, sizeof(id)));
	BT_CHECK(strcmp(type, "struct random_config") == 0 && len == 12 && strcmp(id, "sub/blk.out:x") == 0);
	BT_OK(mq_name_parse("ubx:double:3:a", type, sizeof(type), &len, id, sizeof(id)));
	BT_CHECK(strcmp(type, "double") == 0 && len == 3 && strcmp(id, "a") == 0);
	/* not ours, malformed, too long */
	BT_CHECK(mq_name_parse("/other", type, sizeof(type), &len, id, sizeof(id)) == -1);
	BT_CHECK(mq_name_parse("/ubx:double:x:a", type, sizeof(type), &len, id, sizeof(id)) == -1);
	BT_CHECK(mq_name_parse("/ubx:double:0:a", type, sizeof(type), &len, id, sizeof(id)) == -1);
	BT_CHECK(mq_name_parse("/ubx:dou%2:1:a", type, sizeof(type), &len, id, sizeof(id)) == -1);
	memset(longid, 'a', sizeof(longid) - 1);
	longid[sizeof(longid) - 1] = '\0';
	BT_CHECK(mq_name_format(buf, sizeof(buf), "double", 1, longid) == -1);
	/* data_len within 1 .. MQ_NAME_MAX_MSG_SIZE */
	BT_CHECK(mq_name_format(buf, sizeof(buf), "double", 0, "a") == -1);
	BT_CHECK(mq_name_format(buf, sizeof(buf), "double", -1, "a") == -1);
	BT_CHECK(mq_name_format(buf, sizeof(buf), "double", MQ_NAME_MAX_MSG_SIZE + 1L, "a") == -1);
	BT_OK(mq_name_format(buf, sizeof(buf), "double", MQ_NAME_MAX_MSG_SIZE, "a"));
	BT_CHECK(strcmp(buf, "/ubx:double:16777216:a") == 0);

	/* microblx's: md5 of the type name ("double": e8cd7da0...) */
	{
		char hash[33];

		BT_OK(mq_name_format_microblx(buf, sizeof(buf), "double", 3, "plant_out"));
		BT_CHECK(strcmp(buf, "/ubx_e8cd7da078a86726031ad64f35f5a6c0_3_plant_out") == 0);
		BT_OK(mq_name_parse_microblx(buf, hash, &len, id, sizeof(id)));
		BT_CHECK(strcmp(hash, "e8cd7da078a86726031ad64f35f5a6c0") == 0 && len == 3 &&
			strcmp(id, "plant_out") == 0);
		/* the id may hold '_' (microblx's mq_ids often do) and ':' */
		BT_OK(mq_name_parse_microblx("ubx_13a3acbbb0d74c3a9161089cacf4b1cc_1_a_b:c", hash, &len, id,
			sizeof(id)));
		BT_CHECK(strcmp(id, "a_b:c") == 0 && len == 1);
		BT_CHECK(mq_name_format_microblx(buf, sizeof(buf), "double", 1, "sub/blk.out") == -1);
		BT_CHECK(mq_name_format_microblx(buf, sizeof(buf), "double", 1, "") == -1);
		BT_CHECK(mq_name_format_microblx(buf, sizeof(buf), "double", 1, longid) == -1);
		BT_CHECK(mq_name_parse_microblx("/ubx_E8CD7DA078A86726031AD64F35F5A6C0_1_x", hash, &len, id,
				 sizeof(id)) == -1);
		BT_CHECK(mq_name_parse_microblx("/ubx_e8cd7da078a86726031ad64f35f5a6c0_0_x", hash, &len, id,
				 sizeof(id)) == -1);
		BT_CHECK(mq_name_parse_microblx("/ubx_e8cd7da078a86726031ad64f35f5a6c0_1_", hash, &len, id,
				 sizeof(id)) == -1);
		BT_CHECK(mq_name_parse_microblx("/ubx_e8cd7da078a86726031ad64f35f5a6c0_+1_x", hash, &len, id,
				 sizeof(id)) == -1);
		BT_CHECK(mq_name_parse_microblx("/ubx:double:1:x", hash, &len, id, sizeof(id)) == -1);
		BT_CHECK(mq_name_parse("/ubx_e8cd7da078a86726031ad64f35f5a6c0_1_x", type, sizeof(type), &len, id,
				 sizeof(id)) == -1);
	}
}

/* md5 against RFC 1321's test suite, across the padding's block edges. */
static void test_md5(void)
{
	static const struct {
		const char *in, *hex;
	} rfc[] = {
		{ "", "d41d8cd98f00b204e9800998ecf8427e" },
		{ "a", "0cc175b9c0f1b6a831c399e269772661" },
		{ "abc", "900150983cd24fb0d6963f7d28e17f72" },
		{ "message digest", "f96b697d7cb7938d525a2f31aaf161d0" },
		{ "abcdefghijklmnopqrstuvwxyz", "c3fcd3d76192e4007dfb496cca67e13b" },
		{ "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789",
			"d174ab98d277d9f5a5611c2c9f419d9f" },
		{ "12345678901234567890123456789012345678901234567890123456789012345678901234567890",
			"57edf4a22be3c955ac49da2e2107b67a" },
	};
	char hex[33];

	for (size_t i = 0; i < sizeof(rfc) / sizeof(rfc[0]); i++) {
		md5_hex(rfc[i].in, hex);
		BT_CHECK(strcmp(hex, rfc[i].hex) == 0);
	}
}

/* mq_naming "microblx", and UBX_MQ_NAMING for the blocks that do not set
 * it; bad values and an mq_id with '/' fail init, naming the cause. */
static void test_microblx_naming(ubx_node_t *nd)
{
	char id[48], file[128];
	ubx_block_t *b;

	snprintf(id, sizeof(id), "mbx%d", (int)getpid());
	b = mq_block(nd, "mq_mbx", id, "double", 2, 2, 1);
	bt_set_str(b, "mq_naming", "microblx");
	bt_run(b);
	snprintf(file, sizeof(file), "/dev/mqueue/ubx_e8cd7da078a86726031ad64f35f5a6c0_2_%s", id);
	BT_CHECK(access(file, F_OK) == 0);
	BT_OK(ubx_block_stop(b));
	BT_OK(ubx_block_cleanup(b));
	BT_CHECK(access(file, F_OK) != 0);

	setenv("UBX_MQ_NAMING", "microblx", 1);
	b = mq_block(nd, "mq_env", id, "double", 2, 2, 1);
	bt_run(b);
	BT_CHECK(access(file, F_OK) == 0);
	BT_OK(ubx_block_stop(b));
	BT_OK(ubx_block_cleanup(b));
	/* the block's own config wins over the environment */
	b = mq_block(nd, "mq_env_ubx", id, "double", 2, 2, 1);
	bt_set_str(b, "mq_naming", "ubx");
	bt_run(b);
	snprintf(file, sizeof(file), "/dev/mqueue/ubx:double:2:%s", id);
	BT_CHECK(access(file, F_OK) == 0);
	BT_OK(ubx_block_stop(b));
	BT_OK(ubx_block_cleanup(b));

	setenv("UBX_MQ_NAMING", "mbx", 1);
	b = mq_block(nd, "mq_env_bad", id, "double", 2, 2, 1);
	BT_CHECK(ubx_block_init(b) == UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "UBX_MQ_NAMING: unknown queue naming 'mbx' (expected ubx or microblx)"));
	unsetenv("UBX_MQ_NAMING");

	b = mq_block(nd, "mq_slash", "sub/blk.out", "double", 1, 2, 1);
	bt_set_str(b, "mq_naming", "microblx");
	BT_CHECK(ubx_block_init(b) == UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "holds a '/'"));
	b = mq_block(nd, "mq_badcfg", id, "double", 1, 2, 1);
	bt_set_str(b, "mq_naming", "md5");
	BT_CHECK(ubx_block_init(b) != UBX_OK);
}

/* cconst -> writer mqueue -> POSIX queue -> reader mqueue (another block
 * opening the same queue, as another process would). */
static void test_round_trip(ubx_node_t *nd)
{
	static const double v[] = { 1.0, -2.5, 1e300 };
	ubx_block_t *c = bt_block(nd, "ubx/cconst", "c");
	ubx_block_t *w = mq_block(nd, "mq_w", rt_id, "double", 3, 2, 1);
	ubx_block_t *r = mq_block(nd, "mq_r", rt_id, "double", 3, 2, 0);
	double out[3] = { 0 };
	int i;
	mqd_t q;

	bt_run(w);
	bt_run(r);
	/* the name carries type and length; ubx-mq lists it */
	BT_CHECK(access(rt_file, F_OK) == 0);
	q = mq_open(rt_name, O_RDONLY);
	BT_CHECK(q != (mqd_t)-1);
	mq_close(q);

	bt_set_str(c, "type_name", "double");
	bt_set_int(c, "data_len", 3);
	bt_set_doubles(c, "value", v, 3);
	bt_connect(c, "out", w);
	bt_run(c);

	BT_CHECK(bt_buffer_read(r, "double", out, 3) == 0); /* empty: no blocking */
	BT_OK(ubx_cblock_step(c));
	BT_CHECK(bt_buffer_read(r, "double", out, 3) == 3);
	BT_CHECK(out[0] == 1.0 && out[1] == -2.5 && out[2] == 1e300);

	/* buffer_len 2: the third write is dropped, not waited for */
	for (int k = 0; k < 3; k++)
		BT_OK(ubx_cblock_step(c));
	BT_CHECK(bt_buffer_read(r, "double", out, 3) == 3);
	BT_CHECK(bt_buffer_read(r, "double", out, 3) == 3);
	BT_CHECK(bt_buffer_read(r, "double", out, 3) == 0);
	BT_OK(ubx_block_stop(w));
	BT_CHECK(bt_log_contains(nd, "1 writes dropped"));

	/* a reader asking for fewer elements gets the first ones; another type is refused */
	BT_OK(ubx_block_start(w));
	BT_OK(ubx_cblock_step(c));
	BT_CHECK(bt_buffer_read(r, "double", out, 1) == 1 && out[0] == 1.0);
	BT_CHECK(bt_buffer_read(r, "int", &i, 1) == UBX_EINVALID_TYPE);

	/* cleanup of the writer (unlink 1) removes the queue */
	BT_OK(ubx_block_stop(c));
	BT_OK(ubx_block_stop(w));
	BT_OK(ubx_block_cleanup(w));
	errno = 0;
	BT_CHECK(mq_open(rt_name, O_RDONLY) == (mqd_t)-1 && errno == ENOENT);
}

/* A struct type goes through whole. */
static void test_struct(ubx_node_t *nd)
{
	struct {
		int min, max;
	} mm = { 3, 9 }, got = { 0, 0 };
	ubx_block_t *w = mq_block(nd, "mq_sw", st_id, "struct random_config", 1, 4, 1);

	bt_run(w);
	BT_CHECK(access(st_file, F_OK) == 0);
	bt_buffer_write(w, "struct random_config", &mm, 1);
	BT_CHECK(bt_buffer_read(w, "struct random_config", &got, 1) == 1);
	BT_CHECK(got.min == 3 && got.max == 9);
	BT_OK(ubx_block_stop(w));
	BT_OK(ubx_block_cleanup(w));
}

struct blocking_read {
	ubx_block_t *r;
	double v;
	long n;
};

static void *blocking_reader(void *arg)
{
	struct blocking_read *br = arg;

	/* each empty read waits up to 100 ms, then reports no data: the loop
	 * keeps the test independent of how fast the writer comes */
	do
		br->n = bt_buffer_read(br->r, "double", &br->v, 1);
	while (br->n == 0);
	return NULL;
}

/* blocking = 1: a reader thread waiting on the empty queue gets the message
 * written afterwards; an empty read times out instead of hanging. */
static void test_blocking(ubx_node_t *nd)
{
	ubx_block_t *w = mq_block(nd, "mq_bw", st_id, "double", 1, 2, 1);
	ubx_block_t *r = mq_block(nd, "mq_br", st_id, "double", 1, 2, 0);
	struct blocking_read br = { .r = r, .n = -100 };
	static const double v = 42.0;
	pthread_t th;

	bt_set_int(r, "blocking", 1);
	bt_run(w);
	bt_run(r);
	BT_CHECK(bt_buffer_read(r, "double", &br.v, 1) == 0);
	BT_CHECK(pthread_create(&th, NULL, blocking_reader, &br) == 0);
	bt_buffer_write(w, "double", &v, 1);
	BT_CHECK(pthread_join(th, NULL) == 0);
	BT_CHECK(br.n == 1 && br.v == 42.0);
	BT_OK(ubx_block_stop(r));
	BT_OK(ubx_block_cleanup(r));
	BT_OK(ubx_block_stop(w));
	BT_OK(ubx_block_cleanup(w));
}

/* One write is one message of what was written: a write of fewer than
 * data_len elements gives a message of those (the reader gets 2, not 3
 * with a stale third), a longer one is cut at data_len; a write of another
 * type is dropped and counted; the counts are per run (a restart that
 * drops nothing reports nothing). */
static void test_lengths_and_drops(ubx_node_t *nd)
{
	static const double four[] = { 1.0, 2.0, 3.0, 4.0 }, two[] = { 7.0, 8.0 };
	char id[32];
	ubx_block_t *w, *r;
	double out[4] = { 0, 0, -1.0, -1.0 };
	int i = 5;

	snprintf(id, sizeof(id), "len%d", (int)getpid());
	w = mq_block(nd, "mq_len_w", id, "double", 3, 4, 1);
	r = mq_block(nd, "mq_len_r", id, "double", 3, 4, 0);
	bt_run(w);
	bt_run(r);
	bt_buffer_write(w, "double", four, 3);
	bt_buffer_write(w, "double", two, 2);
	BT_CHECK(bt_buffer_read(r, "double", out, 3) == 3 && out[2] == 3.0);
	out[2] = -1.0;
	BT_CHECK(bt_buffer_read(r, "double", out, 3) == 2);
	BT_CHECK(out[0] == 7.0 && out[1] == 8.0 && out[2] == -1.0);
	bt_buffer_write(w, "double", four, 4);
	BT_CHECK(bt_buffer_read(r, "double", out, 4) == 3 && out[2] == 3.0 && out[3] == -1.0);
	bt_buffer_write(w, "int", &i, 1);
	BT_CHECK(bt_buffer_read(r, "double", out, 3) == 0);
	BT_OK(ubx_block_stop(w));
	BT_CHECK(bt_log_contains(nd, "1 writes dropped, 0 reads failed"));
	BT_OK(ubx_block_start(w));
	bt_buffer_write(w, "double", two, 2);
	BT_CHECK(bt_buffer_read(r, "double", out, 3) == 2);
	BT_OK(ubx_block_stop(w));
	BT_CHECK(!bt_log_contains(nd, "writes dropped"));
	BT_OK(ubx_block_stop(r));
	BT_OK(ubx_block_cleanup(r));
	BT_OK(ubx_block_cleanup(w));
}

static void test_config_errors(ubx_node_t *nd)
{
	ubx_block_t *b = bt_block(nd, "ubx/mqueue", "mq_err");

	BT_CHECK(ubx_block_init(b) != 0); /* mq_id and type_name are required */
	bt_set_str(b, "mq_id", rt_id);
	bt_set_str(b, "type_name", "no such type");
	BT_ERR(ubx_block_init(b), UBX_ENOTYPE);
	BT_CHECK(bt_log_contains(nd, "unknown type 'no such type'"));
	bt_set_str(b, "type_name", "double");
	bt_set_int(b, "blocking", 2);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'blocking': 2, expected 0..1"));
	bt_set_int(b, "blocking", 0);
	bt_set_int(b, "unlink", 3);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'unlink': 3, expected 0..1"));
	bt_set_int(b, "unlink", 1);
	bt_set_int(b, "data_len", 0);
	BT_ERR(ubx_block_init(b), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'data_len': 0, expected >= 1"));
	bt_set_int(b, "data_len", 1);
	bt_set_int(b, "buffer_len", 1L << 40); /* beyond any queue limit */
	BT_ERR(ubx_block_init(b), UBX_ESYSTEM);
	BT_CHECK(bt_log_contains(nd, "mq_open /ubx:double:1:rt"));
	BT_CHECK(b->state == UBX_STATE_PREINIT);
	/* the failed init left no queue behind, and a good one after it works */
	{
		char file[128];

		snprintf(file, sizeof(file), "/dev/mqueue/ubx:double:1:%s", rt_id);
		BT_CHECK(access(file, F_OK) != 0);
		bt_set_int(b, "buffer_len", 2);
		BT_OK(ubx_block_init(b));
		BT_CHECK(access(file, F_OK) == 0);
		BT_OK(ubx_block_cleanup(b));
		BT_CHECK(access(file, F_OK) != 0);
	}
}

int main(void)
{
	ubx_node_t *nd;

	bt_mqueue_require();
	snprintf(rt_id, sizeof(rt_id), "rt%d.out", (int)getpid());
	snprintf(rt_name, sizeof(rt_name), "/ubx:double:3:%s", rt_id);
	snprintf(rt_file, sizeof(rt_file), "/dev/mqueue%s", rt_name);
	snprintf(st_id, sizeof(st_id), "cfg%d", (int)getpid());
	snprintf(st_file, sizeof(st_file), "/dev/mqueue/ubx:struct+random_config:1:%s", st_id);
	nd = bt_node(modules);
	BT_OK(ubx_module_load(nd, "random")); /* for struct random_config */
	test_names();
	test_round_trip(nd);
	test_struct(nd);
	test_blocking(nd);
	test_lengths_and_drops(nd);
	test_config_errors(nd);
	test_md5();
	test_microblx_naming(nd);
	ubx_node_destroy(nd);
	return 0;
}
