// Goal: the automatic fit (AUTO) finds every ridge a person would see, or refuses it with a reason a
// user can act on, in each failure class of issue 9: grids whose size aliases a stride (1), regular
// height steps that are not rounding (2), stray points (3), several ridges side by side (4), curved
// bases (5), limited coverage (6), noise (7), large features (8), an occluded flank (9), duplicate
// candidates and --start (10), polarity and --feature (11), implausible results (12).
// Method: each scene is built here from an analytic height field (so the truth is exact and the
// scene is independent of sim/synth*), posed rigidly into the scanner frame, loaded through the
// harness and fitted through the public API; the fitted h, w, axis direction and offset are compared
// with the truth within stated tolerances, or the refusal's reason is checked.
#include <stdlib.h>            // rand
#include <string.h>            // strstr
#include "tests/check.h"       // RUN, CHECK, CHECK_NEAR
#include "tests/fit_harness.h" // fh_cloud, fh_index, fh_config, fh_run

// ---- scenes ----

enum { RIDGES_MAX = 4 };
typedef enum { PROF_COSINE = 0, PROF_TRAPEZOID, PROF_GAUSS } prof_kind;

typedef struct ridge_def {
    double offset, h, w; // across offset of the centre line (part frame), signed height, FWHM
    prof_kind kind;
    double top;          // TRAPEZOID: half width of the flat top (flanks reach the base at top + w/2)
} ridge_def;

typedef struct scene {
    int nx, ny;             // grid points
    double step;            // grid step (part frame x, y)
    double grid_deg;        // the grid turned in the part plane (0: aligned)
    double ridge_deg;       // ridge direction in the part plane (all ridges parallel)
    ridge_def r[RIDGES_MAX];
    int ridges;
    double cyl_r, cyl_deg;  // cylinder base of radius cyl_r (0: none) with its axis at cyl_deg
    double saddle_r;        // saddle z = (x^2 - y^2) / (2 saddle_r) (0: none)
    double slope;           // base tilt dz/dx (part frame), before the pose
    double noise;           // gaussian sigma along z
    double quant;           // z rounding step (0: none)
    double rot[3], trans[3];// pose: world = Rz Ry Rx * part + trans (degrees)
    double crop_across;     // keep only |across| <= this (0: all)
    double crop_along;      // keep only |along| <= this (0: all)
    unsigned seed;
} scene;

typedef struct scene_truth {
    double h, w;
    double point[3], dir[3], normal[3]; // main ridge (r[0]) at the grid centre, world frame
} scene_truth;

static void scene_default(scene *s) {
    memset(s, 0, sizeof *s);
    s->nx = s->ny = 80;
    s->step = 0.5;
    s->ridges = 1;
    s->r[0] = (ridge_def){0.0, 2.1, 2.7, PROF_COSINE, 0.0};
    s->seed = 1;
}

static double prof_eval(const ridge_def *r, double d) {
    double a = fabs(d);
    switch (r->kind) {
    case PROF_GAUSS: {
        double sg = r->w / 2.3548200450309493;
        return r->h * exp(-d * d / (2 * sg * sg));
    }
    case PROF_TRAPEZOID: // flat top of half width top, linear flanks of horizontal run w - 2 top... FWHM = w
        if (a <= r->top) return r->h;
        {
            double run = 2.0 * (r->w / 2.0 - r->top); // half height at w/2: run/2 past the top
            double f = 1.0 - (a - r->top) / run;
            return f > 0 ? r->h * f : 0.0;
        }
    case PROF_COSINE:
    default: return a < r->w ? r->h * 0.5 * (1.0 + cos(M_PI * d / r->w)) : 0.0;
    }
}

static void rot_of(const double deg[3], double R[9]) {
    double x = deg[0] * M_PI / 180, y = deg[1] * M_PI / 180, z = deg[2] * M_PI / 180;
    double cx = cos(x), sx = sin(x), cy = cos(y), sy = sin(y), cz = cos(z), sz = sin(z);
    double Rm[9] = {cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx, sz * cy, sz * sy * sx + cz * cx,
                    sz * sy * cx - cz * sx, -sy, cy * sx, cy * cx};
    memcpy(R, Rm, sizeof Rm);
}

static double gauss(void) {
    double u = (rand() + 1.0) / (RAND_MAX + 2.0), v = (rand() + 1.0) / (RAND_MAX + 2.0);
    return sqrt(-2 * log(u)) * cos(2 * M_PI * v);
}

