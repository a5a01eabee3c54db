/* test_robot_can_faults.c: ubx/robot_can against a real vcan, this program playing both nodes: commands that are not finite or beyond max_jntvel, controller error frames (error passive, bus-off, restart) and EMCY frames, each seen in the RPDOs the driver sends and its status.
 *
 * The test's own raw socket on IFACE sends the nodes' TPDOs (so both
 * joints are fresh before every step), the controller's error frames
 * (CAN_ERR_FLAG: on vcan any socket may send one, and the driver's
 * CAN_RAW_ERR_FILTER receives it as from a real controller) and EMCYs, and
 * reads the driver's RPDOs back. Needs IFACE up and nothing else on it
 * (test_qemu.sh runs it in the guest before joint_sim starts).
 * usage: test_robot_can_faults IFACE */
#include <errno.h>
#include <math.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include "../common/blocktest.h"
#include "can_pdo.h"

enum { JOINTS = 2 };

struct rig {
	ubx_node_t *nd;
	ubx_block_t *drv, *cmd, *st, *pos;
	int fd;                 /* the nodes' side */
	int32_t fb_pos[JOINTS]; /* the position counts the nodes send */
};

/* A raw socket on ifname receiving the driver's RPDOs to nodes 1 and 2. */
static int nodes_socket(const char *ifname)
{
	struct can_filter filter[JOINTS];
	struct sockaddr_can addr = { .can_family = AF_CAN };
	int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);

	BT_CHECK(fd >= 0);
	for (int i = 0; i < JOINTS; i++) {
		filter[i].can_id = (canid_t)(CAN_PDO_RPDO1_BASE + 1 + i);
		filter[i].can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK;
	}
	BT_CHECK(setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filter, sizeof(filter)) == 0);
	addr.can_ifindex = (int)if_nametoindex(ifname);
	BT_CHECK(addr.can_ifindex > 0);
	BT_CHECK(bind(fd, (struct sockaddr *)&addr, sizeof(addr)) == 0);
	return fd;
}

static void send_frame(int fd, const struct can_frame *f)
{
	if (write(fd, f, sizeof(*f)) != (ssize_t)sizeof(*f))
		bt_fail(__FILE__, __LINE__, "write of frame 0x%x: %s", (unsigned)f->can_id, strerror(errno));
}

/* An error frame of class cls with controller byte ctrl (data[1]). */
static void send_error(int fd, canid_t cls, uint8_t ctrl)
{
	struct can_frame f;

	memset(&f, 0, sizeof(f));
	f.can_id = CAN_ERR_FLAG | cls;
	f.len = CAN_ERR_DLC;
	f.data[1] = ctrl;
	send_frame(fd, &f);
}

/* An EMCY of node with len bytes of code (0..2). */
static void send_emcy(int fd, int node, uint16_t code, int len)
{
	struct can_frame f;

	memset(&f, 0, sizeof(f));
	f.can_id = (canid_t)(CAN_PDO_EMCY_BASE + node);
	f.len = (uint8_t)len;
	f.data[0] = (uint8_t)code;
	f.data[1] = (uint8_t)(code >> 8);
	send_frame(fd, &f);
}

/* The marker of settle(): an id no node uses (heartbeats end at 0x77f). */
enum { MARKER_ID = 0x7ff };

/* A raw socket receiving only its own marker frames. */
static int witness_socket(const char *ifname)
{
	struct can_filter filter = { .can_id = MARKER_ID, .can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK };
	struct sockaddr_can addr = { .can_family = AF_CAN };
	int one = 1, fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);

	BT_CHECK(fd >= 0);
	BT_CHECK(setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof(filter)) == 0);
	BT_CHECK(setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &one, sizeof(one)) == 0);
	addr.can_ifindex = (int)if_nametoindex(ifname);
	BT_CHECK(addr.can_ifindex > 0);
	BT_CHECK(bind(fd, (struct sockaddr *)&addr, sizeof(addr)) == 0);
	return fd;
}

static int witness_fd = -1;

