// ridgefit sweep SCAN --param P [--param2 Q] --range LO:HI:N [--range2 LO:HI:N] --csv FILE [--svg FILE]
// The paper's sensitivity plots (Figs. 6 and 7): M(T(p), S) and H(T(p), S) along one parameter, or over
// a grid of two, around the fitted p (an automatic fit first) with everything else held. h and w ranges
// are absolute values (mm); tx, ty, tz offsets (mm) along the ridge, across it and along the normal;
// rx, ry, rz rotations (degrees) about those axes. CSV: one row per point; SVG: line plot of M and H
// (one parameter: M and H in stacked panels, markers at the fit and at the minimum of M) or a heat
// map of M (two: the fit and the minimum marked); both drawn by svg_plot.c. Prints where M is least.
// Exit 0, 1 when the scan or the fit fails or a file cannot be written, 2 for bad options.
#include <math.h>                   // cos, sin, isfinite
#include <stdio.h>                  // fopen
#include <stdlib.h>                 // strtod
#include <string.h>                 // strcmp, strrchr
#include "core/bins.h"              // bins_build_cloud
#include "core/cloud.h"             // cloud
#include "core/fit.h"               // fit_measure_params
#include "sim/cli/cmd.h"            // cmd_sweep
#include "sim/common/fit_options.h" // fit_options_parse
#include "hal/clock.h"              // clock_now_us
#include "sim/scanio/scan_load.h"   // scan_load
#include "sim/cli/svg_plot.h"       // svg_write_lines, svg_write_heat
#include "sim/common/json_out.h" // cli_print_version

#define SWEEP_N_MAX 201

static cloud sw_cloud;
static bins_storage sw_bs;
static uint8_t sw_safe[CLOUD_POINTS_MAX]; // safe radii: warm-started queries end at once
static fit_state sw_st;
static double sw_M[SWEEP_N_MAX * SWEEP_N_MAX], sw_H[SWEEP_N_MAX * SWEEP_N_MAX];

static const char *const sw_names[] = {"tx", "ty", "tz", "rx", "ry", "rz", "h", "w"};
// Axis labels (with units) of each parameter: pose parameters are offsets from the fitted pose.
static const char *const sw_axis[] = {
    "tx: shift along the ridge from the fit (mm)", "ty: shift across the ridge from the fit (mm)",
    "tz: shift along the normal from the fit (mm)", "rx: rotation about the ridge axis from the fit (deg)",
    "ry: rotation about the across axis from the fit (deg)", "rz: rotation about the normal from the fit (deg)",
    "h: ridge height (mm)", "w: ridge width, FWHM (mm)"};
static const char *const sw_units[] = {"mm", "mm", "mm", "deg", "deg", "deg", "mm", "mm"};

static int param_index(const char *s) {
    for (int i = 0; i < 8; i++)
        if (!strcmp(s, sw_names[i])) return i;
    return -1;
}

static int parse_range(const char *s, double *lo, double *hi, int *n) {
    char *e;
    *lo = strtod(s, &e);
    if (*e != ':') return -1;
    *hi = strtod(e + 1, &e);
    if (*e != ':') return -1;
    long k = strtol(e + 1, &e, 10);
    if (*e || k < 2 || k > SWEEP_N_MAX || !(*hi > *lo)) return -1;
    *n = (int)k;
    return 0;
}

static void rotate(float v[3], const float axis[3], double ang) {
    double c = cos(ang), s = sin(ang), d = (double)(axis[0] * v[0] + axis[1] * v[1] + axis[2] * v[2]);
    double x[3] = {(double)(axis[1] * v[2] - axis[2] * v[1]), (double)(axis[2] * v[0] - axis[0] * v[2]),
                   (double)(axis[0] * v[1] - axis[1] * v[0])};
    for (int k = 0; k < 3; k++) v[k] = (float)((double)v[k] * c + x[k] * s + (double)axis[k] * d * (1 - c));
}