static double base_z(const scene *s, double x, double y) {
    double z = s->slope * x;
    if (s->cyl_r != 0) {
        double a = s->cyl_deg * M_PI / 180, d = -sin(a) * x + cos(a) * y; // distance across the cylinder axis
        double r = fabs(s->cyl_r), sag = r - sqrt(r * r - d * d); // > 0 dome falls away, < 0 hollow rises
        z += s->cyl_r > 0 ? -sag : sag;
    }
    if (s->saddle_r != 0) z += (x * x - y * y) / (2 * s->saddle_r);
    return z;
}

static void pose_point(const scene *s, const double p[3], double out[3]) {
    double R[9];
    rot_of(s->rot, R);
    for (int k = 0; k < 3; k++) out[k] = R[k * 3] * p[0] + R[k * 3 + 1] * p[1] + R[k * 3 + 2] * p[2] + s->trans[k];
}

static void pose_vec(const scene *s, const double p[3], double out[3]) {
    double R[9];
    rot_of(s->rot, R);
    for (int k = 0; k < 3; k++) out[k] = R[k * 3] * p[0] + R[k * 3 + 1] * p[1] + R[k * 3 + 2] * p[2];
}

// Appends one world point to the harness cloud; 0 or -1.
static int put(double x, double y, double z) {
    return cloud_append(&fh_cloud, (float)x, (float)y, (float)z) == CORE_OK ? 0 : -1;
}

// Builds the scene's points into fh_cloud (not yet finalised) and its truth; 0 or -1.
static int scene_points(const scene *s, scene_truth *t) {
    srand(s->seed);
    cloud_reset(&fh_cloud);
    double a = s->ridge_deg * M_PI / 180, g = s->grid_deg * M_PI / 180;
    double dir[2] = {cos(a), sin(a)}, acr[2] = {-sin(a), cos(a)};
    for (int j = 0; j < s->ny; j++)
        for (int i = 0; i < s->nx; i++) {
            double gx = (i - 0.5 * (s->nx - 1)) * s->step, gy = (j - 0.5 * (s->ny - 1)) * s->step;
            double x = cos(g) * gx - sin(g) * gy, y = sin(g) * gx + cos(g) * gy;
            double along = x * dir[0] + y * dir[1], across = x * acr[0] + y * acr[1];
            if (s->crop_across > 0 && fabs(across) > s->crop_across) continue;
            if (s->crop_along > 0 && fabs(along) > s->crop_along) continue;
            double z = base_z(s, x, y);
            for (int k = 0; k < s->ridges; k++) z += prof_eval(&s->r[k], across - s->r[k].offset);
            if (s->noise > 0) z += s->noise * gauss();
            if (s->quant > 0) z = s->quant * floor(z / s->quant + 0.5);
            double p[3] = {x, y, z}, w[3];
            pose_point(s, p, w);
            if (put(w[0], w[1], w[2])) return -1;
        }
    // Truth: the main ridge's centre line over the base at the part-frame origin's foot.
    double x0 = s->r[0].offset * acr[0], y0 = s->r[0].offset * acr[1];
    double p0[3] = {x0, y0, base_z(s, x0, y0)}, d0[3] = {dir[0], dir[1], s->slope * dir[0]};
    // Base normal from the base's gradient there (central differences).
    double e = 1e-4, gx = (base_z(s, x0 + e, y0) - base_z(s, x0 - e, y0)) / (2 * e);
    double gy = (base_z(s, x0, y0 + e) - base_z(s, x0, y0 - e)) / (2 * e);
    double n0[3] = {-gx, -gy, 1}, nn = sqrt(gx * gx + gy * gy + 1), dn = 0;
    for (int k = 0; k < 3; k++) n0[k] /= nn;
    d0[2] = gx * dir[0] + gy * dir[1];
    for (int k = 0; k < 3; k++) dn += d0[k] * d0[k];
    for (int k = 0; k < 3; k++) d0[k] /= sqrt(dn);
    pose_point(s, p0, t->point);
    pose_vec(s, d0, t->dir);
    pose_vec(s, n0, t->normal);
    t->h = s->r[0].h, t->w = s->r[0].w;
    return 0;
}

static int scene_finish(void) { return cloud_finalize(&fh_cloud) == CORE_OK ? fh_index() : -1; }