/* Waits until every frame sent so far (by this program and by the driver)
 * is delivered to every socket: vcan delivers in order, each frame to all
 * its sockets at once, so a marker sent now and received back means all
 * before it are in their sockets' queues. An event, not a time: the guest
 * on a loaded host may run the kernel's receive softirq late; the 60 s
 * bound is for a frame that never comes. */
static void settle(void)
{
	struct can_frame f = { .can_id = MARKER_ID, .len = 0 };

	send_frame(witness_fd, &f);
	if (poll(&(struct pollfd){ witness_fd, POLLIN, 0 }, 1, 60000) != 1)
		bt_fail(__FILE__, __LINE__, "the marker frame did not come back in 60 s");
	BT_CHECK(read(witness_fd, &f, sizeof(f)) == (ssize_t)sizeof(f) && f.can_id == MARKER_ID);
}

/* One cycle: fresh TPDOs from both nodes, the command `cmd` (NULL: none)
 * on the driver's input, one step; then the status and the RPDO counts
 * the driver sent in it. */
static void cycle(struct rig *r, const double *cmd, int status[JOINTS], int32_t counts[JOINTS])
{
	struct can_frame f;
	int got = 0;

	for (int i = 0; i < JOINTS; i++) {
		can_pdo_feedback(&f, 1 + i, r->fb_pos[i], 0);
		send_frame(r->fd, &f);
	}
	if (cmd)
		bt_buffer_write(r->cmd, "double", cmd, JOINTS);
	settle();
	BT_OK(ubx_cblock_step(r->drv));
	BT_CHECK(bt_buffer_read(r->st, "int", status, JOINTS) == JOINTS);
	counts[0] = counts[1] = INT32_MIN;
	while (got < JOINTS && poll(&(struct pollfd){ r->fd, POLLIN, 0 }, 1, 60000) == 1) {
		BT_CHECK(read(r->fd, &f, sizeof(f)) == (ssize_t)sizeof(f));
		/* only RPDOs to nodes 1, 2 pass the filter (little-endian int32) */
		BT_CHECK(f.len == CAN_PDO_RPDO_DLC);
		counts[(f.can_id & 0x7f) - 1] = (int32_t)((uint32_t)f.data[0] | (uint32_t)f.data[1] << 8 |
			(uint32_t)f.data[2] << 16 | (uint32_t)f.data[3] << 24);
		got++;
	}
	BT_CHECK(got == JOINTS);
}

/* cycle(), then the status and counts must be as given. */
#define EXPECT(r, cmd, s0, s1, c0, c1) \
	do { \
		int st_[JOINTS]; \
		int32_t c_[JOINTS]; \
		cycle(r, cmd, st_, c_); \
		if (st_[0] != (s0) || st_[1] != (s1) || c_[0] != (c0) || c_[1] != (c1)) \
			bt_fail(__FILE__, __LINE__, "status [%d,%d], RPDO counts [%d,%d]; expected " \
						    "[%d,%d], [%d,%d]", \
				st_[0], st_[1], c_[0], c_[1], s0, s1, c0, c1); \
	} while (0)

/* A second driver on the same nodes (the first stopped: it sends nothing
 * more) with max_jntvel [1, 0.75]: a command beyond a joint's limit goes
 * out limited to it with status 4 (robot_sim's "velocity clamped"), one at
 * the limit unchanged with 0; fault still wins (a NaN: 2 and zero). */
static void test_max_jntvel(struct rig *r, const char *ifname)
{
	static const double vmax[] = { 1.0, 0.75 }, good[] = { 0.5, -1.0 }, fast0[] = { 2.0, 0.5 };
	static const double at[] = { 1.0, -0.75 }, big[] = { 1e12, -1e12 }, nan_cmd[] = { 0.5, NAN };

	r->drv = bt_block(r->nd, "ubx/robot_can", "lim");
	r->cmd = bt_buffer(r->nd, "lim_cmd", "double", JOINTS, 1);
	r->st = bt_buffer(r->nd, "lim_st", "int", JOINTS, 1);
	bt_set_str(r->drv, "interface", ifname);
	bt_set_int(r->drv, "num_joints", JOINTS);
	bt_set_int(r->drv, "timeout_ms", 1000);
	bt_set_doubles(r->drv, "max_jntvel", vmax, JOINTS);
	bt_connect(r->drv, "cmd_jntvel", r->cmd);
	bt_connect(r->drv, "status", r->st);
	settle();
	while (read(r->fd, &(struct can_frame){ 0 }, sizeof(struct can_frame)) > 0)
		; /* the first driver's stop */
	bt_run(r->drv);
	EXPECT(r, good, 0, 4, 500, -750);
	EXPECT(r, NULL, 0, 4, 500, -750); /* held, and still limited */
	EXPECT(r, fast0, 4, 0, 1000, 500);
	EXPECT(r, at, 0, 0, 1000, -750);
	EXPECT(r, big, 4, 4, 1000, -750); /* before: INT32_MAX, INT32_MIN */
	EXPECT(r, nan_cmd, 2, 2, 0, 0);
	EXPECT(r, good, 0, 4, 500, -750);
	BT_OK(ubx_block_stop(r->drv));
}