// The fitted params with parameter p set (h, w) or moved (pose) by value.
static fit_params apply(const fit_params *base, int p, double value) {
    fit_params q = *base;
    float across[3] = {base->normal[1] * base->axis_dir[2] - base->normal[2] * base->axis_dir[1],
                       base->normal[2] * base->axis_dir[0] - base->normal[0] * base->axis_dir[2],
                       base->normal[0] * base->axis_dir[1] - base->normal[1] * base->axis_dir[0]};
    const float *axes[3] = {base->axis_dir, across, base->normal};
    if (p <= 2)
        for (int k = 0; k < 3; k++) q.axis_point[k] += (float)value * axes[p][k];
    else if (p <= 5) {
        double ang = value * M_PI / 180.0;
        rotate(q.axis_dir, axes[p - 3], ang);
        rotate(q.normal, axes[p - 3], ang);
    } else if (p == 6) {
        q.h = (float)value;
    } else {
        q.w = (float)value;
        if (q.a < 2.6f * q.w) q.a = 2.6f * q.w;
    }
    return q;
}

// The swept value of parameter p at the fit: h and w absolute, pose offsets 0.
static double centre_of(int p, const fit_result *r) {
    return p == 6 ? (double)r->h : p == 7 ? (double)r->w : 0.0;
}

// Index of the least finite M of n, or -1 when none is finite.
static int min_index(int n) {
    int best = -1;
    for (int i = 0; i < n; i++)
        if (isfinite(sw_M[i]) && (best < 0 || sw_M[i] < sw_M[best])) best = i;
    return best;
}

