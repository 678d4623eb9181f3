// The board's one fatal path: every output driven to its safe (inactive) level, then a stop.
// Reached from a broken core invariant (core_assert_fail), a fatal signal, and the main loop's
// unrecoverable errors; the normal SIGINT/SIGTERM exit drives outputs safe through gpio_close.
#ifndef BOARD_SAFE_STATE_H
#define BOARD_SAFE_STATE_H

// Drives every requested output inactive and logs why. Safe to call at any time, repeatedly.
void safe_state_enter(const char *why);

// safe_state_enter, then abort() (a core dump for the post-mortem). Never returns.
_Noreturn void safe_state_fatal(const char *why);

// Installs handlers for SIGSEGV, SIGBUS, SIGILL, SIGFPE and SIGABRT that drive the outputs safe
// (write(2)/ioctl only) before the default action runs. Returns 0, or -errno from sigaction.
int safe_state_install(void);

#endif
