/* test_simple_fifo.c: ubx/simple_fifo's order, partial reads, both overrun policies, wrap-around, type errors, configs, and a writer and a reader in two threads. */
#include <pthread.h>
#include <stdint.h>

#include "../common/blocktest.h"

static const char *const modules[] = { "simple_fifo", NULL };

static ubx_block_t *fifo(ubx_node_t *nd, const char *name, uint32_t size, uint32_t policy)
{
	ubx_block_t *f = bt_block(nd, "ubx/simple_fifo", name);

	BT_OK(ubx_config_set(f, "fifo_size", &size, 1));
	BT_OK(ubx_config_set(f, "overrun_policy", &policy, 1));
	bt_run(f);
	return f;
}

static void put(ubx_block_t *f, int32_t from, size_t n)
{
	int32_t v[16];

	for (size_t i = 0; i < n; i++)
		v[i] = from + (int32_t)i;
	bt_buffer_write(f, "int32_t", v, n);
}

/* Reads at most n and checks they are from, from+1, ... (want of them). */
static void expect(ubx_block_t *f, size_t n, long want, int32_t from)
{
	int32_t v[16];

	BT_CHECK(bt_buffer_read(f, "int32_t", v, n) == want);
	for (long i = 0; i < want; i++)
		BT_CHECK(v[i] == from + i);
}

static void test_order_and_partial(ubx_node_t *nd)
{
	ubx_block_t *f = fifo(nd, "order", 40, 1); /* 10 int32 */

	expect(f, 4, 0, 0); /* nothing written yet */
	put(f, 0, 3);
	put(f, 3, 2);
	expect(f, 4, 4, 0); /* across writes, as many as asked */
	expect(f, 4, 1, 4); /* then what is left */
	expect(f, 4, 0, 0);
	/* wrap-around: 8 + 8 elements through a ring of 10 */
	put(f, 10, 8);
	expect(f, 8, 8, 10);
	put(f, 20, 8);
	expect(f, 16, 8, 20);
}

static void test_drop_new(ubx_node_t *nd)
{
	ubx_block_t *f = fifo(nd, "dropnew", 16, 1); /* 4 int32 */

	put(f, 0, 3);
	put(f, 3, 2); /* does not fit: dropped whole */
	put(f, 3, 1);
	expect(f, 8, 4, 0);
	put(f, 0, 5); /* larger than the fifo: dropped, logged */
	expect(f, 8, 0, 0);
	BT_CHECK(bt_log_contains(nd, "write of 5 int32_t dropped: larger than fifo_size"));
	BT_OK(ubx_block_stop(f));
	BT_OK(ubx_block_cleanup(f));
	BT_CHECK(bt_log_contains(nd, "2 writes dropped: 2 did not fit, 0 of another type"));
}

static void test_drop_old(ubx_node_t *nd)
{
	ubx_block_t *f = fifo(nd, "dropold", 18, 2); /* 4 int32 and 2 bytes */

	put(f, 0, 3);
	put(f, 3, 3); /* drops 0 and 1 */
	expect(f, 8, 4, 2);
	put(f, 10, 4);
	put(f, 20, 1); /* drops 10 */
	expect(f, 2, 2, 11);
	expect(f, 1, 1, 13);
	expect(f, 8, 1, 20);
}

static void test_types(ubx_node_t *nd)
{
	ubx_block_t *f = fifo(nd, "types", 64, 1);
	double x = 1.5, y = 0;
	int32_t i = 7;

	BT_CHECK(bt_buffer_read(f, "double", &y, 1) == 0); /* no type yet, no data */
	bt_buffer_write(f, "double", &x, 1);               /* the first write sets it */
	bt_buffer_write(f, "int32_t", &i, 1);              /* another type: dropped */
	BT_CHECK(bt_log_contains(nd, "write of 1 int32_t dropped: the fifo holds another type"));
	BT_CHECK(bt_buffer_read(f, "int32_t", &i, 1) == UBX_EINVALID_TYPE);
	BT_CHECK(bt_buffer_read(f, "double", &y, 1) == 1 && y == 1.5);
	BT_CHECK(bt_buffer_read(f, "double", &y, 1) == 0);
}

static void test_configs(ubx_node_t *nd)
{
	ubx_block_t *f = bt_block(nd, "ubx/simple_fifo", "cfg");
	uint32_t zero = 0, three = 3, two = 2;

	BT_CHECK(ubx_config_set(f, "fifo_size", &zero, 1) != 0 || ubx_block_init(f) != 0);
	BT_CHECK(f->state == UBX_STATE_PREINIT);
	BT_CHECK(bt_log_contains(nd, "fifo_size"));
	BT_OK(ubx_config_set(f, "fifo_size", &two, 1));
	BT_CHECK(ubx_config_set(f, "overrun_policy", &three, 1) != 0 || ubx_block_init(f) != 0);
	BT_CHECK(f->state == UBX_STATE_PREINIT);
	BT_OK(ubx_config_set(f, "overrun_policy", &two, 1));
	BT_OK(ubx_block_init(f));
	BT_OK(ubx_block_start(f));
	{
		int32_t v = 1; /* fifo_size 2: no int32 fits */

		bt_buffer_write(f, "int32_t", &v, 1);
		BT_CHECK(bt_buffer_read(f, "int32_t", &v, 1) == 0);
	}
}

/* A writer thread and this reader, dropping old data: what is read is in
 * order, never torn (each element's nsec is -sec), and the last value
 * written arrives. */
enum { THREAD_WRITES = 200000 };

static void *writer(void *arg)
{
	ubx_block_t *f = arg;

	for (int64_t k = 1; k <= THREAD_WRITES; k++) {
		struct ubx_timespec ts = { .sec = k, .nsec = -k };

		bt_buffer_write(f, "struct ubx_timespec", &ts, 1);
	}
	return NULL;
}

static void test_threads(ubx_node_t *nd)
{
	ubx_block_t *f = fifo(nd, "threads", 16 * 5, 2);
	struct ubx_timespec ts[3];
	int64_t last = 0;
	pthread_t t;

	BT_CHECK(pthread_create(&t, NULL, writer, f) == 0);
	while (last < THREAD_WRITES) {
		long n = bt_buffer_read(f, "struct ubx_timespec", ts, 3);

		BT_CHECK(n >= 0 && n <= 3);
		for (long i = 0; i < n; i++) {
			BT_CHECK(ts[i].nsec == -ts[i].sec);
			BT_CHECK(ts[i].sec > last);
			last = ts[i].sec;
		}
	}
	BT_CHECK(pthread_join(t, NULL) == 0);
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_order_and_partial(nd);
	test_drop_new(nd);
	test_drop_old(nd);
	test_types(nd);
	test_configs(nd);
	test_threads(nd);
	ubx_node_destroy(nd);
	return 0;
}
