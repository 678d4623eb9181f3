// Test and bench helper: calibration of the reported uncertainty over seeded scans. The scene is the
// issue's: a cosine ridge h 2, w 3 on a generic part in a random pose (random in-plane angle; for the
// touch probe also a random turn of the part about the vertical), scanned by a touch-probe grid (CMM, 0.5 mm ball, vertical
// heights) or by the laser line scanner, with gaussian noise. Per set: the mean error of h and w in
// standard errors, and the scatter of the errors over the rms reported sigma (1 when calibrated).
#ifndef TESTS_CALIB_HARNESS_H
#define TESTS_CALIB_HARNESS_H

#include <stdlib.h>            // srand, rand
#include "tests/fit_harness.h" // fh_load, fh_run, fh_compare

typedef struct calib_stats {
    int n, failed;                 // fits measured, fits that did not end CORE_OK
    double h_bias, w_bias;         // mean error (mm)
    double h_bias_se, w_bias_se;   // mean error over its standard error
    double h_ratio, w_ratio;       // scatter (sample sd) over rms reported sigma
    double h_ratio_mad, w_ratio_mad; // the same with a robust scatter (1.4826 MAD): a gross fit error
                                   // (a wrong minimum) shows as sd >> MAD, a wrong sigma moves both
    double h_U95_cover, w_U95_cover; // share of fits whose |error| <= U95
    double ms;                     // mean fit time
    double eps;                    // mean of the fits' noise shape (across / along the base normal,
                                   // fit_footprint_noise_shape at the optimum)
} calib_stats;

#define CALIB_H 2.0
#define CALIB_W 3.0

static void calib_scene(synth_scanner scanner, double noise, double grid, int i, synth_spec *s) {
    synth_case("cosine", (uint64_t)(1000 + i), s);
    s->h = CALIB_H, s->w = CALIB_W;
    s->scanner = scanner;
    s->noise_sigma = noise;
    s->grid_step = grid;
    srand((unsigned)(7 + i));
    s->angle_deg = 180.0 * rand() / RAND_MAX;
    s->trans[0] = 5.0 * rand() / RAND_MAX, s->trans[1] = 5.0 * rand() / RAND_MAX;
    if (scanner == SYNTH_SCANNER_CMM) {
        s->tip_r = 0.5, s->output = SYNTH_OUT_VERTICAL;
        s->rot_deg[0] = 0, s->rot_deg[1] = 0;
        s->rot_deg[2] = 180.0 * rand() / RAND_MAX;
    } else {
        s->crop = SYNTH_CROP_NONE; // the laser's own coverage of the small part
    }
}

#define CALIB_N_MAX 256

static int calib_cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

// The median of e[0..n-1] (sorts e).
static double calib_median(double *e, int n) {
    qsort(e, (size_t)n, sizeof *e, calib_cmp);
    return n % 2 ? e[n / 2] : 0.5 * (e[n / 2 - 1] + e[n / 2]);
}

// 1.4826 times the median absolute deviation of e[0..n-1] from their median (overwrites e).
static double calib_mad(double *e, int n) {
    double med = calib_median(e, n);
    for (int i = 0; i < n; i++) e[i] = fabs(e[i] - med);
    return 1.4826 * calib_median(e, n);
}

// Scan i of the set made and fitted automatically: its errors in *e, the fit in *r. Returns 0, -1 when
// the scan could not be made, -2 when the fit did not end CORE_OK.
static int calib_fit_error(synth_scanner scanner, double noise, double grid, int i, fh_err *e, fit_result *r) {
    synth_spec s;
    calib_scene(scanner, noise, grid, i, &s);
    synth_truth t;
    if (fh_load(&s, &t)) return -1;
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    if (scanner == SYNTH_SCANNER_CMM) c.probe = (ridge_probe)s.output, c.tip_r = (float)s.tip_r;
    if (fh_run(&c, r, 256) != CORE_OK) return -2;
    *e = fh_compare(r, &t);
    return 0;
}

