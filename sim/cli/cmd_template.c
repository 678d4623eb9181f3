// ridgefit template --from FIT.json --out T.xyz [--m N] [--json]: rebuilds the template a fit reported
// (its "params", "probe" and "tip_r", see sim/common/report.h) with the core's sampler and writes its points in
// the scan frame (mm, XYZ text, 17 significant digits), so M, H and D can be recomputed by any tool;
// `ridgefit distance --template T.xyz --scan SCAN` gives the fit's own M and H. The JSON is read
// with jansson (strict: no NaN, no duplicate keys). Exit 0, 1 when FIT.json cannot be used or T.xyz
// not written, 2 for bad options.
#include <errno.h>                     // errno
#include <jansson.h>                   // json_load_file, json_object_get
#include <stdio.h>                     // fopen, fprintf
#include <string.h>                    // strcmp, strerror
#include "core/ridge.h"                // ridge_template, ridge_probe
#include "sim/cli/cli_args.h"           // cli_common_arg, cli_count_arg
#include "sim/cli/cmd.h"               // cmd_template
#include "sim/common/json_out.h"       // cli_fail, cli_wants_json, json_out_version
#include "sim/common/template_build.h" // template_build

static ridge_template tpl_t;
static double tpl_xyz[3u * TEMPLATE_POINTS_MAX];

static int fail(int json, int status, const char *msg) { return cli_fail("ridgefit template", json, status, msg); }

static void usage(FILE *f) {
    fprintf(f, "usage: ridgefit template --from FIT.json --out T.xyz [--m N] [--json] [--version]\n"
               "  writes the points of the template `ridgefit fit --json` reported (its params, probe and\n"
               "  tip_r) in the scan frame (mm); --m N samples N points instead of the fit's m.\n");
}

// n numbers of the JSON array `key` of obj into v: 0, or -1.
static int get_nums(const json_t *obj, const char *key, double *v, size_t n) {
    const json_t *a = json_object_get(obj, key);
    if (!json_is_array(a) || json_array_size(a) != n) return -1;
    for (size_t i = 0; i < n; i++) {
        const json_t *e = json_array_get(a, i);
        if (!json_is_number(e)) return -1;
        v[i] = json_number_value(e);
    }
    return 0;
}

static int get_num(const json_t *obj, const char *key, double *v) {
    const json_t *e = json_object_get(obj, key);
    if (!json_is_number(e)) return -1;
    *v = json_number_value(e);
    return 0;
}

static int probe_of(const char *s, ridge_probe *p) {
    if (!strcmp(s, "surface")) *p = RIDGE_PROBE_SURFACE;
    else if (!strcmp(s, "centres") || !strcmp(s, "centers")) *p = RIDGE_PROBE_CENTRES;
    else if (!strcmp(s, "vertical")) *p = RIDGE_PROBE_VERTICAL;
    else return -1;
    return 0;
}

// The params, probe and tip_r of a fit's JSON into p: NULL, or the name of what is missing or wrong.
static const char *params_of(const json_t *root, report_params *p, ridge_probe *probe, double *tip_r) {
    const json_t *st = json_object_get(root, "status");
    if (!json_is_string(st) || strcmp(json_string_value(st), "ok")) return "status (not a fit: want \"status\": \"ok\")";
    const json_t *pr = json_object_get(root, "params");
    if (!json_is_object(pr)) return "params (a fit of ridgefit 0.2 or later prints it)";
    const json_t *ps = json_object_get(root, "probe");
    if (!json_is_string(ps) || probe_of(json_string_value(ps), probe) != 0) return "probe";
    if (get_num(root, "tip_r", tip_r) != 0) return "tip_r";
    const struct { const char *key; double *v; size_t n; } fields[] = {
        {"frame_origin", p->frame_origin, 3}, {"axis_point", p->axis_point, 3}, {"axis_dir", p->axis_dir, 3},
        {"normal", p->normal, 3}, {"c1", p->c1, 2}, {"c3", p->c3, 2},
    };
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
        if (get_nums(pr, fields[i].key, fields[i].v, fields[i].n) != 0) return fields[i].key;
    const struct { const char *key; double *v; } scalars[] = {
        {"h", &p->h}, {"w", &p->w}, {"a", &p->a}, {"len", &p->len}, {"s", &p->s},
    };
    for (size_t i = 0; i < sizeof scalars / sizeof scalars[0]; i++)
        if (get_num(pr, scalars[i].key, scalars[i].v) != 0) return scalars[i].key;
    // The cross-curvature (README "Contract extensions"): a fit from before it had a flat base.
    p->k = 0.0;
    if (json_object_get(pr, "k") && get_num(pr, "k", &p->k) != 0) return "k";
    const json_t *m = json_object_get(pr, "m");
    if (!json_is_integer(m) || json_integer_value(m) < 1 || json_integer_value(m) > TEMPLATE_POINTS_MAX) return "m";
    p->m = (uint32_t)json_integer_value(m);
    return NULL;
}

