/* test_robot_can_steppath.c: ubx/robot_can's step makes no allocation and no system call but what docs/robot-can.md allows, against a real vcan.
 *
 * Allowed, and nothing more: recvmmsg and sendmmsg on the driver's own
 * socket, with flags MSG_DONTWAIT exactly, at most RCAN_RECV_BATCH (32)
 * frames per recvmmsg and 2 * num_joints per sendmmsg (commands, and NMT
 * starts for stale joints); at most 2 recvmmsg and
 * exactly 1 sendmmsg per step. A forked child steps the driver under a
 * seccomp filter that traps every other call (and these with other
 * arguments; common/steppath.c installs it and names a trapped call), while
 * the allocator (common/steppath.c) and this program's recvmmsg/sendmmsg
 * (interposed: the program exports them) count. Needs vcan0 up and
 * joint_sim answering nodes 1 and 2 (test_qemu.sh runs it in the guest).
 * The busy-waiting child shares the guest's CPU with joint_sim, so feedback
 * may be late, the more so on a loaded host: the child steps until it has
 * seen events, not for a time: at least MIN_STEPS steps and then until
 * FEEDBACK_MIN steps brought positions and FEEDBACK_MIN had both joints
 * fresh (bounded by LIMIT_S seconds only for a run where they never come).
 * A backlog of 3 batches queued before the first step makes the driver meet
 * its bound of 2 recvmmsg calls (the rest waits for the next step).
 * usage: test_robot_can_steppath IFACE */
#include <dirent.h>
#include <net/if.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <math.h>

#include "../common/blocktest.h"
#include "../common/steppath.h"
#include "can_pdo.h"

enum { JOINTS = 2,
	MIN_STEPS = 1000,
	BAD_STEP = MIN_STEPS / 2, /* the step given a command that is not finite */
	FEEDBACK_MIN = 200,
	LIMIT_S = 60,
	RECV_BATCH = 32,
	RECV_CALLS = 2,
	BACKLOG = 3 * RECV_BATCH };

static volatile int counting;
static volatile unsigned long recv_calls, send_calls;

/* The driver's calls land here first (ENABLE_EXPORTS), are counted, and go
 * to the kernel as the same system calls, which the filter then checks. */
int recvmmsg(int fd, struct mmsghdr *vec, unsigned int vlen, int flags, struct timespec *timeout)
{
	recv_calls += counting;
	return (int)syscall(SYS_recvmmsg, fd, vec, vlen, flags, timeout);
}

int sendmmsg(int fd, struct mmsghdr *vec, unsigned int vlen, int flags)
{
	send_calls += counting;
	return (int)syscall(SYS_sendmmsg, fd, vec, vlen, flags);
}

/* The one socket this process has open: the driver's. Exits when there is
 * not exactly one. */
static int driver_socket(void)
{
	DIR *d = opendir("/proc/self/fd");
	struct dirent *e;
	int fd = -1, count = 0;

	BT_CHECK(d);
	while ((e = readdir(d))) {
		char path[300], link[64];
		ssize_t n;

		snprintf(path, sizeof(path), "/proc/self/fd/%s", e->d_name);
		n = readlink(path, link, sizeof(link) - 1);
		if (n > 0 && (link[n] = 0, strncmp(link, "socket:", 7) == 0)) {
			fd = atoi(e->d_name);
			count++;
		}
	}
	closedir(d);
	BT_CHECK(count == 1);
	return fd;
}

#define ARG_LO(i) (offsetof(struct seccomp_data, args) + (i) * sizeof(__u64)) /* x86-64: low half first */

/* Traps everything but write, exit_group, rt_sigreturn and the driver's
 * two calls with exactly the allowed arguments (jump offsets: see the
 * numbered instructions). */
