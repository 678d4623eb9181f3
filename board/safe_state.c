// PLACEHOLDER handler until the board issue lands.
#include <stdlib.h>        // abort
#include "../core/check.h" // core_assert_fail

_Noreturn void core_assert_fail(const char *file, int line, const char *expr) {
    (void)file;
    (void)line;
    (void)expr;
    abort();
}
