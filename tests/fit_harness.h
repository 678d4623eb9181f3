// Test and bench helper: synthesise a scan with known truth (sim/synth/synth.h), load it into a cloud and
// its bins, run a fit to the end, and compare with the truth (errors of h, w, axis angle and offset).
#ifndef TESTS_FIT_HARNESS_H
#define TESTS_FIT_HARNESS_H

#include <math.h>            // fabs, sqrt, acos
#include <stdint.h>          // uint64_t
#include <stdio.h>           // printf
#include <string.h>          // memset, strcmp
#include <time.h>            // clock_gettime
#include "core/bins.h"       // bins_build_cloud
#include "core/cloud.h"      // cloud
#include "core/fit.h"        // fit_begin, fit_step
#include "sim/synth/synth.h" // synth_generate
#include "sim/synth/synth_corpus.h" // synth_corpus_get

static cloud fh_cloud;
static bins_storage fh_bs;
static bins fh_bins;
static uint8_t fh_safe[CLOUD_POINTS_MAX]; // safe radii: warm-started queries near the surface end at once
static fit_state fh_state;
static double fh_x[CLOUD_POINTS_MAX], fh_y[CLOUD_POINTS_MAX], fh_z[CLOUD_POINTS_MAX];

static uint64_t fh_clock(void *ctx) {
    (void)ctx;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

// Indexes fh_cloud into fh_bins with safe radii, as ridgefit and the board do; 0 or -1.
static int fh_index(void) { return bins_build_cloud(&fh_bins, &fh_cloud, &fh_bs, fh_safe) == CORE_OK ? 0 : -1; }

// Generates s into the cloud and bins; 0 or -1 (message printed).
static int fh_load(const synth_spec *s, synth_truth *truth) {
    char err[256];
    size_t n = 0;
    if (synth_generate(s, fh_x, fh_y, fh_z, NULL, CLOUD_POINTS_MAX, &n, truth, err, sizeof err) != 0) {
        printf("  synth: %s\n", err);
        return -1;
    }
    cloud_reset(&fh_cloud);
    for (size_t i = 0; i < n; i++)
        if (cloud_append(&fh_cloud, (float)fh_x[i], (float)fh_y[i], (float)fh_z[i]) != CORE_OK) return -1;
    if (cloud_finalize(&fh_cloud) != CORE_OK) return -1;
    return fh_index();
}

static void fh_config(fit_config *c, fit_strategy s) {
    fit_config_default(c);
    c->strategy = s;
    for (int k = 0; k < 3; k++) c->origin[k] = fh_cloud.origin[k];
    c->now_us = fh_clock;
}

// A strategy D config starting at the true pose of t with the shape (h, w, a, len).
static inline void fh_config_d_at_truth(fit_config *c, const synth_truth *t, float h, float w, float a, float len) {
    fh_config(c, FIT_STRATEGY_D);
    c->has_start = true;
    for (int k = 0; k < 3; k++) {
        c->start.axis_point[k] = (float)t->axis_point[k];
        c->start.axis_dir[k] = (float)t->axis_dir[k];
        c->start.normal[k] = (float)t->normal[k];
    }
    c->start.h = h, c->start.w = w, c->start.a = a, c->start.len = len;
}

// Runs the initialisation after fit_begin (fit_step's first slices) until the fit has a template to
// show (fit_get_params succeeds: it may be suspended, moved, locked); the last fit_step status.
static inline int fh_run_init(fit_state *st) {
    fit_params p;
    int r = FIT_RUNNING;
    for (uint32_t i = 0; i < 100000u && fit_get_params(st, &p) == CORE_ERR_STATE && r == FIT_RUNNING; i++)
        r = fit_step(st, 64);
    return r;
}

// Runs the fit to its end in slices of `slice` evaluations; returns the last fit_step status.
static int fh_run(const fit_config *c, fit_result *r, uint32_t slice) {
    core_err e = fit_begin(&fh_state, c, &fh_bins);
    if (e != CORE_OK) {
        memset(r, 0, sizeof *r);
        fit_get_result(&fh_state, r);
        return e;
    }
    int st;
    for (int guard = 0; guard < 10000000; guard++) {
        st = fit_step(&fh_state, slice);
        if (st != FIT_RUNNING) break;
    }
    fit_get_result(&fh_state, r);
    return st;
}

// Generates s (truth into *t) and runs the automatic fit to its end; the last fit_step status, or -1
// when the scan could not be made.
static inline int fh_fit_auto(const synth_spec *s, synth_truth *t, fit_result *r) {
    if (fh_load(s, t)) return -1;
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    return fh_run(&c, r, 256);
}

// The acceptance corpus's case `name` at `seed` (sim/synth/synth_corpus.h), fitted by AUTO with the
// probe and ball its user gives, as build/corpus does (not its --start: no caller's case points);
// fh_run's status, or -1 when there is no such case or it cannot be generated.
static inline int fh_fit_corpus_case(const char *name, uint64_t seed, synth_truth *t, fit_result *r) {
    memset(r, 0, sizeof *r);
    synth_corpus_case cc;
    size_t i = 0;
    while (synth_corpus_get(i, seed, &cc) == 0 && strcmp(cc.name, name)) i++;
    if (strcmp(cc.name, name) || fh_load(&cc.spec, t)) return -1;
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    c.probe = !strcmp(cc.probe, "centres") ? RIDGE_PROBE_CENTRES
              : !strcmp(cc.probe, "vertical") ? RIDGE_PROBE_VERTICAL : RIDGE_PROBE_SURFACE;
    c.tip_r = (float)cc.tip_r;
    return fh_run(&c, r, 256);
}

typedef struct fh_err {
    double dh, dw;      // fitted - true
    double angle_deg;   // between axis directions (sign-free)
    double offset;      // distance of the fitted axis point from the true axis line, in the base plane
    double normal_deg;  // between normals
} fh_err;

static fh_err fh_compare(const fit_result *r, const synth_truth *t) {
    fh_err e;
    e.dh = r->h - t->h;
    e.dw = r->w - t->w;
    double dot = 0, dn = 0;
    for (int k = 0; k < 3; k++) dot += r->axis_dir[k] * t->axis_dir[k], dn += r->normal[k] * t->normal[k];
    if (dot > 1) dot = 1;
    if (dot < -1) dot = -1;
    if (dn > 1) dn = 1;
    if (dn < -1) dn = -1;
    e.angle_deg = acos(fabs(dot)) * 180.0 / M_PI;
    e.normal_deg = acos(dn) * 180.0 / M_PI;
    double d[3], along = 0, off2 = 0;
    for (int k = 0; k < 3; k++) d[k] = r->axis_point[k] - t->axis_point[k], along += d[k] * t->axis_dir[k];
    for (int k = 0; k < 3; k++) off2 += (d[k] - along * t->axis_dir[k]) * (d[k] - along * t->axis_dir[k]);
    e.offset = sqrt(off2);
    return e;
}

// Generates s (truth into *t) and begins AUTO on it (the initialisation alone): fit_begin's status,
// or -1 when the scan could not be made; its candidates (scan frame) into cand, their count in *n.
static inline int fh_begin_auto(const synth_spec *s, synth_truth *t, fit_candidate cand[FIT_CANDIDATES_MAX], uint32_t *n) {
    *n = 0;
    if (fh_load(s, t)) return -1;
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    // fit_begin only sets up: the initialisation (which finds the candidates) runs in fit_step
    int e = fit_begin(&fh_state, &c, &fh_bins);
    if (e == CORE_OK) {
        e = fh_run_init(&fh_state);
        if (e == FIT_RUNNING) e = CORE_OK;
    }
    *n = fit_get_candidates(&fh_state, cand, FIT_CANDIDATES_MAX);
    return e;
}

// AUTO on s (fh_fit_auto) and its errors against the truth (fh_compare), printed on one line with
// label; the last fit_step status (or -1 when the scan could not be made).
static inline int fh_fit_auto_errors(const char *label, const synth_spec *s, synth_truth *t, fit_result *r, fh_err *e) {
    int st = fh_fit_auto(s, t, r);
    *e = fh_compare(r, t);
    printf("  %s: st %d h %.5g/%.5g w %.5g/%.5g dir %.2f normal %.2f deg offset %.4g %s\n", label, st, r->h, t->h, r->w,
           t->w, e->angle_deg, e->normal_deg, e->offset, r->no_ridge_why ? r->no_ridge_why : "");
    return st;
}

#endif