static int scene_load(const scene *s, scene_truth *t) {
    if (scene_points(s, t)) return -1;
    return scene_finish();
}

typedef struct fit_err {
    double dh, dw, angle_deg, offset, normal_deg;
} fit_err;

// Errors against the truth; the normal's and h's sign are compared as reported (polarity matters).
static fit_err compare(const fit_result *r, const scene_truth *t) {
    synth_truth st;
    memset(&st, 0, sizeof st);
    st.h = t->h, st.w = t->w;
    for (int k = 0; k < 3; k++) st.axis_point[k] = t->point[k], st.axis_dir[k] = t->dir[k], st.normal[k] = t->normal[k];
    fh_err e = fh_compare(r, &st);
    return (fit_err){e.dh, e.dw, e.angle_deg, e.offset, e.normal_deg};
}

static int run_auto(fit_config *c, fit_result *r, const char *label, const scene_truth *t) {
    for (int k = 0; k < 3; k++) c->origin[k] = fh_cloud.origin[k];
    int st = fh_run(c, r, 64);
    fit_err e = compare(r, t);
    printf("  %-34s n %5u st %2d h %8.3f/%8.3f w %7.3f/%7.3f ang %6.2f off %7.3f nrm %6.2f M %.4f nz %.4f %5.1f ms %s\n", label,
           fh_cloud.n, st, r->h, t->h, r->w, t->w, e.angle_deg, e.offset, e.normal_deg, r->M, r->noise_sigma, r->elapsed_us / 1000.0,
           st == CORE_OK ? "" : (r->no_ridge_why ? r->no_ridge_why : "(error)"));
    return st;
}

// The fit found the truth's ridge: h, w within rel (of the truth) + abs, axis within ang degrees and
// off_mm across, normal within 2 ang.
static void expect_found(int st, const fit_result *r, const scene_truth *t, double rel, double abs_mm, double ang,
                         double off_mm) {
    fit_err e = compare(r, t);
    CHECK(st == CORE_OK);
    CHECK(fabs(e.dh) <= rel * fabs(t->h) + abs_mm);
    CHECK(fabs(e.dw) <= rel * t->w + abs_mm);
    CHECK(e.angle_deg <= ang);
    CHECK(e.offset <= off_mm);
    CHECK(e.normal_deg <= 2 * ang);
}

static void expect_refused(int st, const fit_result *r, const char *why_part) {
    CHECK(st == CORE_ERR_NO_RIDGE);
    CHECK(r->no_ridge_why != NULL);
    if (r->no_ridge_why && why_part) {
        if (!strstr(r->no_ridge_why, why_part)) printf("  reason \"%s\" lacks \"%s\"\n", r->no_ridge_why, why_part);
        CHECK(strstr(r->no_ridge_why, why_part) != NULL);
    }
}

static int fit_scene(const scene *s, const char *label, fit_result *r, scene_truth *t, fit_feature f) {
    if (scene_load(s, t)) {
        CHECK(!"scene over capacity");
        return -100;
    }
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    c.feature = f;
    return run_auto(&c, r, label, t);
}

// ---- 1. subset aliasing ----
// Grids whose row length a fixed stride divides: 256 x 256 at 0.5 mm with the ridge along y, and
// 240 x 273 at 0.3 mm. A stratified subset sees every column.
static void class1_stride_aliasing(void) {
    scene s;
    scene_default(&s);
    s.nx = s.ny = 256;
    s.ridge_deg = 90;
    s.r[0].offset = 3.3;
    fit_result r;
    scene_truth t;
    int st = fit_scene(&s, "256x256 at 0.5, ridge along y", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.01, 0.01, 0.5, 0.05);
    scene_default(&s);
    s.nx = 240, s.ny = 273, s.step = 0.3;
    s.ridge_deg = 90;
    st = fit_scene(&s, "240x273 at 0.3, ridge along y", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.01, 0.01, 0.5, 0.05);
    CHECK(r.h_sigma < 0.05 * r.h);
}

