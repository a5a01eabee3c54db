/* steppath.c: helpers of the step-path tests of blocks: allocator counting (interposed) and a seccomp trap. */
#include "steppath.h"

#include <linux/seccomp.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

/* glibc's allocator under the names it exports for interposers. */
extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *ptr, size_t size);
extern void *__libc_memalign(size_t align, size_t size);
extern void __libc_free(void *ptr);

static atomic_int counting;
static atomic_long calls;

static void steppath_count(void)
{
	if (atomic_load_explicit(&counting, memory_order_relaxed))
		atomic_fetch_add_explicit(&calls, 1, memory_order_relaxed);
}

void steppath_count_begin(void)
{
	atomic_store(&calls, 0);
	atomic_store(&counting, 1);
}

long steppath_count_end(void)
{
	atomic_store(&counting, 0);
	return atomic_load(&calls);
}

/* The allocator entry points of the process. */
void *malloc(size_t size);
void *calloc(size_t n, size_t size);
void *realloc(void *ptr, size_t size);
void *aligned_alloc(size_t align, size_t size);
int posix_memalign(void **out, size_t align, size_t size);
void free(void *ptr);

void *malloc(size_t size)
{
	steppath_count();
	return __libc_malloc(size);
}

void *calloc(size_t n, size_t size)
{
	steppath_count();
	return __libc_calloc(n, size);
}

void *realloc(void *ptr, size_t size)
{
	steppath_count();
	return __libc_realloc(ptr, size);
}

void *aligned_alloc(size_t align, size_t size)
{
	steppath_count();
	return __libc_memalign(align, size);
}

int posix_memalign(void **out, size_t align, size_t size)
{
	steppath_count();
	*out = __libc_memalign(align, size);
	return *out ? 0 : 12; /* ENOMEM */
}

void free(void *ptr)
{
	steppath_count();
	__libc_free(ptr);
}

/* Names the trapped call (async-signal-safe: snprintf into a local
 * buffer, write) and leaves. */
static void steppath_on_sigsys(int sig, siginfo_t *si, void *uc)
{
	char msg[80];
	int n = snprintf(msg, sizeof(msg), "a step made system call %d\n", si->si_syscall);

	(void)sig;
	(void)uc;
	if (write(STDERR_FILENO, msg, (size_t)n) < 0)
		_exit(STEPPATH_TRAPPED + 1);
	_exit(STEPPATH_TRAPPED);
}

int steppath_forbid_syscalls(const struct sock_fprog *prog)
{
	static struct sock_filter only_write_exit[] = {
		BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)),
		BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_write, 3, 0),
		BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_exit_group, 2, 0),
		BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_rt_sigreturn, 1, 0),
		BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_TRAP),
		BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
	};
	static const struct sock_fprog def = { sizeof(only_write_exit) / sizeof(only_write_exit[0]),
		only_write_exit };
	struct sigaction sa;

	memset(&sa, 0, sizeof(sa));
	sa.sa_sigaction = steppath_on_sigsys;
	sa.sa_flags = SA_SIGINFO;
	if (sigaction(SIGSYS, &sa, NULL) != 0 || prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0)
		return -1;
	return prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, prog ? prog : &def);
}
