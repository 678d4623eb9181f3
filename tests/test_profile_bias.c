// Goal: the template family measures a clean ridge of each kind it is made for without bias:
// noise-free, an ideal scan of a cosine, a gaussian and a semicircular (bead) ridge gives h and w (the
// contract's crest height and FWHM, measured on the fitted profile) at the truth.
// Method: the synthetic cases of sim/synth/synth_cases.c, each at its own size and at a second size, pose
// and grid (aspect ratio h / w changes the fit's orthogonal distances, so one size alone would not do);
// the first of each on a grid along the ridge, the second across it at 61 deg.
// Tolerances, relative: the issue asks for 0.1 % in h and w. The cosine (default member, s = 0) and the
// gaussian (long-tailed end, s = -1) meet it (measured: cosine h -0.023 % / -0.018 %, w +0.074 % /
// +0.070 %; gaussian h -0.001 % / +0.005 %, w +0.003 % / -0.020 %; the cosine on the grid along it at six
// phases of the grid: h within 0.037 %, w +0.053 .. +0.083 %: the fit's least squares leaves out the
// foot band, on which the cosine table reads w +0.045 % (tools/derive_profile_tables.py check); a table
// derived without it read -0.011 .. +0.060 % here but let the fit report a step as a ridge:
// core/ridge_profile.c). Before, with the paper's 11 control points, the
// cosine read h +0.24 %: its crest sat on a knot (the centre control point), where a cubic B-spline's
// third derivative jumps, so no table could take a cosine's crest; 12 points put the crest mid-span
// (core/ridge_profile.c, where the tables' derivation is). The bead (s = 1) does NOT meet it: h -0.11 %, w
// -0.18 % along (a grid row on its foot), h -0.17 %, w +0.13 % across; asserted at 0.2 % in h and 0.25 %
// in w so that a regression shows: the table's worst reading is 0.20 % (rows on the foot: w -0.199 %,
// tools/derive_profile_tables.py check) and the fit's stop adds some hundredths, as the cosine's w shows
// (up to +0.083 % where its table reads 0.000 % on every point). Cause: a cubic B-spline with flat
// wings cannot take a semicircle's vertical foot; its best member misses the circle by up to 0.5 % of h
// near the foot and the misfit, seen through a scan's few rows (ten across this bead), moves h and w
// with the grid's phase. The 11-point bead end met the base 1.5 % of h outside the circle's foot, so a row on the foot (here: 1.5 mm
// = 5 x 0.3 mm) lay under its wall and pulled w in by 1.6 %; the 12-point end's table is chosen on the
// worst reading over scans with and without a row on the foot (ridge_profile.c), which brought that case
// to -0.20 % at the price of the grid across (-0.17 % from +0.02 %). Each figure fails for a family that
// cannot reach the shape: the cosine-like bump alone reads the gaussian h -1.8 % w +2.4 %.
#include "tests/check.h"       // RUN, CHECK
#include "tests/fit_harness.h" // fh_load, fh_config, fh_run, fh_compare

typedef struct bias_case {
    const char *name;
    double h_scale, w_scale; // of the case's own h and w (a bead keeps its radius: w = 0)
    double angle_deg, grid;  // in-plane angle, grid step (mm)
    double h_tol, w_tol;     // relative
    double offset;           // added to the case's ridge offset (mm): the grid's phase under the ridge
} bias_case;

static void clean_profile(const bias_case *b) {
    synth_spec s;
    CHECK(synth_case(b->name, 1u, &s) == 0);
    s.h *= b->h_scale, s.w *= b->w_scale;
    s.angle_deg = b->angle_deg;
    s.grid_step = b->grid;
    s.ridge_offset += b->offset;
    s.noise_sigma = 0.0;
    synth_truth t;
    fit_result r;
    CHECK(fh_fit_auto(&s, &t, &r) == CORE_OK);
    fh_err e = fh_compare(&r, &t);
    printf("  %-8s h %.5f (true %.5f, %+.3f %%)  w %.5f (true %.5f, %+.3f %%)  s %+.3f\n", b->name, r.h, t.h,
           100.0 * e.dh / t.h, r.w, t.w, 100.0 * e.dw / t.w, r.params.s);
    CHECK(fabs(e.dh) <= b->h_tol * fabs(t.h));
    CHECK(fabs(e.dw) <= b->w_tol * t.w);
}

static void run_cases(const bias_case *b, int n) {
    for (int i = 0; i < n; i++) clean_profile(&b[i]);
}

static void gaussian(void) {
    static const bias_case b[] = {{"gaussian", 1.0, 1.0, 0.0, 0.3, 0.001, 0.001, 0.0},
                                  {"gaussian", 0.6, 0.8, 61.0, 0.25, 0.001, 0.001, 0.0}};
    run_cases(b, 2);
}

static void cosine(void) {
    static const bias_case b[] = {{"cosine", 1.0, 1.0, 0.0, 0.3, 0.001, 0.001, 0.0},
                                  {"cosine", 0.6, 0.8, 61.0, 0.25, 0.001, 0.001, 0.0}};
    run_cases(b, 2);
}

// The grid's phase under the ridge moves where the rows sample the member's misfit: five more phases of
// the 0.3 mm grid along the cosine (0 is the first case above).
static void cosine_grid_phases(void) {
    bias_case b[5];
    for (int k = 0; k < 5; k++) b[k] = (bias_case){"cosine", 1.0, 1.0, 0.0, 0.3, 0.001, 0.001, 0.05 * (k + 1)};
    run_cases(b, 5);
}

static void bead(void) {
    static const bias_case b[] = {{"bead", 1.0, 1.0, 0.0, 0.3, 0.002, 0.0025, 0.0}, {"bead", 1.0, 1.0, 61.0, 0.25, 0.002, 0.0025, 0.0}};
    run_cases(b, 2);
}

int main(void) {
    RUN(gaussian);
    RUN(cosine);
    RUN(cosine_grid_phases);
    RUN(bead);
    CHECK_EXIT();
}
