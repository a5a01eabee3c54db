/* robot_can.c: ubx/robot_can, the robot set's SocketCAN joint driver (velocity commands out, position and velocity feedback in).
 *
 * Protocol (can_pdo.h, docs/robot-can.md): NMT start to every node on start,
 * one RPDO per joint per step (velocity counts), TPDO feedback (position and
 * velocity counts), EMCY frames for faults, zero velocity and NMT stop on stop.
 *
 * Real-time decision (docs/robot-can.md): no I/O thread. The raw socket is
 * non-blocking and kernel-filtered to our nodes' TPDO and EMCY ids; each step
 * makes at most RCAN_RECV_CALLS recvmmsg calls of RCAN_RECV_BATCH frames and
 * exactly one sendmmsg of num_joints commands (plus an NMT start per joint
 * stale for a timeout), all with MSG_DONTWAIT, into
 * buffers allocated at init. So a step's system calls are bounded in number
 * and never wait; nothing else on the step path allocates, locks or calls
 * the kernel (test_robot_can_steppath.c proves exactly that).
 *
 * Safety: a joint is commanded zero velocity while its feedback is older
 * than timeout_ms (status 1, stale), while it is in fault (status 2: an EMCY
 * with a non-zero error code until an EMCY "error reset", a malformed TPDO
 * until the next good one, or a socket error in this step), and while no
 * command newer than timeout_ms has arrived on cmd_jntvel. A stale joint
 * is sent NMT start again every timeout_ms (a controller that rebooted).
 * Every joint is in fault while the local controller reports error
 * passive or bus-off (error frames, CAN_RAW_ERR_FILTER), until it reports
 * error active/warning or a restart, or the interface goes down (it comes
 * up error active). A command with a value that is not finite is
 * replaced by zero for every joint (it must never reach a motor: inf
 * would saturate to INT32_MAX counts/s), every joint reporting fault while
 * it is the command held. A joint's command beyond max_jntvel is limited
 * to it (status 4, as ubx/robot_sim reports a clamped velocity). Positions
 * and velocities are written only in steps in which a good TPDO came (a
 * silent bus must not look like a robot standing still downstream); status
 * in every step. */
#include <errno.h>
#include <math.h>
#include <net/if.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/if_arp.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"
#include "can_pdo.h"

enum {
	RCAN_MAX_JOINTS = 16,
	RCAN_RECV_BATCH = 32,        /* frames per recvmmsg: two full cycles of 16 joints */
	RCAN_RECV_CALLS = 2,         /* recvmmsg calls per step at most */
	RCAN_START_DRAIN_CALLS = 64, /* at start: a flooded bus cannot keep it draining */
	RCAN_DEFAULT_TIMEOUT_MS = 100,
	RCAN_NODE_NONE = -1,
};

#define RCAN_DEFAULT_SCALE 1000.0

/* Joint status values on the `status` port (the first that applies, in
 * this order: fault, stale, clamped). They are ubx/robot_sim's where they
 * mean the same (docs/robot.md), so either is a drop-in for the other; 3
 * (at a position limit) is the simulation's own. */
enum rcan_status { RCAN_OK = 0,
	RCAN_STALE = 1,
	RCAN_FAULT = 2,
	RCAN_VEL_CLAMPED = 4 };

struct rcan_joint {
	int node;
	double pos_scale, vel_scale;
	double vmax;    /* max_jntvel (rad/s), INFINITY: no limit */
	int64_t fb_ns;  /* receipt of the last good TPDO, INT64_MIN: none since start */
	int64_t nmt_ns; /* the last NMT start sent to it */
	int64_t pos;    /* position counts, unwrapped across the node's int32 wrap */
	int32_t vel;    /* velocity counts */
	int emcy;       /* a non-zero EMCY error code latched */
	int malformed;  /* the last TPDO had the wrong length */
};