// ---- 2. false height quantum ----
// A noise-free flat-topped rib (its heights take a few values: base, top and the flank samples), and a
// noise-free ridge on a base tilted along the grid (every base step the same). Neither is rounding.
static void class2_false_quantum(void) {
    scene s;
    scene_default(&s);
    s.r[0] = (ridge_def){0.0, 3.0, 4.0, PROF_TRAPEZOID, 1.5};
    s.ridge_deg = 90;
    fit_result r;
    scene_truth t;
    int st = fit_scene(&s, "noise-free flat-topped rib", &r, &t, FIT_FEATURE_RIDGE);
    // Outside the template family (a flat top, straight flanks): 15 % on w as for the trapezoid.
    expect_found(st, &r, &t, 0.15, 0.03, 0.5, 0.1);
    CHECK(r.noise_sigma < 0.01f); // no false quantum (it was 0.75 / sqrt(12) = 0.22 mm)
    scene_default(&s);
    s.slope = 0.05;
    s.ridge_deg = 90;
    st = fit_scene(&s, "noise-free ridge, base in steps", &r, &t, FIT_FEATURE_RIDGE);
    // The profile is added along z, not along the tilted base's normal: the crest leans by about
    // h * slope / 2 (0.05 mm), so the offset's tolerance is 0.1 mm here.
    expect_found(st, &r, &t, 0.01, 0.01, 0.5, 0.1);
    CHECK(r.noise_sigma < 0.005f);
    // True rounding is still recognised: 0.05 mm steps, no other noise; the noise reported is the
    // rounding's (step / sqrt(12) = 0.0144), not 0.
    scene_default(&s);
    s.quant = 0.05;
    s.ridge_deg = 20;
    st = fit_scene(&s, "heights rounded to 0.05", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.02, 0.02, 0.5, 0.05);
    CHECK(r.noise_sigma > 0.005f && r.noise_sigma < 0.03f);
}

// ---- 3. stray points ----
static void class3_stray_points(void) {
    scene s;
    scene_default(&s);
    s.ridge_deg = 30;
    s.trans[0] = 600, s.trans[1] = 480, s.trans[2] = 240;
    scene_truth t;
    fit_result r;
    const double strays[2][3] = {{1600, 480, 240}, {0, 0, 0}};
    const char *labels[2] = {"one point 1000 mm away", "a (0,0,0) missing return"};
    for (int i = 0; i < 2; i++) {
        CHECK(scene_points(&s, &t) == 0);
        CHECK(put(strays[i][0], strays[i][1], strays[i][2]) == 0);
        CHECK(scene_finish() == 0);
        fit_config c;
        fh_config(&c, FIT_STRATEGY_AUTO);
        int st = run_auto(&c, &r, labels[i], &t);
        expect_found(st, &r, &t, 0.02, 0.02, 0.5, 0.05);
    }
}

// ---- 4. several ridges side by side ----
static void class4_multi_ridge(void) {
    scene s;
    scene_default(&s);
    s.nx = 100, s.ny = 100;
    s.ridges = 3;
    s.r[1] = (ridge_def){-12.0, 2.1, 2.7, PROF_COSINE, 0};
    s.r[2] = (ridge_def){12.0, 2.1, 2.7, PROF_COSINE, 0};
    s.r[0].h = 2.3; // the main ridge slightly taller: the one to be found
    s.ridge_deg = 15;
    s.noise = 0.01;
    fit_result r;
    scene_truth t;
    int st = fit_scene(&s, "three ridges 12 mm apart", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.02, 0.02, 0.5, 0.05);
    CHECK(r.noise_sigma < 0.03f); // the other ridges do not inflate the noise
    // Two ridges 1.5 w apart with different heights: the taller one.
    scene_default(&s);
    s.ridges = 2;
    s.r[0] = (ridge_def){0.0, 2.0, 2.7, PROF_COSINE, 0};
    s.r[1] = (ridge_def){1.5 * 2.7, 1.2, 2.7, PROF_COSINE, 0};
    s.ridge_deg = 60;
    s.noise = 0.01;
    st = fit_scene(&s, "two ridges 1.5 w apart", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.03, 0.03, 0.5, 0.1);
}

// ---- 5. curved bases ----
static void class5_curved_bases(void) {
    static const struct {
        double cyl_r, cyl_deg, saddle_r, ridge_deg;
        const char *label;
    } cases[] = {
        {140, 0, 0, 0, "cylinder R140 along the ridge"},
        {140, 90, 0, 0, "cylinder R140 across the ridge"},
        {200, 35, 0, 0, "cylinder R200 at 35 deg"},
        {-300, 60, 0, 0, "hollow cylinder R300 at 60 deg"},
        {0, 0, 250, 20, "saddle R250"},
    };
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        scene s;
        scene_default(&s);
        s.nx = s.ny = 90; // 44.5 mm across: the sag (1.8 mm at R140) near the ridge's height
        s.r[0].h = 1.5;
        s.cyl_r = cases[i].cyl_r, s.cyl_deg = cases[i].cyl_deg, s.saddle_r = cases[i].saddle_r;
        s.ridge_deg = cases[i].ridge_deg;
        s.noise = 0.005;
        fit_result r;
        scene_truth t;
        int st = fit_scene(&s, cases[i].label, &r, &t, FIT_FEATURE_RIDGE);
        expect_found(st, &r, &t, 0.05, 0.03, 1.0, 0.27);
    }
}

