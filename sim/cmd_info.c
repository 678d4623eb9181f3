// ridgefit info SCAN [--units mm|m] [--format F] [--decimate K] [--json]: loads a scan exactly as
// fit does (scan_load_cloud into the core's store) and describes it: points, skipped (NaN points the
// format allows), decimated, format, bounding box in the scan's own frame in mm. Exit status 0, 1 when
// the scan cannot be loaded, 2 for bad options.
#include <inttypes.h>        // PRIu64
#include <stdio.h>           // printf
#include <stdlib.h>          // strtoull
#include <string.h>          // strcmp
#include "../core/cloud.h"   // cloud
#include "cmd.h"             // cmd_info
#include "fit_options.h"     // units_scale
#include "json_out.h"        // cli_fail, cli_wants_json, json_out_str
#include "scan_io.h"         // scan_load_cloud

static cloud info_cloud; // about 770 KB: static, as the core's store is meant to be

static int fail(int json, int status, const char *msg) { return cli_fail("ridgefit info", json, status, msg); }

static void usage(FILE *f) {
    fprintf(f, "usage: ridgefit info SCAN [--units mm|m] [--format auto|xyz|csv|ply|pcd] [--decimate K] [--json]\n"
               "  loads SCAN as fit would and prints its point count, skipped and decimated points, format and\n"
               "  bounding box (mm, scan frame). --units m multiplies coordinates by 1000.\n");
}

static int parse_format(const char *s, scan_format *f) {
    static const struct { const char *name; scan_format f; } names[] = {
        {"auto", SCAN_FMT_AUTO}, {"xyz", SCAN_FMT_XYZ}, {"asc", SCAN_FMT_XYZ},
        {"csv", SCAN_FMT_CSV},   {"ply", SCAN_FMT_PLY}, {"pcd", SCAN_FMT_PCD},
    };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (!strcmp(s, names[i].name)) {
            *f = names[i].f;
            return 0;
        }
    return -1;
}

int cmd_info(int argc, char **argv) {
    scan_read_opts opts = {.format = SCAN_FMT_AUTO, .scale = 1.0, .decimate = 1};
    scan_read_info info;
    const char *path = NULL, *units = "mm";
    char msg[600];
    int json = cli_wants_json(argc, argv);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--json")) continue;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        }
        if (!strcmp(a, "--units") || !strcmp(a, "--format") || !strcmp(a, "--decimate")) {
            if (!val) {
                snprintf(msg, sizeof msg, "%s needs a value", a);
                return fail(json, 2, msg);
            }
            i++;
            if (!strcmp(a, "--units")) {
                if (units_scale(val, &opts.scale) != 0) {
                    snprintf(msg, sizeof msg, "--units '%s': want mm or m", val);
                    return fail(json, 2, msg);
                }
                units = val;
            } else if (!strcmp(a, "--format")) {
                if (parse_format(val, &opts.format) != 0) {
                    snprintf(msg, sizeof msg, "--format '%s': want auto, xyz, csv, ply or pcd", val);
                    return fail(json, 2, msg);
                }
            } else {
                char *end;
                unsigned long long k = strtoull(val, &end, 10);
                if (*val < '1' || *val > '9' || *end || k == 0 || k > 1000000000ull) {
                    snprintf(msg, sizeof msg, "--decimate '%s': want an integer from 1 to 1000000000", val);
                    return fail(json, 2, msg);
                }
                opts.decimate = k;
            }
            continue;
        }
        if (a[0] == '-' && a[1]) {
            snprintf(msg, sizeof msg, "unknown option '%s'", a);
            if (!json) usage(stderr);
            return fail(json, 2, msg);
        }
        if (path) {
            snprintf(msg, sizeof msg, "one SCAN only (got '%s' and '%s')", path, a);
            return fail(json, 2, msg);
        }
        path = a;
    }
    if (!path) {
        if (!json) usage(stderr);
        return fail(json, 2, "no SCAN file given");
    }
    if (scan_load_cloud(path, &opts, &info_cloud, &info) != 0) return fail(json, 1, info.error);
    const cloud *c = &info_cloud;
    double lo[3], hi[3];
    for (int k = 0; k < 3; k++) {
        lo[k] = (double)c->origin[k] + (double)c->bbox_min[k];
        hi[k] = (double)c->origin[k] + (double)c->bbox_max[k];
    }
    if (json) {
        printf("{\"status\": \"ok\", \"file\": ");
        json_out_str(stdout, path);
        printf(", \"points\": %" PRIu64 ", \"skipped\": %" PRIu64 ", \"decimated\": %" PRIu64 ", \"decimate\": %" PRIu64
               ", \"format\": ",
               info.points, info.skipped, info.decimated, opts.decimate);
        json_out_str(stdout, info.format);
        printf(", \"units\": \"%s\", \"bbox_min\": [%.9g, %.9g, %.9g], \"bbox_max\": [%.9g, %.9g, %.9g]}\n", units, lo[0],
               lo[1], lo[2], hi[0], hi[1], hi[2]);
    } else {
        printf("%s: %s, %" PRIu64 " points loaded (%" PRIu64 " skipped as NaN, %" PRIu64 " left out by --decimate %" PRIu64
               "), units %s\n",
               path, info.format, info.points, info.skipped, info.decimated, opts.decimate, units);
        printf("  bbox min  %12.6f %12.6f %12.6f mm\n", lo[0], lo[1], lo[2]);
        printf("  bbox max  %12.6f %12.6f %12.6f mm\n", hi[0], hi[1], hi[2]);
        printf("  size      %12.6f %12.6f %12.6f mm\n", hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    }
    return 0;
}
