// Goal: a clean ridge whose cross-section the template family cannot follow exactly (a flat top with
// steep flanks, or strongly lopsided flanks) is measured, not refused as explaining "too little" of the
// surface under it. The family's misfit of such a ridge is a few % of h, concentrated at its corners;
// the footprint evidence used to weigh it against the base's residuals capped at the fit's robust cap
// (0.1 h on a clean scan), where the base's residual over the feature saturates and the misfit does
// not, so the ratio crossed FIT_EXPLAIN_MAX on ridges a person sees at once (core/fit_cost.c,
// fit_footprint_evidence). A flat scan must still be refused.
// Method: synthesised scans (sim/synth) with their own draws, AUTO as ridgefit runs it; the success
// limits are the corpus's (h within 10 %, w within 15 %, axis within 0.3 w, direction within 5 deg).
#include <string.h>            // strstr
#include "tests/check.h"       // RUN, CHECK
#include "tests/fit_harness.h" // fh_load, fh_config, fh_run, fh_compare

// A region 4 w along and 3 w across (a box), 10 grid steps per w, as the corpus sizes one.
static void region(synth_spec *s, double h, double w) {
    synth_spec_default(s);
    s->h = h, s->w = w, s->ridges = 1, s->fillet_r = 0.1 * h;
    double half_along = 4.0 * w, half_across = 3.0 * w;
    s->part_len = s->part_wid = 2.0 * sqrt(half_along * half_along + half_across * half_across) + 8.0 * w;
    s->grid_step = w / 10.0;
    s->crop = SYNTH_CROP_BOX;
    s->crop_half_along = half_along, s->crop_half_across = half_across;
}

static int fit_spec(const synth_spec *s, ridge_probe probe, float tip_r, synth_truth *t, fit_result *r) {
    if (fh_load(s, t)) return -1;
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    c.probe = probe, c.tip_r = tip_r;
    int st = fh_run(&c, r, 256);
    printf("  status %d%s%s h %.4f/%.4f w %.4f/%.4f\n", st, r->no_ridge_why ? ": " : "",
           r->no_ridge_why ? r->no_ridge_why : "", r->h, t->h, r->w, t->w);
    return st;
}

// The scan of s fitted as recorded by probe: reported, and within the corpus's success limits.
static void expect_measured(const synth_spec *s, ridge_probe probe, float tip_r) {
    synth_truth t;
    fit_result r;
    int st = fit_spec(s, probe, tip_r, &t, &r);
    CHECK(st == CORE_OK);
    if (st != CORE_OK) return;
    fh_err e = fh_compare(&r, &t);
    CHECK(fabs(e.dh) < 0.10 * t.h);
    CHECK(fabs(e.dw) < 0.15 * t.w);
    CHECK(e.offset < 0.3 * t.w);
    CHECK(e.angle_deg < 5.0);
}

// A flat-topped trapezoid with 74 deg flanks (a box more than a bump) probed at 0.4 mm by a 1 mm ball,
// reported as vertically compensated heights.
static void flat_top_steep_flanks_measured(void) {
    synth_spec s;
    region(&s, 2.4, 5.6);
    s.profile = SYNTH_PROFILE_TRAPEZOID, s.flank_deg = 74.0;
    s.scanner = SYNTH_SCANNER_CMM, s.output = SYNTH_OUT_VERTICAL, s.tip_r = 1.0, s.grid_step = 0.4;
    s.noise_sigma = 0.006, s.angle_deg = 35.0, s.seed = 41;
    expect_measured(&s, RIDGE_PROBE_VERTICAL, 1.0f);
}

// A raised cosine whose left flank is 4 times as wide as its right one, on an ideal grid.
static void lopsided_flanks_measured(void) {
    synth_spec s;
    region(&s, 2.2, 3.8);
    s.profile = SYNTH_PROFILE_ASYMMETRIC, s.asym = -0.6;
    s.noise_sigma = 0.04, s.angle_deg = 150.0, s.seed = 43;
    expect_measured(&s, RIDGE_PROBE_SURFACE, 0.0f);
}

// The evidence's wider cap lets nothing flat through: a plain noisy plate is still no ridge.
static void flat_plate_still_refused(void) {
    synth_spec s;
    region(&s, 2.2, 3.8);
    s.ridges = 0, s.noise_sigma = 0.04, s.seed = 47;
    synth_truth t;
    fit_result r;
    int st = fit_spec(&s, RIDGE_PROBE_SURFACE, 0.0f, &t, &r);
    CHECK(st == CORE_ERR_NO_RIDGE);
}

int main(void) {
    RUN(flat_top_steep_flanks_measured);
    RUN(lopsided_flanks_measured);
    RUN(flat_plate_still_refused);
    CHECK_EXIT();
}
