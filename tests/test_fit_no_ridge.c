// Goal: the no-ridge rule's uncertainty refusals (core/fit/fit_no_ridge.c) tell a measured feature
// from one the data do not fix, on the uncertainties fit_cov.c reports: a clean fit's small sigma passes,
// the undetermined value (sigma = |w|, or a determined h sigma of half the width) is refused with its
// reason, and an undetermined h alone (its sigma = |h|, e.g. a flat objective in h) is not; a template
// whose base sides stand at different heights over their lever arm (a wrong normal) is refused; a thin
// flank passes as occluded only when no other candidate's band holds points over it; with the base
// unseen on one side, M is judged over all the template's points; a template whose crest stands over
// the base (features apart in a row) is no ridge.
// (That a clean fit's sigma is small in the first place: test_uncertainty's clean_short_ridge_determined.)
// Method: one plausible automatic fit's measures (a 1.5 x 4 ridge, both flanks and base sides level, the
// figures of test_fit_robust's noise-free "8 mm of a 4 mm wide ridge"), then one field changed at a time.
#include <string.h>                // strstr
#include "tests/check.h"           // RUN, CHECK
#include "core/fit/fit_no_ridge.h" // fit_no_ridge_reason, no_ridge_in

static no_ridge_in clean_ridge(void) {
    no_ridge_in in = {
        .ev = {.ms_feature = 1e-6f, .ms_base = 0.2f, .count = 365, .zone = {100, 80, 100, 80},
               .base_level = {0.0f, 0.0f}, .base_across = {-7.0f, 7.0f}, .neighbours = 0,
               .flank_column = {80, 80}, .flank_claimed = {0, 0}},
        .measured = true, .h = 1.503f, .w = 4.004f, .h_sigma = 0.0018f, .w_sigma = 0.0057f,
        .h_determined = true, .rms_fp = 0.001f, .M = 0.2f, .M_trim = 0.19f, .noise = 0.0004f, .spacing = 0.5f,
        .extent = 24.0f, .zspan = 1.6f, .feature = FIT_FEATURE_RIDGE, .automatic = true,
    };
    return in;
}

static int reason_has(const no_ridge_in *in, const char *part) {
    const char *why = fit_no_ridge_reason(in);
    printf("  %s\n", why ? why : "(reported)");
    return why && strstr(why, part);
}

static void clean_fit_reported(void) {
    no_ridge_in in = clean_ridge();
    CHECK(fit_no_ridge_reason(&in) == NULL);
}

static void undetermined_width_refused(void) {
    no_ridge_in in = clean_ridge();
    in.w_sigma = in.w; // fit_cov.c's undetermined value
    CHECK(reason_has(&in, "does not determine the width"));
    in.w_sigma = 0.49f * in.w; // just under half the width: still reported
    CHECK(fit_no_ridge_reason(&in) == NULL);
}

static void undetermined_height(void) {
    no_ridge_in in = clean_ridge();
    in.h = 7.0f, in.zspan = 7.2f; // tall enough that 3 sigma stays under h: the half-width rule decides
    in.h_sigma = 0.5f * in.w;      // determined but as large as half the width: refused
    CHECK(reason_has(&in, "does not determine the height"));
    in.h_sigma = 0.49f * in.w;
    CHECK(fit_no_ridge_reason(&in) == NULL);
    in = clean_ridge();
    in.h_sigma = in.h, in.h_determined = false; // the undetermined value alone does not refuse
    CHECK(fit_no_ridge_reason(&in) == NULL);
}

// A tall rib's template leaning on its base (the lidar rib of tests/data, view 3: normal 14 deg off):
// the step rule allows half of h between the sides, so only the lever arm tells the lean.
static void template_leaning_on_base_refused(void) {
    no_ridge_in in = clean_ridge();
    in.h = 83.0f, in.w = 14.0f, in.zspan = 90.0f, in.noise = 1.0f, in.spacing = 2.1f;
    in.h_sigma = 6.0f, in.w_sigma = 1.8f, in.M = 3.1f, in.M_trim = 3.0f;
    in.ev.base_across[0] = -22.0f, in.ev.base_across[1] = 22.0f;
    float arm = 44.0f, lean = 0.25f * arm; // tan 14 deg
    in.ev.base_level[0] = -0.5f * lean, in.ev.base_level[1] = 0.5f * lean;
    CHECK(lean < 0.5f * in.h);                  // within the step rule's allowance
    CHECK(reason_has(&in, "leans on the base")); // but not a pose that stands on its base
    float limit = 0.14f * arm + 3.0f * in.noise;   // tan 8 deg plus the levels' noise
    in.ev.base_level[0] = -0.5f * 0.97f * limit, in.ev.base_level[1] = 0.5f * 0.97f * limit;
    CHECK(fit_no_ridge_reason(&in) == NULL);
    in.ev.base_level[0] = -0.5f * 1.03f * limit, in.ev.base_level[1] = 0.5f * 1.03f * limit;
    CHECK(reason_has(&in, "leans on the base"));
}