struct rcan_info {
	int fd;
	size_t n; /* num_joints */
	int64_t timeout_ns;
	int64_t cmd_ns;       /* receipt of the last command, INT64_MIN: none since start */
	enum can_pdo_bus bus; /* the controller's state from its error frames (ACTIVE at start) */
	int bad_cmd;          /* the last command had a value that is not finite */
	int fb_new;           /* a good TPDO came in this step */
	unsigned long bus_notes, bad_cmds;
	ubx_port_t *p_pos, *p_vel, *p_cmd, *p_status;
	unsigned long tx_dropped, rx_errors, tx_errors;
	signed char joint_of_node[CAN_PDO_NODE_MAX + 1]; /* node id -> joint index */
	struct rcan_joint joint[RCAN_MAX_JOINTS];
	double cmd[RCAN_MAX_JOINTS], cmd_in[RCAN_MAX_JOINTS], out_pos[RCAN_MAX_JOINTS], out_vel[RCAN_MAX_JOINTS];
	int status[RCAN_MAX_JOINTS];
	/* tx: a command per joint, then an NMT start per stale joint */
	struct can_frame rx[RCAN_RECV_BATCH], tx[2 * RCAN_MAX_JOINTS];
	struct iovec rx_iov[RCAN_RECV_BATCH], tx_iov[2 * RCAN_MAX_JOINTS];
	struct mmsghdr rx_msg[RCAN_RECV_BATCH], tx_msg[2 * RCAN_MAX_JOINTS];
	char ifname[IFNAMSIZ];
};

static const ubx_proto_config_t rcan_configs[] = {
	{ .name = "interface", .doc = "SocketCAN interface, e.g. can0 (required; must exist and be up at init)", .type_name = "char", .min = 1, .attrs = UBX_CONFIG_CONST },
	{ .name = "num_joints", .doc = "number of joints, 1..16 (required)", .type_name = "int", .min = 1, .max = 1, .attrs = UBX_CONFIG_CONST, .checks = UBX_CHECKS(UBX_RANGE(1, RCAN_MAX_JOINTS)) },
	{ .name = "node_ids", .doc = "CAN node id (1..127) of each joint (default 1..num_joints)", .type_name = "int", .len_config = "num_joints", .attrs = UBX_CONFIG_CONST, .checks = UBX_CHECKS(UBX_LEN_OF("num_joints"), UBX_RANGE(CAN_PDO_NODE_MIN, CAN_PDO_NODE_MAX), UBX_UNIQUE()) },
	{ .name = "pos_scale", .doc = "position counts per rad: one for all joints or num_joints (default 1000)", .type_name = "double", .len_config = "num_joints", .attrs = UBX_CONFIG_CONST, .def = "1000", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("num_joints"), UBX_NONZERO()) },
	{ .name = "vel_scale", .doc = "velocity counts per rad/s: one for all joints or num_joints (default 1000)", .type_name = "double", .len_config = "num_joints", .attrs = UBX_CONFIG_CONST, .def = "1000", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("num_joints"), UBX_NONZERO()) },
	{ .name = "max_jntvel", .doc = "velocity limit |v| (rad/s): one for all joints or num_joints, each finite "
				       "and > 0 (default none); a command beyond it is limited, status 4",
		.type_name = "double",
		.len_config = "num_joints",
		.attrs = UBX_CONFIG_CONST,
		.checks = UBX_CHECKS(UBX_LEN_ONE_OR("num_joints"), UBX_ABOVE(0)) },
	{ .name = "timeout_ms", .doc = "feedback or command older than this: joint stale, commanded 0 (default 100)", .type_name = "int", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "100", .checks = UBX_CHECKS(UBX_RANGE(1, 3600 * 1000)) },
	{ .name = "loglevel", .doc = "log level of the block", .type_name = "int", .max = 1 },
	{ 0 },
};

