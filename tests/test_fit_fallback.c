// Goal: issue 9 class 10. When the final step refuses AUTO's chosen candidate (a weak duplicate of a
// feature: the one nearest --start), the driver fits the next candidate on the same feature and
// reports it; a candidate on another feature is never taken instead, and when every try is refused
// the first refusal is reported.
// Method: a clean gaussian ridge probed at 0.3 mm, AUTO with a start point at the truth. After the
// initialisation (its runs prepared, nothing evaluated) a weak duplicate is put in front by hand: the
// chosen candidate's start 1 mm across, at 40 % of its width, owning a tag no scan point carries (its
// footprint loses the ridge's points to the real candidate, as a duplicate's does: refused). The real
// candidate's run follows. Figures: the status, h and w against the truth (2 %), the run the trace
// ends in; then the real candidate moved 3 widths away (another feature): refused, with the first
// refusal's reason.
#include "tests/check.h"         // RUN, CHECK, CHECK_NEAR
#include "tests/fit_harness.h"   // fh_state, fh_load, fh_config, fh_run_init
#include "core/fit_internal.h"   // fit_params_of

#define DUP_TAG (FIT_CANDIDATES_MAX - 1u) // no candidate of a one-ridge scan has it

static void ridge_spec(synth_spec *s) {
    synth_spec_default(s);
    s->seed = 3;
    s->profile = SYNTH_PROFILE_GAUSSIAN;
    s->h = 2.0, s->w = 4.0;
    s->scanner = SYNTH_SCANNER_CMM, s->output = SYNTH_OUT_SURFACE;
    s->grid_step = 0.3, s->noise_sigma = 0.01;
    s->angle_deg = 17.0;
    s->part_len = s->part_wid = 60.0;
    s->crop = SYNTH_CROP_ELLIPSE, s->crop_half_along = 12.0, s->crop_half_across = 9.0;
}

// Begins AUTO with a start point at the truth and runs the initialisation; then puts the weak duplicate
// in run 0 and the chosen candidate's run (moved `away` of its widths across) after it. 0 or -1.
static int begin_with_duplicate(const synth_truth *t, float away) {
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    c.has_start_point = true;
    for (int k = 0; k < 3; k++) c.start_point[k] = (float)t->axis_point[k];
    fit_state *st = &fh_state;
    if (fit_begin(st, &c, &fh_bins) != CORE_OK || fh_run_init(st) != FIT_RUNNING) return -1;
    if (st->runs_n < 1u || st->runs[0].owner < 0 || st->cand_n >= DUP_TAG) return -1;
    fit_start good = st->runs[0], dup = good;
    float w = good.intr[FIT_W];
    for (uint32_t k = 0; k < 3u; k++) {
        dup.pose.t[k] += 1.0f * good.pose.R[k * 3u + 1u]; // 1 mm across the axis
        good.pose.t[k] += away * w * good.pose.R[k * 3u + 1u];
    }
    dup.intr[FIT_W] = 0.4f * w;
    dup.owner = (int32_t)DUP_TAG;
    // Restart run 0 from the duplicate (fit_set_params starts it; its guard and owner set after).
    fit_params p;
    fit_params_of(st, &dup.pose, dup.intr, &p);
    if (fit_set_params(st, &p) != CORE_OK) return -1;
    st->runs[0] = dup;
    st->runs[1] = good;
    st->runs_n = 2;
    st->owner = dup.owner, st->h_sign = dup.h_sign, st->h_min_abs = dup.h_min_abs;
    return 0;
}

// The ridge with the duplicate in front and the chosen candidate `away` widths across, fitted to the
// end: the last fit_step status (-1 when it could not be set up).
static int fit_with_duplicate(float away, synth_truth *t, fit_result *r) {
    synth_spec s;
    ridge_spec(&s);
    memset(r, 0, sizeof *r);
    if (fh_load(&s, t) != 0 || begin_with_duplicate(t, away) != 0) return -1;
    int st = FIT_RUNNING;
    for (uint32_t i = 0; i < 100000u && st == FIT_RUNNING; i++) st = fit_step(&fh_state, 64);
    fit_get_result(&fh_state, r);
    return st;
}

static void weak_duplicate_falls_back(void) {
    synth_truth t;
    fit_result r;
    int st = fit_with_duplicate(0.0f, &t, &r);
    printf("  fallback: status %d h %.4f/%.4f w %.4f/%.4f runs ended in %u%s%s\n", st, r.h, t.h, r.w, t.w,
           r.trace_n ? r.trace[r.trace_n - 1u].run : 99u, r.no_ridge_why ? ", " : "", r.no_ridge_why ? r.no_ridge_why : "");
    CHECK(st == CORE_OK);
    CHECK(fabs(r.h - t.h) <= 0.02 * t.h && fabs(r.w - t.w) <= 0.02 * t.w);
    CHECK(r.trace_n > 0u && r.trace[r.trace_n - 1u].run == 1u);
    CHECK(fh_state.fallbacks == 1u);
}

// The only other candidate stands on another feature (3 widths away): no fallback, the duplicate's refusal.
static void other_feature_is_no_fallback(void) {
    synth_truth t;
    fit_result r;
    int st = fit_with_duplicate(3.0f, &t, &r);
    printf("  other feature: status %d, %s\n", st, r.no_ridge_why ? r.no_ridge_why : "-");
    CHECK(st == CORE_ERR_NO_RIDGE && r.no_ridge_why != NULL);
    CHECK(fh_state.fallbacks == 0u);
    CHECK(r.trace_n > 0u && r.trace[r.trace_n - 1u].run == 0u);
}

int main(void) {
    RUN(weak_duplicate_falls_back);
    RUN(other_feature_is_no_fallback);
    CHECK_EXIT();
}
