// ridgefit fit SCAN [options] [--json]: loads the scan (scan_load_cloud), builds its bins, runs the
// core fit (core/fit.h) to its end in slices, and prints the report (sim/report.h): the contract's
// JSON with --json, a readable report otherwise. Exit 0 when a fit was made (pass or fail), 1 when it
// could not be made (unreadable scan, no ridge found, fit error), 2 for bad options.
#include <stdio.h>         // printf
#include <stdlib.h>        // strtod, strtoul
#include <string.h>        // strcmp
#include <time.h>          // clock_gettime
#include "../core/bins.h"  // bins_build_cloud
#include "../core/cloud.h" // cloud
#include "../core/fit.h"   // fit_begin, fit_step
#include "cmd.h"           // cmd_fit
#include "json_out.h"      // cli_fail
#include "report.h"        // report_print_json
#include "scan_io.h"       // scan_load_cloud

static cloud fit_cloud;
static bins_storage fit_bins_storage;
static uint8_t fit_safe[CLOUD_POINTS_MAX]; // safe radii: warm-started queries end at once
static fit_state fit_st;
static report fit_report;

static uint64_t mono_us(void *ctx) {
    (void)ctx;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static int fail(int json, int status, const char *msg) { return cli_fail("ridgefit fit", json, status, msg); }

static void usage(FILE *f) {
    fprintf(f,
            "usage: ridgefit fit SCAN [--strategy auto|A|B|C|D] [--units mm|m] [--probe surface|centres|vertical]\n"
            "         [--tip-r R] [--start X,Y,Z] [--m N] [--evals N] [--time-ms T] [--tol T]\n"
            "         [--init-point X,Y,Z --init-dir X,Y,Z --init-normal X,Y,Z --init-h H --init-w W\n"
            "          [--init-a A] [--init-len L]]   (start params: required for D, optional for auto)\n"
            "         [--lock P,P,...] (tx,ty,tz,rx,ry,rz,h,w) [--h-nom H --h-tol T] [--w-nom W --w-tol T]\n"
            "         [--trace] [--json]\n");
}

static int parse3(const char *s, float v[3]) {
    char *end;
    for (int k = 0; k < 3; k++) {
        v[k] = strtof(s, &end);
        if (end == s) return -1;
        s = end;
        if (k < 2) {
            if (*s != ',') return -1;
            s++;
        }
    }
    return *s ? -1 : 0;
}

static int parse_num(const char *s, double *out) {
    char *end;
    *out = strtod(s, &end);
    return (end == s || *end) ? -1 : 0;
}

static int parse_locks(const char *s, uint32_t *mask) {
    static const char *const names[] = {"tx", "ty", "tz", "rx", "ry", "rz", "h", "w", "a"};
    *mask = 0;
    char buf[128];
    snprintf(buf, sizeof buf, "%s", s);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        int found = 0;
        for (unsigned i = 0; i < sizeof names / sizeof names[0]; i++)
            if (!strcmp(tok, names[i])) *mask |= 1u << i, found = 1;
        if (!found) return -1;
    }
    return 0;
}

