/* ubx-log.c: follows the log ring of a running node (POSIX shared memory
 * /ubx-log-NODE). Without NODE it lists the rings there are; when NODE
 * matches several live rings it lists those and fails. Stops on
 * SIGINT/SIGTERM, or when the node's process has exited and its last
 * messages are printed. */
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

#include <ubx/ubx.h>

#define SHM_DIR "/dev/shm"
#define RING_PREFIX "ubx-log-"
#define POLL_NS 20000000L /* 20 ms between drains when idle */

static volatile sig_atomic_t stop_requested;

/* Only sets the flag: the main loop notices it within one poll period. */
static void on_signal(int sig)
{
	(void)sig;
	stop_requested = 1;
}

static void usage(FILE *out)
{
	fprintf(out, "usage: ubx-log [-d] [NODE] | ubx-log -clean\n"
		     "  Follows the log of node NODE (a node name or a shm name like\n"
		     "  /ubx-log-robot). Without NODE: lists the log rings.\n"
		     "  -d      print what the ring holds and exit, do not follow\n"
		     "  -clean  remove the rings of nodes whose process has exited\n");
}

static const char *level_name(int level)
{
	static const char *const names[] = { "EMERG", "ALERT", "CRIT", "ERR", "WARN", "NOTICE", "INFO", "DEBUG" };

	return level >= 0 && level < (int)(sizeof(names) / sizeof(names[0])) ? names[level] : "?";
}

static void print_msg(void *ctx, int level, const char *src, const char *msg, const struct ubx_timespec *ts)
{
	time_t sec = (time_t)ts->sec;
	struct tm tm;
	char when[32];

	(void)ctx;
	localtime_r(&sec, &tm);
	strftime(when, sizeof(when), "%Y-%m-%d %H:%M:%S", &tm);
	printf("%s.%06ld %-6s %s: %s\n", when, (long)(ts->nsec / 1000), level_name(level), src, msg);
}

struct ring_entry {
	char shm[300];
	char node[64];
	int alive;
};

/* Every log ring in /dev/shm, optionally only those of node `want`. Returns
 * how many were found (at most max). */
static size_t list_rings(const char *want, struct ring_entry *out, size_t max)
{
	DIR *dir = opendir(SHM_DIR);
	struct dirent *e;
	size_t n = 0;

	while (dir && (e = readdir(dir)) && n < max) {
		ubx_log_ring_t *r;
		char shm[300];
		int err;

		if (strncmp(e->d_name, RING_PREFIX, strlen(RING_PREFIX)) != 0)
			continue;
		snprintf(shm, sizeof(shm), "/%s", e->d_name);
		r = ubx_log_ring_open(shm, &err);
		if (!r)
			continue;
		if (!want || strcmp(ubx_log_ring_node(r), want) == 0) {
			snprintf(out[n].shm, sizeof(out[n].shm), "%s", shm);
			snprintf(out[n].node, sizeof(out[n].node), "%s", ubx_log_ring_node(r));
			out[n].alive = ubx_log_ring_alive(r);
			n++;
		}
		ubx_log_ring_close(r);
	}
	if (dir)
		closedir(dir);
	return n;
}

static void print_rings(FILE *out, const struct ring_entry *rings, size_t n)
{
	size_t i;

	fprintf(out, "%-32s %-24s %s\n", "NODE", "RING", "STATE");
	for (i = 0; i < n; i++)
		fprintf(out, "%-32s %-24s %s\n", rings[i].node, rings[i].shm, rings[i].alive ? "running" : "exited");
}

/* Unlinks every ring whose creator has exited (a crashed process leaves
 * its ring behind). Returns 1 if one could not be removed. */
static int clean_rings(struct ring_entry *rings, size_t max)
{
	size_t n = list_rings(NULL, rings, max), i;
	int status = 0;

	for (i = 0; i < n; i++) {
		if (rings[i].alive)
			continue;
		if (shm_unlink(rings[i].shm) == 0) {
			printf("removed %s (node %s)\n", rings[i].shm, rings[i].node);
		} else {
			fprintf(stderr, "ubx-log: %s: %s\n", rings[i].shm, strerror(errno));
			status = 1;
		}
	}
	return status;
}

/* The one ring to follow for node `want`, preferring live ones. Prints
 * the rings there are and returns NULL when there is none or several. */
static const struct ring_entry *pick_ring(const char *want, struct ring_entry *rings, size_t max)
{
	size_t n = list_rings(want, rings, max), i, live = 0, pick = 0;

	for (i = 0; i < n; i++)
		if (rings[i].alive) {
			live++;
			pick = i;
		}
	if (n == 1)
		return &rings[0];
	if (live == 1)
		return &rings[pick];
	if (n == 0) {
		fprintf(stderr, "ubx-log: no log ring of node %s in " SHM_DIR "\n", want);
		n = list_rings(NULL, rings, max);
		if (n > 0)
			print_rings(stderr, rings, n);
		return NULL;
	}
	fprintf(stderr, "ubx-log: %zu rings match; name one (a shm name selects exactly):\n", n);
	print_rings(stderr, rings, n);
	return NULL;
}

/* Drains r until asked to stop, or until its node has exited and nothing
 * is left. Reports drops as they happen. */
static void follow(ubx_log_ring_t *r, int once)
{
	const struct timespec idle = { 0, POLL_NS };
	unsigned long dropped = 0;

	for (;;) {
		int alive = ubx_log_ring_alive(r);
		size_t n = ubx_log_ring_drain(r, print_msg, NULL);

		if (ubx_log_ring_dropped(r) != dropped) {
			printf("ubx-log: %lu messages dropped\n", ubx_log_ring_dropped(r) - dropped);
			dropped = ubx_log_ring_dropped(r);
		}
		fflush(stdout);
		if (once || stop_requested)
			return;
		if (n == 0 && !alive) {
			printf("ubx-log: node %s has exited\n", ubx_log_ring_node(r));
			return;
		}
		if (n == 0)
			nanosleep(&idle, NULL);
	}
}

int main(int argc, char **argv)
{
	static struct ring_entry rings[256];
	const struct ring_entry *ring;
	const char *want = NULL;
	struct sigaction sa;
	ubx_log_ring_t *r;
	int once = 0, i, err;

	for (i = 1; i < argc; i++) {
		if (strcmp(argv[i], "-d") == 0) {
			once = 1;
		} else if (strcmp(argv[i], "-clean") == 0) {
			return clean_rings(rings, sizeof(rings) / sizeof(rings[0]));
		} else if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
			usage(stdout);
			return 0;
		} else if (argv[i][0] == '-' || want) {
			fprintf(stderr, "ubx-log: unexpected argument '%s'\n", argv[i]);
			usage(stderr);
			return 1;
		} else {
			want = argv[i];
		}
	}
	if (!want) {
		size_t n = list_rings(NULL, rings, sizeof(rings) / sizeof(rings[0]));

		if (n == 0)
			printf("ubx-log: no log rings in " SHM_DIR "\n");
		else
			print_rings(stdout, rings, n);
		return 0;
	}
	if (want[0] == '/') {
		r = ubx_log_ring_open(want, &err);
	} else {
		ring = pick_ring(want, rings, sizeof(rings) / sizeof(rings[0]));
		if (!ring)
			return 1;
		r = ubx_log_ring_open(ring->shm, &err);
	}
	if (!r) {
		fprintf(stderr, "ubx-log: %s: %s\n", want, ubx_strerror(err));
		return 1;
	}
	memset(&sa, 0, sizeof(sa));
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	follow(r, once);
	ubx_log_ring_close(r);
	return 0;
}
