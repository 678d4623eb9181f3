// Goal: the template family measures a clean ridge of each kind it is made for without bias:
// noise-free, an ideal scan of a cosine, a gaussian and a semicircular (bead) ridge gives h and w (the
// contract's crest height and FWHM, measured on the fitted profile) at the truth.
// Method: the synthetic cases of sim/synth/synth_cases.c, each at its own size and at a second size, pose
// and grid (aspect ratio h / w changes the fit's orthogonal distances, so one size alone would not do);
// the first of each on a grid along the ridge, the second across it at 61 deg; the cosine at five more
// phases of its grid, the bead at two more phases and two more sizes, grids and directions.
// Tolerances, relative: the 0.1 % in h and w, for every case. Measured:
// - cosine (default member, s = 0): h +0.004 % / -0.006 %, w +0.038 % / +0.061 %; along it at six
//   phases h within 0.051 %, w +0.038 .. +0.085 %: the fit's least squares leaves out the foot band, on
//   which the cosine table reads w +0.045 % (tools/derive_profile_tables.py check); a table derived
//   without it read -0.011 .. +0.060 % here but let the fit report a step as a ridge
//   (core/ridge_profile.c). With the paper's 11 control points the cosine read h +0.24 %: its crest sat
//   on a knot, where a cubic B-spline's third derivative jumps; 12 points put the crest mid-span.
// - gaussian (long-tailed end, s = -1): h -0.007 % / +0.030 %, w -0.037 % / -0.002 %.
// - bead (s = 1): along with a row on its foot h -0.010 %, w -0.029 %; across h +0.008 %, w +0.000 %;
//   along at two more phases h +0.004 / -0.003 %, w +0.001 / +0.004 %; radius 1.05 mm on a 0.2 mm grid
//   at 30 deg h -0.061 %, w +0.018 %; radius 2.1 mm on a 0.35 mm grid at 90 deg h -0.073 %,
//   w +0.027 %. The bead end is rational (a NURBS: weights on the corner, shoulder and crest pair,
//   core/ridge_profile.c) and lies within 3.7e-5 of the radius of the semicircle; its table reads
//   every grid phase within 0.006 %, so what is left here is where the fit stops (s 0.998 .. 1.007).
//   The plain cubic B-spline end before it could not take a semicircle's vertical foot: its best
//   member missed the circle by 0.57 % of h near the foot, and seen through a scan's few rows (ten
//   across this bead) the misfit moved h and w with the grid's phase: h -0.10 .. -0.16 %, w -0.21 ..
//   +0.18 % on these six cases, each over 0.1 %.
//   Not asserted, the limit left: the case's own 0.5 mm grid along it (three rows a radius, one on the
//   foot) reads h -0.010 %, w -0.19 % (the plain end: h -0.18 %, w -0.44 %): nothing scans its wall
//   between the foot and 0.75 h, and the fit stops past the bead (s 1.009), where the first step
//   towards the flat end trades with h and w. Holding the member at the bead over the first half of
//   the window past it read that grid w -0.08 % but turned corpus seed 2026 probe/24 inexact (w +51 %).
// Each figure fails for a family that cannot reach the shape: the cosine-like bump alone reads the
// gaussian h -1.8 % w +2.4 %, and the plain B-spline bead end fails all six of the bead's.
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
    static const bias_case b[] = {{"bead", 1.0, 1.0, 0.0, 0.3, 0.001, 0.001, 0.0}, {"bead", 1.0, 1.0, 61.0, 0.25, 0.001, 0.001, 0.0}};
    run_cases(b, 2);
}

// The bead on other grids: the 0.3 mm grid along it at two more phases (a row on the foot above, here
// none), and two other sizes on other grids and directions.
static void bead_grids(void) {
    static const bias_case b[] = {{"bead", 1.0, 1.0, 0.0, 0.3, 0.001, 0.001, 0.1},
                                  {"bead", 1.0, 1.0, 0.0, 0.3, 0.001, 0.001, 0.2},
                                  {"bead", 0.7, 1.0, 30.0, 0.2, 0.001, 0.001, 0.0},
                                  {"bead", 1.4, 1.0, 90.0, 0.35, 0.001, 0.001, 0.07}};
    run_cases(b, 4);
}

int main(void) {
    RUN(gaussian);
    RUN(cosine);
    RUN(cosine_grid_phases);
    RUN(bead);
    RUN(bead_grids);
    CHECK_EXIT();
}
