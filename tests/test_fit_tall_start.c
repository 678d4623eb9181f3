// A start as tall as the scan is not fitted (core/fit.c, start_as_tall). Seed 11's coverage/29, a
// tight crop (the base 2.5-3 w across), was where it showed: its robust plane lay on the gaussian's
// flank, the candidate stood on a normal across the scan and its start height was the scan's width,
// about twice what the scan's height span allows; fitted, it ended refused after 883 evaluations
// (1.32 G instructions), and with start_as_tall it was refused at the cost of the final measures.
// Since the base plane stands on the scan's outline (core/fit/init_base.c, outline_plane) its start
// is upright and it is fitted: asserted here, with the limit itself, and tall and narrow ribs that
// stand on the scan's own normal fitted as before. (On armhf coverage/11's initialisation once
// rounded to another candidate than x86-64's; its verdict is not asserted.)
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

static void tight_crop_start_upright(void) {
    fit_result r;
    synth_truth t;
    int st = fh_fit_corpus_case("coverage/29", 11u, &t, &r);
    fh_err e = fh_compare(&r, &t);
    printf("  coverage/29: %u evaluations, normal %.2f deg, h %.4f / %.4f %s\n", r.evaluations, e.normal_deg, r.h, t.h,
           r.no_ridge_why ? r.no_ridge_why : "(reported)");
    CHECK(st == CORE_OK);
    CHECK(r.evaluations > FINAL_EVALS_MAX);
    CHECK(e.normal_deg <= 10.0);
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
    RUN(tight_crop_start_upright);
    RUN(tall_ribs_still_fitted);
    CHECK_EXIT();
}
