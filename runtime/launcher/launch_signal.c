/* launch_signal.c: ubx-launch's signal handlers (launch_signal.h).
 *
 * The handler only sets a flag, except in the loading phase, where it ends
 * the process with async-signal-safe calls only (write, unlink, _exit).
 * The loading state is two buffers and an index: the main thread writes
 * the buffer not in use and then switches the index, so that a handler
 * interrupting it reads a complete name. */
#include "launch_signal.h"

#include <signal.h>
#include <string.h>
#include <unistd.h>

#define LAUNCH_NAME_MAX 1024

struct launch_loading {
	char file[LAUNCH_NAME_MAX];
	char shm_path[LAUNCH_NAME_MAX]; /* "/dev/shm/ubx-log-..." or "" */
};

static volatile sig_atomic_t launch_signalled;
static volatile sig_atomic_t launch_loading_slot; /* 0: not loading, else 1 + buffer index */
static struct launch_loading launch_loading_state[2];

static const int launch_signals[] = { SIGINT, SIGTERM, SIGHUP, SIGPIPE };

const char *launch_signal_name(int sig)
{
	switch (sig) {
	case SIGINT:
		return "SIGINT";
	case SIGTERM:
		return "SIGTERM";
	case SIGHUP:
		return "SIGHUP";
	case SIGPIPE:
		return "SIGPIPE";
	default:
		return "signal";
	}
}

/* write(2) of s, its control bytes as \DDD (a file name is printed). */
static void launch_write_escaped(const char *s)
{
	char buf[4 * LAUNCH_NAME_MAX + 1];
	size_t n = 0;

	for (; *s && n + 4 < sizeof(buf); s++) {
		unsigned char c = (unsigned char)*s;

		if (c < 0x20 || c == 0x7f) {
			buf[n++] = '\\';
			buf[n++] = (char)('0' + c / 100);
			buf[n++] = (char)('0' + c / 10 % 10);
			buf[n++] = (char)('0' + c % 10);
		} else {
			buf[n++] = (char)c;
		}
	}
	if (write(STDERR_FILENO, buf, n) < 0)
		return;
}

static void launch_write(const char *s)
{
	if (write(STDERR_FILENO, s, strlen(s)) < 0)
		return;
}

static void launch_on_signal(int sig)
{
	int slot = launch_loading_slot;

	launch_signalled = sig;
	if (slot) {
		const struct launch_loading *l = &launch_loading_state[slot - 1];

		if (l->shm_path[0])
			unlink(l->shm_path);
		launch_write("ubx-launch: interrupted while loading ");
		launch_write_escaped(l->file);
		launch_write(" (");
		launch_write(launch_signal_name(sig));
		launch_write(")\n");
		_exit(1);
	}
}

int launch_signals_install(void)
{
	struct sigaction sa;

	memset(&sa, 0, sizeof(sa));
	sa.sa_handler = launch_on_signal;
	sigemptyset(&sa.sa_mask);
	for (size_t i = 0; i < sizeof(launch_signals) / sizeof(launch_signals[0]); i++)
		sigaddset(&sa.sa_mask, launch_signals[i]);
	/* No SA_RESTART: a signal cuts the sleep in host.wait short. */
	for (size_t i = 0; i < sizeof(launch_signals) / sizeof(launch_signals[0]); i++) {
		if (sigaction(launch_signals[i], &sa, NULL) < 0)
			return -1;
	}
	return 0;
}

int launch_signal_pending(void)
{
	return launch_signalled;
}

void launch_signal_loading(const char *file, const char *shm)
{
	int next;
	struct launch_loading *l;

	if (!file) {
		launch_loading_slot = 0;
		return;
	}
	next = launch_loading_slot == 1 ? 1 : 0; /* the buffer not in use */
	l = &launch_loading_state[next];
	strncpy(l->file, file, sizeof(l->file) - 1);
	l->file[sizeof(l->file) - 1] = '\0';
	l->shm_path[0] = '\0';
	if (shm && shm[0] == '/' && strlen(shm) + sizeof("/dev/shm") <= sizeof(l->shm_path)) {
		memcpy(l->shm_path, "/dev/shm", sizeof("/dev/shm") - 1);
		strcpy(l->shm_path + sizeof("/dev/shm") - 1, shm);
	}
	launch_loading_slot = next + 1;
	/* a signal that came before the phase began is handled as if in it */
	if (launch_signalled)
		launch_on_signal(launch_signalled);
}
