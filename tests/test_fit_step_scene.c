// Goal: a step is no ridge (issue 9, the negatives), also where AUTO's candidates split it: the
// template on the step's edge and another candidate's band on its low side.
// Method: black box on the acceptance corpus's scans (sim/synth/synth_corpus.h, seeded: the same points
// everywhere) that were reported as ridges: seed 11's neg_step/5 and neg_step/8, straight 0.30 mm
// steps under 0.03 mm noise. Each came back "ok" with h 0.14-0.15 and w 3-5 mm, a flank missing and
// excused as occluded though the scan had points there, in the other band. Refused now, with a reason
// a user can act on (the flank claimed by another feature, or, with the template no wider than the gap
// to the groove's band, the edge's fit collapsing); and a real occluded wall (seed 2026's laser/3, a flank share of 0.15) is still
// measured.
#include <string.h>                 // strstr
#include "tests/check.h"            // RUN, CHECK
#include "tests/fit_harness.h"      // fh_fit_corpus_case, fh_compare
#include "sim/synth/synth_corpus.h" // SYNTH_CORPUS_SEED

static void step_with_claimed_low_side_refused(void) {
    static const char *const names[] = {"neg_step/5", "neg_step/8"};
    for (unsigned k = 0; k < 2u; k++) {
        fit_result r;
        synth_truth t;
        int st = fh_fit_corpus_case(names[k], 11u, &t, &r);
        printf("  %s: %s\n", names[k], r.no_ridge_why ? r.no_ridge_why : "(reported)");
        CHECK(st == CORE_ERR_NO_RIDGE);
        CHECK(r.stop == FIT_STOP_NO_RIDGE);
        // The edge's template stops at the groove candidate's band on the low side (its width: init_candidates.c's
        // cand_room_to_neighbours), and its height collapses before the shape test: either refusal names what to do.
        CHECK(r.no_ridge_why && (strstr(r.no_ridge_why, "points of another feature") ||
                                 strstr(r.no_ridge_why, "the fit from the candidate's start fails")));
    }
}

static void occluded_wall_still_measured(void) {
    fit_result r;
    synth_truth t;
    CHECK(fh_fit_corpus_case("laser/3", SYNTH_CORPUS_SEED, &t, &r) == CORE_OK);
    fh_err e = fh_compare(&r, &t);
    printf("  laser/3: h %.4f / %.4f, w %.4f / %.4f\n", r.h, t.h, r.w, t.w);
    CHECK(r.stop != FIT_STOP_NO_RIDGE);
    CHECK(fabs(e.dh) <= 0.10 * t.h);
    CHECK(fabs(e.dw) <= 0.15 * t.w);
}

int main(void) {
    RUN(step_with_claimed_low_side_refused);
    RUN(occluded_wall_still_measured);
    CHECK_EXIT();
}
