/* test_steppath.c: the step path of the core (ubx_port_write/read through
 * iblocks, ubx_cblock_step, ubx_log, ubx_block_log, ubx_gettime) makes no
 * allocation, counted by replacing malloc in this program, and no system
 * call, proved in a child that runs it under a seccomp filter trapping
 * every system call but write and exit_group (the trap names the call).
 * Not built with the sanitizers, which replace malloc themselves. */
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <signal.h>
#include <stdatomic.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"

extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *ptr, size_t size);
extern void *__libc_memalign(size_t align, size_t size);
extern void __libc_free(void *ptr);

static atomic_int counting;
static atomic_long allocations;

static void count(void)
{
	if (atomic_load_explicit(&counting, memory_order_relaxed))
		atomic_fetch_add_explicit(&allocations, 1, memory_order_relaxed);
}

/* The allocator entry points of this process, counting while asked to. */
void *malloc(size_t size);
void *calloc(size_t n, size_t size);
void *realloc(void *ptr, size_t size);
void *aligned_alloc(size_t align, size_t size);
int posix_memalign(void **out, size_t align, size_t size);
void free(void *ptr);

void *malloc(size_t size)
{
	count();
	return __libc_malloc(size);
}

void *calloc(size_t n, size_t size)
{
	count();
	return __libc_calloc(n, size);
}

void *realloc(void *ptr, size_t size)
{
	count();
	return __libc_realloc(ptr, size);
}

void *aligned_alloc(size_t align, size_t size)
{
	count();
	return __libc_memalign(align, size);
}

int posix_memalign(void **out, size_t align, size_t size)
{
	count();
	*out = __libc_memalign(align, size);
	return *out ? 0 : 12;
}

void free(void *ptr)
{
	__libc_free(ptr);
}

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
	int i;

	CHECK(cycle(c, 0) == 0); /* warm-up: lazy symbol binding, stdio locale */
	atomic_store(&allocations, 0);
	atomic_store(&counting, 1);
	for (i = 1; i <= 2000; i++)
		CHECK(cycle(c, i) == 0);
	atomic_store(&counting, 0);
	if (atomic_load(&allocations) != 0) {
		fprintf(stderr, "step path allocated %ld times in 2000 cycles\n", atomic_load(&allocations));
		exit(1);
	}
	/* The counter itself works (volatile: compilers may elide a malloc
	 * whose result is unused). */
	atomic_store(&counting, 1);
	{
		void *volatile probe = malloc(16);

		free(probe);
	}
	atomic_store(&counting, 0);
	CHECK(atomic_load(&allocations) == 1);
}

/* In the child: reports the system call the step path made and exits. */
static void on_sigsys(int sig, siginfo_t *si, void *uc)
{
	char msg[80];
	int n = snprintf(msg, sizeof(msg), "the step path made system call %d\n", si->si_syscall);

	(void)sig;
	(void)uc;
	if (write(STDERR_FILENO, msg, (size_t)n) < 0)
		_exit(6);
	_exit(5);
}

/* Traps every system call but write, exit_group and rt_sigreturn. */
static int forbid_system_calls(void)
{
	static struct sock_filter filter[] = {
		BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)),
		BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_write, 3, 0),
		BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_exit_group, 2, 0),
		BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_rt_sigreturn, 1, 0),
		BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_TRAP),
		BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
	};
	struct sock_fprog prog = { sizeof(filter) / sizeof(filter[0]), filter };
	struct sigaction sa;

	memset(&sa, 0, sizeof(sa));
	sa.sa_sigaction = on_sigsys;
	sa.sa_flags = SA_SIGINFO;
	if (sigaction(SIGSYS, &sa, NULL) != 0 || prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0)
		return -1;
	return prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &prog);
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
		if (forbid_system_calls() != 0)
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
	if (WEXITSTATUS(status) == 5)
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