static const char *base_name(const char *path) {
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

// The sweep as a plot: M and H along p1 (p2 < 0), else a heat map of M over p1 x p2. x1[i], x2[j]
// the swept values; imin the least M (or -1). Returns svg_write_*'s status.
static int write_svg(FILE *g, const char *path, int p1, int p2, const double *x1, int n1, const double *x2, int n2,
                     const fit_result *r, int imin) {
    char title[256], sub[256], fit1[64], fit2[64], min1[96];
    double c1 = centre_of(p1, r), c2 = p2 >= 0 ? centre_of(p2, r) : 0.0;
    double m1 = imin >= 0 ? x1[imin % n1] : (double)NAN, m2 = imin >= 0 && p2 >= 0 ? x2[imin / n1] : (double)NAN;
    snprintf(fit1, sizeof fit1, "fit %.5g %s", c1, sw_units[p1]);
    if (p2 < 0) {
        snprintf(title, sizeof title, "Sensitivity of M and H to %s: %s", sw_names[p1], base_name(path));
        snprintf(sub, sizeof sub, "around the fit (h %.4f mm, w %.4f mm); min M %.4g mm at %s = %.4g %s", (double)r->h,
                 (double)r->w, imin >= 0 ? sw_M[imin] : (double)NAN, sw_names[p1], m1, sw_units[p1]);
        snprintf(min1, sizeof min1, "min M at %.4g %s", m1, sw_units[p1]);
        svg_lines L = {.title = title, .subtitle = sub, .x_label = sw_axis[p1], .x = x1, .n = n1, .n_series = 2,
                       .y = {sw_M, sw_H}, .y_label = {"M(T(p),S) (mm)", "H(T(p),S) (mm)"},
                       .legend = {"M(T(p),S): mean distance (top)", "H(T(p),S): max distance (bottom)"},
                       .n_marks = imin >= 0 ? 2 : 1,
                       .marks = {{SVG_MARK_FIT, c1, 0, fit1}, {SVG_MARK_MIN, m1, 0, min1}}};
        return svg_write_lines(g, &L);
    }
    snprintf(title, sizeof title, "M(T(p),S) over %s x %s: %s", sw_names[p1], sw_names[p2], base_name(path));
    snprintf(sub, sizeof sub, "around the fit (h %.4f mm, w %.4f mm); min M %.4g mm at %s = %.4g %s, %s = %.4g %s",
             (double)r->h, (double)r->w, imin >= 0 ? sw_M[imin] : (double)NAN, sw_names[p1], m1, sw_units[p1], sw_names[p2],
             m2, sw_units[p2]);
    snprintf(fit2, sizeof fit2, "fit");
    snprintf(min1, sizeof min1, "min %.4g mm", imin >= 0 ? sw_M[imin] : (double)NAN);
    svg_heat Hm = {.title = title, .subtitle = sub, .x_label = sw_axis[p1], .y_label = sw_axis[p2],
                   .z_label = "M(T(p),S) (mm)", .nx = n1, .ny = n2, .x_lo = x1[0], .x_hi = x1[n1 - 1],
                   .y_lo = x2[0], .y_hi = x2[n2 - 1], .z = sw_M, .n_marks = imin >= 0 ? 2 : 1,
                   .marks = {{SVG_MARK_FIT, c1, c2, fit2}, {SVG_MARK_MIN, m1, m2, min1}}};
    return svg_write_heat(g, &Hm);
}

static uint64_t sw_clock(void *ctx) {
    (void)ctx;
    return clock_now_us();
}

int cmd_sweep(int argc, char **argv) {
    const char *path = NULL, *csv = NULL, *svg = NULL;
    int p1 = -1, p2 = -1, n1 = 0, n2 = 0;
    double r1[2] = {0, 0}, r2[2] = {0, 0};
    fit_options fo;
    fit_options_default(&fo);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--version")) return cli_print_version("ridgefit"), 0;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            printf("usage: ridgefit sweep SCAN --param P [--param2 Q] --range LO:HI:N [--range2 LO:HI:N]\n"
                   "         --csv FILE [--svg FILE] [--units mm|m] [--probe surface|centres|vertical --tip-r R]\n"
                   "         [the other fit options of ridgefit fit, for the fit swept around]\n"
                   "  P, Q: h, w (absolute, mm), tx, ty, tz (offsets, mm), rx, ry, rz (offsets, degrees)\n"
                   "  --svg: one parameter: M and H in stacked panels, markers at the fit and the least M;\n"
                   "         two: heat map of M with contours, a colour scale, the fit and the least M marked\n");
            return 0;
        }
        if (a[0] == '-' && !v) {
            fprintf(stderr, "ridgefit sweep: %s needs a value\n", a);
            return 2;
        }
        int bad = 0;
        if (!strcmp(a, "--param")) bad = (p1 = param_index(v)) < 0, i++;
        else if (!strcmp(a, "--param2")) bad = (p2 = param_index(v)) < 0, i++;
        else if (!strcmp(a, "--range")) bad = parse_range(v, &r1[0], &r1[1], &n1), i++;
        else if (!strcmp(a, "--range2")) bad = parse_range(v, &r2[0], &r2[1], &n2), i++;
        else if (!strcmp(a, "--csv")) csv = v, i++;
        else if (!strcmp(a, "--svg")) svg = v, i++;
        else if (a[0] == '-') {
            int rc = fit_options_parse(&fo, a, v); // --units, --probe, --tip-r and the fit's other options
            if (rc == -2) {
                fprintf(stderr, "ridgefit sweep: unknown option '%s'\n", a);
                return 2;
            }
            bad = rc != 0, i++;
        } else path = a;
        if (bad) {
            fprintf(stderr, "ridgefit sweep: %s '%s': invalid value\n", a, v);
            return 2;
        }
    }
    if (!path || p1 < 0 || !n1 || !csv || (p2 >= 0) != (n2 > 0)) {
        fprintf(stderr, "ridgefit sweep: need SCAN, --param, --range and --csv (and --range2 with --param2)\n");
        return 2;
    }
    if (p2 < 0) n2 = 1;
    scan_read_opts opts = {.format = SCAN_FMT_AUTO, .scale = fo.scale, .decimate = 1};
    fit_config cfg;
    fit_config_default(&cfg);
    fit_options_to_config(&fo, &cfg);
    static scan_load_info info;
    if (scan_load(path, &opts, &fo.roi, SCAN_LOAD_REDUCE, &sw_cloud, &info) != 0) {
        fprintf(stderr, "ridgefit sweep: %s\n", info.read.error);
        return 1;
    }
    bins b;
    if (bins_build_cloud(&b, &sw_cloud, &sw_bs, sw_safe) != CORE_OK) {
        fprintf(stderr, "ridgefit sweep: %s: cannot index the points\n", path);
        return 1;
    }
    // The sweep prints shapes and distances only: the scan frame's origin rounded to float will do.
    for (int k = 0; k < 3; k++) cfg.origin[k] = (float)info.origin[k];
    cfg.now_us = sw_clock;
    int st = fit_begin(&sw_st, &cfg, &b);
    while (st == CORE_OK || st == FIT_RUNNING) {
        st = fit_step(&sw_st, 256);
        if (st == CORE_OK) break;
    }
    fit_result r;
    if (st != CORE_OK || fit_get_result(&sw_st, &r) != CORE_OK) {
        fprintf(stderr, "ridgefit sweep: %s: the fit to sweep around failed: %s\n", path, core_err_str((core_err)st));
        return 1;
    }
    FILE *f = fopen(csv, "w");
    if (!f) {
        fprintf(stderr, "ridgefit sweep: cannot write %s\n", csv);
        return 1;
    }
    fprintf(f, "%s%s%s,M,H\n", sw_names[p1], p2 >= 0 ? "," : "", p2 >= 0 ? sw_names[p2] : "");
    static double x1s[SWEEP_N_MAX], x2s[SWEEP_N_MAX];
    for (int i = 0; i < n1; i++) x1s[i] = r1[0] + (r1[1] - r1[0]) * i / (n1 - 1);
    for (int j = 0; j < n2; j++) x2s[j] = p2 >= 0 ? r2[0] + (r2[1] - r2[0]) * j / (n2 - 1) : 0.0;
    uint32_t m = cfg.m ? cfg.m : TEMPLATE_POINTS_DEFAULT;
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < n1; i++) {
            fit_params q = apply(&r.params, p1, x1s[i]);
            if (p2 >= 0) q = apply(&q, p2, x2s[j]);
            float M = NAN, H = NAN;
            if (fit_measure_params(&sw_st, &q, m, &M, &H) != CORE_OK) M = H = NAN;
            sw_M[j * n1 + i] = (double)M, sw_H[j * n1 + i] = (double)H;
            if (p2 >= 0) fprintf(f, "%.17g,%.17g,%.9g,%.9g\n", x1s[i], x2s[j], (double)M, (double)H);
            else fprintf(f, "%.17g,%.9g,%.9g\n", x1s[i], (double)M, (double)H);
        }
    if (fclose(f) != 0) {
        fprintf(stderr, "ridgefit sweep: cannot write %s\n", csv);
        return 1;
    }
    int imin = min_index(n1 * n2);
    if (svg) {
        FILE *g = fopen(svg, "w");
        int rc = g ? write_svg(g, path, p1, p2, x1s, n1, x2s, n2, &r, imin) : -2;
        if (g && fclose(g) != 0) rc = -2;
        if (rc != 0) {
            fprintf(stderr, "ridgefit sweep: %s: %s\n", svg, rc == -1 ? "no finite M to plot" : "cannot write");
            return 1;
        }
    }
    printf("swept %s%s%s around the fit (h %.4f, w %.4f): %d points -> %s%s%s\n", sw_names[p1], p2 >= 0 ? " x " : "",
           p2 >= 0 ? sw_names[p2] : "", (double)r.h, (double)r.w, n1 * n2, csv, svg ? ", " : "", svg ? svg : "");
    if (imin < 0) printf("min M: none (no parameter set of the sweep could be measured)\n");
    else if (p2 < 0) printf("min M %.6g mm at %s %.6g %s\n", sw_M[imin], sw_names[p1], x1s[imin], sw_units[p1]);
    else
        printf("min M %.6g mm at %s %.6g %s, %s %.6g %s\n", sw_M[imin], sw_names[p1], x1s[imin % n1], sw_units[p1],
               sw_names[p2], x2s[imin / n1], sw_units[p2]);
    return 0;
}