// A base curving across the ridge under wide wings (w 4, the template ~16 mm across: the sag at its
// wings' ends is ~0.2 mm, 14 % of h at R150): the template's cross-curvature follows it, so h and w
// come out within 1 % and k is the base's curvature across the ridge (-cos^2 of the cylinder axis's
// angle to the ridge over R; the saddle's -1/R). With flat wings (k held at 0) h was 8-14 % off.
// A cylinder at 45 deg also twists the base (z has an x y term: the across slope changes along the
// ridge, 0.27 mm over the template's corner), which the template does not model: there k is right and
// h, w within 4 %, the twist's share.
static void class5_cross_curvature(void) {
    static const struct {
        double cyl_r, cyl_deg, saddle_r, k, rel, ang;
        const char *label;
    } cases[] = {
        {150, 0, 0, -1.0 / 150, 0.01, 0.5, "cylinder R150, axis along the ridge"},
        {-150, 0, 0, 1.0 / 150, 0.01, 0.5, "hollow cylinder R150 along"},
        {150, 45, 0, -0.5 / 150, 0.04, 1.0, "cylinder R150 at 45 deg"},
        {0, 0, 200, -1.0 / 200, 0.01, 0.5, "saddle R200"},
    };
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        scene s;
        scene_default(&s);
        s.nx = s.ny = 100;
        s.step = 0.4;
        s.r[0].h = 1.5, s.r[0].w = 4.0;
        s.cyl_r = cases[i].cyl_r, s.cyl_deg = cases[i].cyl_deg, s.saddle_r = cases[i].saddle_r;
        s.rot[0] = 20, s.rot[1] = -35, s.rot[2] = 50; // posed: the base's frame is the fit's to find
        s.noise = 0.003;
        fit_result r;
        scene_truth t;
        int st = fit_scene(&s, cases[i].label, &r, &t, FIT_FEATURE_RIDGE);
        printf("  %-34s k %.6f (base %.6f)\n", "", r.params.k, cases[i].k);
        expect_found(st, &r, &t, cases[i].rel, 0.0, cases[i].ang, 0.1);
        CHECK(fabs(r.params.k - cases[i].k) <= 0.15 * fabs(cases[i].k));
    }
    // A flat base: k stays at the noise's level (its sag over the wings under a tenth of the noise).
    scene s;
    scene_default(&s);
    s.r[0].w = 4.0;
    s.noise = 0.01;
    fit_result r;
    scene_truth t;
    int st = fit_scene(&s, "flat base", &r, &t, FIT_FEATURE_RIDGE);
    double half_a = 0.5 * r.params.a;
    printf("  %-34s k %.2e: sag %.2e mm at the wings' ends\n", "", r.params.k, 0.5 * r.params.k * half_a * half_a);
    expect_found(st, &r, &t, 0.01, 0.0, 0.5, 0.1);
    CHECK(fabs(0.5 * r.params.k * half_a * half_a) <= 0.1 * s.noise);
}

// ---- 6. limited coverage ----
static void class6_limited_coverage(void) {
    scene s;
    fit_result r;
    scene_truth t;
    // The ridge crosses the scan's edge (enters and leaves through adjacent sides).
    scene_default(&s);
    s.ridge_deg = 45;
    s.r[0].offset = 12.0;
    int st = fit_scene(&s, "ridge across a corner", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.02, 0.02, 0.5, 0.05);
    // Only 8 mm of a 4 mm wide ridge recorded.
    scene_default(&s);
    s.r[0] = (ridge_def){0.0, 1.5, 4.0, PROF_COSINE, 0};
    s.crop_along = 4.0;
    s.ridge_deg = 10;
    st = fit_scene(&s, "8 mm of a 4 mm wide ridge", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.03, 0.03, 2.0, 0.1);
    // A tight crop: the base 2.6 w across in all.
    scene_default(&s);
    s.crop_across = 1.3 * 2.7;
    s.ridge_deg = 70;
    st = fit_scene(&s, "crop 2.6 w across", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.03, 0.03, 0.5, 0.05);
}