// One flank with 4 points against 80 (share 0.05), the base level on both sides: a wall in the
// scanner's shadow when its column is empty of anyone's points; refused when another candidate's band
// holds the points there (seed 11's neg_step/5: the low side of a 0.3 mm step, claimed as a groove,
// left the "ridge" on the step's edge one flank, and it was reported as h 0.15 w 5.2).
static void thin_flank_occluded_or_claimed(void) {
    no_ridge_in in = clean_ridge();
    in.ev.zone[3] = 4, in.ev.flank_column[1] = 4;
    CHECK(fit_no_ridge_reason(&in) == NULL); // occluded: reported
    in.ev.flank_column[1] = 84, in.ev.flank_claimed[1] = 80;
    CHECK(reason_has(&in, "points of another feature"));
    in.ev.flank_claimed[1] = 11; // under 0.15 of the fuller column (84): still read as unseen
    CHECK(fit_no_ridge_reason(&in) == NULL);
    in.ev.flank_claimed[1] = 13;
    CHECK(reason_has(&in, "points of another feature"));
}

// Both flanks counted in the footprint, but one's column lies mostly in another candidate's band: seed
// 11's neg_step/8 (a 0.31 mm step) under a fit ending a little differently kept 29 footprint points on
// that flank against 180 (over the 0.15 share), with 313 of the column's 372 subset points in the
// groove's band on the step's low side; refused. A ridge beside a neighbour 1.5 w away, whose band
// takes a third of the flank's column (the most any corpus success showed), is reported.
static void flank_in_another_band_refused(void) {
    no_ridge_in in = clean_ridge();
    in.ev.zone[1] = 29, in.ev.zone[3] = 180;
    in.ev.flank_column[0] = 372, in.ev.flank_column[1] = 375;
    in.ev.flank_claimed[0] = 313;
    CHECK(reason_has(&in, "points of another feature"));
    in.ev.flank_claimed[0] = 124; // a third
    CHECK(fit_no_ridge_reason(&in) == NULL);
    in.ev.flank_claimed[0] = 0, in.ev.flank_claimed[1] = 190; // just over half, on the other side
    CHECK(reason_has(&in, "points of another feature"));
}

// The share of the footprint's variance the feature leaves, beyond the noise. Seed 17's neg_step/6, a
// 0.64 mm step under 0.03 mm noise, came back as h 0.36 w 4.7: its template, tilted and bent to join
// the two levels, left 0.34 of the variance (the plain share passes under 0.5), 0.30 of its part beyond
// the noise. A noisy ridge leaving the same plain share, all of it noise, is reported; so is a ridge
// out of the family leaving 7 % beyond the noise (the most any corpus success left at five seeds).
static void step_edge_explains_too_little_beyond_noise(void) {
    no_ridge_in in = clean_ridge();
    in.noise = 0.0304f, in.h = 0.364f, in.w = 4.72f, in.rms_fp = 0.08f, in.M = 0.17f, in.M_trim = 0.16f, in.zspan = 0.83f;
    in.h_sigma = 0.011f, in.w_sigma = 0.28f;
    float n2 = in.noise * in.noise;
    in.ev.ms_base = 0.0166f, in.ev.ms_feature = 0.0057f;
    CHECK(in.ev.ms_feature <= 0.5f * in.ev.ms_base); // the plain share passes
    CHECK(reason_has(&in, "explains too little"));
    in.ev.ms_feature = n2 + 0.07f * (in.ev.ms_base - n2); // out of the family, beyond the noise
    CHECK(fit_no_ridge_reason(&in) == NULL);
    in.ev.ms_feature = n2 + 0.21f * (in.ev.ms_base - n2);
    CHECK(reason_has(&in, "explains too little"));
    // The noisy ridge: the base's variance three times the noise's, the feature's the noise's alone.
    in.noise = 0.074f, n2 = in.noise * in.noise;
    in.ev.ms_base = 3.0f * n2, in.ev.ms_feature = 1.02f * n2;
    CHECK(in.ev.ms_feature > 0.3f * in.ev.ms_base);
    in.h = 5.0f * in.noise; // out of the noise's height rule
    CHECK(fit_no_ridge_reason(&in) == NULL);
}

