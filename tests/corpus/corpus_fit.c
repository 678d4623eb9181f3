// One corpus case through the fit: in memory exactly as sim/cli/cmd_fit.c drives the core (the same
// option parser, config, bins and slices), or through a file and the `ridgefit fit --json` binary
// itself, so the host reader (units, big files) is on the path too.
#include <stdbool.h>                // bool
#include <stddef.h>                 // offsetof
#include <stdio.h>                  // popen, snprintf
#include <stdlib.h>                 // malloc, free, strtod
#include <string.h>                 // strstr, strncpy, memcmp
#include <unistd.h>                 // unlink
#include "core/bins.h"              // bins_build_cloud
#include "core/cloud.h"             // cloud_append
#include "core/fit.h"               // fit_begin, fit_step
#include "sim/common/fit_options.h" // fit_options_parse
#include "hal/clock.h"              // clock_now_us
#include "sim/scanio/scan_io.h"     // scan_write
#include "tests/corpus/corpus.h"    // corpus_fit_case

static cloud cf_cloud;
static bins_storage cf_bins_storage;
static uint8_t cf_safe[CLOUD_POINTS_MAX];
static fit_state cf_state;

static uint64_t now_us(void *ctx) {
    (void)ctx;
    return clock_now_us();
}

static void fail(corpus_fit *out, corpus_status st, const char *why) {
    out->status = st;
    snprintf(out->why, sizeof out->why, "%s", why);
}

// Whether two fits of the same points reported the same pose, shape and distances, bit for bit.
static bool same_floats(const float *a, const float *b, size_t n) { return memcmp(a, b, n * sizeof *a) == 0; }
_Static_assert(offsetof(fit_result, w_sigma) == offsetof(fit_result, h) + 3u * sizeof(float) &&
                   offsetof(fit_result, H) == offsetof(fit_result, M) + sizeof(float),
               "h, w, h_sigma, w_sigma and M, H lie next to each other");
static bool same_result(const fit_result *a, const fit_result *b) {
    return a->stop == b->stop && a->evaluations == b->evaluations &&
           same_floats(&a->h, &b->h, 4) && // h, w, h_sigma, w_sigma
           same_floats(a->axis_point, b->axis_point, 3) && same_floats(a->normal, b->normal, 3) &&
           same_floats(&a->M, &b->M, 2); // M, H
}

// The fit options a user of this scan would give: the probe and ball, and --start when pointing.
static int options(const synth_corpus_case *c, const synth_truth *t, fit_options *fo) {
    char v[96];
    fit_options_default(fo);
    if (fit_options_parse(fo, "--probe", c->probe)) return -1;
    snprintf(v, sizeof v, "%.9g", c->tip_r);
    if (fit_options_parse(fo, "--tip-r", v)) return -1;
    if (c->start) {
        snprintf(v, sizeof v, "%.9g,%.9g,%.9g", t->axis_point[0], t->axis_point[1], t->axis_point[2]);
        if (fit_options_parse(fo, "--start", v)) return -1;
    }
    return 0;
}

static void fit_memory(const synth_corpus_case *c, const synth_truth *t, const double *x, const double *y,
                       const double *z, size_t n, int runs, corpus_fit *out) {
    fit_options fo;
    if (options(c, t, &fo)) return fail(out, CORPUS_ERROR, "corpus: bad fit options");
    cloud_reset(&cf_cloud);
    for (size_t i = 0; i < n; i++)
        if (cloud_append(&cf_cloud, (float)x[i], (float)y[i], (float)z[i]) != CORE_OK)
            return fail(out, CORPUS_ERROR, "cloud_append failed");
    bins b;
    if (cloud_finalize(&cf_cloud) != CORE_OK) return fail(out, CORPUS_ERROR, "no points");
    core_err e = bins_build_cloud(&b, &cf_cloud, &cf_bins_storage, cf_safe);
    if (e != CORE_OK) return fail(out, CORPUS_ERROR, core_err_str(e));
    fit_config cfg;
    fit_config_default(&cfg);
    fit_options_to_config(&fo, &cfg);
    for (int k = 0; k < 3; k++) cfg.origin[k] = cf_cloud.origin[k];
    cfg.now_us = now_us;
    // The fit runs `runs` times on the same bins and its time is the median: one sample per case let
    // any interruption of a shared machine set the slowest-fit gates. The repeats must agree bit for
    // bit (the fit keeps no state between fits), so they test reproducibility too.
    double ms[CORPUS_RUNS_MAX];
    fit_result r, first = {0};
    int st = CORE_OK;
    for (int run = 0; run < runs; run++) {
        uint64_t t0 = now_us(NULL);
        e = fit_begin(&cf_state, &cfg, &b);
        st = e;
        if (e == CORE_OK)
            do st = fit_step(&cf_state, 256u);
            while (st == FIT_RUNNING);
        ms[run] = (double)(now_us(NULL) - t0) / 1000.0;
        fit_get_result(&cf_state, &r);
        if (run == 0) first = r;
        else if (!same_result(&first, &r))
            return fail(out, CORPUS_ERROR, "corpus: a repeated fit of the same points gave different numbers");
    }
    out->fit_ms = corpus_median(ms, (unsigned)runs);
    if (st == CORE_ERR_NO_RIDGE)
        return fail(out, CORPUS_REFUSED, r.no_ridge_why ? r.no_ridge_why : "nothing stands out of the base surface's noise");
    if (st != CORE_OK) return fail(out, CORPUS_ERROR, core_err_str((core_err)st));
    out->status = CORPUS_OK;
    out->h = r.h;
    out->w = r.w;
    for (int k = 0; k < 3; k++) {
        out->axis_point[k] = r.axis_point[k];
        out->axis_dir[k] = r.axis_dir[k];
        out->normal[k] = r.normal[k];
    }
    out->M = r.M;
    out->h_sigma = r.h_sigma;
    out->w_sigma = r.w_sigma;
    out->noise = r.noise_sigma;
    out->spacing = r.spacing;
}