static int allow_only_driver_io(int fd)
{
	struct sock_filter filter[] = {
		/* 0 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)),
		/* 1 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_write, 18, 0),
		/* 2 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_exit_group, 17, 0),
		/* 3 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_rt_sigreturn, 16, 0),
		/* 4 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_recvmmsg, 0, 6),
		/* 5 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LO(0)),
		/* 6 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, (__u32)fd, 0, 12),
		/* 7 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LO(3)),
		/* 8 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, MSG_DONTWAIT, 0, 10),
		/* 9 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LO(2)),
		/* 10 */ BPF_JUMP(BPF_JMP | BPF_JGT | BPF_K, RECV_BATCH, 8, 9),
		/* 11 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)),
		/* 12 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_sendmmsg, 0, 6),
		/* 13 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LO(0)),
		/* 14 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, (__u32)fd, 0, 4),
		/* 15 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LO(3)),
		/* 16 */ BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, MSG_DONTWAIT, 0, 2),
		/* 17 */ BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LO(2)),
		/* 18 */ BPF_JUMP(BPF_JMP | BPF_JGT | BPF_K, 2 * JOINTS, 0, 1),
		/* 19 */ BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_TRAP),
		/* 20 */ BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
	};
	struct sock_fprog prog = { sizeof(filter) / sizeof(filter[0]), filter };

	return steppath_forbid_syscalls(&prog);
}

/* Queues BACKLOG feedback frames (position and velocity 0, where joint_sim
 * starts) in the driver's socket through a socket of our own, so that its
 * first step finds more than RECV_CALLS full batches: the bound is met and
 * must hold. */
static void queue_backlog(const char *ifname)
{
	struct sockaddr_can addr = { .can_family = AF_CAN };
	int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);

	BT_CHECK(fd >= 0);
	addr.can_ifindex = (int)if_nametoindex(ifname);
	BT_CHECK(bind(fd, (struct sockaddr *)&addr, sizeof(addr)) == 0);
	for (int k = 0; k < BACKLOG; k++) {
		struct can_frame f;

		can_pdo_feedback(&f, 1 + k % JOINTS, 0, 0);
		BT_CHECK(write(fd, &f, sizeof(f)) == (ssize_t)sizeof(f));
	}
	/* the controller's error frames, so that their handling (and its
	 * log messages) runs under the filter too: bus-off, then restarted */
	for (int k = 0; k < 2; k++) {
		struct can_frame f;

		memset(&f, 0, sizeof(f));
		f.can_id = CAN_ERR_FLAG | (k ? CAN_ERR_RESTARTED : CAN_ERR_BUSOFF);
		f.len = CAN_ERR_DLC;
		BT_CHECK(write(fd, &f, sizeof(f)) == (ssize_t)sizeof(f));
	}
	close(fd);
}

struct result {
	long allocs;
	long steps;
	unsigned long sends, max_recv_per_step, bad_send_steps;
	long ok_steps;            /* steps after which both joints were status 0 */
	long pos_steps;           /* steps that wrote positions (new feedback) */
	double pos_first[JOINTS]; /* the first positions written */
	double pos_last[JOINTS];
};

/* Busy-waits about 1 ms on the vDSO clock (no system call): the joints
 * move and answer between steps. */
static void spin_1ms(void)
{
	struct ubx_timespec t0, t;

	ubx_gettime(&t0);
	do
		ubx_gettime(&t);
	while (ubx_ts_to_ns(&t) - ubx_ts_to_ns(&t0) < 1000000);
}

static void child_steps(ubx_block_t *drv, ubx_block_t *cmd, ubx_block_t *pos, ubx_block_t *st, int fd,
	int out)
{
	static const double vel[JOINTS] = { 0.5, -1.0 }, bad[JOINTS] = { NAN, -1.0 };
	struct result r = { 0 };
	struct ubx_timespec t0, t;
	int have_first = 0;

	if (allow_only_driver_io(fd) != 0)
		_exit(3);
	steppath_count_begin();
	counting = 1;
	ubx_gettime(&t0);
	for (long s = 0;; s++) {
		double p[JOINTS];
		int status[JOINTS];

		ubx_gettime(&t);
		if (s >= MIN_STEPS && ((r.pos_steps >= FEEDBACK_MIN && r.ok_steps >= FEEDBACK_MIN) || ubx_ts_to_ns(&t) - ubx_ts_to_ns(&t0) > LIMIT_S * 1000000000LL))
			break;
		r.steps++;
		recv_calls = send_calls = 0;
		/* one command that is not finite: its handling and log as well */
		bt_buffer_write(cmd, "double", s == BAD_STEP ? bad : vel, JOINTS);
		ubx_cblock_step(drv);
		if (recv_calls > r.max_recv_per_step)
			r.max_recv_per_step = recv_calls;
		r.sends += send_calls;
		r.bad_send_steps += send_calls != 1;
		/* positions come only in steps with new feedback (joint_sim
		 * sends every 2 ms), the status in every step */
		if (bt_buffer_read(pos, "double", p, JOINTS) == JOINTS) {
			memcpy(r.pos_last, p, sizeof(p));
			r.pos_steps++;
			if (!have_first)
				memcpy(r.pos_first, p, sizeof(p));
			have_first = 1;
		}
		if (bt_buffer_read(st, "int", status, JOINTS) == JOINTS && status[0] == 0 && status[1] == 0)
			r.ok_steps++;
		spin_1ms();
	}
	counting = 0;
	r.allocs = steppath_count_end();
	if (write(out, &r, sizeof(r)) != sizeof(r))
		_exit(4);
	_exit(0);
}

