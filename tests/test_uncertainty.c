// Goal: the reported h_sigma, w_sigma are calibrated (the scatter of h and w over seeded scans matches
// them) and h, w are unbiased, on both scanner types; U95 follows from the degrees of freedom.
// Method: calib_harness.h's seeded scenes (cosine ridge h 2 w 3, random pose) on the touch-probe grid
// and the laser; CALIB_N (50) fits per scanner, the least.
// - At noise 0.05 mm (calib_judge, the figures): scatter over the rms reported sigma within
//   0.8-1.25, asserted on both scanners for h and w (the 1-D estimate before gave 1.6-1.7; one
//   residual variance for every point gave the probe's w 0.80, its flanks carrying less of the
//   vertical noise than the base: fit_cov.c's sandwich, 0.96-0.99; with the weighted residuals below
//   probe h 0.87, w 0.96, laser h 1.04, w 1.01). Mean error within 3 standard errors or 0.1 %: met by
//   h and w on both scanners, asserted (probe h +0.05 %, 1.8 se, w -0.02 %; laser h +0.05 %, 1.5 se,
//   w +0.03 %; h was +0.33 % and +0.28 % before the profile family measured a clean cosine). The
//   fits' noise shape (eps, below) is asserted where the scanners' noise puts it.
// - The weighted least squares' foot band (fit_cost.c's foot_height) takes a point by the height of
//   its foot on the profile along the noise, not by its own height: by its own, a point just outside
//   the band's edge stayed in more often when its noise pushed it away from the band, so the kept
//   points there leaned outwards (bench_uncertainty's 100 seeds: probe 0.05 mm w +0.146 %, 4.4 se ->
//   +0.027 %; laser 0.2 mm w +0.471 %, 3.1 se -> +0.237 %, 1.5 se, its noise part +0.518 % -> +0.285 %).
// - The noise's own part (calib_noise_run: each seed fitted noise-free and at 0.2 mm, so the family's
//   misfit cancels in each pair), gate lines printed, asserted on both scanners for h and w. Plain
//   orthogonal residuals read h high by it, growing with sigma^2 (probe +0.99 %, 8 se; laser +0.43 %,
//   4.7 se): noise along z reaches a flank's orthogonal distance by cos^2 of its slope, so the least
//   squares bought noise away by steepening. fit_cost.c's weighted residual (the height over the
//   profile over sqrt(1 + eps g'^2), eps the noise's across-to-along variance estimated from the scan)
//   leaves probe h +0.26 % (2.2 se), w -0.33 % (1.9 se); laser h +0.20 % (1.9 se), w +0.34 % (1.4 se;
//   +0.51 % before the foot band's foot_height; +0.32 % with orthogonal residuals: the laser's noise,
//   along the camera ray, differs between the lit flanks, which one eps does not describe).
//   The laser's w (bench_uncertainty, 0.2 mm: the noise's part +0.54 %, 3.5 se, on its 100 seeds; +0.30 %, 2.6 se,
//   median +0.31 %, on 256), measured with the noise-free scan's points plus parts of their noise: the noise along
//   the ridge alone moves w by +0.03 %, along the normal alone +0.22 %, across it alone +0.37 %, across and along
//   the normal without the part along the ridge -0.06 % (100 seeds each, 1 se about 0.15 %). The synthetic
//   scanner's camera turns with the table, so in the ridge's frame the ray's across part changes sign across the
//   ridge (cov(across, normal) +0.35 sigma^2 on the base left of it, -0.35 right, 0 on the crest, mixed by
//   occlusion near the feet): a single tilt per region does not hold there, and a term odd in g' (variance 1 - 2 b
//   g' + eps g'^2) would fit b = 0: the measured -2 g' cov_yz lowers both flanks' height variance alike, an even
//   part, which eps has. What biases w is the data's mean height at a measured across position, not the weights:
//   E[z | y] - g(y) = var_y g''/2 + (p'/p) (g' var_y - cov_yz) (p the points' density across), measured +0.013 mm
//   at the feet, -0.005 on the crest, +0.006 on the base beside the feet. Tried and not kept: subtracting the
//   curvature part var_y g''/2 from the height residual (var_y = eps times the variance along the normal): w's
//   noise part +0.30 -> +0.22 % but h's +0.19 -> +0.34 % (5.8 se, 256 seeds), one across variance being too large
//   for the crest and too small for the feet; the density part needs the per-point ray, which an xyz scan does not
//   carry.
//   Tried and not kept: a corrected score taking each point's expected noise square off (probe h
//   +0.38 %, but a 17 %-noise scene's w +12 %, test_fit_robust class7_noise, and a corpus case past its
//   limit); Sampson's d / sqrt(c^2 + eps (1 - c^2)) (probe h +0.55 %, laser +0.32 %: an orthogonal
//   distance's second-order curvature part left); the distance in the noise's metric (across scaled
//   by 1 / sqrt(eps); figures as now and 6 % fewer instructions on the corpus's slowest case, but its
//   yaw derivative missed test_fit_objective's differences by 8-15 %, not understood in time).
// The large set (100 seeds per set, noise 0.2 mm too) is `make bench` (tests/bench/bench_uncertainty.c),
// which prints the same gate lines.
#include "tests/check.h"         // RUN, CHECK
#include "tests/calib_harness.h" // calib_run, calib_print, calib_judge, calib_noise_run, calib_judge_noise
#include "core/fit_cov.h"        // fit_student_t95