static const ubx_proto_port_t rcan_ports[] = {
	{ .name = "msr_jntpos", .doc = "measured joint positions (rad)", .out_type_name = "double", .out_len = 1, .len_config = "num_joints" },
	{ .name = "msr_jntvel", .doc = "measured joint velocities (rad/s)", .out_type_name = "double", .out_len = 1, .len_config = "num_joints" },
	{ .name = "cmd_jntvel", .doc = "commanded joint velocities (rad/s)", .in_type_name = "double", .in_len = 1, .len_config = "num_joints" },
	{ .name = "status", .doc = "per joint: 0 ok, 1 stale feedback, 2 fault (or command not finite), "
				   "4 velocity clamped to max_jntvel",
		.out_type_name = "int",
		.out_len = 1,
		.len_config = "num_joints" },
	{ 0 },
};

/* An int config of at most one value: `def` when unset, else it must lie in
 * lo..hi. Fails (logged, naming the config) with UBX_ECONFIG_VALUE or the
 * error of ubx_config_get_int. */
static int rcan_int(const ubx_block_t *b, const char *name, int def, int lo, int hi, int *out)
{
	const int *v;
	long len = ubx_config_get_int(b, name, &v);

	if (len < 0) {
		ubx_err(b, "config %s: %s", name, ubx_strerror((int)len));
		return (int)len;
	}
	*out = len > 0 ? *v : def;
	if (*out < lo || *out > hi) {
		ubx_err(b, "config %s: %d, expected %d..%d", name, *out, lo, hi);
		return UBX_ECONFIG_VALUE;
	}
	return UBX_OK;
}

/* node_ids into the joints and the node -> joint map: unset gives 1..n.
 * Fails (logged) with UBX_ECONFIG_LEN for a length other than n,
 * UBX_ECONFIG_VALUE for an id outside 1..127 or used twice. */
static int rcan_node_ids(const ubx_block_t *b, struct rcan_info *inf)
{
	const int *ids;
	long len = ubx_config_get_int(b, "node_ids", &ids);

	if (len < 0) {
		ubx_err(b, "config node_ids: %s", ubx_strerror((int)len));
		return (int)len;
	}
	if (len > 0 && (size_t)len != inf->n) {
		ubx_err(b, "config node_ids: %ld values, expected num_joints (%zu)", len, inf->n);
		return UBX_ECONFIG_LEN;
	}
	memset(inf->joint_of_node, RCAN_NODE_NONE, sizeof(inf->joint_of_node));
	for (size_t i = 0; i < inf->n; i++) {
		int id = len > 0 ? ids[i] : (int)i + 1;

		if (id < CAN_PDO_NODE_MIN || id > CAN_PDO_NODE_MAX) {
			ubx_err(b, "config node_ids[%zu]: %d, expected %d..%d", i, id, CAN_PDO_NODE_MIN,
				CAN_PDO_NODE_MAX);
			return UBX_ECONFIG_VALUE;
		}
		if (inf->joint_of_node[id] != RCAN_NODE_NONE) {
			ubx_err(b, "config node_ids[%zu]: node %d already used by joint %d", i, id,
				inf->joint_of_node[id]);
			return UBX_ECONFIG_VALUE;
		}
		inf->joint_of_node[id] = (signed char)i;
		inf->joint[i].node = id;
	}
	return UBX_OK;
}

/* A per-joint double config (one value or num_joints, `def` when unset)
 * into v. Fails (logged) with UBX_ECONFIG_LEN naming num_joints, or
 * blkcfg_dvec's error. */
static int rcan_jvec(const ubx_block_t *b, const struct rcan_info *inf, const char *name, double def, double *v)
{
	const double *raw;
	long len = ubx_config_get_double(b, name, &raw);

	if (len > 1 && (size_t)len != inf->n) {
		ubx_err(b, "config %s: %ld values, expected 1 or num_joints (%zu)", name, len, inf->n);
		return UBX_ECONFIG_LEN;
	}
	return blkcfg_dvec(b, name, def, 0, v, inf->n);
}

/* max_jntvel into the joints: unset gives no limit (INFINITY, as
 * ubx/robot_sim's default). Fails (logged) with rcan_jvec's errors, or
 * UBX_ECONFIG_VALUE for a value that is not finite or not > 0 (a limit of 0
 * would hold the joint for good: not a limit but a mistake). */
