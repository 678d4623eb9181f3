// ridgefit synth: synthesises a scan of a ridged part (sim/synth/synth.h) and writes it with its truth sidecar
// FILE.truth.json. A named case sets everything; the other options then override single fields.
#include <errno.h>              // errno
#include <math.h>               // isfinite
#include <stdio.h>              // printf, fprintf, snprintf
#include <stdlib.h>             // strtod, strtoull, malloc, free
#include <string.h>             // strcmp, strlen, strrchr
#include "sim/cli/cmd.h"        // cmd_synth
#include "sim/scanio/scan_io.h" // scan_write
#include "sim/synth/synth.h"    // synth_generate
#include "sim/common/json_out.h" // cli_print_version

static void usage(FILE *f) {
    fprintf(f,
            "usage: ridgefit synth --case NAME [--seed S] --out FILE(.xyz|.ply) [options]\n"
            "       ridgefit synth --list\n"
            "Writes the scan and FILE.truth.json (h, w, axis_point, axis_dir, normal, profile, scanner, seed).\n"
            "  --case NAME          a named case (see --list); without it, the defaults (custom)\n"
            "  --seed S             noise and outlier seed (default 1; same seed, same file)\n"
            "  --out FILE           .xyz (text) or .ply (binary little endian); --format overrides\n"
            "  --format F           xyz | ply | ply-ascii | ply-be\n"
            "  --scanner K          ideal | cmm | laser\n"
            "  --tip-r R            CMM ball radius (mm)    --mode M   surface | centres | vertical\n"
            "  --noise SIGMA        gaussian noise (mm)     --outliers F   fraction 0..0.5\n"
            "  --quant Q            z step (mm, 0 none)     --step S   grid step (mm)\n"
            "  --lines N --per-line N   laser table angles and samples per stripe\n"
            "  --profile P          bspline | cosine | trapezoid | gaussian | bead\n"
            "  --h H --w W          main ridge height (negative: groove) and FWHM (mm)\n"
            "  --flank DEG --fillet R   trapezoid flank angle and fillet radius\n"
            "  --angle DEG          ridge direction in the part plane\n"
            "  --ridges N --spacing S --offset O --side-h H --side-w W   parallel ridges\n"
            "  --part L,W           part top length and width (mm)\n"
            "  --rot RX,RY,RZ --trans X,Y,Z --tilt DEG[,AZIMUTH]   pose of the part (deg, mm)\n"
            "  --curved R | --flat  base: sphere of radius R (> 0 dome, < 0 dish) or flat\n"
            "  --crop               the default region (ellipse 22 x 8.4 mm about the main ridge) unless the case has one\n"
            "  --crop-ellipse A,C | --crop-box A,C   half sizes along and across the main ridge\n"
            "  --crop-at ALONG,ACROSS   shift of the region from the main ridge's middle | --no-crop\n");
}

static int num(const char *opt, const char *s, double *v) {
    char *end;
    errno = 0;
    double d = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(d)) {
        fprintf(stderr, "ridgefit synth: %s: '%s' is not a number\n", opt, s);
        return -1;
    }
    *v = d;
    return 0;
}

static int nums(const char *opt, const char *s, double *v, int want_min, int want_max, int *got) {
    char buf[256];
    if (strlen(s) >= sizeof buf) {
        fprintf(stderr, "ridgefit synth: %s: value too long\n", opt);
        return -1;
    }
    snprintf(buf, sizeof buf, "%s", s);
    int k = 0;
    char *p = buf;
    for (;;) {
        char *comma = strchr(p, ',');
        if (comma) *comma = '\0';
        if (k >= want_max || num(opt, p, &v[k])) {
            if (k >= want_max) fprintf(stderr, "ridgefit synth: %s: at most %d values\n", opt, want_max);
            return -1;
        }
        k++;
        if (!comma) break;
        p = comma + 1;
    }
    if (k < want_min) {
        fprintf(stderr, "ridgefit synth: %s: needs %d comma-separated values\n", opt, want_min);
        return -1;
    }
    *got = k;
    return 0;
}

static int count(const char *opt, const char *s, unsigned *v) {
    double d;
    if (num(opt, s, &d)) return -1;
    if (d < 0 || d > 1e6 || d != (double)(unsigned)d) {
        fprintf(stderr, "ridgefit synth: %s: '%s' is not a whole number in 0..1000000\n", opt, s);
        return -1;
    }
    *v = (unsigned)d;
    return 0;
}

static int list_cases(void) {
    for (size_t i = 0; i < synth_case_count(); i++) printf("%-22s %s\n", synth_case_name(i), synth_case_about(i));
    return 0;
}

static scan_format format_of(const char *path) {
    const char *dot = strrchr(path, '.');
    if (dot && !strcmp(dot, ".ply")) return SCAN_FMT_PLY;
    if (dot && (!strcmp(dot, ".xyz") || !strcmp(dot, ".asc") || !strcmp(dot, ".txt"))) return SCAN_FMT_XYZ;
    return SCAN_FMT_AUTO;
}