// ---- 7. noise ----
static void class7_noise(void) {
    scene s;
    scene_default(&s);
    s.nx = s.ny = 70; // 4,900 points
    s.ridge_deg = 25;
    s.noise = 0.17 * 2.1;
    fit_result r;
    scene_truth t;
    int st = fit_scene(&s, "noise 17 % of h, 4900 points", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.08, 0.0, 2.0, 0.25);
    // The bias at 10 %: the mean over seeds within 2 % of h.
    double sum_dh = 0, sum_dw = 0;
    int ok = 0;
    for (unsigned k = 0; k < 4; k++) {
        s.noise = 0.10 * 2.1;
        s.seed = 10 + k;
        st = fit_scene(&s, "noise 10 % of h", &r, &t, FIT_FEATURE_RIDGE);
        if (st == CORE_OK) ok++, sum_dh += r.h - t.h, sum_dw += r.w - t.w;
    }
    CHECK(ok == 4);
    if (ok) {
        printf("  mean dh %+.4f (%.2f %% of h), mean dw %+.4f at 10 %% noise\n", sum_dh / ok, 100 * sum_dh / ok / 2.1,
               sum_dw / ok);
        CHECK(fabs(sum_dh / ok) <= 0.02 * 2.1);
        CHECK(fabs(sum_dw / ok) <= 0.03 * 2.7);
    }
}

// ---- 8. large features ----
static void class8_large_features(void) {
    scene s;
    fit_result r;
    scene_truth t;
    // A tall rib, 90 mm tall and 20 mm wide, at 2 mm spacing.
    scene_default(&s);
    s.nx = 100, s.ny = 60;
    s.step = 2.0;
    s.r[0] = (ridge_def){0.0, 90.0, 20.0, PROF_GAUSS, 0};
    s.ridge_deg = 0;
    s.noise = 0.3;
    int st = fit_scene(&s, "tall rib 90 x 20 at 2 mm", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.05, 0.5, 1.0, 1.0);
    // A 10 mm bump 17 mm wide: the template must not tilt about its own axis.
    scene_default(&s);
    s.nx = 60, s.ny = 60;
    s.step = 1.0;
    s.r[0] = (ridge_def){0.0, 10.0, 17.0, PROF_COSINE, 0};
    s.ridge_deg = 40;
    s.noise = 0.02;
    st = fit_scene(&s, "bump 10 x 17", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.03, 0.05, 1.0, 0.3);
}

// ---- 9. occluded flank ----
// A 12.6 mm deep groove seen by a profiler that caught its one wall with only a few points: the base
// is present on both sides at the same level, so the groove is measured, not refused.
// A scanner's shadow: drops the scene's points with lo < x < hi (x across a ridge along y) except
// every keep_every-th (0: all of them); returns how many were dropped.
static uint32_t shadow_across(double lo, double hi, uint32_t keep_every) {
    static cloud kept;
    cloud_reset(&kept);
    uint32_t dropped = 0;
    for (uint32_t i = 0; i < fh_cloud.n; i++) {
        double x = fh_cloud.x[i] + fh_cloud.origin[0];
        if (x > lo && x < hi && (keep_every == 0u || i % keep_every != 0u)) {
            dropped++;
            continue;
        }
        CHECK(cloud_append(&kept, (float)x, fh_cloud.y[i] + fh_cloud.origin[1], fh_cloud.z[i] + fh_cloud.origin[2]) ==
              CORE_OK);
    }
    fh_cloud = kept;
    return dropped;
}

static void class9_occluded_flank(void) {
    scene s;
    scene_default(&s);
    s.nx = 120, s.ny = 60;
    s.step = 0.5;
    s.r[0] = (ridge_def){0.0, -12.6, 8.0, PROF_COSINE, 0};
    s.ridge_deg = 90; // along y: x is across
    s.noise = 0.02;
    scene_truth t;
    CHECK(scene_points(&s, &t) == 0);
    // Drop the points of the steep part of the left wall (x in (-6.5, -1.5)) except every 40th: the
    // profiler's view of that wall was blocked; the bottom and both sides of the base are seen.
    uint32_t dropped = shadow_across(-6.5, -1.5, 40u);
    CHECK(scene_finish() == 0);
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    c.feature = FIT_FEATURE_GROOVE;
    fit_result r;
    int st = run_auto(&c, &r, "groove, one wall occluded", &t);
    printf("  (%u wall points dropped)\n", dropped);
    expect_found(st, &r, &t, 0.03, 0.05, 1.0, 0.3);
}