int main(int argc, char **argv)
{
	static const char *const modules[] = { "robot_can", NULL };
	ubx_node_t *nd = bt_node(modules);
	ubx_block_t *drv = bt_block(nd, "ubx/robot_can", "drv");
	ubx_block_t *cmd = bt_buffer(nd, "cmd", "double", JOINTS, 1);
	ubx_block_t *pos = bt_buffer(nd, "pos", "double", JOINTS, 1);
	ubx_block_t *st = bt_buffer(nd, "st", "int", JOINTS, 1);
	struct result r;
	int fds[2], status, fd;
	pid_t child;

	if (argc != 2) {
		fprintf(stderr, "usage: test_robot_can_steppath IFACE\n");
		return 2;
	}
	bt_set_str(drv, "interface", argv[1]);
	bt_set_int(drv, "num_joints", JOINTS);
	bt_set_int(drv, "timeout_ms", 100);
	bt_connect(drv, "cmd_jntvel", cmd);
	bt_connect(drv, "msr_jntpos", pos);
	bt_connect(drv, "status", st);
	bt_run(drv);
	fd = driver_socket();
	ubx_cblock_step(drv); /* warm-up outside the filter: lazy binding */
	queue_backlog(argv[1]);
	BT_CHECK(pipe(fds) == 0);
	fflush(NULL);
	child = fork();
	BT_CHECK(child >= 0);
	if (child == 0)
		child_steps(drv, cmd, pos, st, fd, fds[1]);
	close(fds[1]);
	BT_CHECK(waitpid(child, &status, 0) == child);
	if (WIFEXITED(status) && WEXITSTATUS(status) == STEPPATH_TRAPPED)
		bt_fail(__FILE__, __LINE__, "a forbidden system call on the step path (see above)");
	BT_CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
	BT_CHECK(read(fds[0], &r, sizeof(r)) == sizeof(r));
	close(fds[0]);
	printf("steppath: %ld steps, %ld allocations, %lu sendmmsg, at most %lu recvmmsg per step, "
	       "%ld steps ok, %ld with positions, pos %.4f %.4f -> %.4f %.4f\n",
		r.steps, r.allocs, r.sends, r.max_recv_per_step, r.ok_steps, r.pos_steps, r.pos_first[0],
		r.pos_first[1], r.pos_last[0], r.pos_last[1]);
	if (r.allocs)
		bt_fail(__FILE__, __LINE__, "%ld allocator calls in %ld steps", r.allocs, r.steps);
	BT_CHECK(r.sends == (unsigned long)r.steps && r.bad_send_steps == 0);
	BT_CHECK(r.max_recv_per_step == RECV_CALLS); /* the backlog met the bound */
	/* the driver really talked to the joints: feedback came, and moved
	 * the way the commands said */
	BT_CHECK(r.ok_steps >= FEEDBACK_MIN);
	BT_CHECK(r.pos_steps >= FEEDBACK_MIN);
	BT_CHECK(r.pos_last[0] > r.pos_first[0] && r.pos_last[1] < r.pos_first[1]);
	BT_CHECK(bt_log_contains(nd, "controller bus-off"));
	BT_OK(ubx_block_stop(drv));
	ubx_node_destroy(nd);
	return 0;
}