// Applies the option at argv[*i] (and its value) to s. Returns 0, 1 when not an override, -1 on error.
static int apply(synth_spec *s, int argc, char **argv, int *i) {
    const char *o = argv[*i];
    static const char *const with_value[] = {"--tip-r", "--noise", "--outliers", "--quant", "--step", "--lines",
                                             "--per-line", "--profile", "--h", "--w", "--flank", "--fillet",
                                             "--angle", "--ridges", "--spacing", "--offset", "--side-h", "--side-w",
                                             "--part", "--rot", "--trans", "--tilt", "--curved", "--crop-ellipse",
                                             "--crop-box", "--crop-at", "--scanner", "--mode"};
    int needs = 0;
    for (size_t k = 0; k < sizeof with_value / sizeof with_value[0]; k++)
        if (!strcmp(o, with_value[k])) needs = 1;
    if (!needs) {
        if (!strcmp(o, "--flat")) s->base = SYNTH_BASE_FLAT;
        else if (!strcmp(o, "--no-crop")) s->crop = SYNTH_CROP_NONE;
        else if (!strcmp(o, "--crop")) {
            if (s->crop == SYNTH_CROP_NONE) {
                s->crop = SYNTH_CROP_ELLIPSE;
                s->crop_half_along = 22.0;
                s->crop_half_across = 8.4;
            }
        } else return 1;
        return 0;
    }
    if (*i + 1 >= argc) {
        fprintf(stderr, "ridgefit synth: %s needs a value\n", o);
        return -1;
    }
    const char *v = argv[++*i];
    double a[3];
    int got;
    if (!strcmp(o, "--tip-r")) return num(o, v, &s->tip_r);
    if (!strcmp(o, "--noise")) return num(o, v, &s->noise_sigma);
    if (!strcmp(o, "--outliers")) return num(o, v, &s->outlier_frac);
    if (!strcmp(o, "--quant")) return num(o, v, &s->quant_z);
    if (!strcmp(o, "--step")) return num(o, v, &s->grid_step);
    if (!strcmp(o, "--lines")) return count(o, v, &s->laser_lines);
    if (!strcmp(o, "--per-line")) return count(o, v, &s->laser_per_line);
    if (!strcmp(o, "--h")) return num(o, v, &s->h);
    if (!strcmp(o, "--w")) return num(o, v, &s->w);
    if (!strcmp(o, "--flank")) return num(o, v, &s->flank_deg);
    if (!strcmp(o, "--fillet")) return num(o, v, &s->fillet_r);
    if (!strcmp(o, "--angle")) return num(o, v, &s->angle_deg);
    if (!strcmp(o, "--ridges")) return count(o, v, &s->ridges);
    if (!strcmp(o, "--spacing")) return num(o, v, &s->spacing);
    if (!strcmp(o, "--offset")) return num(o, v, &s->ridge_offset);
    if (!strcmp(o, "--side-h")) return num(o, v, &s->side_h);
    if (!strcmp(o, "--side-w")) return num(o, v, &s->side_w);
    if (!strcmp(o, "--curved")) {
        s->base = SYNTH_BASE_CURVED;
        return num(o, v, &s->base_radius);
    }
    if (!strcmp(o, "--profile")) {
        if (!synth_profile_parse(v, &s->profile)) return 0;
        fprintf(stderr, "ridgefit synth: --profile: unknown '%s' (bspline, cosine, trapezoid, gaussian, bead)\n", v);
        return -1;
    }
    if (!strcmp(o, "--scanner")) {
        if (!synth_scanner_parse(v, &s->scanner)) return 0;
        fprintf(stderr, "ridgefit synth: --scanner: unknown '%s' (ideal, cmm, laser)\n", v);
        return -1;
    }
    if (!strcmp(o, "--mode")) {
        if (!synth_output_parse(v, &s->output)) return 0;
        fprintf(stderr, "ridgefit synth: --mode: unknown '%s' (surface, centres, vertical)\n", v);
        return -1;
    }
    if (!strcmp(o, "--part")) {
        if (nums(o, v, a, 2, 2, &got)) return -1;
        s->part_len = a[0];
        s->part_wid = a[1];
        return 0;
    }
    if (!strcmp(o, "--rot") || !strcmp(o, "--trans")) {
        if (nums(o, v, a, 3, 3, &got)) return -1;
        double *dst = !strcmp(o, "--rot") ? s->rot_deg : s->trans;
        for (int k = 0; k < 3; k++) dst[k] = a[k];
        return 0;
    }
    if (!strcmp(o, "--tilt")) {
        if (nums(o, v, a, 1, 2, &got)) return -1;
        s->tilt_deg = a[0];
        if (got == 2) s->tilt_azimuth_deg = a[1];
        return 0;
    }
    if (!strcmp(o, "--crop-ellipse") || !strcmp(o, "--crop-box")) {
        if (nums(o, v, a, 2, 2, &got)) return -1;
        s->crop = !strcmp(o, "--crop-box") ? SYNTH_CROP_BOX : SYNTH_CROP_ELLIPSE;
        s->crop_half_along = a[0];
        s->crop_half_across = a[1];
        return 0;
    }
    // --crop-at
    if (nums(o, v, a, 2, 2, &got)) return -1;
    s->crop_along = a[0];
    s->crop_across = a[1];
    return 0;
}