// A flat-bottomed slot 12.3 mm deep with steep walls, as a laser profiler sees it: one wall and the
// floor at its foot in the shadow (no point at all), both sides of the base present at one level.
// A whole flank of the template then has no scan points near it, and M over the best 90 % is far
// above the noise; judged without that flank's share the fit is accepted. The cosine-like template
// family rounds the slot's corners (h a few % deeper, w wider), so h and w are held to 15 %.
static void class9_occluded_slot(void) {
    scene s;
    scene_default(&s);
    s.nx = 150, s.ny = 60;
    s.step = 0.3;
    s.r[0] = (ridge_def){0.0, -12.3, 7.8, PROF_TRAPEZOID, 3.4};
    s.ridge_deg = 90; // along y: x is across
    s.noise = 0.02;
    scene_truth t;
    CHECK(scene_points(&s, &t) == 0);
    (void)shadow_across(-4.5, -2.8, 0u); // the left wall and the floor at its foot
    CHECK(scene_finish() == 0);
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    c.feature = FIT_FEATURE_GROOVE;
    fit_result r;
    int st = run_auto(&c, &r, "slot, one wall shadowed", &t);
    expect_found(st, &r, &t, 0.15, 0.0, 1.0, 0.5);
}

// ---- 10. candidates ----
// A wide ridge with a slightly dimpled top has two extremes 1 mm apart: one candidate, and a start
// point on the weaker crest still measures the whole ridge.
static void class10_candidates(void) {
    scene s;
    scene_default(&s);
    s.ridges = 2;
    s.r[0] = (ridge_def){0.0, 2.0, 5.0, PROF_COSINE, 0};
    s.r[1] = (ridge_def){0.0, -0.08, 1.2, PROF_COSINE, 0}; // a dimple on the crest
    s.ridge_deg = 90;
    s.noise = 0.005;
    scene_truth t;
    CHECK(scene_load(&s, &t) == 0);
    t.h = 2.0 - 0.08 + 0.0; // the crest's height beside the dimple is about h - dimple at centre
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    fit_result r;
    int st = run_auto(&c, &r, "dimpled crest", &t);
    CHECK(st == CORE_OK);
    fit_candidate cand[FIT_CANDIDATES_MAX];
    uint32_t n = fit_get_candidates(&fh_state, cand, FIT_CANDIDATES_MAX);
    printf("  candidates %u\n", n);
    CHECK(n == 1u);
    // A start point 0.6 mm beside the centre.
    fh_config(&c, FIT_STRATEGY_AUTO);
    c.has_start_point = true;
    for (int k = 0; k < 3; k++) c.start_point[k] = (float)(t.point[k] + 0.6 * (k == 0));
    st = run_auto(&c, &r, "dimpled crest, start beside", &t);
    fit_err e = compare(&r, &t);
    CHECK(st == CORE_OK);
    CHECK(e.offset < 0.1);
    CHECK(fabs(r.w - 5.0) < 0.25);
}

// --start on a scan where the candidate nearest the start fails: another candidate is fitted.
static void class10_start_fallback(void) {
    scene s;
    scene_default(&s);
    s.nx = 100;
    s.ridges = 2;
    s.r[0] = (ridge_def){0.0, 2.1, 2.7, PROF_COSINE, 0};
    s.r[1] = (ridge_def){14.0, 0.0, 2.7, PROF_COSINE, 0}; // nothing there
    s.ridge_deg = 0;
    s.noise = 0.01;
    scene_truth t;
    CHECK(scene_load(&s, &t) == 0);
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    c.has_start_point = true;
    for (int k = 0; k < 3; k++) c.start_point[k] = (float)(t.point[k] + 14.0 * (k == 1));
    fit_result r;
    int st = run_auto(&c, &r, "start where there is no ridge", &t);
    expect_found(st, &r, &t, 0.01, 0.01, 0.5, 0.05);
}

