// Tiny test macros: every check reports file:line and keeps going; each case prints one line
// "PASS name", "FAIL name: why" or "SKIP name: why", which tests/run.sh counts.
// Goal and method of each test go in a comment at its top.
#ifndef TESTS_CHECK_H
#define TESTS_CHECK_H

#include <math.h>   // fabs
#include <stdio.h>  // printf
#include <string.h> // strncpy

static int check_case_failed;
static int check_case_skipped;
static int check_total_failed;
static char check_skip_reason[256];

#define CHECK(cond)                                                                              \
    do {                                                                                         \
        if (!(cond)) {                                                                           \
            printf("  %s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);                   \
            check_case_failed = 1;                                                               \
        }                                                                                        \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                                    \
    do {                                                                                         \
        double check_a_ = (double)(a), check_b_ = (double)(b), check_t_ = (double)(tol);         \
        if (!(fabs(check_a_ - check_b_) <= check_t_)) {                                          \
            printf("  %s:%d: %s = %.9g, expected %s = %.9g within %.3g\n", __FILE__, __LINE__,   \
                   #a, check_a_, #b, check_b_, check_t_);                                        \
            check_case_failed = 1;                                                               \
        }                                                                                        \
    } while (0)

// Marks the running case skipped (with a reason) and leaves it.
#define SKIP(reason)                                                                             \
    do {                                                                                         \
        strncpy(check_skip_reason, (reason), sizeof check_skip_reason - 1);                      \
        check_case_skipped = 1;                                                                  \
        return;                                                                                  \
    } while (0)

#define RUN(fn)                                                                                  \
    do {                                                                                         \
        check_case_failed = 0;                                                                   \
        check_case_skipped = 0;                                                                  \
        fn();                                                                                    \
        if (check_case_failed) {                                                                 \
            printf("FAIL %s\n", #fn);                                                            \
            check_total_failed++;                                                                \
        } else if (check_case_skipped) {                                                         \
            printf("SKIP %s: %s\n", #fn, check_skip_reason);                                     \
        } else {                                                                                 \
            printf("PASS %s\n", #fn);                                                            \
        }                                                                                        \
        fflush(stdout);                                                                          \
    } while (0)

#define CHECK_EXIT() return check_total_failed ? 1 : 0

// Directory of the shared real scans, or NULL (the caller skips) when ../shared is absent.
static inline const char *check_shared_scans(void) {
    static const char *const candidates[] = {"../shared/scans", "../../shared/scans"};
    for (unsigned i = 0; i < sizeof candidates / sizeof candidates[0]; i++) {
        FILE *f;
        char probe[256];
        snprintf(probe, sizeof probe, "%s/README.md", candidates[i]);
        f = fopen(probe, "r");
        if (f) {
            fclose(f);
            return candidates[i];
        }
    }
    return NULL;
}

#endif