int main(int argc, char **argv)
{
	static const char *const modules[] = { "robot_can", NULL };
	static const double good[] = { 0.5, -1.0 }, nan_cmd[] = { NAN, -1.0 }, inf_cmd[] = { 0.5, INFINITY };
	static const double big[] = { 1e12, -1e12 };
	struct rig r = { 0 };
	double pos[JOINTS];

	if (argc != 2) {
		fprintf(stderr, "usage: test_robot_can_faults IFACE\n");
		return 2;
	}
	r.nd = bt_node(modules);
	r.drv = bt_block(r.nd, "ubx/robot_can", "drv");
	r.cmd = bt_buffer(r.nd, "cmd", "double", JOINTS, 1);
	r.st = bt_buffer(r.nd, "st", "int", JOINTS, 1);
	r.pos = bt_buffer(r.nd, "pos", "double", JOINTS, 1);
	bt_set_str(r.drv, "interface", argv[1]);
	bt_set_int(r.drv, "num_joints", JOINTS);
	bt_set_int(r.drv, "timeout_ms", 1000); /* no stale joints on a slow guest */
	bt_connect(r.drv, "cmd_jntvel", r.cmd);
	bt_connect(r.drv, "status", r.st);
	bt_connect(r.drv, "msr_jntpos", r.pos);
	r.fd = nodes_socket(argv[1]);
	witness_fd = witness_socket(argv[1]);
	bt_run(r.drv);

	/* feedback and a good command: counts at vel_scale 1000 */
	EXPECT(&r, good, 0, 0, 500, -1000);
	/* a command that is not finite stops both joints, each in fault
	 * (status 2, as robot_sim's) while it is the command held; the next
	 * good one goes through again */
	EXPECT(&r, nan_cmd, 2, 2, 0, 0);
	EXPECT(&r, NULL, 2, 2, 0, 0); /* held: still the command */
	EXPECT(&r, good, 0, 0, 500, -1000);
	EXPECT(&r, inf_cmd, 2, 2, 0, 0); /* before: INT32_MAX counts/s to node 2 */
	BT_CHECK(bt_log_contains(r.nd, "cmd_jntvel not finite: every joint commanded zero"));
	EXPECT(&r, good, 0, 0, 500, -1000);
	/* without max_jntvel, a finite command beyond the int32 range
	 * saturates (documented) */
	EXPECT(&r, big, 0, 0, INT32_MAX, INT32_MIN);

	/* a step without any feedback frame writes no positions or
	 * velocities (re-published held values would look like a robot
	 * standing still downstream); status still goes out every step */
	{
		int st[JOINTS];

		BT_CHECK(bt_buffer_read(r.pos, "double", pos, JOINTS) == JOINTS); /* the last cycle's */
		bt_buffer_write(r.cmd, "double", good, JOINTS);
		BT_OK(ubx_cblock_step(r.drv));
		BT_CHECK(bt_buffer_read(r.pos, "double", pos, JOINTS) == 0);
		BT_CHECK(bt_buffer_read(r.st, "int", st, JOINTS) == JOINTS && st[0] == 0 && st[1] == 0);
		settle();
		while (read(r.fd, &(struct can_frame){ 0 }, sizeof(struct can_frame)) > 0)
			; /* its RPDOs */
	}

	/* the controller goes bus-off: every joint in fault, commanded zero,
	 * until it restarts */
	send_error(r.fd, CAN_ERR_BUSOFF, 0);
	EXPECT(&r, good, 2, 2, 0, 0);
	EXPECT(&r, good, 2, 2, 0, 0); /* latched: fresh TPDOs do not clear it */
	BT_CHECK(bt_log_contains(r.nd, "controller bus-off: every joint in fault"));
	send_error(r.fd, CAN_ERR_RESTARTED, 0);
	EXPECT(&r, good, 0, 0, 500, -1000);
	/* error passive (RX), then back to error active */
	send_error(r.fd, CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
	EXPECT(&r, good, 2, 2, 0, 0);
	send_error(r.fd, CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING);
	EXPECT(&r, good, 0, 0, 500, -1000);
	send_error(r.fd, CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
	EXPECT(&r, good, 2, 2, 0, 0);
	send_error(r.fd, CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE);
	EXPECT(&r, good, 0, 0, 500, -1000);
	/* a buffer overflow is a warning, not a fault */
	send_error(r.fd, CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW);
	EXPECT(&r, good, 0, 0, 500, -1000);
	BT_CHECK(bt_log_contains(r.nd, "controller problem 0x01"));

	/* EMCY: a code latches the fault; an EMCY too short for its code
	 * does not reset it (before it did: it read as code 0), code 0 does */
	send_emcy(r.fd, 1, 0x1000, 2);
	EXPECT(&r, good, 2, 0, 0, -1000);
	send_emcy(r.fd, 1, 0, 0);
	EXPECT(&r, good, 2, 0, 0, -1000);
	send_emcy(r.fd, 1, 0, 2);
	EXPECT(&r, good, 0, 0, 500, -1000);

	/* the int32 position counts wrap (a continuous joint turning one way:
	 * 2^31 counts at 1000 per rad are 2.1e6 rad; behind a 100:1 gear and
	 * 65536 counts per motor turn, 5,000 joint turns): the position goes
	 * on across the wrap instead of jumping by 2^32 counts, either way */
	r.fb_pos[0] = INT32_MAX - 500;
	r.fb_pos[1] = INT32_MIN + 500;
	EXPECT(&r, good, 0, 0, 500, -1000);
	BT_CHECK(bt_buffer_read(r.pos, "double", pos, JOINTS) == JOINTS);
	BT_NEAR(pos[0], (INT32_MAX - 500) / 1000.0, 1e-9);
	BT_NEAR(pos[1], (INT32_MIN + 500) / 1000.0, 1e-9);
	r.fb_pos[0] = INT32_MIN + 499; /* +1000 counts */
	r.fb_pos[1] = INT32_MAX - 499; /* -1000 counts */
	EXPECT(&r, good, 0, 0, 500, -1000);
	BT_CHECK(bt_buffer_read(r.pos, "double", pos, JOINTS) == JOINTS);
	BT_NEAR(pos[0], (INT32_MAX - 500) / 1000.0 + 1.0, 1e-9);
	BT_NEAR(pos[1], (INT32_MIN + 500) / 1000.0 - 1.0, 1e-9);

	/* a bus-off while the driver is stopped is still the controller's
	 * state at the next start: the frames drained at start are old, its
	 * error frames are not (before, the drain dropped them: [0,0]) */
	BT_OK(ubx_block_stop(r.drv));
	settle();
	while (read(r.fd, &(struct can_frame){ 0 }, sizeof(struct can_frame)) > 0)
		; /* the stop's zero commands */
	send_error(r.fd, CAN_ERR_BUSOFF, 0);
	settle();
	BT_OK(ubx_block_start(r.drv));
	EXPECT(&r, good, 2, 2, 0, 0);
	send_error(r.fd, CAN_ERR_RESTARTED, 0);
	EXPECT(&r, good, 0, 0, 500, -1000);

	BT_OK(ubx_block_stop(r.drv));
	test_max_jntvel(&r, argv[1]);
	close(r.fd);
	close(witness_fd);
	ubx_node_destroy(r.nd);
	printf("test_robot_can_faults: ok\n");
	return 0;
}