static int rcan_vmax(const ubx_block_t *b, struct rcan_info *inf)
{
	double v[RCAN_MAX_JOINTS];
	int ret = rcan_jvec(b, inf, "max_jntvel", INFINITY, v);
	const double *raw;
	int set = ubx_config_get_double(b, "max_jntvel", &raw) > 0;

	for (size_t i = 0; !ret && i < inf->n; i++) {
		if (set && !(v[i] > 0.0 && isfinite(v[i]))) {
			ubx_err(b, "config max_jntvel[%zu]: %g, expected a finite number > 0 (rad/s)", i, v[i]);
			return UBX_ECONFIG_VALUE;
		}
		inf->joint[i].vmax = v[i];
	}
	return ret;
}

/* pos_scale or vel_scale (one value or num_joints, default 1000) into the
 * joints. Fails (logged) with rcan_jvec's errors, or UBX_ECONFIG_VALUE for
 * a value that is zero or not finite. */
static int rcan_scales(const ubx_block_t *b, struct rcan_info *inf, const char *name, int pos)
{
	double v[RCAN_MAX_JOINTS];
	int ret = rcan_jvec(b, inf, name, RCAN_DEFAULT_SCALE, v);

	for (size_t i = 0; !ret && i < inf->n; i++) {
		if (v[i] == 0.0 || !isfinite(v[i])) {
			ubx_err(b, "config %s[%zu]: %g, expected a finite non-zero number", name, i, v[i]);
			return UBX_ECONFIG_VALUE;
		}
		if (pos)
			inf->joint[i].pos_scale = v[i];
		else
			inf->joint[i].vel_scale = v[i];
	}
	return ret;
}

/* Opens the raw CAN socket on inf->ifname: non-blocking, bound, filtered
 * to the TPDO and EMCY ids of our nodes. Fails (logged, naming the config
 * interface and the cause) with UBX_ESYSTEM when the kernel has no
 * SocketCAN, or UBX_ECONFIG_VALUE when the interface does not exist, is
 * not a CAN interface or is down; the socket is closed then. */
static int rcan_open(const ubx_block_t *b, struct rcan_info *inf)
{
	struct can_filter filter[2 * RCAN_MAX_JOINTS];
	struct sockaddr_can addr = { .can_family = AF_CAN };
	can_err_mask_t err_mask = CAN_PDO_ERR_MASK;
	struct ifreq ifr;
	int fd, ret = UBX_ESYSTEM;

	fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
	if (fd < 0) {
		ubx_err(b, "config interface: %s: no SocketCAN in this kernel: socket(PF_CAN, CAN_RAW): %s",
			inf->ifname, strerror(errno));
		return UBX_ESYSTEM;
	}
	memset(&ifr, 0, sizeof(ifr));
	memcpy(ifr.ifr_name, inf->ifname, sizeof(ifr.ifr_name));
	if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
		ubx_err(b, "config interface: no network interface '%s' (%s)", inf->ifname, strerror(errno));
		ret = UBX_ECONFIG_VALUE;
		goto fail;
	}
	addr.can_ifindex = ifr.ifr_ifindex;
	if (ioctl(fd, SIOCGIFHWADDR, &ifr) < 0 || ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
		ubx_err(b, "config interface: '%s' is not a CAN interface", inf->ifname);
		ret = UBX_ECONFIG_VALUE;
		goto fail;
	}
	if (ioctl(fd, SIOCGIFFLAGS, &ifr) < 0 || !(ifr.ifr_flags & IFF_UP)) {
		ubx_err(b, "config interface: '%s' is down (ip link set up %s)", inf->ifname, inf->ifname);
		ret = UBX_ECONFIG_VALUE;
		goto fail;
	}
	for (size_t i = 0; i < inf->n; i++) {
		filter[2 * i].can_id = (canid_t)(CAN_PDO_TPDO1_BASE + inf->joint[i].node);
		filter[2 * i + 1].can_id = (canid_t)(CAN_PDO_EMCY_BASE + inf->joint[i].node);
		filter[2 * i].can_mask = filter[2 * i + 1].can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK;
	}
	if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filter, (socklen_t)(2 * inf->n * sizeof(filter[0]))) < 0 ||
		setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0 ||
		bind(fd, (struct sockaddr *)&addr, sizeof(addr)) < 0) {
		ubx_err(b, "config interface: '%s': filter or bind: %s", inf->ifname, strerror(errno));
		goto fail;
	}
	inf->fd = fd;
	return UBX_OK;