int cmd_fit(int argc, char **argv) {
    const char *path = NULL;
    int json = 0, trace = 0;
    char msg[700];
    scan_read_opts opts = {.format = SCAN_FMT_AUTO, .scale = 1.0, .decimate = 1};
    fit_config cfg;
    fit_config_default(&cfg);
    double time_ms = 0, tip_r = 0;
    const char *probe_name = "surface";
    int have_init = 0;
    fit_params init = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 0, 0, 0, 0, {0, 0}, {0, 0}};
    report_tol htol = {0, 0, 0}, wtol = {0, 0, 0};
    int h_nom = 0, h_t = 0, w_nom = 0, w_t = 0;
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--json")) json = 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        double d;
        if (!strcmp(a, "--json")) continue;
        if (!strcmp(a, "--trace")) {
            trace = 1;
            continue;
        }
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        }
        if (a[0] == '-' && a[1] == '-') {
            if (!val) {
                snprintf(msg, sizeof msg, "%s needs a value", a);
                return fail(json, 2, msg);
            }
            i++;
            int bad = 0;
            if (!strcmp(a, "--strategy")) {
                if (!strcmp(val, "auto")) cfg.strategy = FIT_STRATEGY_AUTO;
                else if (!strcmp(val, "A")) cfg.strategy = FIT_STRATEGY_A;
                else if (!strcmp(val, "B")) cfg.strategy = FIT_STRATEGY_B;
                else if (!strcmp(val, "C")) cfg.strategy = FIT_STRATEGY_C;
                else if (!strcmp(val, "D")) cfg.strategy = FIT_STRATEGY_D;
                else bad = 1;
            } else if (!strcmp(a, "--units")) {
                if (!strcmp(val, "mm")) opts.scale = 1.0;
                else if (!strcmp(val, "m")) opts.scale = 1000.0;
                else bad = 1;
            } else if (!strcmp(a, "--probe")) {
                probe_name = val;
                if (!strcmp(val, "surface")) cfg.probe = RIDGE_PROBE_SURFACE;
                else if (!strcmp(val, "centres") || !strcmp(val, "centers")) cfg.probe = RIDGE_PROBE_CENTRES;
                else if (!strcmp(val, "vertical")) cfg.probe = RIDGE_PROBE_VERTICAL;
                else bad = 1;
            } else if (!strcmp(a, "--tip-r")) {
                bad = parse_num(val, &tip_r) || tip_r < 0;
            } else if (!strcmp(a, "--start")) {
                bad = parse3(val, cfg.start_point);
                cfg.has_start_point = true;
            } else if (!strcmp(a, "--m")) {
                bad = parse_num(val, &d) || d < 1 || d > TEMPLATE_POINTS_MAX;
                cfg.m = (uint32_t)d;
            } else if (!strcmp(a, "--evals")) {
                bad = parse_num(val, &d) || d < 1 || d > FIT_EVALS_MAX;
                cfg.evals_max = (uint32_t)d;
            } else if (!strcmp(a, "--time-ms")) {
                bad = parse_num(val, &time_ms) || time_ms <= 0;
            } else if (!strcmp(a, "--tol")) {
                bad = parse_num(val, &d) || d <= 0 || d >= 1;
                cfg.tol = (float)d;
            } else if (!strcmp(a, "--lock")) {
                bad = parse_locks(val, &cfg.lock_mask);
            } else if (!strcmp(a, "--init-point")) {
                bad = parse3(val, init.axis_point), have_init = 1;
            } else if (!strcmp(a, "--init-dir")) {
                bad = parse3(val, init.axis_dir), have_init = 1;
            } else if (!strcmp(a, "--init-normal")) {
                bad = parse3(val, init.normal), have_init = 1;
            } else if (!strcmp(a, "--init-h")) {
                bad = parse_num(val, &d), init.h = (float)d, have_init = 1;
            } else if (!strcmp(a, "--init-w")) {
                bad = parse_num(val, &d) || d <= 0, init.w = (float)d, have_init = 1;
            } else if (!strcmp(a, "--init-a")) {
                bad = parse_num(val, &d) || d <= 0, init.a = (float)d;
            } else if (!strcmp(a, "--init-len")) {
                bad = parse_num(val, &d) || d <= 0, init.len = (float)d;
            } else if (!strcmp(a, "--h-nom")) {
                bad = parse_num(val, &htol.nom), h_nom = 1;
            } else if (!strcmp(a, "--h-tol")) {
                bad = parse_num(val, &htol.tol) || htol.tol < 0, h_t = 1;
            } else if (!strcmp(a, "--w-nom")) {
                bad = parse_num(val, &wtol.nom), w_nom = 1;
            } else if (!strcmp(a, "--w-tol")) {
                bad = parse_num(val, &wtol.tol) || wtol.tol < 0, w_t = 1;
            } else {
                snprintf(msg, sizeof msg, "unknown option '%s' (see ridgefit fit --help)", a);
                return fail(json, 2, msg);
            }
            if (bad) {
                snprintf(msg, sizeof msg, "%s '%s': invalid value", a, val);
                return fail(json, 2, msg);
            }
            continue;
        }
        if (path) {
            snprintf(msg, sizeof msg, "more than one scan given ('%s', '%s')", path, a);
            return fail(json, 2, msg);
        }
        path = a;
    }
    if (!path) {
        if (!json) usage(stderr);
        return fail(json, 2, "no scan file given");
    }
    if (h_nom != h_t || w_nom != w_t) return fail(json, 2, "--h-nom/--h-tol and --w-nom/--w-tol go in pairs");
    htol.set = h_nom, wtol.set = w_nom;
    if (cfg.strategy == FIT_STRATEGY_D && !have_init)
        return fail(json, 2, "strategy D needs start params (--init-point, --init-dir, --init-normal, --init-h, --init-w)");
    scan_read_info info;
    if (scan_load_cloud(path, &opts, &fit_cloud, &info) != 0) return fail(json, 1, info.error);
    bins b;
    core_err e = bins_build_cloud(&b, &fit_cloud, &fit_bins_storage, fit_safe);
    if (e != CORE_OK) {
        snprintf(msg, sizeof msg, "%s: cannot index the points: %s", path, core_err_str(e));
        return fail(json, 1, msg);
    }
    cfg.tip_r = (float)tip_r;
    for (int k = 0; k < 3; k++) cfg.origin[k] = fit_cloud.origin[k];
    cfg.now_us = mono_us;
    if (time_ms > 0) cfg.time_us_max = (uint64_t)(time_ms * 1000.0);
    if (have_init) {
        if (init.a <= 0) init.a = 3.5f * init.w;
        if (init.len <= 0) init.len = 10.0f * init.w;
        cfg.has_start = true;
        cfg.start = init;
    }
    e = fit_begin(&fit_st, &cfg, &b);
    int st = e;
    if (e == CORE_OK)
        for (;;) {
            st = fit_step(&fit_st, 256u);
            if (st != FIT_RUNNING) break;
        }
    fit_result res;
    if (st == CORE_ERR_NO_RIDGE) {
        fit_get_result(&fit_st, &res);
        snprintf(msg, sizeof msg, "no ridge found in %s: %s (noise sigma %.3g mm, spacing %.3g mm)", path,
                 res.no_ridge_why ? res.no_ridge_why : "nothing stands out of the base surface's noise",
                 (double)res.noise_sigma, (double)res.spacing);
        return fail(json, 1, msg);
    }
    if (st != CORE_OK) {
        snprintf(msg, sizeof msg, "%s: fit failed: %s", path, core_err_str((core_err)st));
        return fail(json, 1, msg);
    }
    fit_get_result(&fit_st, &res);
    report_from_result(&fit_report, &res, probe_name, tip_r, trace);
    fit_report.h_tol = htol;
    fit_report.w_tol = wtol;
    if (json) report_print_json(stdout, &fit_report);
    else report_print_text(stdout, &fit_report);
    return 0;
}
