// scan_load_cloud: streams a scan file into the core's fixed-capacity store. A file with more
// points than CLOUD_POINTS_MAX is an error naming the capacity (never a silent truncation).
#include <float.h>          // FLT_MAX
#include <stdio.h>          // snprintf
#include "../core/cloud.h"  // cloud_append, cloud_finalize
#include "../core/config.h" // CLOUD_POINTS_MAX
#include "scan_io.h"        // scan_load_cloud

typedef struct load_ctx {
    cloud *c;
    char why[160]; // the sink's message, alive until scan_read has copied it
} load_ctx;

static int sink_cloud(void *ctx, double x, double y, double z, const char **why) {
    load_ctx *l = ctx;
    const double lim = (double)FLT_MAX;
    if (x > lim || x < -lim || y > lim || y < -lim || z > lim || z < -lim) {
        *why = "coordinate out of float range";
        return 1;
    }
    core_err e = cloud_append(l->c, (float)x, (float)y, (float)z);
    if (e == CORE_ERR_CAPACITY) {
        snprintf(l->why, sizeof l->why,
                 "over capacity (CLOUD_POINTS_MAX = %u points; use --decimate or a smaller region)",
                 (unsigned)CLOUD_POINTS_MAX);
        *why = l->why;
        return 1;
    }
    if (e != CORE_OK) {
        *why = core_err_str(e);
        return 1;
    }
    return 0;
}

int scan_load_cloud(const char *path, const scan_read_opts *opts, cloud *c, scan_read_info *info) {
    load_ctx l = {.c = c};
    cloud_reset(c);
    if (scan_read(path, opts, sink_cloud, &l, info) != 0) return -1;
    if (c->n == 0 || cloud_finalize(c) != CORE_OK) {
        snprintf(info->error, sizeof info->error, "%s: no points in the file", path);
        return -1;
    }
    return 0;
}
