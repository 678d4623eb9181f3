// Goal: AUTO's candidates (core/fit/init_candidates.c) are read with the polarity of the part: a
// ridge on a part turned over (its outside facing away from +z) is seen from +z as a groove, and the
// noise beside it as tiny ridges; those noise extremes are no ridge to look for, nor a sliver of
// outliers a tenth as significant, so the scan is read from the other side and the groove becomes
// the ridge it is. A laser's lone outliers at the fringe
// of a scan do not make a rib a step's edge.
// Method: cand_select_feature on a candidate list built by hand (the figure: the prominence of the
// candidate kept), then AUTO through the public API on synthesised turned-over parts against their
// truth.
#include "tests/check.h"                     // RUN, CHECK, CHECK_NEAR
#include "tests/fit_harness.h"               // fh_state, fh_fit_auto_errors, fh_begin_auto
#include "core/fit/init_candidates.h" // cand_select_feature, cand_room_to_neighbours

static void set_cand(fit_candidate *c, float h0, float score) {
    memset(c, 0, sizeof *c);
    c->normal[2] = 1.0f, c->dir[0] = 1.0f;
    c->h0 = h0, c->w0 = 10.0f, c->len = 40.0f, c->a = 30.0f, c->score = score;
}

// The list: a groove (h0 < 0) and a ridge beside it, with their prominences and scores.
static fit_state *groove_and_ridge(float groove_h0, float groove_score, float ridge_h0, float ridge_score) {
    fit_state *st = &fh_state;
    st->cand_n = 2;
    set_cand(&st->cand[0], groove_h0, groove_score);
    set_cand(&st->cand[1], ridge_h0, ridge_score);
    st->cand_tag[0] = 0, st->cand_tag[1] = 1;
    return st;
}

// A groove of 3.3 mm and a "ridge" of 0.005 mm (noise): --feature ridge reads the part turned over.
static void noise_ridge_beside_groove(void) {
    fit_state *st = groove_and_ridge(-3.3f, 9000.0f, 0.005f, 10.0f);
    CHECK(cand_select_feature(st, FIT_FEATURE_RIDGE) == 1u);
    CHECK_NEAR(st->cand[0].h0, 3.3, 1e-6);
    CHECK_NEAR(st->cand[0].normal[2], -1.0, 1e-6);
    // A real ridge (a third of the groove's prominence) beside it is the ridge asked for: no flip.
    st = groove_and_ridge(-3.3f, 9000.0f, 1.2f, 3000.0f);
    CHECK(cand_select_feature(st, FIT_FEATURE_RIDGE) == 1u);
    CHECK_NEAR(st->cand[0].h0, 1.2, 1e-6);
    CHECK_NEAR(st->cand[0].normal[2], 1.0, 1e-6);
}

// A laser's outliers where the region's edge leaves a profile bin few points: a "ridge" two thirds as
// high as the groove (a turned-over part's ridge seen from +z), but a tenth as significant, 0.47 mm
// wide and 2.5 mm long (the figures of such a scan's candidates): no ridge of the part, which is read
// from the other side; the sliver, a groove that way, goes.
static void outlier_sliver_beside_groove(void) {
    fit_state *st = groove_and_ridge(-1.83f, 1040.0f, 1.18f, 101.0f);
    st->cand[1].w0 = 0.47f, st->cand[1].len = 2.5f;
    CHECK(cand_select_feature(st, FIT_FEATURE_RIDGE) == 1u);
    CHECK_NEAR(st->cand[0].h0, 1.83, 1e-6);
    CHECK_NEAR(st->cand[0].normal[2], -1.0, 1e-6);
    // --feature any keeps the +z reading and both; the groove first (the more significant).
    st = groove_and_ridge(-1.83f, 1040.0f, 1.18f, 101.0f);
    CHECK(cand_select_feature(st, FIT_FEATURE_ANY) == 2u);
    CHECK_NEAR(st->cand[0].h0, -1.83, 1e-6);
}

// A gaussian ridge h 3.4, w 10.1 probed at 1 mm on a part whose outside faces 127 deg from +z,
// 2 m from the machine's zero, two noise draws: found as a ridge with its normal out of the part.
static void turned_over_part(void) {
    for (uint64_t seed = 1; seed <= 2; seed++) {
        synth_spec s;
        synth_spec_default(&s);
        s.seed = seed;
        s.profile = SYNTH_PROFILE_GAUSSIAN;
        s.h = 3.41, s.w = 10.14;
        s.part_len = s.part_wid = 182.6;
        s.angle_deg = 4.0, s.rot_deg[2] = -143.2;
        s.scanner = SYNTH_SCANNER_CMM, s.output = SYNTH_OUT_SURFACE, s.tip_r = 0.5;
        s.grid_step = 1.014, s.noise_sigma = 0.005;
        s.crop = SYNTH_CROP_ELLIPSE, s.crop_half_along = 40.6, s.crop_half_across = 30.4;
        s.frame_rot_deg[0] = 127.2, s.frame_rot_deg[2] = -48.2;
        s.frame_trans[0] = 825.5, s.frame_trans[1] = -743.4, s.frame_trans[2] = 1489.1;
        synth_truth t;
        fit_result r;
        fh_err e;
        int st = fh_fit_auto_errors(seed == 1 ? "seed 1" : "seed 2", &s, &t, &r, &e);
        CHECK(st == CORE_OK);
        CHECK(fabs(e.dh) <= 0.02 * t.h && fabs(e.dw) <= 0.03 * t.w);
        CHECK(e.angle_deg <= 1.0 && e.normal_deg <= 1.0 && e.offset <= 0.1 * t.w);
    }
}

