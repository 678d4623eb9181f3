// ridgefit distance --template T --scan S [--repeat K] [--units mm|m] [--json]: H(T,S) and M(T,S)
// (plain mean over the template points, eq. 4) with the core's nearest-neighbour engine, computed K
// times and timed with CLOCK_MONOTONIC, so the engine can be compared with other nearest-neighbour
// libraries on the same points. build_ns is the engine's index build over the scan (bins and safe
// radii, as a fit builds them). Exit status 0, 1 when a file cannot be loaded or the distance not
// computed, 2 for bad options.
#include <inttypes.h>        // PRIu32
#include <stdint.h>          // uint64_t
#include <stdio.h>           // printf
#include <stdlib.h>          // strtoull
#include <string.h>          // strcmp
#include <time.h>            // clock_gettime
#include "../core/bins.h"    // bins_build_cloud
#include "../core/cloud.h"   // cloud
#include "../core/dist.h"    // dist_template_to_scan
#include "cmd.h"             // cmd_distance
#include "fit_options.h"     // units_scale
#include "json_out.h"        // cli_fail, cli_wants_json
#include "scan_io.h"         // scan_load_cloud

#define DISTANCE_REPEAT_MAX 1000000ull

// About 770 KB each, plus the grid: static, as the core's stores are meant to be.
static cloud dist_scan, dist_template;
static bins_storage dist_cells;
static uint8_t dist_safe[CLOUD_POINTS_MAX];
static float tx[CLOUD_POINTS_MAX], ty[CLOUD_POINTS_MAX], tz[CLOUD_POINTS_MAX];

static uint64_t now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000ull + (uint64_t)ts.tv_nsec;
}

static int fail(int json, int status, const char *msg) { return cli_fail("ridgefit distance", json, status, msg); }

static void usage(FILE *f) {
    fprintf(f, "usage: ridgefit distance --template T --scan S [--repeat K] [--units mm|m] [--json]\n"
               "  H(T,S) and M(T,S) (mean nearest distance from the template points to the scan, eq. 4),\n"
               "  computed K times (default 1) and timed; --units m multiplies both files' coordinates by 1000.\n");
}

int cmd_distance(int argc, char **argv) {
    scan_read_opts opts = {.format = SCAN_FMT_AUTO, .scale = 1.0, .decimate = 1};
    const char *tpath = NULL, *spath = NULL;
    unsigned long long repeat = 1;
    char msg[1200];
    int json = cli_wants_json(argc, argv);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--json")) continue;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        }
        if (strcmp(a, "--template") && strcmp(a, "--scan") && strcmp(a, "--repeat") && strcmp(a, "--units")) {
            snprintf(msg, sizeof msg, a[0] == '-' ? "unknown option '%s'" : "unexpected argument '%s'", a);
            if (!json) usage(stderr);
            return fail(json, 2, msg);
        }
        if (!val) {
            snprintf(msg, sizeof msg, "%s needs a value", a);
            return fail(json, 2, msg);
        }
        i++;
        if (!strcmp(a, "--template")) {
            tpath = val;
        } else if (!strcmp(a, "--scan")) {
            spath = val;
        } else if (!strcmp(a, "--units")) {
            if (units_scale(val, &opts.scale) != 0) {
                snprintf(msg, sizeof msg, "--units '%s': want mm or m", val);
                return fail(json, 2, msg);
            }
        } else {
            char *end;
            repeat = strtoull(val, &end, 10);
            if (*val < '1' || *val > '9' || *end || repeat > DISTANCE_REPEAT_MAX) {
                snprintf(msg, sizeof msg, "--repeat '%s': want an integer from 1 to %llu", val, DISTANCE_REPEAT_MAX);
                return fail(json, 2, msg);
            }
        }
    }
    if (!tpath || !spath) {
        if (!json) usage(stderr);
        return fail(json, 2, !tpath ? "no --template file given" : "no --scan file given");
    }
    scan_read_info info;
    if (scan_load_cloud(tpath, &opts, &dist_template, &info) != 0) {
        snprintf(msg, sizeof msg, "template: %s", info.error);
        return fail(json, 1, msg);
    }
    if (scan_load_cloud(spath, &opts, &dist_scan, &info) != 0) {
        snprintf(msg, sizeof msg, "scan: %s", info.error);
        return fail(json, 1, msg);
    }
    // The template into the scan store's re-centred frame (in double, one rounding).
    const uint32_t m = dist_template.n;
    for (uint32_t i = 0; i < m; i++) {
        tx[i] = (float)((double)dist_template.origin[0] + (double)dist_template.x[i] - (double)dist_scan.origin[0]);
        ty[i] = (float)((double)dist_template.origin[1] + (double)dist_template.y[i] - (double)dist_scan.origin[1]);
        tz[i] = (float)((double)dist_template.origin[2] + (double)dist_template.z[i] - (double)dist_scan.origin[2]);
    }
    bins b;
    uint64_t t0 = now_ns();
    core_err e = bins_build_cloud(&b, &dist_scan, &dist_cells, dist_safe);
    uint64_t build_ns = now_ns() - t0;
    if (e != CORE_OK) {
        snprintf(msg, sizeof msg, "bins over the scan: %s", core_err_str(e));
        return fail(json, 1, msg);
    }
    dist_query q = {tx, ty, tz, NULL, m, __builtin_inff(), NULL, 0.0f, NULL};
    dist_stats st = {0};
    t0 = now_ns();
    for (unsigned long long k = 0; k < repeat && e == CORE_OK; k++) e = dist_template_to_scan(&b, &q, &st);
    uint64_t eval_ns = now_ns() - t0;
    if (e != CORE_OK) {
        snprintf(msg, sizeof msg, "distance: %s", core_err_str(e));
        return fail(json, 1, msg);
    }
    const double ns_per_eval = (double)eval_ns / (double)repeat;
    if (json) {
        printf("{\"status\": \"ok\", \"H\": %.9g, \"M\": %.9g, \"repeat\": %llu, \"ns_per_eval\": %.1f, "
               "\"build_ns\": %" PRIu64 ", \"template_points\": %" PRIu32 ", \"scan_points\": %" PRIu32 "}\n",
               (double)st.H, (double)st.M, repeat, ns_per_eval, build_ns, m, dist_scan.n);
    } else {
        printf("H %.6f mm, M %.6f mm (template %" PRIu32 " points, scan %" PRIu32 " points)\n", (double)st.H,
               (double)st.M, m, dist_scan.n);
        printf("%.1f us per evaluation over %llu, %.1f ns per template point; index build %.1f us\n",
               ns_per_eval / 1e3, repeat, ns_per_eval / m, (double)build_ns / 1e3);
    }
    return 0;
}