fail:
	close(fd);
	return ret;
}

/* Reads and checks every config, then opens the interface. Fails, logged
 * and naming the config, with the errors of the helpers above, or
 * UBX_ENOMEM; nothing stays open or allocated on failure. */
static int rcan_init(ubx_block_t *b)
{
	struct rcan_info *inf = calloc(1, sizeof(*inf));
	int num_joints = 0, timeout_ms = 0, ret;
	long len;

	if (!inf)
		return UBX_ENOMEM;
	inf->fd = -1;
	len = blkcfg_string(b, "interface", inf->ifname, sizeof(inf->ifname));
	ret = len < 0 ? (int)len : UBX_OK;
	if (len == 0) {
		ubx_err(b, "config interface: empty, expected an interface name such as can0");
		ret = UBX_ECONFIG_VALUE;
	}
	if (!ret)
		ret = rcan_int(b, "num_joints", 0, 1, RCAN_MAX_JOINTS, &num_joints);
	inf->n = (size_t)num_joints;
	if (!ret)
		ret = rcan_node_ids(b, inf);
	if (!ret)
		ret = rcan_scales(b, inf, "pos_scale", 1);
	if (!ret)
		ret = rcan_scales(b, inf, "vel_scale", 0);
	if (!ret)
		ret = rcan_vmax(b, inf);
	if (!ret)
		ret = rcan_int(b, "timeout_ms", RCAN_DEFAULT_TIMEOUT_MS, 1, 3600 * 1000, &timeout_ms);
	if (!ret)
		ret = rcan_open(b, inf);
	if (ret) {
		free(inf);
		return ret;
	}
	inf->timeout_ns = (int64_t)timeout_ms * 1000000;
	for (size_t i = 0; i < RCAN_RECV_BATCH; i++) {
		inf->rx_iov[i] = (struct iovec){ &inf->rx[i], sizeof(inf->rx[i]) };
		inf->rx_msg[i].msg_hdr.msg_iov = &inf->rx_iov[i];
		inf->rx_msg[i].msg_hdr.msg_iovlen = 1;
	}
	for (size_t i = 0; i < 2 * inf->n; i++) {
		inf->tx_iov[i] = (struct iovec){ &inf->tx[i], sizeof(inf->tx[i]) };
		inf->tx_msg[i].msg_hdr.msg_iov = &inf->tx_iov[i];
		inf->tx_msg[i].msg_hdr.msg_iovlen = 1;
	}
	inf->p_pos = ubx_port_get(b, "msr_jntpos");
	inf->p_vel = ubx_port_get(b, "msr_jntvel");
	inf->p_cmd = ubx_port_get(b, "cmd_jntvel");
	inf->p_status = ubx_port_get(b, "status");
	b->private_data = inf;
	return UBX_OK;
}

/* Sends the first `count` frames of inf->tx (one sendmmsg, not waiting).
 * Returns how many the kernel took, or -errno. */
static int rcan_send(struct rcan_info *inf, size_t count)
{
	int sent = sendmmsg(inf->fd, inf->tx_msg, (unsigned int)count, MSG_DONTWAIT);

	return sent < 0 ? -errno : sent;
}

/* One NMT command to every node (control path). Fails with UBX_ESYSTEM
 * (logged, naming the interface) when the frames cannot be sent. */