static int write_points(const char *path, const char *from, uint32_t n, char *msg, size_t size) {
    FILE *f = fopen(path, "w");
    if (!f) return snprintf(msg, size, "%s: cannot create: %s", path, strerror(errno)), -1;
    fprintf(f, "# template of %s: %u points, scan frame, mm\n", from, n);
    for (uint32_t i = 0; i < n; i++)
        fprintf(f, "%.17g %.17g %.17g\n", tpl_xyz[3u * i], tpl_xyz[3u * i + 1u], tpl_xyz[3u * i + 2u]);
    if (ferror(f) | fclose(f)) return snprintf(msg, size, "%s: write failed", path), -1;
    return 0;
}

// --from, --out, --m into the pointers: 0, 2 (message in msg) or -1 (--help or --version printed).
static int parse(int argc, char **argv, const char **from, const char **out, uint32_t *m, char *msg, size_t n) {
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        cli_arg common = cli_common_arg(a, usage);
        if (common == CLI_ARG_EXIT) return -1;
        if (common == CLI_ARG_SKIP) continue;
        if (strcmp(a, "--from") && strcmp(a, "--out") && strcmp(a, "--m"))
            return snprintf(msg, n, a[0] == '-' ? "unknown option '%s'" : "unexpected argument '%s'", a), 2;
        if (!v) return snprintf(msg, n, "%s needs a value", a), 2;
        i++;
        if (!strcmp(a, "--from")) *from = v;
        else if (!strcmp(a, "--out")) *out = v;
        else {
            unsigned long long k;
            if (cli_count_arg(a, v, TEMPLATE_POINTS_MAX, &k, msg, n) != 0) return 2;
            *m = (uint32_t)k;
        }
    }
    if (!*from || !*out) return snprintf(msg, n, "%s", !*from ? "no --from FIT.json given" : "no --out file given"), 2;
    return 0;
}

int cmd_template(int argc, char **argv) {
    const char *from = NULL, *out = NULL;
    uint32_t m = 0;
    char msg[700];
    int json = cli_wants_json(argc, argv);
    int rc = parse(argc, argv, &from, &out, &m, msg, sizeof msg);
    if (rc < 0) return 0;
    if (rc != 0) return fail(json, rc, msg);
    json_error_t jerr;
    json_t *root = json_load_file(from, JSON_REJECT_DUPLICATES, &jerr);
    if (!root) {
        snprintf(msg, sizeof msg, "%s: line %d: %s", from, jerr.line, jerr.text);
        return fail(json, 1, msg);
    }
    report_params p;
    ridge_probe probe;
    double tip_r = 0.0;
    const char *bad = params_of(root, &p, &probe, &tip_r);
    json_decref(root);
    if (bad) {
        snprintf(msg, sizeof msg, "%s: missing or invalid %s", from, bad);
        return fail(json, 1, msg);
    }
    char why[300];
    if (template_build(&p, probe, (float)tip_r, m, &tpl_t, tpl_xyz, why, sizeof why) != 0) {
        snprintf(msg, sizeof msg, "%s: %s", from, why);
        return fail(json, 1, msg);
    }
    if (write_points(out, from, tpl_t.m, msg, sizeof msg) != 0) return fail(json, 1, msg);
    if (json) {
        printf("{\"status\": \"ok\", \"out\": ");
        json_out_str(stdout, out);
        printf(", \"points\": %u", tpl_t.m);
        json_out_version(stdout);
        printf("}\n");
    } else {
        printf("%s: %u template points (scan frame, mm)\n", out, tpl_t.m);
    }
    return 0;
}
