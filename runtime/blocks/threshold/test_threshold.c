/* test_threshold.c: ubx/threshold's state and events in both directions between real buffers; restart; config errors. */
#include <stdio.h>

#include "../common/blocktest.h"
#include "thres_event.h"

static const char *const modules[] = { "threshold", NULL };

struct rig {
	ubx_block_t *t, *in, *state, *event;
};

static struct rig rig(ubx_node_t *nd, const char *name, double threshold)
{
	struct rig r = { .t = bt_block(nd, "ubx/threshold", name) };
	char buf[64];

	snprintf(buf, sizeof(buf), "%s_in", name);
	r.in = bt_buffer(nd, buf, "double", 1, 8);
	snprintf(buf, sizeof(buf), "%s_state", name);
	r.state = bt_buffer(nd, buf, "int", 1, 8);
	snprintf(buf, sizeof(buf), "%s_event", name);
	r.event = bt_buffer(nd, buf, "struct thres_event", 1, 8);
	bt_set_doubles(r.t, "threshold", &threshold, 1);
	bt_connect(r.t, "in", r.in);
	bt_connect(r.t, "state", r.state);
	bt_connect(r.t, "event", r.event);
	bt_run(r.t);
	return r;
}

/* Feeds x, steps, and checks the state written and the event (dir, or -1: none). */
static void feed(struct rig *r, double x, int want_state, int want_dir)
{
	int state = -1;
	struct thres_event ev = { .dir = -1 };
	long n;

	bt_buffer_write(r->in, "double", &x, 1);
	BT_OK(ubx_cblock_step(r->t));
	BT_CHECK(bt_buffer_read(r->state, "int", &state, 1) == 1 && state == want_state);
	n = bt_buffer_read(r->event, "struct thres_event", &ev, 1);
	if (want_dir < 0) {
		BT_CHECK(n == 0);
		return;
	}
	BT_CHECK(n == 1 && ev.dir == want_dir);
	BT_CHECK(ev.ts.sec > 0 || ev.ts.nsec > 0);
}

static void test_crossings(ubx_node_t *nd)
{
	struct rig r = rig(nd, "thr", 0.5);
	struct thres_event e1, e2;
	int state;

	feed(&r, 0.1, 0, -1);  /* below: the start state, no event */
	feed(&r, 0.7, 1, 1);   /* rising */
	feed(&r, 0.9, 1, -1);  /* still above */
	feed(&r, 0.5, 0, 0);   /* at the threshold is not above: falling */
	feed(&r, -3.0, 0, -1); /* still below */
	/* no new input: nothing written */
	BT_OK(ubx_cblock_step(r.t));
	BT_CHECK(bt_buffer_read(r.state, "int", &state, 1) == 0);
	BT_CHECK(bt_buffer_read(r.event, "struct thres_event", &e1, 1) == 0);

	/* the events' times follow each other */
	{
		double up = 1.0, down = 0.0;

		bt_buffer_write(r.in, "double", &up, 1);
		BT_OK(ubx_cblock_step(r.t));
		bt_buffer_write(r.in, "double", &down, 1);
		BT_OK(ubx_cblock_step(r.t));
		BT_CHECK(bt_buffer_read(r.event, "struct thres_event", &e1, 1) == 1 && e1.dir == 1);
		BT_CHECK(bt_buffer_read(r.event, "struct thres_event", &e2, 1) == 1 && e2.dir == 0);
		BT_CHECK(ubx_ts_to_ns(&e2.ts) >= ubx_ts_to_ns(&e1.ts));
		while (bt_buffer_read(r.state, "int", &state, 1) > 0)
			;
	}

	/* a restart begins below again: the first input above rises */
	feed(&r, 2.0, 1, 1);
	BT_OK(ubx_block_stop(r.t));
	BT_OK(ubx_block_start(r.t));
	feed(&r, 2.0, 1, 1);
}

/* A negative threshold: 0 is above it. */
static void test_negative(ubx_node_t *nd)
{
	struct rig r = rig(nd, "neg", -1.0);

	feed(&r, 0.0, 1, 1);
	feed(&r, -1.5, 0, 0);
}

static void test_config_errors(ubx_node_t *nd)
{
	static const double two[] = { 1.0, 2.0 };
	ubx_block_t *t = bt_block(nd, "ubx/threshold", "thr_err");
	int level = UBX_LOGLEVEL_DEBUG;

	BT_CHECK(ubx_block_init(t) != 0); /* threshold is required */
	BT_CHECK(t->state == UBX_STATE_PREINIT);
	BT_CHECK(ubx_config_set(t, "threshold", two, 2) != 0 || ubx_block_init(t) != 0);
	BT_CHECK(t->state == UBX_STATE_PREINIT);
	BT_OK(ubx_config_set(t, "threshold", two, 1));
	BT_OK(ubx_config_set(t, "loglevel", &level, 1));
	BT_OK(ubx_block_init(t));
	BT_CHECK(t->loglevel == UBX_LOGLEVEL_DEBUG);
	BT_CHECK(ubx_type_get(nd, "struct thres_event")->size == sizeof(struct thres_event));
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_crossings(nd);
	test_negative(nd);
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