static int rcan_nmt_all(ubx_block_t *b, struct rcan_info *inf, enum can_pdo_nmt cs)
{
	int sent;

	for (size_t i = 0; i < inf->n; i++)
		can_pdo_nmt(&inf->tx[i], cs, inf->joint[i].node);
	sent = rcan_send(inf, inf->n);
	if (sent != (int)inf->n) {
		ubx_err(b, "%s: NMT %s: %s", inf->ifname, cs == CAN_PDO_NMT_START ? "start" : "stop",
			sent < 0 ? strerror(-sent) : "transmit queue full");
		return UBX_ESYSTEM;
	}
	return UBX_OK;
}

/* An error frame of the local controller: its new state, logged when it
 * changes (a note, such as a buffer overflow, on its first and every
 * 1000th time). */
static void rcan_bus_frame(ubx_block_t *b, struct rcan_info *inf, const struct can_pdo_msg *m)
{
	static const char *const names[] = { "note", "error active", "error passive", "bus-off" };

	if (m->bus == CAN_PDO_BUS_NOTE) {
		if (inf->bus_notes++ % 1000 == 0)
			ubx_warn(b, "%s: controller problem 0x%02x (frames may be lost; %lu times)", inf->ifname,
				m->ctrl, inf->bus_notes);
		return;
	}
	if (m->bus == inf->bus)
		return;
	if (m->bus == CAN_PDO_BUS_ACTIVE)
		ubx_info(b, "%s: controller %s again (was %s)", inf->ifname, names[m->bus], names[inf->bus]);
	else
		ubx_err(b, "%s: controller %s: every joint in fault, commanded zero", inf->ifname, names[m->bus]);
	inf->bus = m->bus;
}

/* Forgets everything received before (frames queued while inactive are
 * old; at most RCAN_START_DRAIN_CALLS batches) but the controller's error
 * frames, marks every joint stale until it answers, starts the nodes. Fails
 * with UBX_ESYSTEM (logged) when the NMT start cannot be sent: then an NMT
 * stop is attempted, so no node is left started. */
static int rcan_start(ubx_block_t *b)
{
	struct rcan_info *inf = b->private_data;
	struct ubx_timespec ts;
	int ret;

	ubx_gettime(&ts);
	/* old frames go, but not the controller's state: a bus-off while
	 * stopped still holds */
	inf->bus = CAN_PDO_BUS_ACTIVE;
	for (int k = 0; k < RCAN_START_DRAIN_CALLS; k++) {
		int got = recvmmsg(inf->fd, inf->rx_msg, RCAN_RECV_BATCH, MSG_DONTWAIT, NULL);

		for (int f = 0; f < got; f++) {
			struct can_pdo_msg m;

			if (can_pdo_decode(&inf->rx[f], &m) == CAN_PDO_BUS)
				rcan_bus_frame(b, inf, &m);
		}
		if (got < RCAN_RECV_BATCH)
			break;
	}
	for (size_t i = 0; i < inf->n; i++) {
		struct rcan_joint *j = &inf->joint[i];

		j->fb_ns = INT64_MIN;
		j->nmt_ns = ubx_ts_to_ns(&ts);
		j->pos = j->vel = 0;
		j->emcy = j->malformed = 0;
		inf->cmd[i] = 0.0;
	}
	inf->cmd_ns = INT64_MIN;
	inf->bad_cmd = 0;
	inf->tx_dropped = inf->rx_errors = inf->tx_errors = inf->bus_notes = inf->bad_cmds = 0;
	ret = rcan_nmt_all(b, inf, CAN_PDO_NMT_START);
	if (ret)
		rcan_nmt_all(b, inf, CAN_PDO_NMT_STOP);
	return ret;
}

/* Takes the frames the socket holds: at most RCAN_RECV_CALLS non-blocking
 * recvmmsg calls, fewer when one returns less than a full batch. Returns 0,
 * or -1 when the socket reported an error (interface down, ...; errno
 * says which). */