// With the base unseen on one side, M is judged over all the template's points, not its best 90 %:
// seed 37's neg_clutter/3, a block's edge at the scan's edge read as h 5.6 w 4.7 on a 0.92 mm grid,
// its far side 3.4 mm past the last points (base points 3 and 0): M 1.94 at a limit of 1.76 (5 x the
// noise 0.045 and 0.38 spacing combined), M_trim 1.55. With base points on both sides the best 90 %
// decide (a hole under the template, a wall in the shadow).
static void template_past_the_scan_edge_refused(void) {
    no_ridge_in in = clean_ridge();
    in.h = 5.63f, in.w = 4.75f, in.h_sigma = 0.146f, in.w_sigma = 0.39f, in.noise = 0.0453f, in.spacing = 0.916f;
    in.zspan = 12.0f, in.extent = 100.0f, in.rms_fp = 0.20f;
    in.ev.zone[0] = 3, in.ev.zone[1] = 11, in.ev.zone[2] = 0, in.ev.zone[3] = 8;
    in.ev.base_level[0] = 0.094f, in.ev.base_level[1] = 0.0f;
    in.ev.base_across[0] = -5.4f, in.ev.base_across[1] = 0.0f;
    in.ev.flank_column[0] = 11, in.ev.flank_column[1] = 8;
    in.ev.ms_feature = 0.0898f, in.ev.ms_base = 4.35f;
    in.M = 1.94f, in.M_trim = 1.55f, in.M_occluded = 1.11f;
    CHECK(reason_has(&in, "on its side without base"));
    in.M = 1.70f; // within 1.755
    CHECK(fit_no_ridge_reason(&in) == NULL);
    in.M = 1.94f, in.ev.zone[2] = 5, in.ev.base_level[1] = 1.1f, in.ev.base_across[1] = 5.4f; // a base there, 1 mm higher
    CHECK(fit_no_ridge_reason(&in) == NULL); // judged by M_trim
    in.ev.zone[2] = 0, in.ev.neighbours = 40; // a neighbour in the base's place
    CHECK(fit_no_ridge_reason(&in) == NULL);
}

// The scan under the template's crest at the base over part of its length: features apart, bridged by
// one template. Seed 28's neg_clutter/2, a 22 mm template along a chain of blocks, a third of its
// length over the floor between them: 41 of its crest's 121 footprint points nearer the base than
// h / 2; both flanks and base sides seen, the base level, M passed without a flank. A laser's outliers
// under a real crest (5.9 % at most in the corpus) are no such gap.
static void crest_over_the_base_refused(void) {
    no_ridge_in in = clean_ridge();
    in.h = 22.0f, in.w = 13.2f, in.h_sigma = 0.169f, in.w_sigma = 1.12f, in.noise = 0.0251f, in.spacing = 0.94f;
    in.zspan = 26.0f, in.extent = 100.0f, in.rms_fp = 0.73f;
    in.ev.zone[0] = 373, in.ev.zone[1] = 124, in.ev.zone[2] = 358, in.ev.zone[3] = 125;
    in.ev.base_level[0] = 0.415f, in.ev.base_level[1] = 1.336f; // within 0.1 h: level
    in.ev.base_across[0] = -25.2f, in.ev.base_across[1] = 24.9f;
    in.ev.flank_column[0] = 238, in.ev.flank_column[1] = 244;
    in.ev.ms_feature = 2.05f, in.ev.ms_base = 15.9f;
    in.M = 3.82f, in.M_trim = 2.68f, in.M_occluded = 1.72f; // within the limit (1.79) without a flank
    in.ev.crest[0] = 121, in.ev.crest[1] = 41;
    CHECK(reason_has(&in, "under the template's crest lies at the base"));
    in.ev.crest[1] = 7; // 5.8 %: outliers
    CHECK(fit_no_ridge_reason(&in) == NULL);
    in.ev.crest[1] = 19; // 16 %
    CHECK(reason_has(&in, "under the template's crest lies at the base"));
}

int main(void) {
    RUN(clean_fit_reported);
    RUN(undetermined_width_refused);
    RUN(undetermined_height);
    RUN(template_leaning_on_base_refused);
    RUN(thin_flank_occluded_or_claimed);
    RUN(step_edge_explains_too_little_beyond_noise);
    RUN(flank_in_another_band_refused);
    RUN(template_past_the_scan_edge_refused);
    RUN(crest_over_the_base_refused);
    CHECK_EXIT();
}
