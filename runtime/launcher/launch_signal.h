/* launch_signal.h: what SIGINT, SIGTERM, SIGHUP and SIGPIPE do to ubx-launch.
 *
 * Every one of them asks the launcher to stop, cleaning up as for SIGTERM
 * (docs/launcher.md, "Signals"). While the system's files are loaded and
 * flattened, user Lua code runs that may never come back to look at a flag
 * (a loop, compiled or inside a C function of the string library); then
 * the handler itself ends the process: it prints "interrupted while
 * loading FILE", removes the node's log ring when one exists, and exits 1.
 * Nothing else exists in that phase. */
#ifndef UBX_LAUNCH_SIGNAL_H
#define UBX_LAUNCH_SIGNAL_H

/* Installs the handlers. Returns -1 (errno set) on failure. */
int launch_signals_install(void);

/* The signal that asked to stop (SIGINT, ...), or 0. */
int launch_signal_pending(void);

/* The name of a signal the handler takes ("SIGTERM"), else "signal". */
const char *launch_signal_name(int sig);

/* Enters (file != NULL) or leaves (NULL) the loading phase: a signal now
 * exits at once naming `file`, after unlinking `shm` (the node's log ring
 * name "/ubx-log-...", or NULL / "" for none). Copies both. */
void launch_signal_loading(const char *file, const char *shm);

#endif
