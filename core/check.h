// CORE_ASSERT: programmer errors only (broken invariants), never bad input, which returns a core_err.
// The build links a handler; on the board it drives the outputs safe and stops.
#ifndef CORE_CHECK_H
#define CORE_CHECK_H

// Called on a failed assertion; must not return.
_Noreturn void core_assert_fail(const char *file, int line, const char *expr);

#define CORE_ASSERT(expr) ((expr) ? (void)0 : core_assert_fail(__FILE__, __LINE__, #expr))

#endif