// JSON number after "key": (0 when absent), vectors too.
static int json_nums(const char *js, const char *key, double *v, int n) {
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(js, pat);
    if (!p) return -1;
    p += strlen(pat);
    if (*p == '[') p++;
    for (int k = 0; k < n; k++) {
        char *end;
        v[k] = strtod(p, &end);
        if (end == p) return -1;
        p = end;
        while (*p == ',' || *p == ' ') p++;
    }
    return 0;
}

// "no ridge found in FILE: why (noise sigma ..)" -> "why"; other errors lose the file name.
static void json_reason(const char *js, corpus_fit *out) {
    const char *p = strstr(js, "\"error\": \"");
    char why[200] = "unknown error";
    if (p) {
        p += 10;
        const char *q = strstr(p, ": ");
        if (q && q - p < 400) p = q + 2;
        size_t len = strcspn(p, "\"(");
        if (len >= sizeof why) len = sizeof why - 1;
        memcpy(why, p, len);
        why[len] = 0;
        while (len && why[len - 1] == ' ') why[--len] = 0;
    }
    fail(out, strstr(js, "no ridge found") ? CORPUS_REFUSED : CORPUS_ERROR, why);
}

static int write_scan(const char *path, const double *x, const double *y, const double *z, size_t n, double scale) {
    float *f = malloc(3 * n * sizeof *f);
    if (!f) return -1;
    for (size_t i = 0; i < n; i++) {
        f[i] = (float)(x[i] * scale);
        f[n + i] = (float)(y[i] * scale);
        f[2 * n + i] = (float)(z[i] * scale);
    }
    char err[256];
    int rc = scan_write(path, SCAN_FMT_PLY, f, f + n, f + 2 * n, n, err, sizeof err);
    free(f);
    return rc;
}

static void fit_file(const synth_corpus_case *c, const synth_truth *t, const double *x, const double *y,
                     const double *z, size_t n, const char *ridgefit, const char *tmpdir, corpus_fit *out) {
    char path[512], cmd[1400], start[128] = "";
    int metres = c->io == SYNTH_CORPUS_FILE_M;
    snprintf(path, sizeof path, "%s/case.ply", tmpdir);
    if (write_scan(path, x, y, z, n, metres ? 0.001 : 1.0)) return fail(out, CORPUS_ERROR, "corpus: cannot write the scan");
    if (c->start)
        snprintf(start, sizeof start, " --start %.9g,%.9g,%.9g", t->axis_point[0], t->axis_point[1], t->axis_point[2]);
    snprintf(cmd, sizeof cmd, "%s fit %s --json --probe %s --tip-r %.9g%s%s 2>&1", ridgefit, path, c->probe, c->tip_r,
             metres ? " --units m" : "", start);
    uint64_t t0 = now_us(NULL);
    FILE *p = popen(cmd, "r");
    static char js[16384];
    size_t len = p ? fread(js, 1, sizeof js - 1, p) : 0;
    js[len] = 0;
    int rc = p ? pclose(p) : -1;
    out->fit_ms = (double)(now_us(NULL) - t0) / 1000.0;
    unlink(path);
    if (!strstr(js, "\"status\": \"ok\"")) {
        if (strstr(js, "\"status\"")) return json_reason(js, out);
        snprintf(out->why, sizeof out->why, "ridgefit exited with %d and no JSON", rc);
        out->status = CORPUS_ERROR;
        return;
    }
    out->status = CORPUS_OK;
    if (json_nums(js, "h", &out->h, 1) || json_nums(js, "w", &out->w, 1) || json_nums(js, "axis_point", out->axis_point, 3) ||
        json_nums(js, "axis_dir", out->axis_dir, 3) || json_nums(js, "normal", out->normal, 3) ||
        json_nums(js, "M", &out->M, 1))
        return fail(out, CORPUS_ERROR, "ridgefit: JSON without the contract's keys");
    // The fit's own noise and spacing, as the memory path reads them from its fit_result (-1: absent).
    if (json_nums(js, "noise_sigma", &out->noise, 1)) out->noise = -1.0;
    if (json_nums(js, "spacing", &out->spacing, 1)) out->spacing = -1.0;
    if (json_nums(js, "h_sigma", &out->h_sigma, 1)) out->h_sigma = 0.0;
    if (json_nums(js, "w_sigma", &out->w_sigma, 1)) out->w_sigma = 0.0;
}

void corpus_fit_case(const synth_corpus_case *c, const synth_truth *t, const double *x, const double *y,
                     const double *z, size_t n, int runs, const char *ridgefit, const char *tmpdir, corpus_fit *out) {
    memset(out, 0, sizeof *out);
    out->noise = -1.0;
    out->spacing = -1.0;
    out->via_file = c->io != SYNTH_CORPUS_MEMORY || n > CLOUD_POINTS_MAX;
    if (out->via_file) fit_file(c, t, x, y, z, n, ridgefit, tmpdir, out);
    else fit_memory(c, t, x, y, z, n, runs < 1 ? 1 : runs > CORPUS_RUNS_MAX ? CORPUS_RUNS_MAX : runs, out);
}