#define CALIB_N 50

// h_rel, w_rel: the present bound on |mean error| / truth where the bias figure is not met yet
// (0: the figure itself is asserted). eps_lo, eps_hi: where the fits' mean noise shape (the noise's
// variance across the base normal over along it, which weights the residuals) must lie for the
// scanner's known noise: the probe's is vertical (0, floored at 0.02); the laser's is along the camera
// ray, 40 deg above the table, all round it: across a ridge cos^2 40 / 2 of the variance, along the
// normal sin^2 40, 0.71 on an open base, less where a flank hides the part of the turn that would see
// it across (measured 0.61; the probe 0.07).
static void calibrated(synth_scanner scanner, const char *label, double grid, double h_rel, double w_rel, double eps_lo,
                       double eps_hi) {
    calib_stats o;
    CHECK(calib_run(scanner, 0.05, grid, CALIB_N, &o) == 0);
    calib_print(label, 0.05, &o);
    calib_verdict v = calib_judge(label, 0.05, &o, CALIB_H, CALIB_W);
    CHECK(o.failed == 0 && o.n == CALIB_N);
    CHECK(o.eps >= eps_lo && o.eps <= eps_hi);
    CHECK(v.h_ratio_ok);
    CHECK(v.w_ratio_ok);
    if (h_rel > 0.0) CHECK(fabs(o.h_bias) <= h_rel * CALIB_H);
    else CHECK(v.h_bias_ok);
    if (w_rel > 0.0) CHECK(fabs(o.w_bias) <= w_rel * CALIB_W);
    else CHECK(v.w_bias_ok);
}

static void touch_probe_calibrated(void) { calibrated(SYNTH_SCANNER_CMM, "probe", 0.5, 0.0, 0.0, 0.02, 0.15); }
static void laser_calibrated(void) { calibrated(SYNTH_SCANNER_LASER, "laser", 0.3, 0.0, 0.0, 0.45, 0.9); }