static int rcan_receive(ubx_block_t *b, struct rcan_info *inf, int64_t now)
{
	for (int call = 0; call < RCAN_RECV_CALLS; call++) {
		int got = recvmmsg(inf->fd, inf->rx_msg, RCAN_RECV_BATCH, MSG_DONTWAIT, NULL);

		if (got < 0)
			return errno == EAGAIN || errno == EWOULDBLOCK ? 0 : -1;
		for (int k = 0; k < got; k++) {
			struct can_pdo_msg m;
			enum can_pdo_kind kind = can_pdo_decode(&inf->rx[k], &m);
			struct rcan_joint *j;

			if (kind == CAN_PDO_BUS) {
				rcan_bus_frame(b, inf, &m);
				continue;
			}
			if (kind == CAN_PDO_OTHER || inf->joint_of_node[m.node] == RCAN_NODE_NONE)
				continue;
			j = &inf->joint[inf->joint_of_node[m.node]];
			if (kind == CAN_PDO_EMERGENCY) {
				j->emcy = m.emcy;
			} else if (kind == CAN_PDO_MALFORMED) {
				j->malformed = 1;
			} else {
				/* a continuous position across the int32 wrap; after a
				 * silence (a controller that rebooted) its raw value */
				int fresh = j->fb_ns != INT64_MIN && now - j->fb_ns <= inf->timeout_ns;

				j->malformed = 0;
				j->pos = fresh ? can_pdo_unwrap(j->pos, m.pos) : m.pos;
				inf->fb_new = 1;
				j->vel = m.vel;
				j->fb_ns = now;
			}
		}
		if (got < RCAN_RECV_BATCH)
			break;
	}
	return 0;
}

/* Feedback in, status and safe commands out: see the file comment. Errors
 * are named with strerrorname_np ("ENETDOWN"): strerror may translate,
 * which allocates. A failing call is logged on its first and every 1000th
 * time. */