// Fits n (<= CALIB_N_MAX) seeded scans; returns 0, or -1 when a scan could not be made.
static int calib_run(synth_scanner scanner, double noise, double grid, int n, calib_stats *o) {
    double sh = 0, sw = 0, sh2 = 0, sw2 = 0, vh = 0, vw = 0, ms = 0, eps = 0;
    int cov_h = 0, cov_w = 0, m = 0, failed = 0;
    static double eh[CALIB_N_MAX], ew[CALIB_N_MAX];
    if (n > CALIB_N_MAX) return -1;
    for (int i = 0; i < n; i++) {
        fh_err e;
        fit_result r;
        int rc = calib_fit_error(scanner, noise, grid, i, &e, &r);
        if (rc == -1) return -1;
        if (rc) {
            failed++;
            continue;
        }
        eh[m] = e.dh, ew[m] = e.dw;
        sh += e.dh, sw += e.dw, sh2 += e.dh * e.dh, sw2 += e.dw * e.dw;
        vh += (double)r.h_sigma * r.h_sigma, vw += (double)r.w_sigma * r.w_sigma;
        cov_h += fabs(e.dh) <= r.h_U95, cov_w += fabs(e.dw) <= r.w_U95;
        ms += r.elapsed_us / 1000.0;
        eps += fh_state.ls_eps; // the fit's last estimate, the covariance's
        m++;
    }
    o->n = m, o->failed = failed;
    if (m < 2) return -1;
    double mh = sh / m, mw = sw / m;
    double sdh = sqrt((sh2 - m * mh * mh) / (m - 1)), sdw = sqrt((sw2 - m * mw * mw) / (m - 1));
    o->h_bias = mh, o->w_bias = mw;
    o->h_bias_se = mh / (sdh / sqrt(m)), o->w_bias_se = mw / (sdw / sqrt(m));
    o->h_ratio = sdh / sqrt(vh / m), o->w_ratio = sdw / sqrt(vw / m);
    o->h_ratio_mad = calib_mad(eh, m) / sqrt(vh / m), o->w_ratio_mad = calib_mad(ew, m) / sqrt(vw / m);
    o->h_U95_cover = (double)cov_h / m, o->w_U95_cover = (double)cov_w / m;
    o->ms = ms / m;
    o->eps = eps / m;
    return 0;
}

// The noise's own part of the mean error: each seed's scan fitted noise-free and at `noise`, the same
// part, pose and sampling, so the template family's own misfit of the profile (the noise-free bias)
// cancels in each pair and the difference is what the noise adds. Mean, standard error and median of the
// paired differences of h and w over n seeds (<= CALIB_N_MAX); returns 0, or -1 when a scan could not
// be made or a fit failed.
typedef struct calib_noise_part {
    int n;
    double dh, dw;       // mean of (noisy error - noise-free error), mm
    double dh_se, dw_se; // its standard error, mm
    double dh_med, dw_med; // their median, mm: a mean far from it is carried by a few seeds
} calib_noise_part;

static int calib_noise_run(synth_scanner scanner, double noise, double grid, int n, calib_noise_part *o) {
    double sh = 0, sw = 0, sh2 = 0, sw2 = 0;
    static double eh[CALIB_N_MAX], ew[CALIB_N_MAX];
    if (n < 2 || n > CALIB_N_MAX) return -1;
    for (int i = 0; i < n; i++) {
        fh_err clean, noisy;
        static fit_result r;
        if (calib_fit_error(scanner, 0.0, grid, i, &clean, &r) || calib_fit_error(scanner, noise, grid, i, &noisy, &r))
            return -1;
        double dh = noisy.dh - clean.dh, dw = noisy.dw - clean.dw;
        sh += dh, sw += dw, sh2 += dh * dh, sw2 += dw * dw;
        eh[i] = dh, ew[i] = dw;
    }
    o->n = n;
    o->dh = sh / n, o->dw = sw / n;
    o->dh_med = calib_median(eh, n), o->dw_med = calib_median(ew, n);
    o->dh_se = sqrt((sh2 - n * o->dh * o->dh) / (n - 1) / n), o->dw_se = sqrt((sw2 - n * o->dw * o->dw) / (n - 1) / n);
    return 0;
}

// The figures for one measure: the scatter over the reported sigma within 0.8-1.25, and the
// mean error within 3 standard errors of zero or within 0.1 % of the true value.
#define CALIB_RATIO_LO 0.8
#define CALIB_RATIO_HI 1.25
#define CALIB_BIAS_SE 3.0
#define CALIB_BIAS_REL 0.001

