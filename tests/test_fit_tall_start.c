// A start as tall as the scan is not fitted (core/fit.c, start_as_tall). Seed 11's coverage/11 and
// coverage/29 are tight crops (the base 2.5-3 w across) whose candidates stand on a normal across the
// scan: the start's height is the scan's width, 3-5 times what the scan's height span allows. Fitted,
// they ended refused after 512 and 883 evaluations (coverage/29: 1.32 G instructions, 68 % of it in
// footprint residuals of points far from the template); now they are refused at the cost of the final
// measures alone. Tall and narrow ribs that stand on the scan's own normal are fitted as before.
#include "tests/check.h"            // RUN, CHECK
#include "tests/fit_harness.h"      // fh_fit_corpus_case, fh_compare
#include "core/fit/fit_no_ridge.h"  // fit_as_tall_as_scan
#include "sim/synth/synth_corpus.h" // SYNTH_CORPUS_SEED

// The final measures evaluate the template a few times; a fitted run takes hundreds of evaluations.
#define FINAL_EVALS_MAX 16u

static void tall_limit(void) {
    // 1.5 times the height span plus a spacing, either sign (a groove too).
    CHECK(!fit_as_tall_as_scan(2.45f, 1.6f, 0.05f));
    CHECK(fit_as_tall_as_scan(2.46f, 1.6f, 0.05f));
    CHECK(fit_as_tall_as_scan(-2.46f, 1.6f, 0.05f));
    CHECK(!fit_as_tall_as_scan(-2.44f, 1.6f, 0.05f));
}

static void sideways_starts_refused_unfitted(void) {
    static const char *const names[] = {"coverage/11", "coverage/29"};
    for (unsigned k = 0; k < 2u; k++) {
        fit_result r;
        synth_truth t;
        int st = fh_fit_corpus_case(names[k], 11u, &t, &r);
        printf("  %s: %u evaluations, %s\n", names[k], r.evaluations, r.no_ridge_why ? r.no_ridge_why : "(reported)");
        CHECK(st == CORE_ERR_NO_RIDGE);
        CHECK(r.stop == FIT_STOP_NO_RIDGE);
        CHECK(r.evaluations <= FINAL_EVALS_MAX);
    }
}

static void tall_ribs_still_fitted(void) {
    static const char *const names[] = {"sizes/13", "sizes/26"}; // h / w 4.2 and h 82 mm
    for (unsigned k = 0; k < 2u; k++) {
        fit_result r;
        synth_truth t;
        CHECK(fh_fit_corpus_case(names[k], SYNTH_CORPUS_SEED, &t, &r) == CORE_OK);
        fh_err e = fh_compare(&r, &t);
        printf("  %s: h %.4f / %.4f, w %.4f / %.4f, %u evaluations\n", names[k], r.h, t.h, r.w, t.w, r.evaluations);
        CHECK(r.evaluations > FINAL_EVALS_MAX);
        CHECK(fabs(e.dh) <= 0.01 * t.h);
        CHECK(fabs(e.dw) <= 0.01 * t.w);
    }
}

int main(void) {
    RUN(tall_limit);
    RUN(sideways_starts_refused_unfitted);
    RUN(tall_ribs_still_fitted);
    CHECK_EXIT();
}
