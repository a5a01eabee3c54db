/* test_steppath.c: the step path of the core (ubx_port_write/read through
 * iblocks, ubx_cblock_step, ubx_log, ubx_block_log, ubx_gettime) makes no
 * allocation, counted by replacing malloc in this program, and no system
 * call, proved in a child that runs it under a seccomp filter trapping
 * every system call but write and exit_group (the trap names the call).
 * Not built with the sanitizers, which replace malloc themselves. */
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "steppath.h"
#include "testutil.h"

struct chain {
	ubx_node_t *nd;
	ubx_block_t *mid;
	ubx_port_t *src_out, *dst_in;
};

/* src.out -> a -> mid (out = gain * in) -> b -> dst.in, all active. */
static struct chain chain_new(void)
{
	struct chain c;
	const char *dbl = "double";
	const double gain = 2;
	ubx_block_t *b[5];
	const char *names[5] = { "src", "mid", "dst", "a", "b" };
	int i, err;

	c.nd = test_node("steppath", 1);
	for (i = 0; i < 5; i++) {
		b[i] = ubx_block_create(c.nd, i < 3 ? "test/cblock" : "test/buffer", names[i], &err);
		CHECK(b[i]);
		if (i < 3)
			CHECK_RET(c.nd, ubx_config_set(b[i], "gain", &gain, 1), UBX_OK);
		else
			CHECK_RET(c.nd, ubx_config_set(b[i], "type_name", dbl, strlen(dbl)), UBX_OK);
	}
	CHECK_RET(c.nd, ubx_ports_connect(ubx_port_get(b[0], "out"), ubx_port_get(b[1], "in"), b[3]), UBX_OK);
	CHECK_RET(c.nd, ubx_ports_connect(ubx_port_get(b[1], "out"), ubx_port_get(b[2], "in"), b[4]), UBX_OK);
	for (i = 4; i >= 0; i--) {
		CHECK_RET(c.nd, ubx_block_init(b[i]), UBX_OK);
		CHECK_RET(c.nd, ubx_block_start(b[i]), UBX_OK);
	}
	c.mid = b[1];
	c.src_out = ubx_port_get(b[0], "out");
	c.dst_in = ubx_port_get(b[2], "in");
	return c;
}

/* One cycle of everything the step path may call; 0 when the value came
 * through the chain. */
static int cycle(const struct chain *c, int i)
{
	struct ubx_timespec ts;
	double v = i, r = 0;

	ubx_gettime(&ts);
	ubx_port_write(c->src_out, &v, 1);
	if (ubx_cblock_step(c->mid) != UBX_OK)
		return 1;
	if (ubx_port_read(c->dst_in, &r, 1) != 1 || r != 2.0 * i)
		return 1;
	ubx_log(c->nd, UBX_LOGLEVEL_INFO, "steppath", "cycle %d at %lld ns, %f", i,
		(long long)ubx_ts_to_ns(&ts), r);
	ubx_info(c->mid, "cycle %d", i);
	return 0;
}

static void test_no_allocation(const struct chain *c)
{

	long n;
	int i;

	CHECK(cycle(c, 0) == 0); /* warm-up: lazy symbol binding, stdio locale */
	steppath_count_begin();
	for (i = 1; i <= 2000; i++)
		CHECK(cycle(c, i) == 0);
	n = steppath_count_end();
	if (n != 0) {
		fprintf(stderr, "step path allocated %ld times in 2000 cycles\n", n);
		exit(1);
	}
	/* The counter itself works: the malloc and the free (volatile:
	 * compilers may elide a malloc whose result is unused). */
	steppath_count_begin();
	{
		void *volatile probe = malloc(16);

		free(probe);
	}
	CHECK(steppath_count_end() == 2);
}

static void test_no_system_call(const struct chain *c)
{
	int fds[2], status, i;
	char res = 0;
	pid_t pid;

	CHECK(pipe(fds) == 0);
	pid = fork();
	CHECK(pid >= 0);
	if (pid == 0) {
		char ok = 'y';

		close(fds[0]);
		if (cycle(c, 0) != 0) /* warm-up outside the filter */
			_exit(2);
		if (steppath_forbid_syscalls(NULL) != 0) /* all but write, exit */
			_exit(3);
		for (i = 1; i <= 2000; i++)
			if (cycle(c, i) != 0)
				ok = 'n';
		if (write(fds[1], &ok, 1) != 1)
			ok = 'n';
		_exit(0);
	}
	close(fds[1]);
	CHECK(waitpid(pid, &status, 0) == pid);
	CHECK(WIFEXITED(status));
	if (WEXITSTATUS(status) == STEPPATH_TRAPPED)
		exit(1); /* the child said which call */
	CHECK(WEXITSTATUS(status) == 0);
	CHECK(read(fds[0], &res, 1) == 1 && res == 'y');
	close(fds[0]);
}

int main(void)
{
	struct chain c = chain_new();

	test_no_allocation(&c);
	test_no_system_call(&c);
	ubx_node_destroy(c.nd);
	return 0;
}
