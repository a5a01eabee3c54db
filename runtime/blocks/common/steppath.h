/* steppath.h: helpers of the step-path tests of blocks: counting the allocator's calls, and trapping system calls with seccomp.
 *
 * A test that compiles steppath.c in replaces malloc, calloc, realloc,
 * aligned_alloc, posix_memalign and free for the whole process (libubx and
 * the modules too); they count while counting is on. Not for sanitizer
 * builds, which replace the allocator themselves. */
#ifndef UBX_STEPPATH_H
#define UBX_STEPPATH_H

#include <stddef.h>

#include <linux/filter.h>

/* Starts counting allocator calls from 0. */
void steppath_count_begin(void);

/* Stops counting; returns the calls counted since steppath_count_begin. */
long steppath_count_end(void);

/* Installs the seccomp filter prog (NULL: trap every system call but
 * write, exit_group and rt_sigreturn) in the calling thread, with a
 * SIGSYS handler that writes "a step made system call N" to stderr and
 * _exits with STEPPATH_TRAPPED. Meant for a forked child. Returns 0, or
 * -1 (errno set) when the handler or the filter cannot be installed. */
int steppath_forbid_syscalls(const struct sock_fprog *prog);

enum { STEPPATH_TRAPPED = 5 };

#endif
