// Goal: a clear ridge or groove in a tight crop is measured although a dozen outliers lie just past the
// crop's edge (issue 9, classes 6 and 12: a scanner's stray returns beyond the region a user cropped to).
// Method: generated scenes (sim/synth): a feature cropped to a box 1.4 w either side of its axis, the
// base 0.9 w beside its feet, and 12 points 0.5-0.65 w past the box's long edge (a gap of 5 point
// spacings and more), along a tenth of the feature, 0.5 or 1 h on the far side of the base from it
// (below a ridge, above a groove): the level the test for a step's edge takes for the base on that
// side. Each is fitted by AUTO and must be reported within the corpus's tolerances (h 10 %, w 15 %,
// axis within 0.3 w, direction 5 deg, normal 10 deg). On main (d7c2195) 8 of the 12 were refused
// (a step, nothing standing out, no ridge shape, explains too little): the outliers' bins were read
// as the base's level beside the feature, which was dropped as a step's edge.
#include <math.h>              // fabs, cos, sin
#include <stdlib.h>            // srand, rand
#include "tests/check.h"       // RUN, CHECK
#include "tests/fit_harness.h" // fh_config, fh_run, fh_compare, fh_cloud

#define OUTLIERS 12

// The scene: profile p, h, w, the ridge along x turned by deg in the plane; outliers at level
// frac * h, past the edge at +y (side > 0) or -y.
static int load_scene(synth_profile p, double h, double w, double deg, double frac, int side, synth_truth *t) {
    synth_spec s;
    synth_spec_default(&s);
    s.profile = p;
    s.h = h, s.w = w;
    s.ridges = 1;
    s.part_len = s.part_wid = 16.0 * w;
    s.scanner = SYNTH_SCANNER_IDEAL;
    s.grid_step = w / 10.0;
    s.noise_sigma = 0.01 * fabs(h);
    s.crop = SYNTH_CROP_BOX;
    s.crop_half_along = 3.0 * w;
    s.crop_half_across = 1.4 * w;
    s.angle_deg = deg;
    char err[256];
    size_t n = 0;
    if (synth_generate(&s, fh_x, fh_y, fh_z, NULL, CLOUD_POINTS_MAX - OUTLIERS, &n, t, err, sizeof err) != 0) {
        printf("  %s\n", err);
        return -1;
    }
    double c = cos(deg * M_PI / 180.0), sn = sin(deg * M_PI / 180.0);
    srand(1);
    for (int k = 0; k < OUTLIERS; k++) {
        double across = side * w * (1.4 + 0.5 + 0.15 * rand() / (double)RAND_MAX);
        double along = 0.3 * w * (rand() / (double)RAND_MAX - 0.5);
        double z = frac * h * (0.9 + 0.2 * rand() / (double)RAND_MAX); // frac < 0: the base's far side
        fh_x[n] = t->axis_point[0] + along * c - across * sn;
        fh_y[n] = t->axis_point[1] + along * sn + across * c;
        fh_z[n] = t->axis_point[2] + z;
        n++;
    }
    cloud_reset(&fh_cloud);
    for (size_t i = 0; i < n; i++)
        if (cloud_append(&fh_cloud, (float)fh_x[i], (float)fh_y[i], (float)fh_z[i]) != CORE_OK) return -1;
    if (cloud_finalize(&fh_cloud) != CORE_OK) return -1;
    return fh_index();
}

// AUTO on the loaded scene (as `ridgefit fit --feature F`), judged against t as the corpus judges a
// success; the line printed with label.
static bool measured(const synth_truth *t, fit_feature feature, const char *label) {
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    c.feature = feature;
    fit_result r;
    int st = fh_run(&c, &r, 256);
    fh_err e = fh_compare(&r, t);
    bool ok = st == CORE_OK && fabs(e.dh) <= 0.10 * fabs(t->h) && fabs(e.dw) <= 0.15 * t->w && e.offset <= 0.3 * t->w &&
              e.angle_deg <= 5.0 && e.normal_deg <= 10.0;
    printf("  %s: h %.4f / %.4f w %.4f / %.4f offset %.3f %s\n", label, r.h, t->h, r.w, t->w, e.offset,
           r.no_ridge_why ? r.no_ridge_why : (ok ? "" : "(off)"));
    return ok;
}

// Profiles with a base beside their feet (a gaussian's tails fill a tight crop: another class).
static const synth_profile profiles[] = {SYNTH_PROFILE_COSINE, SYNTH_PROFILE_BEAD, SYNTH_PROFILE_BSPLINE};

static void feature_measured_beside_outliers(void) {
    unsigned ok = 0, scenes = 0;
    for (unsigned p = 0; p < 3u; p++)
        for (int groove = 0; groove <= 1; groove++)
            for (int side = -1; side <= 1; side += 2) {
                double h = (1.5 + 0.5 * p) * (groove ? -1.0 : 1.0), w = 2.0 * fabs(h);
                double deg = 20.0 + 35.0 * (double)p + 15.0 * (double)groove, frac = side > 0 ? -1.0 : -0.5;
                synth_truth t;
                CHECK(load_scene(profiles[p], h, w, deg, frac, side, &t) == 0);
                char label[96];
                snprintf(label, sizeof label, "profile %d h %+.1f outliers at %+.1f h, side %+d", (int)profiles[p], h,
                         frac, side);
                ok += measured(&t, groove ? FIT_FEATURE_GROOVE : FIT_FEATURE_RIDGE, label) ? 1u : 0u;
                scenes++;
            }
    CHECK(ok == scenes);
}

int main(void) {
    RUN(feature_measured_beside_outliers);
    CHECK_EXIT();
}