static void rcan_step(ubx_block_t *b)
{
	struct rcan_info *inf = b->private_data;
	struct ubx_timespec ts;
	int64_t now;
	int io_fault, cmd_fresh, cmd_bad, sent;
	size_t count = inf->n; /* frames to send */
	long got;

	ubx_gettime(&ts);
	now = ubx_ts_to_ns(&ts);
	inf->fb_new = 0;
	io_fault = rcan_receive(b, inf, now) != 0;
	if (io_fault) {
		int err = errno;

		if (inf->rx_errors++ % 1000 == 0)
			ubx_err(b, "%s: receive failed: %s (%lu times)", inf->ifname, strerrorname_np(err),
				inf->rx_errors);
		/* an interface that went down comes up error active (no
		 * error frame says so) */
		if (err == ENETDOWN)
			inf->bus = CAN_PDO_BUS_ACTIVE;
	}
	got = ubx_port_read_double(inf->p_cmd, inf->cmd_in, inf->n);
	if (got > 0) {
		int finite = 1;

		for (long i = 0; i < got; i++)
			finite = finite && isfinite(inf->cmd_in[i]);
		if (finite) {
			memcpy(inf->cmd, inf->cmd_in, (size_t)got * sizeof(double));
		} else {
			/* one bad value means a broken source: stop every joint */
			memset(inf->cmd, 0, sizeof(inf->cmd));
			if (!inf->bad_cmd && inf->bad_cmds++ % 1000 == 0)
				ubx_err(b, "cmd_jntvel not finite: every joint commanded zero (%lu times)",
					inf->bad_cmds);
		}
		inf->bad_cmd = !finite;
		inf->cmd_ns = now;
	}
	cmd_fresh = inf->cmd_ns != INT64_MIN && now - inf->cmd_ns <= inf->timeout_ns;
	/* a non-finite command held (until the next command or the watchdog)
	 * is a fault of every joint: each is commanded zero for it, and the
	 * status must say why (as robot_sim's 2 for a non-finite command) */
	cmd_bad = inf->bad_cmd && cmd_fresh;
	for (size_t i = 0; i < inf->n; i++) {
		struct rcan_joint *j = &inf->joint[i];
		double v = 0.0;

		if (io_fault || cmd_bad || inf->bus >= CAN_PDO_BUS_PASSIVE || j->emcy || j->malformed)
			inf->status[i] = RCAN_FAULT;
		else if (j->fb_ns == INT64_MIN || now - j->fb_ns > inf->timeout_ns)
			inf->status[i] = RCAN_STALE;
		else
			inf->status[i] = RCAN_OK;
		if (inf->status[i] == RCAN_OK && cmd_fresh) {
			v = can_pdo_limit(inf->cmd[i], j->vmax);
			if (v != inf->cmd[i])
				inf->status[i] = RCAN_VEL_CLAMPED;
		}
		/* a controller that rebooted (or came late) waits in pre-operational:
		 * start it again, once per timeout while it stays silent */
		if (inf->status[i] == RCAN_STALE && now - j->nmt_ns > inf->timeout_ns) {
			can_pdo_nmt(&inf->tx[count++], CAN_PDO_NMT_START, j->node);
			j->nmt_ns = now;
		}
		can_pdo_command(&inf->tx[i], j->node, can_pdo_to_counts(v, j->vel_scale));
		inf->out_pos[i] = can_pdo_from_counts(j->pos, j->pos_scale);
		inf->out_vel[i] = can_pdo_from_counts(j->vel, j->vel_scale);
	}
	sent = rcan_send(inf, count);
	if (sent < (int)count) {
		/* A full transmit queue (ENOBUFS, or a short count) drops this
		 * cycle's rest; the next cycle sends fresh commands anyway. */
		if (sent < 0 && sent != -ENOBUFS && sent != -EAGAIN) {
			if (inf->tx_errors++ % 1000 == 0)
				ubx_err(b, "%s: send failed: %s (%lu times)", inf->ifname,
					strerrorname_np(-sent), inf->tx_errors);
			for (size_t i = 0; i < inf->n; i++)
				inf->status[i] = RCAN_FAULT;
		} else if (inf->tx_dropped++ % 1000 == 0) {
			ubx_warn(b, "%s: transmit queue full, commands dropped (%lu cycles; raise txqueuelen)",
				inf->ifname, inf->tx_dropped);
		}
	}
	/* measurements only when one came: held ones re-published would look
	 * like a robot standing still downstream (kinematics, cart_trajgen's
	 * stale-pose stop); status goes out every step */
	if (inf->fb_new) {
		ubx_port_write_double(inf->p_pos, inf->out_pos, inf->n);
		ubx_port_write_double(inf->p_vel, inf->out_vel, inf->n);
	}
	ubx_port_write_int(inf->p_status, inf->status, inf->n);
}

/* Zero velocity to every joint, then NMT stop. Failures are logged (the
 * nodes then stop on their own watchdogs, docs/robot-can.md). */
static void rcan_stop(ubx_block_t *b)
{
	struct rcan_info *inf = b->private_data;
	int sent;

	for (size_t i = 0; i < inf->n; i++)
		can_pdo_command(&inf->tx[i], inf->joint[i].node, 0);
	sent = rcan_send(inf, inf->n);
	if (sent != (int)inf->n)
		ubx_err(b, "%s: stop: zero velocity not sent: %s", inf->ifname,
			sent < 0 ? strerror(-sent) : "transmit queue full");
	rcan_nmt_all(b, inf, CAN_PDO_NMT_STOP);
}

/* Closes the socket and frees the private data. Cannot fail. */
static void rcan_cleanup(ubx_block_t *b)
{
	struct rcan_info *inf = b->private_data;

	if (inf && inf->fd >= 0)
		close(inf->fd);
	blkcfg_free_private(b);
}

static const ubx_proto_t rcan_proto = {
	.name = "ubx/robot_can",
	.doc = "SocketCAN joint driver: velocity RPDOs out, position/velocity TPDOs in, stale/fault status "
	       "(docs/robot-can.md)",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = rcan_ports,
	.configs = rcan_configs,
	.init = rcan_init,
	.start = rcan_start,
	.step = rcan_step,
	.stop = rcan_stop,
	.cleanup = rcan_cleanup,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &rcan_proto);
}
