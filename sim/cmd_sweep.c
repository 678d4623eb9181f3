// ridgefit sweep SCAN --param P [--param2 Q] --range LO:HI:N [--range2 LO:HI:N] --csv FILE [--svg FILE]
// The paper's sensitivity plots (Figs. 6 and 7): M(T(p), S) and H(T(p), S) along one parameter, or over
// a grid of two, around the fitted p (an automatic fit first) with everything else held. h and w ranges
// are absolute values (mm); tx, ty, tz offsets (mm) along the ridge, across it and along the normal;
// rx, ry, rz rotations (degrees) about those axes. CSV: one row per point; SVG: line plot of M and H
// (one parameter) or a heat map of M (two). Exit 0, 1 when the scan or the fit fails, 2 for bad options.
#include <math.h>          // cos, sin
#include <stdio.h>         // fopen
#include <stdlib.h>        // strtod
#include <string.h>        // strcmp
#include <time.h>          // clock_gettime
#include "../core/bins.h"  // bins_build_cloud
#include "../core/cloud.h" // cloud
#include "../core/fit.h"   // fit_measure_params
#include "cmd.h"           // cmd_sweep
#include "fit_options.h"   // fit_options_parse
#include "scan_io.h"       // scan_load_cloud

#define SWEEP_N_MAX 201

static cloud sw_cloud;
static bins_storage sw_bs;
static uint8_t sw_safe[CLOUD_POINTS_MAX]; // safe radii: warm-started queries end at once
static fit_state sw_st;
static double sw_M[SWEEP_N_MAX * SWEEP_N_MAX], sw_H[SWEEP_N_MAX * SWEEP_N_MAX];

static const char *const sw_names[] = {"tx", "ty", "tz", "rx", "ry", "rz", "h", "w"};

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

static void svg_line(FILE *f, const double *xs, int n, const char *pname) {
    double ymax = 0;
    for (int i = 0; i < n; i++) ymax = fmax(ymax, fmax(sw_M[i], sw_H[i]));
    if (!(ymax > 0)) ymax = 1;
    double W = 640, Hh = 400, L = 60, B = 40;
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\">\n", W, Hh);
    fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/>\n", L, Hh - B, W - 10, Hh - B);
    fprintf(f, "<line x1=\"%g\" y1=\"10\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/>\n", L, L, Hh - B);
    const double *ys[2] = {sw_M, sw_H};
    const char *col[2] = {"#1f77b4", "#d62728"};
    for (int c = 0; c < 2; c++) {
        fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\" points=\"", col[c]);
        for (int i = 0; i < n; i++)
            fprintf(f, "%.1f,%.1f ", L + (W - L - 10) * (xs[i] - xs[0]) / (xs[n - 1] - xs[0]),
                    (Hh - B) - (Hh - B - 10) * ys[c][i] / ymax);
        fprintf(f, "\"/>\n");
    }
    fprintf(f, "<text x=\"%g\" y=\"%g\" font-size=\"14\">%s from %.4g to %.4g</text>\n", L + 150, Hh - 10, pname, xs[0],
            xs[n - 1]);
    fprintf(f, "<text x=\"5\" y=\"20\" font-size=\"12\">%.3g mm</text>\n", ymax);
    fprintf(f, "<text x=\"%g\" y=\"30\" font-size=\"14\" fill=\"%s\">M(T(p),S)</text>\n", W - 200, col[0]);
    fprintf(f, "<text x=\"%g\" y=\"50\" font-size=\"14\" fill=\"%s\">H(T(p),S)</text>\n", W - 200, col[1]);
    fprintf(f, "</svg>\n");
}