typedef struct calib_verdict {
    int h_ratio_ok, w_ratio_ok, h_bias_ok, w_bias_ok;
} calib_verdict;

static int calib_ratio_ok(double r) { return r >= CALIB_RATIO_LO && r <= CALIB_RATIO_HI; }
static int calib_bias_ok(double bias, double bias_se, double truth) {
    return fabs(bias_se) <= CALIB_BIAS_SE || fabs(bias) <= CALIB_BIAS_REL * fabs(truth);
}

// The figures of o against the (h_true, w_true: the scene's truth, for the 0.1 %), one gate
// line per measure.
static calib_verdict calib_judge(const char *label, double noise, const calib_stats *o, double h_true, double w_true) {
    calib_verdict v;
    v.h_ratio_ok = calib_ratio_ok(o->h_ratio), v.w_ratio_ok = calib_ratio_ok(o->w_ratio);
    v.h_bias_ok = calib_bias_ok(o->h_bias, o->h_bias_se, h_true);
    v.w_bias_ok = calib_bias_ok(o->w_bias, o->w_bias_se, w_true);
    const double bias[2] = {o->h_bias, o->w_bias}, se[2] = {o->h_bias_se, o->w_bias_se};
    const double ratio[2] = {o->h_ratio, o->w_ratio}, truth[2] = {h_true, w_true};
    const int rok[2] = {v.h_ratio_ok, v.w_ratio_ok}, bok[2] = {v.h_bias_ok, v.w_bias_ok};
    for (int k = 0; k < 2; k++)
        printf("  gate %-5s noise %.2f %c: scatter/sigma %.2f %s (0.8-1.25); mean error %+.5f mm = %+.2f se = %+.3f %% %s"
               " (3 se or 0.1 %%)\n",
               label, noise, k ? 'w' : 'h', ratio[k], rok[k] ? "PASS" : "FAIL", bias[k], se[k], 100.0 * bias[k] / truth[k],
               bok[k] ? "PASS" : "FAIL");
    return v;
}

// The mean-error figure on the noise's own part (3 standard errors or 0.1 %), one gate line
// per measure; whether each is met in *h_ok, *w_ok.
static void calib_judge_noise(const char *label, double noise, const calib_noise_part *o, double h_true, double w_true,
                              int *h_ok, int *w_ok) {
    const double m[2] = {o->dh, o->dw}, se[2] = {o->dh_se, o->dw_se}, truth[2] = {h_true, w_true};
    const double med[2] = {o->dh_med, o->dw_med};
    int ok[2];
    for (int k = 0; k < 2; k++) {
        ok[k] = calib_bias_ok(m[k], se[k] > 0 ? m[k] / se[k] : 0.0, truth[k]);
        printf("  gate %-5s noise %.2f %c, the noise's part (paired with noise-free, %d seeds): mean error %+.5f mm ="
               " %+.2f se = %+.3f %% %s (3 se or 0.1 %%); median %+.3f %%\n",
               label, noise, k ? 'w' : 'h', o->n, m[k], se[k] > 0 ? m[k] / se[k] : 0.0, 100.0 * m[k] / truth[k],
               ok[k] ? "PASS" : "FAIL", 100.0 * med[k] / truth[k]);
    }
    *h_ok = ok[0], *w_ok = ok[1];
}

static void calib_print(const char *label, double noise, const calib_stats *o) {
    printf("  %-6s noise %.2f: n %3d (failed %d)  h: bias %+.5f mm (%+5.2f se) scatter/sigma %.2f (robust %.2f) U95 covers %3.0f%%"
           "  w: bias %+.5f mm (%+5.2f se) scatter/sigma %.2f (robust %.2f) U95 covers %3.0f%%  noise shape %.2f  %.1f ms/fit\n",
           label, noise, o->n, o->failed, o->h_bias, o->h_bias_se, o->h_ratio, o->h_ratio_mad, 100 * o->h_U95_cover,
           o->w_bias, o->w_bias_se, o->w_ratio, o->w_ratio_mad, 100 * o->w_U95_cover, o->eps, o->ms);
}

#endif
