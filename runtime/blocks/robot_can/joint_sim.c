/* joint_sim.c: the motor controllers of the robot_can qemu test: answers NMT, integrates the commanded velocities, sends feedback TPDOs.
 *
 * usage: joint_sim IFACE NODE... (nodes 1..127). Each node is silent until
 * an NMT start (to it or to all, node 0) and sends no feedback again after
 * an NMT stop, as a CANopen node outside "operational" sends no PDOs. While
 * started, every 2 ms it integrates its last RPDO's velocity (counts/s)
 * into its position (counts) and sends a TPDO with both. Each NMT
 * transition is printed on stdout ("joint_sim: node 1 started").
 * SIGTERM or SIGINT only set a flag; the loop then exits 0. */
#include <errno.h>
#include <math.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>

#include "can_pdo.h"

enum { SIM_MAX_NODES = 16,
	SIM_PERIOD_MS = 2 };

struct sim_node {
	int id, started;
	double pos, vel; /* counts, counts/s */
};

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
	(void)sig;
	stop_requested = 1;
}

static double now_s(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

/* A raw socket on ifname receiving NMT and the nodes' RPDOs; exits 1 with
 * perror on failure (this is a test program's edge). */
static int sim_open(const char *ifname, const struct sim_node *nodes, int n)
{
	struct can_filter filter[SIM_MAX_NODES + 1];
	struct sockaddr_can addr = { .can_family = AF_CAN };
	int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);

	if (fd < 0) {
		perror("joint_sim: socket");
		exit(1);
	}
	addr.can_ifindex = (int)if_nametoindex(ifname);
	if (addr.can_ifindex == 0) {
		perror(ifname);
		exit(1);
	}
	filter[0].can_id = CAN_PDO_NMT_ID;
	for (int i = 0; i < n; i++)
		filter[i + 1].can_id = (canid_t)(CAN_PDO_RPDO1_BASE + nodes[i].id);
	for (int i = 0; i <= n; i++)
		filter[i].can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK;
	if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filter, (socklen_t)((size_t)(n + 1) * sizeof(filter[0]))) < 0 ||
		bind(fd, (struct sockaddr *)&addr, sizeof(addr)) < 0) {
		perror("joint_sim: filter/bind");
		exit(1);
	}
	return fd;
}

static void sim_frame(struct sim_node *nodes, int n, const struct can_frame *f)
{
	for (int i = 0; i < n; i++) {
		struct sim_node *s = &nodes[i];

		if (f->can_id == CAN_PDO_NMT_ID && f->len == 2 && (f->data[1] == 0 || f->data[1] == s->id)) {
			int start = f->data[0] == CAN_PDO_NMT_START;

			if (f->data[0] != CAN_PDO_NMT_START && f->data[0] != CAN_PDO_NMT_STOP)
				continue;
			if (start != s->started)
				printf("joint_sim: node %d %s\n", s->id, start ? "started" : "stopped");
			s->started = start;
			if (!start)
				s->vel = 0.0;
		} else if (f->can_id == (canid_t)(CAN_PDO_RPDO1_BASE + s->id) && f->len == CAN_PDO_RPDO_DLC &&
			s->started) {
			s->vel = (double)(int32_t)((uint32_t)f->data[0] | (uint32_t)f->data[1] << 8 |
				(uint32_t)f->data[2] << 16 | (uint32_t)f->data[3] << 24);
		}
	}
	fflush(stdout);
}

int main(int argc, char **argv)
{
	struct sim_node nodes[SIM_MAX_NODES];
	struct sigaction sa;
	double last, next;
	int n = argc - 2, fd;

	if (argc < 3 || n > SIM_MAX_NODES) {
		fprintf(stderr, "usage: joint_sim IFACE NODE... (at most %d nodes)\n", SIM_MAX_NODES);
		return 2;
	}
	for (int i = 0; i < n; i++) {
		nodes[i] = (struct sim_node){ .id = atoi(argv[i + 2]) };
		if (nodes[i].id < CAN_PDO_NODE_MIN || nodes[i].id > CAN_PDO_NODE_MAX) {
			fprintf(stderr, "joint_sim: node id %s outside 1..127\n", argv[i + 2]);
			return 2;
		}
	}
	memset(&sa, 0, sizeof(sa));
	sa.sa_handler = on_signal;
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGINT, &sa, NULL);
	fd = sim_open(argv[1], nodes, n);
	printf("joint_sim: %d nodes on %s\n", n, argv[1]);
	fflush(stdout);
	last = next = now_s();
	while (!stop_requested) {
		struct pollfd pfd = { .fd = fd, .events = POLLIN };
		int wait_ms = (int)ceil((next - now_s()) * 1000.0);
		double t;

		if (poll(&pfd, 1, wait_ms > 0 ? wait_ms : 0) > 0) {
			struct can_frame f;

			if (read(fd, &f, sizeof(f)) == (ssize_t)sizeof(f))
				sim_frame(nodes, n, &f);
		}
		t = now_s();
		if (t < next)
			continue;
		for (int i = 0; i < n; i++) {
			struct can_frame f;

			if (!nodes[i].started)
				continue;
			nodes[i].pos += nodes[i].vel * (t - last);
			can_pdo_feedback(&f, nodes[i].id, (int32_t)lround(nodes[i].pos), (int32_t)nodes[i].vel);
			/* a full queue or an interface set down (the test does) loses the frame */
			if (write(fd, &f, sizeof(f)) < 0 && errno != ENOBUFS && errno != EAGAIN && errno != ENETDOWN) {
				perror("joint_sim: write");
				return 1;
			}
		}
		last = t;
		next = t + SIM_PERIOD_MS * 1e-3;
	}
	close(fd);
	return 0;
}