// ---- 11. polarity ----
static void class11_polarity(void) {
    scene s;
    fit_result r;
    scene_truth t;
    // A ridge on a part turned over (base normal 150 deg from +z): still a ridge, normal out of it.
    scene_default(&s);
    s.rot[0] = 150, s.rot[2] = 20;
    s.ridge_deg = 10;
    int st = fit_scene(&s, "ridge, normal 150 deg from +z", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.02, 0.02, 0.5, 0.05);
    CHECK(r.h > 0);
    // A sideways part (normal along -x).
    scene_default(&s);
    s.rot[1] = -90;
    st = fit_scene(&s, "ridge, normal along -x", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.02, 0.02, 0.5, 0.05);
    // A groove seen from above: --feature groove reports h < 0 with the normal up (out of the part);
    // any takes it too; ridge looks for a ridge: the same scan read as a ridge of a part turned over.
    scene_default(&s);
    s.r[0].h = -1.5;
    s.ridge_deg = 50;
    st = fit_scene(&s, "groove, --feature groove", &r, &t, FIT_FEATURE_GROOVE);
    expect_found(st, &r, &t, 0.02, 0.02, 0.5, 0.05);
    CHECK(r.h < 0 && r.normal[2] > 0.99f);
    st = fit_scene(&s, "groove, --feature any", &r, &t, FIT_FEATURE_ANY);
    expect_found(st, &r, &t, 0.02, 0.02, 0.5, 0.05);
    st = fit_scene(&s, "groove, --feature ridge", &r, &t, FIT_FEATURE_RIDGE);
    CHECK(st == CORE_OK && r.h > 0 && r.normal[2] < -0.99f);
    // A ridge beside a deeper groove: ridge takes the ridge, groove the groove, any the deeper groove.
    scene_default(&s);
    s.nx = 100;
    s.ridges = 2;
    s.r[0] = (ridge_def){-6.0, 1.2, 2.7, PROF_COSINE, 0};
    s.r[1] = (ridge_def){6.0, -2.0, 3.0, PROF_COSINE, 0};
    s.ridge_deg = 0;
    s.noise = 0.01;
    st = fit_scene(&s, "ridge + deeper groove, ridge", &r, &t, FIT_FEATURE_RIDGE);
    expect_found(st, &r, &t, 0.02, 0.02, 0.5, 0.05);
    st = fit_scene(&s, "ridge + deeper groove, any", &r, &t, FIT_FEATURE_ANY);
    CHECK(st == CORE_OK && r.h < -1.9f && r.h > -2.1f && r.normal[2] > 0.99f);
}

// ---- 12. implausible results are refused, saying why ----
static void class12_refusals(void) {
    scene s;
    fit_result r;
    scene_truth t;
    // A flat noisy plate.
    scene_default(&s);
    s.r[0].h = 0;
    s.noise = 0.02;
    int st = fit_scene(&s, "flat plate", &r, &t, FIT_FEATURE_RIDGE);
    expect_refused(st, &r, NULL);
    // A step (one flank, no second base level): not a ridge.
    scene_default(&s);
    s.ridges = 0;
    s.noise = 0.005;
    CHECK(scene_points(&s, &t) == 0);
    for (uint32_t i = 0; i < fh_cloud.n; i++)
        if (fh_cloud.x[i] + fh_cloud.origin[0] > 3.0) fh_cloud.z[i] += 2.0f;
    CHECK(scene_finish() == 0);
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    st = run_auto(&c, &r, "a step", &t);
    expect_refused(st, &r, NULL);
    // A groove only, --feature ridge on a part known from above... (see class 11: read as a turned part)
    // A ridge with --feature groove: no groove in the scan.
    scene_default(&s);
    s.noise = 0.01;
    st = fit_scene(&s, "ridge, --feature groove", &r, &t, FIT_FEATURE_GROOVE);
    if (st == CORE_OK) CHECK(r.h < 0);
}

int main(void) {
    (void)fh_load; // the harness's synthesiser path (this test builds its own scenes)
    RUN(class1_stride_aliasing);
    RUN(class2_false_quantum);
    RUN(class3_stray_points);
    RUN(class4_multi_ridge);
    RUN(class5_curved_bases);
    RUN(class5_cross_curvature);
    RUN(class6_limited_coverage);
    RUN(class7_noise);
    RUN(class8_large_features);
    RUN(class9_occluded_flank);
    RUN(class9_occluded_slot);
    RUN(class10_candidates);
    RUN(class10_start_fallback);
    RUN(class11_polarity);
    RUN(class12_refusals);
    CHECK_EXIT();
}
