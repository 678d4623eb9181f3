// AUTO's first run failing (its height collapsed to the guard's floor) with more runs to follow ends
// the fit refused (core/fit.c, chain_refused): over the corpus at five seeds such chains of yaw
// perturbations and other candidates never ended in a correct measurement. Seed 7's neg_flat/3 took
// four whole fits (1,529 evaluations) to be refused; seed 3's bases/30 was reported with h 0.026 for a
// true 0.229 (the best run's h at its floor). Fits whose first run holds are untouched.
#include <string.h>                 // strstr
#include "tests/check.h"            // RUN, CHECK
#include "tests/fit_harness.h"      // fh_fit_corpus_case, fh_compare
#include "sim/synth/synth_corpus.h" // SYNTH_CORPUS_SEED

// One run of a 1,000-point scan: the first run's stages alone (main: 1,529 for the four).
#define ONE_RUN_EVALS_MAX 600u

static void collapsed_first_run_refused(void) {
    static const char *const names[] = {"neg_flat/3", "bases/30"};
    static const unsigned seeds[] = {7u, 3u};
    for (unsigned k = 0; k < 2u; k++) {
        fit_result r;
        synth_truth t;
        int st = fh_fit_corpus_case(names[k], seeds[k], &t, &r);
        printf("  %s (seed %u): %u evaluations, %s\n", names[k], seeds[k], r.evaluations,
               r.no_ridge_why ? r.no_ridge_why : "(reported)");
        CHECK(st == CORE_ERR_NO_RIDGE);
        CHECK(r.stop == FIT_STOP_NO_RIDGE);
        CHECK(r.no_ridge_why && strstr(r.no_ridge_why, "collapses"));
        if (k == 0u) CHECK(r.evaluations <= ONE_RUN_EVALS_MAX);
    }
}

static void first_run_holding_still_measured(void) {
    static const char *const names[] = {"profiles/0", "laser/3"};
    for (unsigned k = 0; k < 2u; k++) {
        fit_result r;
        synth_truth t;
        CHECK(fh_fit_corpus_case(names[k], SYNTH_CORPUS_SEED, &t, &r) == CORE_OK);
        fh_err e = fh_compare(&r, &t);
        printf("  %s: h %.4f / %.4f, w %.4f / %.4f\n", names[k], r.h, t.h, r.w, t.w);
        CHECK(fabs(e.dh) <= 0.05 * t.h);
        CHECK(fabs(e.dw) <= 0.05 * t.w);
    }
}

int main(void) {
    RUN(collapsed_first_run_refused);
    RUN(first_run_holding_still_measured);
    CHECK_EXIT();
}