static void svg_heat(FILE *f, int n1, int n2, const char *p1, const char *p2, const double r1[2], const double r2[2]) {
    double lo = sw_M[0], hi = sw_M[0];
    for (int i = 0; i < n1 * n2; i++) lo = fmin(lo, sw_M[i]), hi = fmax(hi, sw_M[i]);
    double cw = 480.0 / n1, ch = 480.0 / n2;
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"600\" height=\"560\">\n");
    fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < n1; i++) {
            double t = hi > lo ? (sw_M[j * n1 + i] - lo) / (hi - lo) : 0; // dark = low M (as the paper's Fig. 6)
            int g = (int)(255 * t);
            fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"rgb(%d,%d,%d)\"/>\n",
                    60 + i * cw, 10 + (n2 - 1 - j) * ch, cw + 0.5, ch + 0.5, g, g, g);
        }
    fprintf(f, "<text x=\"200\" y=\"520\" font-size=\"14\">%s %.4g .. %.4g (right)</text>\n", p1, r1[0], r1[1]);
    fprintf(f, "<text x=\"200\" y=\"545\" font-size=\"14\">%s %.4g .. %.4g (up); dark = low M %.3g..%.3g mm</text>\n",
            p2, r2[0], r2[1], lo, hi);
    fprintf(f, "</svg>\n");
}

static uint64_t sw_clock(void *ctx) {
    (void)ctx;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

int cmd_sweep(int argc, char **argv) {
    const char *path = NULL, *csv = NULL, *svg = NULL;
    int p1 = -1, p2 = -1, n1 = 0, n2 = 0;
    double r1[2] = {0, 0}, r2[2] = {0, 0};
    fit_options fo;
    fit_options_default(&fo);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            printf("usage: ridgefit sweep SCAN --param P [--param2 Q] --range LO:HI:N [--range2 LO:HI:N]\n"
                   "         --csv FILE [--svg FILE] [--units mm|m] [--probe surface|centres|vertical --tip-r R]\n"
                   "         [the other fit options of ridgefit fit, for the fit swept around]\n"
                   "  P, Q: h, w (absolute, mm), tx, ty, tz (offsets, mm), rx, ry, rz (offsets, degrees)\n");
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
    scan_read_info info;
    if (scan_load_cloud(path, &opts, &sw_cloud, &info) != 0) {
        fprintf(stderr, "ridgefit sweep: %s\n", info.error);
        return 1;
    }
    bins b;
    if (bins_build_cloud(&b, &sw_cloud, &sw_bs, sw_safe) != CORE_OK) {
        fprintf(stderr, "ridgefit sweep: %s: cannot index the points\n", path);
        return 1;
    }
    for (int k = 0; k < 3; k++) cfg.origin[k] = sw_cloud.origin[k];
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
    double xs[SWEEP_N_MAX];
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < n1; i++) {
            double x1 = r1[0] + (r1[1] - r1[0]) * i / (n1 - 1), x2 = p2 >= 0 ? r2[0] + (r2[1] - r2[0]) * j / (n2 - 1) : 0;
            xs[i] = x1;
            fit_params q = apply(&r.params, p1, x1);
            if (p2 >= 0) q = apply(&q, p2, x2);
            float M = NAN, H = NAN;
            core_err e = fit_measure_params(&sw_st, &q, cfg.m ? cfg.m : TEMPLATE_POINTS_DEFAULT, &M, &H);
            if (e != CORE_OK) M = H = NAN;
            sw_M[j * n1 + i] = (double)M, sw_H[j * n1 + i] = (double)H;
            if (p2 >= 0) fprintf(f, "%.6g,%.6g,%.6g,%.6g\n", x1, x2, (double)M, (double)H);
            else fprintf(f, "%.6g,%.6g,%.6g\n", x1, (double)M, (double)H);
        }
    fclose(f);
    if (svg) {
        FILE *g = fopen(svg, "w");
        if (!g) {
            fprintf(stderr, "ridgefit sweep: cannot write %s\n", svg);
            return 1;
        }
        if (p2 >= 0) svg_heat(g, n1, n2, sw_names[p1], sw_names[p2], r1, r2);
        else svg_line(g, xs, n1, sw_names[p1]);
        fclose(g);
    }
    printf("swept %s%s%s around the fit (h %.4f, w %.4f): %d points -> %s%s%s\n", sw_names[p1], p2 >= 0 ? " x " : "",
           p2 >= 0 ? sw_names[p2] : "", (double)r.h, (double)r.w, n1 * n2, csv, svg ? ", " : "", svg ? svg : "");
    return 0;
}