static int write_all(const char *out, scan_format fmt, const double *x, const double *y, const double *z, size_t n,
                     const synth_truth *t) {
    float *f = malloc(3 * (n ? n : 1) * sizeof *f);
    char err[600], tpath[4200];
    if (!f) {
        fprintf(stderr, "ridgefit synth: out of memory\n");
        return 1;
    }
    for (size_t k = 0; k < n; k++) {
        f[k] = (float)x[k];
        f[n + k] = (float)y[k];
        f[2 * n + k] = (float)z[k];
    }
    int rc = scan_write(out, fmt, f, f + n, f + 2 * n, n, err, sizeof err);
    free(f);
    if (rc) {
        fprintf(stderr, "ridgefit synth: %s\n", err);
        return 1;
    }
    snprintf(tpath, sizeof tpath, "%s.truth.json", out);
    if (synth_truth_write(tpath, t, err, sizeof err)) {
        fprintf(stderr, "ridgefit synth: %s\n", err);
        return 1;
    }
    printf("wrote %s: %zu points (%zu outliers, %zu occluded, %zu missed); truth in %s\n", out, n, t->outliers,
           t->occluded, t->missed, tpath);
    return 0;
}

int cmd_synth(int argc, char **argv) {
    synth_spec s;
    const char *case_name = NULL, *out = NULL, *format = NULL;
    uint64_t seed = 1;
    int seed_set = 0;
    synth_spec_default(&s);
    // first pass: the case and seed, so that overrides apply on top whatever their order
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return 0;
        }
        if (!strcmp(argv[i], "--version")) return cli_print_version("ridgefit"), 0;
        if (!strcmp(argv[i], "--list")) return list_cases();
        if ((!strcmp(argv[i], "--case") || !strcmp(argv[i], "--seed") || !strcmp(argv[i], "--out") ||
             !strcmp(argv[i], "--format")) && i + 1 < argc) {
            const char *v = argv[++i];
            if (!strcmp(argv[i - 1], "--case")) case_name = v;
            else if (!strcmp(argv[i - 1], "--out")) out = v;
            else if (!strcmp(argv[i - 1], "--format")) format = v;
            else {
                char *end;
                errno = 0;
                unsigned long long u = strtoull(v, &end, 10);
                if (end == v || *end || errno || v[0] == '-') {
                    fprintf(stderr, "ridgefit synth: --seed: '%s' is not a whole number >= 0\n", v);
                    return 2;
                }
                seed = (uint64_t)u;
                seed_set = 1;
            }
        }
    }
    if (case_name && synth_case(case_name, seed, &s)) {
        fprintf(stderr, "ridgefit synth: unknown case '%s' (ridgefit synth --list)\n", case_name);
        return 2;
    }
    if (seed_set) s.seed = seed;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--case") || !strcmp(argv[i], "--seed") || !strcmp(argv[i], "--out") ||
            !strcmp(argv[i], "--format")) {
            if (i + 1 >= argc) {
                fprintf(stderr, "ridgefit synth: %s needs a value\n", argv[i]);
                return 2;
            }
            i++;
            continue;
        }
        int r = apply(&s, argc, argv, &i);
        if (r < 0) return 2;
        if (r > 0) {
            fprintf(stderr, "ridgefit synth: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (!out) {
        fprintf(stderr, "ridgefit synth: --out FILE is required\n");
        return 2;
    }
    scan_format fmt = format_of(out);
    if (format) {
        if (!strcmp(format, "xyz")) fmt = SCAN_FMT_XYZ;
        else if (!strcmp(format, "ply")) fmt = SCAN_FMT_PLY;
        else if (!strcmp(format, "ply-ascii")) fmt = SCAN_FMT_PLY_ASCII;
        else if (!strcmp(format, "ply-be")) fmt = SCAN_FMT_PLY_BE;
        else {
            fprintf(stderr, "ridgefit synth: --format: unknown '%s' (xyz, ply, ply-ascii, ply-be)\n", format);
            return 2;
        }
    }
    if (fmt == SCAN_FMT_AUTO) {
        fprintf(stderr, "ridgefit synth: %s: cannot tell the format from the name (use .xyz or .ply, or --format)\n", out);
        return 2;
    }
    char err[600];
    if (synth_validate(&s, err, sizeof err)) {
        fprintf(stderr, "ridgefit %s\n", err);
        return 2;
    }
    size_t cap = synth_points_max(&s), n = 0;
    double *buf = malloc(3 * (cap ? cap : 1) * sizeof *buf);
    if (!buf) {
        fprintf(stderr, "ridgefit synth: out of memory for %zu points\n", cap);
        return 1;
    }
    synth_truth t;
    int rc = synth_generate(&s, buf, buf + cap, buf + 2 * cap, NULL, cap, &n, &t, err, sizeof err);
    if (rc) {
        fprintf(stderr, "ridgefit %s\n", err);
        free(buf);
        return 2;
    }
    rc = write_all(out, fmt, buf, buf + cap, buf + 2 * cap, n, &t);
    free(buf);
    return rc;
}