// The noise's own part of the mean error at 0.2 mm, paired with the noise-free fits: the issue's
// figure (3 standard errors or 0.1 %) for h and w.
static void noise_unbiased(synth_scanner scanner, const char *label, double grid) {
    calib_noise_part o = {0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    CHECK(calib_noise_run(scanner, 0.2, grid, CALIB_N, &o) == 0);
    int h_ok = 0, w_ok = 0;
    calib_judge_noise(label, 0.2, &o, CALIB_H, CALIB_W, &h_ok, &w_ok);
    CHECK(h_ok);
    CHECK(w_ok);
}

static void touch_probe_noise_unbiased(void) { noise_unbiased(SYNTH_SCANNER_CMM, "probe", 0.5); }
static void laser_noise_unbiased(void) { noise_unbiased(SYNTH_SCANNER_LASER, "laser", 0.3); }

// Student's t at 95 %: the table's values, the series within 2e-4 of the exact t from 10 degrees up,
// and the normal 1.96 in the limit.
static void student_t(void) {
    CHECK_NEAR(fit_student_t95(1.0f), 12.7062f, 1e-3f);
    CHECK_NEAR(fit_student_t95(5.5f), 2.5706f, 1e-3f); // the integer below: never smaller than exact
    CHECK_NEAR(fit_student_t95(10.0f), 2.2281f, 2e-4f);
    CHECK_NEAR(fit_student_t95(20.0f), 2.0860f, 2e-4f);
    CHECK_NEAR(fit_student_t95(30.0f), 2.0423f, 2e-4f);
    CHECK_NEAR(fit_student_t95(120.0f), 1.9799f, 2e-4f);
    CHECK_NEAR(fit_student_t95(1e6f), 1.9600f, 2e-4f);
    CHECK_NEAR(fit_student_t95(0.2f), 12.7062f, 1e-3f);
}

// The scene s made and fitted automatically (its truth in t, the configuration left in c).
static void fit_auto(const synth_spec *s, synth_truth *t, fit_config *c, fit_result *r) {
    CHECK(fh_load(s, t) == 0);
    fh_config(c, FIT_STRATEGY_AUTO);
    CHECK(fh_run(c, r, 256) == CORE_OK);
}

// U95 is sigma times Student's t for a region scan's hundreds of degrees of freedom (1.96-2.0); with h
// locked (strategy D, the operator's value) w's uncertainty still comes from the data, and h's is
// not claimed to (sigma = |h|, the undetermined value).
static void u95_and_locks(void) {
    synth_spec s;
    calib_scene(SYNTH_SCANNER_IDEAL, 0.05, 0.3, 0, &s);
    synth_truth t;
    fit_config c;
    fit_result r;
    fit_auto(&s, &t, &c, &r);
    printf("  auto: h_sigma %.5f U95 %.5f (k %.3f), w_sigma %.5f U95 %.5f\n", r.h_sigma, r.h_U95, r.h_U95 / r.h_sigma,
           r.w_sigma, r.w_U95);
    CHECK(r.h_U95 / r.h_sigma >= 1.96f && r.h_U95 / r.h_sigma <= 2.0f);
    CHECK(r.w_U95 / r.w_sigma >= 1.96f && r.w_U95 / r.w_sigma <= 2.0f);
    float w_auto = r.w_sigma;
    fh_config(&c, FIT_STRATEGY_D);
    c.has_start = true;
    c.start = r.params;
    c.lock_mask = FIT_BIT(FIT_H);
    CHECK(fh_run(&c, &r, 256) == CORE_OK);
    printf("  D with h locked: h_sigma %.5f, w_sigma %.5f\n", r.h_sigma, r.w_sigma);
    CHECK(r.h_sigma == fabsf(r.h));
    CHECK(r.w_sigma > 0.5f * w_auto && r.w_sigma < 2.0f * w_auto);
}

// A noise-free scan's residuals are the template's smooth misfit, so neighbours correlate (rho near 1)
// and the effective count falls to 2 % of the footprint. That lowers the degrees of freedom and raises
// k; it must not make h and w undetermined (sigma = |h|, |w|, which the no-ridge rule refuses): 8 mm
// of a ridge 3 wide, a few hundred footprint points, is measured to 0.3 % and its sigma says so.
static void clean_short_ridge_determined(void) {
    synth_spec s;
    calib_scene(SYNTH_SCANNER_IDEAL, 0.0, 0.5, 0, &s);
    s.part_len = 8.0, s.part_wid = 24.0, s.angle_deg = 10.0;
    synth_truth t;
    fit_config c;
    fit_result r;
    fit_auto(&s, &t, &c, &r);
    fh_err e = fh_compare(&r, &t);
    printf("  clean 8 mm: h %.4f (err %+.4f) sigma %.5f U95 %.5f, w %.4f (err %+.4f) sigma %.5f U95 %.5f\n", r.h, e.dh,
           r.h_sigma, r.h_U95, r.w, e.dw, r.w_sigma, r.w_U95);
    CHECK(r.h_sigma > 0.0f && r.h_sigma < 0.01f * r.h);
    CHECK(r.w_sigma > 0.0f && r.w_sigma < 0.01f * r.w);
    CHECK(r.w_U95 > 1.96f * r.w_sigma); // fewer degrees of freedom: k above the normal's
}

int main(void) {
    RUN(student_t);
    RUN(clean_short_ridge_determined);
    RUN(u95_and_locks);
    RUN(touch_probe_calibrated);
    RUN(laser_calibrated);
    RUN(touch_probe_noise_unbiased);
    RUN(laser_noise_unbiased);
    CHECK_EXIT();
}
