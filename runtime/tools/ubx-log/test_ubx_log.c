/* test_ubx_log.c: ubx-log against the real log ring of a node in this
 * process: dump, follow (new messages appear), clean exit on SIGINT, and
 * an unknown node refused. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"

/* Reads lines from f until one contains needle; 0 at EOF. */
static int wait_line(FILE *f, const char *needle)
{
	char line[1024];

	while (fgets(line, sizeof(line), f))
		if (strstr(line, needle))
			return 1;
	return 0;
}

static void test_dump(const char *node)
{
	char cmd[512];
	FILE *p;

	snprintf(cmd, sizeof(cmd), "%s -d %s", UBX_LOG_BIN, node);
	p = popen(cmd, "r");
	CHECK(p);
	CHECK(wait_line(p, "ERR    blk: first message 1"));
	CHECK(wait_line(p, "WARN   blk: second message 2"));
	CHECK(pclose(p) == 0);
	snprintf(cmd, sizeof(cmd), "%s -d no-such-node-%d 2>/dev/null", UBX_LOG_BIN, (int)getpid());
	p = popen(cmd, "r");
	CHECK(p && !wait_line(p, "message"));
	CHECK(WEXITSTATUS(pclose(p)) == 1);
	/* Without a node: the list, which has ours as running. */
	snprintf(cmd, sizeof(cmd), "%s", UBX_LOG_BIN);
	p = popen(cmd, "r");
	CHECK(p && wait_line(p, node));
	CHECK(pclose(p) == 0);
}

static void test_follow_and_sigint(ubx_node_t *nd)
{
	int out[2], status;
	pid_t pid;
	FILE *f;

	CHECK(pipe(out) == 0);
	pid = fork();
	CHECK(pid >= 0);
	if (pid == 0) {
		dup2(out[1], STDOUT_FILENO);
		close(out[0]);
		close(out[1]);
		execl(UBX_LOG_BIN, UBX_LOG_BIN, ubx_node_name(nd), (char *)NULL);
		_exit(127);
	}
	close(out[1]);
	f = fdopen(out[0], "r");
	CHECK(f);
	CHECK(wait_line(f, "second message 2")); /* the history first */
	ubx_log(nd, UBX_LOGLEVEL_NOTICE, "blk", "while following %d", 3);
	CHECK(wait_line(f, "NOTICE blk: while following 3"));
	CHECK(kill(pid, SIGINT) == 0);
	CHECK(waitpid(pid, &status, 0) == pid);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
	fclose(f);
}

/* Following a node whose process then exits: its messages, then a note,
 * then ubx-log exits 0 by itself. */
static void test_node_exit(void)
{
	int to_child[2], from_child[2], out[2], status;
	char shm[128] = { 0 }, go;
	pid_t node_pid, log_pid;
	FILE *f;

	CHECK(pipe(to_child) == 0 && pipe(from_child) == 0 && pipe(out) == 0);
	node_pid = fork();
	CHECK(node_pid >= 0);
	if (node_pid == 0) {
		char name[64];
		ubx_node_t *nd;
		int err;

		snprintf(name, sizeof(name), "ubxlogexit-%d", (int)getpid());
		nd = ubx_node_create(name, &err);
		if (!nd)
			_exit(1);
		ubx_log(nd, UBX_LOGLEVEL_ERR, "child", "last words");
		if (write(from_child[1], ubx_node_log_shm(nd), strlen(ubx_node_log_shm(nd))) < 0 ||
			read(to_child[0], &go, 1) != 1)
			_exit(1);
		ubx_node_destroy(nd);
		_exit(0);
	}
	CHECK(read(from_child[0], shm, sizeof(shm) - 1) > 0);
	log_pid = fork();
	CHECK(log_pid >= 0);
	if (log_pid == 0) {
		dup2(out[1], STDOUT_FILENO);
		close(out[0]);
		execl(UBX_LOG_BIN, UBX_LOG_BIN, shm, (char *)NULL);
		_exit(127);
	}
	close(out[1]);
	f = fdopen(out[0], "r");
	CHECK(f && wait_line(f, "child: last words"));
	CHECK(write(to_child[1], "x", 1) == 1);
	CHECK(waitpid(node_pid, &status, 0) == node_pid && WIFEXITED(status) && WEXITSTATUS(status) == 0);
	CHECK(wait_line(f, "has exited"));
	CHECK(waitpid(log_pid, &status, 0) == log_pid && WIFEXITED(status) && WEXITSTATUS(status) == 0);
	fclose(f);
}

/* A process that dies without destroying its node leaves a stale ring:
 * listed as exited, removed by -clean. */
static void test_clean(void)
{
	char name[64], shm[128], cmd[512];
	ubx_log_ring_t *r;
	int status, err;
	pid_t pid;
	FILE *p;

	snprintf(name, sizeof(name), "ubxlogstale-%d", (int)getpid());
	pid = fork();
	CHECK(pid >= 0);
	if (pid == 0)
		_exit(ubx_node_create(name, &err) ? 0 : 1); /* no destroy: the ring stays */
	CHECK(waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0);
	snprintf(shm, sizeof(shm), "/ubx-log-%s", name);
	r = ubx_log_ring_open(shm, &err);
	CHECK(r && !ubx_log_ring_alive(r));
	ubx_log_ring_close(r);
	snprintf(cmd, sizeof(cmd), "%s -clean", UBX_LOG_BIN);
	p = popen(cmd, "r");
	CHECK(p && wait_line(p, shm));
	CHECK(pclose(p) == 0);
	CHECK(ubx_log_ring_open(shm, &err) == NULL && err == UBX_ENOENT);
}

int main(void)
{
	char name[64];
	ubx_node_t *nd;
	int err;

	alarm(60); /* a hung ubx-log fails the test instead of blocking it */
	snprintf(name, sizeof(name), "ubxlogtest-%d", (int)getpid());
	nd = ubx_node_create(name, &err);
	CHECK(nd);
	CHECK(strcmp(ubx_node_log_shm(nd), "") != 0);
	ubx_log(nd, UBX_LOGLEVEL_ERR, "blk", "first message %d", 1);
	ubx_log(nd, UBX_LOGLEVEL_WARN, "blk", "second message %d", 2);
	test_dump(name);
	test_follow_and_sigint(nd);
	test_clean();
	test_node_exit();
	ubx_node_destroy(nd);
	return 0;
}
