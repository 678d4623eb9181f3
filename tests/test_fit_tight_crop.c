// Goal: a ridge in a tight crop, the base only 2.5-3 w across (issue 9, class 6), is measured: the
// base plane under it must not be taken from the feature's top or a flank (core/fit/init_base.c,
// outline_plane: the base stands on the scan's outline).
// Method: generated scenes (sim/synth), drawn as the corpus's tight crops are but from this test's own
// stream and at the steep end of their widths: h 1-3 mm, w 1-1.5 h (where main failed), a box 2-6 w
// along and 1.25-1.5 w either side of the axis, turned anywhere in the plane, the four profiles of
// the corpus's coverage category (b-spline, cosine, trapezoid with flanks of 50-75 deg, gaussian),
// on the ideal grid with 1 % noise or the touch probe (0.5 mm ball, surface points, 5 um noise: its
// contacts crowd on a narrow feature's convex top and edges, so the feature holds more points than
// the base strips beside it). Each is fitted by AUTO and judged with the corpus's tolerances (h 10 %,
// w 15 %, axis within 0.3 w, direction 5 deg, normal 10 deg). On main (4b3ecc3) 34 of the 40 were
// measured (every failure on the touch probe: the robust plane on a trapezoid's top or on a flank,
// then refused); with the outline's plane and no quadric bent under the feature 39. The one left (a
// trapezoid of w/h 1.47 whose plane is still a flank's) is counted, not hidden.
#include <math.h>              // fabs
#include "tests/check.h"       // RUN, CHECK
#include "tests/fit_harness.h" // fh_load, fh_config, fh_run, fh_compare

#define SCENES 40u
#define MEASURED_MIN 38u // of SCENES (39 on x86-64, one of slack for another target's rounding); main (4b3ecc3): 34

// The test's own stream (a 64-bit LCG: the same scenes on every machine), uniform in [lo, hi).
static uint64_t rng = 0x7419c0ffeeULL;
static double uniform(double lo, double hi) {
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(rng >> 11) / 9007199254740992.0;
}

static const synth_profile profiles[] = {SYNTH_PROFILE_BSPLINE, SYNTH_PROFILE_COSINE, SYNTH_PROFILE_TRAPEZOID,
                                         SYNTH_PROFILE_GAUSSIAN};

// Scene k: a tight crop about one ridge.
static void scene(unsigned k, synth_spec *s) {
    double h = uniform(1.0, 3.0), w = h * uniform(1.0, 1.5);
    double half_along = uniform(2.0, 6.0) * w, half_across = uniform(1.25, 1.5) * w;
    synth_spec_default(s);
    s->profile = profiles[k % 4u];
    s->h = h, s->w = w;
    s->ridges = 1;
    s->fillet_r = 0.1 * h;
    double side = 2.0 * sqrt(half_along * half_along + half_across * half_across) + 8.0 * w;
    s->part_len = s->part_wid = side;
    s->grid_step = w / 10.0;
    s->crop = SYNTH_CROP_BOX;
    s->crop_half_along = half_along, s->crop_half_across = half_across;
    if (s->profile == SYNTH_PROFILE_TRAPEZOID) s->flank_deg = uniform(50.0, 75.0);
    if ((k / 4u) % 2u) {
        s->scanner = SYNTH_SCANNER_CMM;
        s->tip_r = 0.5, s->output = SYNTH_OUT_SURFACE, s->noise_sigma = 0.005;
    } else {
        s->scanner = SYNTH_SCANNER_IDEAL;
        s->noise_sigma = 0.01 * h;
    }
    s->rot_deg[2] = uniform(-180.0, 180.0);
    char err[200];
    if (s->profile == SYNTH_PROFILE_TRAPEZOID && synth_validate(s, err, sizeof err)) s->profile = SYNTH_PROFILE_COSINE;
}

static bool measured(unsigned k, const synth_spec *s) {
    synth_truth t;
    if (fh_load(s, &t)) return false;
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    fit_result r;
    int st = fh_run(&c, &r, 256);
    fh_err e = fh_compare(&r, &t);
    bool ok = st == CORE_OK && fabs(e.dh) <= 0.10 * fabs(t.h) && fabs(e.dw) <= 0.15 * t.w && e.offset <= 0.3 * t.w &&
              e.angle_deg <= 5.0 && e.normal_deg <= 10.0;
    printf("  %2u profile %d %s w/h %.2f across %.2f w: h %.4f / %.4f w %.4f / %.4f normal %.1f deg %s\n", k,
           (int)s->profile, s->scanner == SYNTH_SCANNER_CMM ? "cmm  " : "ideal", t.w / t.h,
           s->crop_half_across / s->w, r.h, t.h, r.w, t.w, e.normal_deg,
           r.no_ridge_why ? r.no_ridge_why : (ok ? "" : "(off)"));
    return ok;
}

static void tight_crops_measured(void) {
    unsigned ok = 0;
    for (unsigned k = 0; k < SCENES; k++) {
        synth_spec s;
        scene(k, &s);
        ok += measured(k, &s) ? 1u : 0u;
    }
    printf("  %u of %u measured\n", ok, SCENES);
    CHECK(ok >= MEASURED_MIN);
}

int main(void) {
    RUN(tight_crops_measured);
    CHECK_EXIT();
}