// A flat-topped rib (trapezoid h 1.61, w 3.63) seen by a turntable laser with 5 % outliers and 13 %
// dropouts: at the fringe of the region lone outliers stand 1.6 mm off the base in bins of one point.
// The step test takes the lowest level beside the crest; from such a bin (or the bins the profile's
// smoothing spreads it into) the two sides differ by the rib's height and the rib was taken for a
// step's edge (a 0.18 mm artefact beside it was fitted and refused).
static void laser_fringe_outliers(void) {
    for (uint64_t seed = 1; seed <= 10; seed++) {
        synth_spec s;
        synth_spec_default(&s);
        s.seed = seed;
        s.profile = SYNTH_PROFILE_TRAPEZOID;
        s.h = 1.608, s.w = 3.631;
        s.part_len = 81.09, s.part_wid = 44.57;
        s.rot_deg[2] = -1.04;
        s.trans[0] = 56.22, s.trans[1] = 47.60, s.trans[2] = 13.46;
        s.scanner = SYNTH_SCANNER_LASER, s.laser_lines = 720, s.laser_per_line = 121;
        s.noise_sigma = 0.0539, s.outlier_frac = 0.0497, s.dropout_frac = 0.1346;
        s.crop = SYNTH_CROP_ELLIPSE, s.crop_along = 21.99, s.crop_half_along = 16.22, s.crop_half_across = 10.89;
        s.frame_rot_deg[0] = 25.49, s.frame_rot_deg[2] = 168.16;
        s.frame_trans[0] = 14.68, s.frame_trans[1] = -397.55, s.frame_trans[2] = 310.35;
        synth_truth t;
        fit_candidate cand[FIT_CANDIDATES_MAX];
        uint32_t n;
        int e = fh_begin_auto(&s, &t, cand, &n);
        printf("  seed %llu: begin %d, %u candidates, step edges %u, first h0 %.4g w0 %.4g\n", (unsigned long long)seed, e,
               n, fh_state.steps, n ? cand[0].h0 : 0.0f, n ? cand[0].w0 : 0.0f);
        CHECK(e == CORE_OK && n >= 1u);
        if (n >= 1u) CHECK(fabs(cand[0].h0 - t.h) <= 0.1 * t.h && fabs(cand[0].w0 - t.w) <= 0.15 * t.w);
    }
}

// A candidate's template width a stops at the nearest other feature's band (FIT_OWN_W of its width
// about its axis), at no less than 2.6 of its own width: seed 11's multi/1 (flat-topped ridges 5.6 mm
// apart, w 3.3) started at a = 4 w, its wings over both neighbours' tops 2.3 mm above them, and M came
// out over the plausibility limit for the right h and w. A noise extreme owns no band and stops none.
static void template_width_stops_at_neighbours(void) {
    fit_state *st = &fh_state;
    st->cand_n = 3;
    const float h0[3] = {2.5f, 2.27f, 0.1f}, across[3] = {0.0f, 8.0f, -4.0f};
    for (uint32_t i = 0; i < 3u; i++) {
        set_cand(&st->cand[i], h0[i], 100.0f - (float)i);
        st->cand[i].w0 = 3.0f, st->cand[i].a = 12.0f;
        st->cand_across[i] = across[i];
        st->cand_tag[i] = (uint8_t)i;
    }
    cand_room_to_neighbours(st);
    printf("  a: %.3f %.3f %.3f\n", st->cand[0].a, st->cand[1].a, st->cand[2].a);
    CHECK_NEAR(st->cand[0].a, 10.0, 1e-5); // 2 (8 - 3): the noise extreme 4 mm away does not count
    CHECK_NEAR(st->cand[1].a, 10.0, 1e-5);
    CHECK_NEAR(st->cand[2].a, 7.8, 1e-5);  // 2 (4 - 3) = 2, floored at 2.6 w0
    st->cand_n = 1, st->cand[0].a = 12.0f; // alone: its own width
    cand_room_to_neighbours(st);
    CHECK_NEAR(st->cand[0].a, 12.0, 1e-6);
}

int main(void) {
    RUN(noise_ridge_beside_groove);
    RUN(outlier_sliver_beside_groove);
    RUN(turned_over_part);
    RUN(laser_fringe_outliers);
    RUN(template_width_stops_at_neighbours);
    CHECK_EXIT();
}
