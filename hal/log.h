// Diagnostics of the host-side programs (board daemon, simulator): one line per message on stderr,
// prefixed with the program name and the level, so an operator or a test can grep for them.
#ifndef HAL_LOG_H
#define HAL_LOG_H

typedef enum log_level { LOG_LVL_DEBUG = 0, LOG_LVL_INFO = 1, LOG_LVL_WARN = 2, LOG_LVL_ERROR = 3 } log_level;

// Sets the program name shown on every line (not copied: pass a string literal) and the lowest level
// printed (default LOG_LVL_INFO). Never fails.
void log_setup(const char *program, log_level min_level);

// printf-style message at a level; a newline is added. Never fails (a failed write is dropped).
void log_msg(log_level level, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#define log_debug(...) log_msg(LOG_LVL_DEBUG, __VA_ARGS__)
#define log_info(...) log_msg(LOG_LVL_INFO, __VA_ARGS__)
#define log_warn(...) log_msg(LOG_LVL_WARN, __VA_ARGS__)
#define log_error(...) log_msg(LOG_LVL_ERROR, __VA_ARGS__)

#endif
