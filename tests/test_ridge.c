// Goal: the ridge template T(p) (core/ridge.c, core/ridge_profile.c) is the surface it claims to be,
// sampled by area, and its h / w measure means what the contract says.
// Method: an independent double-precision B-spline evaluator (textbook Cox-de Boor) on the same
// control points is the reference curve. Checks: measured h and FWHM equal the built h and w (many
// h, w, a, grooves; also on the sampled polyline and on foreign control points); the profile is
// flat with zero slope outside its bump; area weights are uniform and sum to profile arclength x
// length; every sample lies on the reference surface; a collinear 15-parameter ridge in another
// direction equals the rotated 8-parameter one; a bent trajectory's rows are perpendicular to it;
// the ball envelope equals the analytic offset of a semicircle and a brute-force envelope of the
// reference curve, equals a brute-force max over the vertices and segments of any polyline (folds,
// walls, gaps), is >= profile + r, vertical mode is envelope - r; sampling with a reused profile equals
// sampling afresh; a cross-curvature k raises every sample by k y^2 / 2 and weights the curved surface's
// area; fullness s = 0 is the default bump exactly and s = 1 a near semicircle; bad
// arguments give their codes;
// M(T, S) is invariant under a common rigid motion (with core/bins + core/dist); sampling time.
#include <math.h>        // sqrt, fabs
#include <stdlib.h>      // rand
#include <string.h>      // memcmp
#include "core/ridge.h"  // ridge_sample, ridge_measure
#include "core/geom.h"   // geom_rotation_xyz, geom_apply
#include "core/bins.h"   // bins_build
#include "core/dist.h"   // dist_template_to_scan
#include "tests/check.h" // RUN, CHECK, CHECK_NEAR
#include "sim/synth/synth.h" // synth_profile_eval (the corpus's trapezoid)

static ridge_template T1, T2; // large: static

// ---- reference curve (double) ----
static double ref_knot(int i) {
    int k = i - 3;
    if (k < 0) k = 0;
    if (k > (int)RIDGE_PROFILE_CPS - 3) k = (int)RIDGE_PROFILE_CPS - 3;
    return k / (double)(RIDGE_PROFILE_CPS - 3);
}
static double ref_basis(int i, int p, double t) {
    if (p == 0) {
        double a = ref_knot(i), b = ref_knot(i + 1);
        return (a < b && ((t >= a && t < b) || (t >= 1.0 && b == 1.0))) ? 1.0 : 0.0;
    }
    double v = 0.0, d1 = ref_knot(i + p) - ref_knot(i), d2 = ref_knot(i + p + 1) - ref_knot(i + 1);
    if (d1 > 0.0) v += (t - ref_knot(i)) / d1 * ref_basis(i, p - 1, t);
    if (d2 > 0.0) v += (ref_knot(i + p + 1) - t) / d2 * ref_basis(i + 1, p - 1, t);
    return v;
}
static void ref_curve(const float *cy, const float *cz, double t, double *y, double *z) {
    *y = *z = 0.0;
    for (int i = 0; i < (int)RIDGE_PROFILE_CPS; i++) {
        double b = ref_basis(i, 3, t);
        *y += b * cy[i];
        *z += b * cz[i];
    }
}
// z of the reference curve at a given y (y(t) increases: bisection on t).
static double ref_z_at(const float *cy, const float *cz, double y) {
    double lo = 0.0, hi = 1.0, yy, zz;
    for (int it = 0; it < 60; it++) {
        double m = 0.5 * (lo + hi);
        ref_curve(cy, cz, m, &yy, &zz);
        if (yy < y) lo = m;
        else hi = m;
    }
    ref_curve(cy, cz, 0.5 * (lo + hi), &yy, &zz);
    return zz;
}
static double ref_arclength(const float *cy, const float *cz) {
    double L = 0.0, py, pz, y, z;
    const int K = 40000;
    ref_curve(cy, cz, 0.0, &py, &pz);
    for (int k = 1; k <= K; k++) {
        ref_curve(cy, cz, (double)k / K, &y, &z);
        L += sqrt((y - py) * (y - py) + (z - pz) * (z - pz));
        py = y;
        pz = z;
    }
    return L;
}
// Linear interpolation of a polyline's z at y (y non-decreasing).
static double poly_z_at(const float *py, const float *pz, unsigned n, double y) {
    if (y <= py[0]) return pz[0];
    for (unsigned j = 1; j < n; j++)
        if (py[j] >= y) {
            double d = py[j] - py[j - 1];
            double f = d > 0 ? (y - py[j - 1]) / d : 1.0;
            return pz[j - 1] + f * (pz[j] - pz[j - 1]);
        }
    return pz[n - 1];
}

// ---- cases ----
static void measure_equals_build(void) {
    const float hs[] = {0.05f, 0.3f, 2.0f, 5.0f, -1.5f, -0.2f};
    const float ws[] = {0.3f, 2.7f, 10.0f, 55.0f};
    const float as[] = {2.5f, 4.0f, 10.0f};
    double worst_h = 0.0, worst_w = 0.0;
    for (unsigned i = 0; i < 6; i++)
        for (unsigned j = 0; j < 4; j++)
            for (unsigned k = 0; k < 3; k++) {
                ridge_shape s;
                ridge_shape_straight(&s, hs[i], ws[j], as[k] * ws[j], 20.0f);
                float h, w;
                CHECK(ridge_measure(&s, &h, &w) == CORE_OK);
                worst_h = fmax(worst_h, fabs(h / hs[i] - 1.0));
                worst_w = fmax(worst_w, fabs(w / ws[j] - 1.0));
                // Independently: crest and half-height crossings of the reference curve in double.
                float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
                ridge_profile_controls(hs[i], ws[j], as[k] * ws[j], cy, cz);
                double yl = 0, yr = 0, y, z, zmax = 0;
                const int K = 20000;
                double prev_y = 0, prev_z = 0;
                for (int q = 0; q <= K; q++) {
                    ref_curve(cy, cz, (double)q / K, &y, &z);
                    double zs = z * (hs[i] > 0 ? 1 : -1), ps = prev_z * (hs[i] > 0 ? 1 : -1),
                           half = fabs(hs[i]) / 2;
                    if (fabs(z) > fabs(zmax)) zmax = z;
                    if (q > 0 && ps < half && zs >= half) yl = prev_y + (half - ps) / (zs - ps) * (y - prev_y);
                    if (q > 0 && ps >= half && zs < half) yr = prev_y + (ps - half) / (ps - zs) * (y - prev_y);
                    prev_y = y;
                    prev_z = z;
                }
                CHECK_NEAR(zmax, hs[i], 1e-5 * fabs(hs[i]));
                CHECK_NEAR(yr - yl, ws[j], 1e-4 * ws[j]);
            }
    printf("  FWHM calibration: worst |w_measured / w - 1| = %.2e, worst |h_measured / h - 1| = %.2e\n",
           worst_w, worst_h);
    CHECK(worst_w < 1e-5); // the brief asks for 0.1%; the calibration is exact to float rounding
    CHECK(worst_h < 1e-5);
}

static void measure_on_sampled_polyline(void) {
    ridge_shape s;
    ridge_shape_straight(&s, 2.0f, 2.7f, 10.0f, 20.0f);
    CHECK(ridge_sample(&s, 1300, &T1) == CORE_OK);
    unsigned n = T1.prof_n, jmax = 0;
    for (unsigned j = 0; j < n; j++)
        if (T1.prof_z[j] > T1.prof_z[jmax]) jmax = j;
    double half = 1.0, yl = 0, yr = 0;
    for (unsigned j = 1; j <= jmax; j++)
        if (T1.prof_z[j - 1] < half && T1.prof_z[j] >= half)
            yl = T1.prof_y[j - 1] + (half - T1.prof_z[j - 1]) / (T1.prof_z[j] - T1.prof_z[j - 1]) * (T1.prof_y[j] - T1.prof_y[j - 1]);
    for (unsigned j = jmax + 1; j < n; j++)
        if (T1.prof_z[j - 1] >= half && T1.prof_z[j] < half)
            yr = T1.prof_y[j - 1] + (T1.prof_z[j - 1] - half) / (T1.prof_z[j - 1] - T1.prof_z[j]) * (T1.prof_y[j] - T1.prof_y[j - 1]);
    CHECK_NEAR(T1.prof_z[jmax], 2.0, 2e-3); // polyline vertex near the crest
    CHECK_NEAR(yr - yl, 2.7, 2e-3);
}

static void measure_foreign_controls(void) {
    // An asymmetric bump on a raised base: base 0.5, crest found by refinement, FWHM from the
    // reference curve.
    const float cy[RIDGE_PROFILE_CPS] = {-6, -4, -3, -2.2f, -1.5f, -0.4f, 0.3f, 1.0f, 2.5f, 3.2f, 4, 6};
    const float cz[RIDGE_PROFILE_CPS] = {0.5f, 0.5f, 0.5f, 0.9f, 2.0f, 3.1f, 2.2f, 1.2f, 0.7f, 0.5f, 0.5f, 0.5f};
    float h, w;
    CHECK(ridge_measure_controls(cy, cz, &h, &w) == CORE_OK);
    double y, z, zmax = -1e9, tmax = 0;
    const int K = 200000;
    for (int q = 0; q <= K; q++) {
        ref_curve(cy, cz, (double)q / K, &y, &z);
        if (z > zmax) {
            zmax = z;
            tmax = (double)q / K;
        }
    }
    double href = zmax - 0.5, level = 0.5 + href / 2, lo, hi, yl, yr;
    lo = 0, hi = tmax;
    for (int it = 0; it < 60; it++) {
        double m = (lo + hi) / 2;
        ref_curve(cy, cz, m, &y, &z);
        if (z < level) lo = m; else hi = m;
    }
    ref_curve(cy, cz, lo, &yl, &z);
    lo = tmax, hi = 1;
    for (int it = 0; it < 60; it++) {
        double m = (lo + hi) / 2;
        ref_curve(cy, cz, m, &y, &z);
        if (z >= level) lo = m; else hi = m;
    }
    ref_curve(cy, cz, lo, &yr, &z);
    CHECK_NEAR(h, href, 1e-5);
    CHECK_NEAR(w, yr - yl, 1e-5);
    const float flat[RIDGE_PROFILE_CPS] = {0};
    CHECK(ridge_measure_controls(cy, flat, &h, &w) == CORE_ERR_DEGENERATE);
    // A monotone ramp never comes back down: no width.
    const float ramp[RIDGE_PROFILE_CPS] = {0, 0, 0, 0.1f, 0.5f, 1, 1.5f, 2, 2, 2, 2, 2};
    CHECK(ridge_measure_controls(cy, ramp, &h, &w) == CORE_ERR_DEGENERATE);
}

static void profile_flat_outside_bump_and_symmetric(void) {
    const float w = 2.7f, h = 2.0f, a = 10.0f;
    float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
    ridge_profile_controls(h, w, a, cy, cz);
    double y, z, y2, z2;
    for (int q = 0; q <= 4000; q++) {
        double t = q / 4000.0;
        ref_curve(cy, cz, t, &y, &z);
        ref_curve(cy, cz, 1.0 - t, &y2, &z2);
        CHECK_NEAR(y, -y2, 1e-5);
        CHECK_NEAR(z, z2, 1e-5);
        CHECK(z >= -1e-7 && z <= h + 1e-5);
        if (fabs(y) >= 1.011 * w) CHECK_NEAR(z, 0.0, 1e-7);
    }
    // Zero slope where it meets the base: z rises like the cube of the distance from the toe.
    double toe = 1.0108126667 * w;
    CHECK(ref_z_at(cy, cz, toe - 0.01) < 1e-5 * h);
    CHECK(ref_z_at(cy, cz, toe - 0.3) > 1e-3 * h);
    CHECK(ref_z_at(cy, cz, -a / 2 + 0.01) == 0.0);
}

static void area_sampling_uniform_and_total(void) {
    const unsigned ms[] = {1300, 1297, 100, 1, 4096};
    for (unsigned c = 0; c < sizeof ms / sizeof ms[0]; c++) {
        ridge_shape s;
        ridge_shape_straight(&s, 2.0f, 2.7f, 10.0f, 20.0f);
        CHECK(ridge_sample(&s, ms[c], &T1) == CORE_OK);
        CHECK(T1.m == ms[c]);
        double sum = 0, wmin = 1e30, wmax = 0;
        for (unsigned i = 0; i < T1.m; i++) {
            sum += T1.weight[i];
            wmin = fmin(wmin, T1.weight[i]);
            wmax = fmax(wmax, T1.weight[i]);
        }
        double mean = sum / T1.m;
        CHECK(wmax <= mean * 1.001 && wmin >= mean * 0.999); // straight ridge: +-0.1% (exact cells)
        CHECK_NEAR(T1.area, sum, 1e-5 * sum);
        float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
        ridge_profile_controls(2.0f, 2.7f, 10.0f, cy, cz);
        double L = ref_arclength(cy, cz);
        CHECK_NEAR(T1.area, L * 20.0, 2e-5 * L * 20.0);
        CHECK_NEAR(T1.traj_len, 20.0, 2e-5 * 20.0);
    }
    // Equal arclength across: in a row of nk points, a stretch of profile of arclength A holds
    // nk * A / prof_len points (+-1), whether it is a steep flank or a flat wing.
    ridge_shape s;
    ridge_shape_straight(&s, 3.0f, 2.0f, 8.0f, 20.0f);
    CHECK(ridge_sample(&s, 1300, &T1) == CORE_OK);
    float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
    ridge_profile_controls(3.0f, 2.0f, 8.0f, cy, cz);
    unsigned nk = 1300 / T1.rows; // the first row holds floor(m / rows) points
    // Stretches in t: left wing (t < 1/9, the first span), left flank (1/9 .. 1/2): their arclengths by chords.
    double t_cut[3] = {0.0, 1.0 / 9.0, 0.5};
    for (int part = 0; part < 2; part++) {
        double A = 0, py, pz, y, z, ylo, yhi;
        ref_curve(cy, cz, t_cut[part], &py, &pz);
        ylo = py;
        for (int q = 1; q <= 20000; q++) {
            ref_curve(cy, cz, t_cut[part] + (t_cut[part + 1] - t_cut[part]) * q / 20000.0, &y, &z);
            A += sqrt((y - py) * (y - py) + (z - pz) * (z - pz));
            py = y;
            pz = z;
        }
        yhi = py;
        unsigned count = 0;
        for (unsigned i = 0; i < nk; i++)
            if (T1.y[i] >= ylo && T1.y[i] < yhi) count++;
        double expect = nk * A / T1.prof_len;
        printf("  row of %u: %s y in [%.2f, %.2f] arclength %.3f holds %u points, expected %.2f\n", nk,
               part ? "flank" : "wing", ylo, yhi, A, count, expect);
        CHECK(fabs(count - expect) <= 1.0);
    }
}

static void points_lie_on_surface(void) {
    const float hs[] = {2.0f, -1.0f};
    for (unsigned c = 0; c < 2; c++) {
        ridge_shape s;
        ridge_shape_straight(&s, hs[c], 2.7f, 10.0f, 20.0f);
        CHECK(ridge_sample(&s, 1300, &T1) == CORE_OK);
        float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
        ridge_profile_controls(hs[c], 2.7f, 10.0f, cy, cz);
        double worst = 0, worst_poly = 0;
        for (unsigned i = 0; i < T1.m; i++) {
            CHECK(T1.x[i] >= -10.0f - 1e-4f && T1.x[i] <= 10.0f + 1e-4f);
            CHECK(T1.y[i] >= -5.0f - 1e-4f && T1.y[i] <= 5.0f + 1e-4f);
            worst = fmax(worst, fabs(T1.z[i] - ref_z_at(cy, cz, T1.y[i])));
            worst_poly = fmax(worst_poly, fabs(T1.z[i] - poly_z_at(T1.prof_y, T1.prof_z, T1.prof_n, T1.y[i])));
        }
        CHECK(worst < 1e-5);
        CHECK(worst_poly < 2e-3);
    }
}

// The cross-curvature k (a base curving across the ridge): every sample is the flat template's sample
// at the same (x, y), raised by k y^2 / 2 (the reference profile plus the sag, to 1e-5), so the bump
// keeps its h and w over the curved base; the weights sum to the curved surface's area (length times
// the raised reference profile's arclength by fine chords); a tip-dilated template reuses its profile
// whatever k; a slope beyond RIDGE_CROSS_SLOPE_MAX at the wings' ends or a non-finite k is refused.
static void cross_curvature(void) {
    const float ks[] = {1.0f / 150.0f, -1.0f / 100.0f, -1.0f / 400.0f};
    const float hs[] = {2.0f, 2.0f, -1.0f};
    for (unsigned c = 0; c < 3; c++) {
        ridge_shape s;
        ridge_shape_straight(&s, hs[c], 2.7f, 10.0f, 20.0f);
        CHECK(ridge_sample(&s, 1300, &T2) == CORE_OK);
        s.k = ks[c];
        CHECK(ridge_sample(&s, 1300, &T1) == CORE_OK);
        CHECK(T1.m == T2.m && T1.rows == T2.rows);
        float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
        ridge_profile_controls(hs[c], 2.7f, 10.0f, cy, cz);
        double worst = 0, worst_xy = 0, sum = 0;
        for (unsigned i = 0; i < T1.m; i++) {
            double y = T1.y[i], sag = 0.5 * ks[c] * y * y;
            worst = fmax(worst, fabs(T1.z[i] - sag - ref_z_at(cy, cz, y)));
            worst_xy = fmax(worst_xy, fmax(fabs(T1.x[i] - T2.x[i]), fabs(T1.y[i] - T2.y[i])));
            sum += T1.weight[i];
        }
        double L = 0, py = 0, pz = 0;
        for (int q = 0; q <= 200000; q++) {
            double y, z;
            ref_curve(cy, cz, q / 200000.0, &y, &z);
            z += 0.5 * ks[c] * y * y;
            if (q) L += sqrt((y - py) * (y - py) + (z - pz) * (z - pz));
            py = y, pz = z;
        }
        printf("  k %.5f: worst |z - (ref + k y^2/2)| %.2e, area %.5f (curved surface %.5f, flat %.5f)\n", ks[c], worst,
               sum, L * 20.0, T2.area);
        CHECK(worst < 1e-5);
        CHECK(worst_xy == 0.0);
        CHECK_NEAR(T1.area, L * 20.0, 1e-4 * L * 20.0);
        // The weights see the change (the flat template's area is 5e-4 to 2e-3 off the curved surface's).
        CHECK(fabs(T1.area - L * 20.0) < 0.1 * fabs(T2.area - L * 20.0));
    }
    // Tip-dilated: the envelope is the flat base's, so a new k reuses it and equals a fresh sample.
    ridge_shape d;
    ridge_shape_straight(&d, 2.0f, 2.7f, 10.0f, 20.0f);
    d.probe = RIDGE_PROBE_CENTRES, d.tip_r = 0.5f;
    CHECK(ridge_sample(&d, 800, &T2) == CORE_OK);
    d.k = 1.0f / 120.0f;
    CHECK(ridge_sample_with_profile(&d, 800, &T2, &T2) == CORE_OK);
    CHECK(ridge_sample(&d, 800, &T1) == CORE_OK);
    CHECK(memcmp(T1.x, T2.x, 800 * sizeof(float)) == 0 && memcmp(T1.z, T2.z, 800 * sizeof(float)) == 0);
    // Bounds: a slope of 1 at the wings' ends (a / 2 = 5 mm) is the limit.
    ridge_shape b;
    ridge_shape_straight(&b, 2.0f, 2.7f, 10.0f, 20.0f);
    b.k = 0.19f;
    CHECK(ridge_sample(&b, 100, &T1) == CORE_OK);
    b.k = -0.2001f;
    CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_ARG);
    b.k = NAN;
    CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_NAN);
}

static void straight_15_equals_8(void) {
    ridge_shape s8, s15;
    ridge_shape_straight(&s8, 2.0f, 2.7f, 10.0f, 20.0f);
    CHECK(ridge_sample(&s8, 1300, &T1) == CORE_OK);
    // The defaults written out explicitly: identical.
    s15 = s8;
    s15.c1[0] = -10.0f; s15.c1[1] = 0; s15.c1[2] = 0;
    s15.c2[0] = 0; s15.c2[1] = 0; s15.c2[2] = 0;
    s15.c3[0] = 10.0f; s15.c3[1] = 0; s15.c3[2] = 0;
    CHECK(ridge_sample(&s15, 1300, &T2) == CORE_OK);
    CHECK(memcmp(T1.x, T2.x, sizeof(float) * 1300) == 0 && memcmp(T1.z, T2.z, sizeof(float) * 1300) == 0);
    // Collinear along 30 degrees in the base plane, c2 off the middle (40% of the way), shifted:
    // the same surface rotated by 30 degrees about z and translated.
    const double th = 30.0 * M_PI / 180.0, cx = 1.5, cyy = -2.0;
    double ux = cos(th), uy = sin(th);
    s15.c1[0] = cx - 10 * ux; s15.c1[1] = cyy - 10 * uy;
    s15.c2[0] = cx - 2 * ux;  s15.c2[1] = cyy - 2 * uy;
    s15.c3[0] = cx + 10 * ux; s15.c3[1] = cyy + 10 * uy;
    CHECK(ridge_sample(&s15, 1300, &T2) == CORE_OK);
    CHECK(T2.m == T1.m && T2.rows == T1.rows);
    double worst = 0;
    for (unsigned i = 0; i < 1300; i++) {
        double X = cx + ux * T1.x[i] - uy * T1.y[i], Y = cyy + uy * T1.x[i] + ux * T1.y[i];
        worst = fmax(worst, fabs(X - T2.x[i]) + fabs(Y - T2.y[i]) + fabs(T1.z[i] - T2.z[i]));
    }
    printf("  collinear 15-parameter vs rotated 8-parameter: worst |difference| = %.2e mm\n", worst);
    CHECK(worst < 2e-3);
    CHECK_NEAR(T2.area, T1.area, 1e-4 * T1.area);
}

static void bent_rows_perpendicular(void) {
    ridge_shape s;
    ridge_shape_straight(&s, 2.0f, 2.7f, 10.0f, 20.0f);
    s.c2[1] = 2.0f; // bow in the base plane: end tangents at about 22 degrees to x
    CHECK(ridge_sample(&s, 1300, &T1) == CORE_OK);
    // Reference trajectory: Q(s) = (1-s)^2 c1 + 2 s (1-s) q + s^2 c3, q = 2 c2 - (c1 + c3) / 2.
    double q[2] = {0.0, 4.0};
    double worst = 0, worst_naive = 0;
    unsigned rows = T1.rows;
    for (unsigned k = 0; k < rows; k++) {
        unsigned o = k * 1300 / rows, o1 = (k + 1) * 1300 / rows;
        // Row centre: the sample nearest y_local = 0 (the middle of the row).
        unsigned ic = o + (o1 - o) / 2;
        // Closest trajectory point to it, and the tangent there.
        double best = 1e9, sb = 0;
        for (int j = 0; j <= 20000; j++) {
            double sp = j / 20000.0, u = 1 - sp;
            double X = u * u * -10 + 2 * sp * u * q[0] + sp * sp * 10, Y = 2 * sp * u * q[1];
            double d = (X - T1.x[ic]) * (X - T1.x[ic]) + (Y - T1.y[ic]) * (Y - T1.y[ic]);
            if (d < best) { best = d; sb = sp; }
        }
        double tx = 2 * (1 - sb) * (q[0] + 10) + 2 * sb * (10 - q[0]), ty = 2 * (1 - sb) * q[1] - 2 * sb * q[1];
        double tl = sqrt(tx * tx + ty * ty);
        tx /= tl; ty /= tl;
        for (unsigned i = o; i < o1; i++) {
            double dx = T1.x[i] - T1.x[ic], dy = T1.y[i] - T1.y[ic], dz = T1.z[i] - T1.z[ic];
            double len = sqrt(dx * dx + dy * dy + dz * dz);
            if (len < 1.0) continue;
            worst = fmax(worst, fabs(dx * tx + dy * ty) / len);
            worst_naive = fmax(worst_naive, fabs(dx) / len); // a row that stayed perpendicular to x
        }
    }
    printf("  bent trajectory: worst |cos(row, tangent)| = %.2e (rows kept across x would give %.2f)\n",
           worst, worst_naive);
    CHECK(worst < 0.01);
    CHECK(worst_naive > 0.2);
    // Symmetric profile: the inner side's shrinkage cancels the outer side's growth, so the area
    // is still profile length x trajectory length.
    CHECK_NEAR(T1.area, T1.prof_len * T1.traj_len, 5e-3 * T1.area);
    double sum = 0;
    for (unsigned i = 0; i < T1.m; i++) sum += T1.weight[i];
    CHECK_NEAR(sum, T1.area, 1e-5 * sum);
    // Trajectory arclength of the quadratic, reference by fine chords.
    double L = 0, px = -10, py = 0;
    for (int j = 1; j <= 100000; j++) {
        double sp = j / 100000.0, u = 1 - sp;
        double X = u * u * -10 + sp * sp * 10, Y = 2 * sp * u * q[1];
        L += sqrt((X - px) * (X - px) + (Y - py) * (Y - py));
        px = X; py = Y;
    }
    CHECK_NEAR(T1.traj_len, L, 1e-5 * L);
}

static void dilation_semicircle_analytic(void) {
    static float py[257], pz[257], oy[257], oz[257];
    const double R = 1.0, r = 0.5;
    unsigned n = 0;
    py[n] = -5; pz[n++] = 0;
    for (int j = 0; j <= 200; j++) { // semicircle from (-R, 0) over the top to (R, 0)
        double ang = M_PI - M_PI * j / 200.0;
        py[n] = (float)(R * cos(ang));
        pz[n++] = (float)(R * sin(ang));
    }
    py[n] = 5; pz[n++] = 0;
    unsigned no = 0;
    CHECK(ridge_profile_dilate(py, pz, n, (float)r, 0, oy, oz, 257, &no) == CORE_OK);
    CHECK(no >= 150 && no <= n);
    CHECK(oy[0] == -5.0f && oy[no - 1] == 5.0f);
    double worst = 0;
    for (unsigned j = 0; j < no; j++) {
        if (j) CHECK(oy[j] > oy[j - 1]);
        double y = oy[j], ref = r;
        if (fabs(y) < R + r) ref = fmax(r, sqrt((R + r) * (R + r) - y * y));
        worst = fmax(worst, fabs(oz[j] - ref));
    }
    printf("  semicircle R=1 under a ball r=0.5: worst |envelope - analytic| = %.2e mm\n", worst);
    CHECK(worst < 2e-4); // the 200-chord semicircle's sagitta is 3e-5
    // Vertical probe: exactly r lower.
    static float vy[257], vz[257];
    unsigned nv = 0;
    CHECK(ridge_profile_dilate(py, pz, n, (float)r, 1, vy, vz, 257, &nv) == CORE_OK);
    CHECK(nv == no);
    for (unsigned j = 0; j < nv; j++) {
        CHECK(vy[j] == oy[j]);
        CHECK_NEAR(vz[j], oz[j] - r, 1e-6);
    }
}

// The envelope of ANY polyline (not only smooth profiles) equals the brute-force max over every vertex's
// semicircle and every segment's offset line (double precision) at each output abscissa: random
// polylines with tight concave folds (swallowtails), vertical walls (repeated y), gaps wider than the
// ball and balls from tiny to wider than the features. A wrong pick in the fast envelope shows here.
static double brute_env(const float *py, const float *pz, unsigned n, double r, double y) {
    double best = -1e30;
    if (y <= py[0]) best = pz[0] + r;
    if (y >= py[n - 1]) best = fmax(best, pz[n - 1] + r);
    for (unsigned i = 0; i < n; i++) {
        double dy = y - py[i];
        if (fabs(dy) <= r * (1 + 1e-6)) best = fmax(best, pz[i] + sqrt(fmax(0.0, r * r - dy * dy)));
    }
    for (unsigned j = 0; j + 1 < n; j++) {
        double ey = (double)py[j + 1] - py[j], ez = (double)pz[j + 1] - pz[j], len = sqrt(ey * ey + ez * ez);
        if (!(ey > 0) || !(len > 0)) continue;
        double ya = py[j] - r * ez / len, yb = py[j + 1] - r * ez / len;
        if (y >= ya && y <= yb) best = fmax(best, pz[j] + r * ey / len + (y - ya) / ey * ez);
    }
    return best;
}

static void dilation_equals_brute_force_any_polyline(void) {
    static float py[RIDGE_PROFILE_SAMPLES_MAX + 1], pz[RIDGE_PROFILE_SAMPLES_MAX + 1];
    static float oy[RIDGE_PROFILE_SAMPLES_MAX + 1], oz[RIDGE_PROFILE_SAMPLES_MAX + 1];
    srand(11);
    double worst = 0;
    unsigned outputs = 0;
    for (int t = 0; t < 3000; t++) {
        unsigned n = 2 + (unsigned)rand() % (RIDGE_PROFILE_SAMPLES_MAX - 1);
        int kind = t % 4; // 0 dense smooth bump, 1 wavy, 2 sparse wavy with gaps, 3 random heights
        double y = -5;
        for (unsigned i = 0; i < n; i++) {
            double step = kind == 0 ? 0.04 : (double)rand() / RAND_MAX * (kind == 1 ? 0.3 : 2.0);
            if (rand() % 10 == 0) step = 0; // a vertical wall
            y += step;
            py[i] = (float)y;
            pz[i] = kind == 3 ? (float)(3.0 * rand() / RAND_MAX) : (float)(2.0 * exp(-y * y) + 0.3 * sin(3 * y) * (kind >= 1));
        }
        float r = (float)(2.0 * rand() / RAND_MAX);
        unsigned no = 0;
        CHECK(ridge_profile_dilate(py, pz, n, r, 0, oy, oz, RIDGE_PROFILE_SAMPLES_MAX, &no) == CORE_OK);
        CHECK(no >= 2 && no <= n && oy[0] == py[0] && oy[no - 1] == py[n - 1]);
        for (unsigned j = 0; j < no; j++) {
            if (j) CHECK(oy[j] > oy[j - 1]);
            // Skip abscissae within rounding of a reach's end next to a wall: the envelope jumps there.
            int edge = 0;
            for (unsigned i = 0; i < n; i++) edge |= fabs(fabs(oy[j] - py[i]) - r) < 1e-5 * (1 + fabs(py[i]));
            if (edge) continue;
            // Float abscissae: compare with the brute force over y +- a few ulps (steep walls amplify).
            double d = 4e-7 * (1 + fabs(oy[j])), e0 = brute_env(py, pz, n, r, oy[j]);
            double e1 = brute_env(py, pz, n, r, oy[j] - d), e2 = brute_env(py, pz, n, r, oy[j] + d);
            double lo = fmin(e0, fmin(e1, e2)), hi = fmax(e0, fmax(e1, e2));
            double err = oz[j] < lo ? lo - oz[j] : (oz[j] > hi ? oz[j] - hi : 0);
            worst = fmax(worst, err / (1 + fabs(e0)));
            outputs++;
        }
    }
    printf("  3000 random polylines, %u outputs: worst |envelope - brute force| = %.2e (relative)\n", outputs, worst);
    CHECK(outputs > 100000);
    CHECK(worst < 1e-5); // float rounding; a wrong envelope piece is off by ~0.1 or more
    // Over capacity is an error, never truncation.
    for (unsigned i = 0; i <= RIDGE_PROFILE_SAMPLES_MAX; i++) py[i] = (float)i, pz[i] = 0;
    unsigned no = 0;
    CHECK(ridge_profile_dilate(py, pz, RIDGE_PROFILE_SAMPLES_MAX + 1, 0.5f, 0, oy, oz, RIDGE_PROFILE_SAMPLES_MAX + 1, &no) ==
          CORE_ERR_CAPACITY);
}

static void dilated_template_matches_brute_envelope(void) {
    struct { float h, w, r; } cs[] = {{2.0f, 2.7f, 0.5f}, {1.0f, 0.6f, 1.0f}, {-1.0f, 0.5f, 2.0f}, {-2.0f, 3.0f, 0.8f}};
    for (unsigned c = 0; c < 4; c++) {
        ridge_shape s;
        float a = 4.0f * cs[c].w;
        ridge_shape_straight(&s, cs[c].h, cs[c].w, a, 10.0f);
        s.probe = RIDGE_PROBE_CENTRES;
        s.tip_r = cs[c].r;
        CHECK(ridge_sample(&s, 1300, &T1) == CORE_OK);
        s.probe = RIDGE_PROBE_VERTICAL;
        CHECK(ridge_sample(&s, 1300, &T2) == CORE_OK);
        CHECK(T1.prof_n == T2.prof_n);
        float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
        ridge_profile_controls(cs[c].h, cs[c].w, a, cy, cz);
        // Brute-force envelope of the dense reference curve (+ flat continuation beyond the ends).
        enum { K = 6000 };
        static double ry[K + 1], rz[K + 1];
        for (int q = 0; q <= K; q++) ref_curve(cy, cz, (double)q / K, &ry[q], &rz[q]);
        double r = cs[c].r, worst = 0, worst_lower = 0;
        for (unsigned j = 0; j < T1.prof_n; j++) {
            double y = T1.prof_y[j], e = -1e9; // (beyond the ends the base's contribution equals the end vertex's)
            for (int q = 0; q <= K; q++) {
                double d = y - ry[q];
                if (fabs(d) <= r) e = fmax(e, rz[q] + sqrt(r * r - d * d));
            }
            worst = fmax(worst, fabs(T1.prof_z[j] - e));
            // Never below the profile + r; vertical mode exactly r lower.
            worst_lower = fmax(worst_lower, (ref_z_at(cy, cz, y) + r) - T1.prof_z[j]);
            CHECK(T2.prof_y[j] == T1.prof_y[j]);
            CHECK_NEAR(T2.prof_z[j], T1.prof_z[j] - r, 1e-6 * (1 + r));
            if (fabs(y) > 1.011 * cs[c].w + r) CHECK_NEAR(T1.prof_z[j], r, 1e-6); // flat base
        }
        printf("  h=%.1f w=%.1f r=%.1f: worst |envelope - brute force| = %.2e mm, profile+r above it by %.2e\n",
               cs[c].h, cs[c].w, r, worst, worst_lower);
        CHECK(worst < 2e-3 * fabs(cs[c].h));
        CHECK(worst_lower < 1e-4);
        // Samples lie on the dilated polyline, across the full width.
        double wp = 0;
        for (unsigned i = 0; i < T1.m; i++) wp = fmax(wp, fabs(T1.z[i] - poly_z_at(T1.prof_y, T1.prof_z, T1.prof_n, T1.y[i])));
        CHECK(wp < 1e-4 * (1 + fabs(cs[c].h)));
        CHECK(T1.prof_y[0] == -a / 2 && T1.prof_y[T1.prof_n - 1] == a / 2);
        // The surface profile is measured undilated, whatever the probe.
        float hm, wm;
        CHECK(ridge_measure(&s, &hm, &wm) == CORE_OK);
        CHECK_NEAR(hm, cs[c].h, 1e-5 * fabs(cs[c].h));
        CHECK_NEAR(wm, cs[c].w, 1e-4 * cs[c].w);
    }
    // The narrow groove (w = 0.5) under a 2 mm ball: the ball cannot reach the bottom.
    ridge_shape s;
    ridge_shape_straight(&s, -1.0f, 0.5f, 2.0f, 10.0f);
    s.probe = RIDGE_PROBE_CENTRES;
    s.tip_r = 2.0f;
    CHECK(ridge_sample(&s, 500, &T1) == CORE_OK);
    float zmin = 1e9f;
    for (unsigned j = 0; j < T1.prof_n; j++) zmin = fminf(zmin, T1.prof_z[j]);
    CHECK(zmin > -1.0f + 2.0f + 0.5f);
}

static void bad_arguments(void) {
    ridge_shape s, b;
    ridge_shape_straight(&s, 2.0f, 2.7f, 10.0f, 20.0f);
    CHECK(ridge_sample(NULL, 100, &T1) == CORE_ERR_ARG);
    CHECK(ridge_sample(&s, 100, NULL) == CORE_ERR_ARG);
    CHECK(ridge_sample(&s, 0, &T1) == CORE_ERR_ARG);
    CHECK(ridge_sample(&s, TEMPLATE_POINTS_MAX + 1u, &T1) == CORE_ERR_CAPACITY);
    CHECK(ridge_sample(&s, TEMPLATE_POINTS_MAX, &T1) == CORE_OK);
    b = s; b.h = NAN; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_NAN);
    b = s; b.w = INFINITY; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_NAN);
    b = s; b.c3[2] = NAN; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_NAN);
    b = s; b.tip_r = NAN; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_NAN);
    b = s; b.w = 0.0f; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_ARG);
    b = s; b.w = -1.0f; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_ARG);
    b = s; b.a = 2.4f * b.w; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_ARG);
    b = s; b.a = 2.5f * b.w; CHECK(ridge_sample(&b, 100, &T1) == CORE_OK);
    b = s; b.tip_r = -0.1f; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_ARG);
    b = s; b.probe = (ridge_probe)7; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_ARG);
    b = s; b.c2[0] = b.c1[0]; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_ARG);           // c1 == c2
    b = s; b.c3[0] = b.c1[0]; b.c2[0] = 1.0f; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_ARG); // c1 == c3
    b = s; b.c2[0] = 30.0f; CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_ARG);             // turns back: cusp
    b = s; b.c1[0] = 0; b.c1[2] = -10; b.c3[0] = 0; b.c3[2] = 10;
    CHECK(ridge_sample(&b, 100, &T1) == CORE_ERR_ARG); // runs along local z
    b = s; b.h = 0.0f; CHECK(ridge_sample(&b, 100, &T1) == CORE_OK); // flat template is legal
    float h, w;
    CHECK(ridge_measure(&b, &h, &w) == CORE_ERR_DEGENERATE);
    CHECK(ridge_measure(NULL, &h, &w) == CORE_ERR_ARG);
    b = s; b.w = 0.0f; CHECK(ridge_measure(&b, &h, &w) == CORE_ERR_ARG);
    b = s; b.h = NAN; CHECK(ridge_measure(&b, &h, &w) == CORE_ERR_NAN);
    float py[3] = {0, 1, 0.5f}, pz[3] = {0, 0, 0}, oy[3], oz[3];
    unsigned no;
    CHECK(ridge_profile_dilate(py, pz, 3, 0.5f, 0, oy, oz, 3, &no) == CORE_ERR_ARG); // y decreases
    py[2] = 2;
    CHECK(ridge_profile_dilate(py, pz, 3, 0.5f, 0, oy, oz, 2, &no) == CORE_ERR_ARG); // out too small
    CHECK(ridge_profile_dilate(py, pz, 3, -0.5f, 0, oy, oz, 3, &no) == CORE_ERR_ARG);
    CHECK(ridge_profile_dilate(py, pz, 1, 0.5f, 0, oy, oz, 3, &no) == CORE_ERR_ARG);
    CHECK(ridge_profile_dilate(py, pz, 3, NAN, 0, oy, oz, 3, &no) == CORE_ERR_NAN);
    CHECK(ridge_profile_dilate(py, pz, 3, 0.5f, 0, oy, oz, 3, &no) == CORE_OK && no == 3);
}

// ridge_sample_with_profile gives exactly ridge_sample's template: reusing a bent shape's profile from a
// straight sample of the same cross-section (also in place, prof == t), and ignoring a profile made for
// another h or for the surface probe. A profile reused from the wrong cross-section would move points.
static ridge_template T3;
static void sample_with_profile_equals_sample(void) {
    ridge_shape straight, bent;
    ridge_shape_straight(&straight, 2.0f, 2.7f, 9.0f, 30.0f);
    straight.probe = RIDGE_PROBE_VERTICAL;
    straight.tip_r = 0.5f;
    bent = straight;
    bent.c1[1] = 0.4f, bent.c1[2] = -0.3f, bent.c3[2] = 0.5f;
    CHECK(ridge_sample(&straight, 130, &T1) == CORE_OK);
    CHECK(ridge_sample(&bent, 1300, &T2) == CORE_OK);
    CHECK(ridge_sample_with_profile(&bent, 1300, &T1, &T3) == CORE_OK);
    CHECK(T3.m == T2.m && T3.prof_n == T2.prof_n);
    CHECK(memcmp(T3.x, T2.x, T2.m * sizeof(float)) == 0 && memcmp(T3.y, T2.y, T2.m * sizeof(float)) == 0 &&
          memcmp(T3.z, T2.z, T2.m * sizeof(float)) == 0 && memcmp(T3.weight, T2.weight, T2.m * sizeof(float)) == 0);
    CHECK(T3.area == T2.area && T3.prof_len == T2.prof_len);
    // In place: T1 resampled as the bent shape from its own profile.
    CHECK(ridge_sample_with_profile(&bent, 1300, &T1, &T1) == CORE_OK);
    CHECK(memcmp(T1.x, T2.x, T2.m * sizeof(float)) == 0 && memcmp(T1.z, T2.z, T2.m * sizeof(float)) == 0);
    // Another h: the profile of T1 (h = 2) must not be used for h = 1.
    ridge_shape other = bent;
    other.h = 1.0f;
    CHECK(ridge_sample(&other, 500, &T2) == CORE_OK);
    CHECK(ridge_sample_with_profile(&other, 500, &T1, &T3) == CORE_OK);
    CHECK(memcmp(T3.z, T2.z, T2.m * sizeof(float)) == 0 && T3.prof_z[T3.prof_n / 2] == T2.prof_z[T2.prof_n / 2]);
    // Surface probe: samples go back to the curve; same as ridge_sample whatever prof holds.
    other.probe = RIDGE_PROBE_SURFACE;
    CHECK(ridge_sample(&other, 500, &T2) == CORE_OK);
    CHECK(ridge_sample_with_profile(&other, 500, &T1, &T3) == CORE_OK);
    CHECK(memcmp(T3.z, T2.z, T2.m * sizeof(float)) == 0);
    CHECK(ridge_sample_with_profile(NULL, 500, &T1, &T3) == CORE_ERR_ARG);
}

// M(T(p), S) under a common rigid motion of template and scan: the congruence the fit relies on.
static float scan_x[20000], scan_y[20000], scan_z[20000];
static float tx_[TEMPLATE_POINTS_MAX], ty_[TEMPLATE_POINTS_MAX], tz_[TEMPLATE_POINTS_MAX];
static bins_storage store;
static void m_invariant_under_rigid_motion(void) {
    ridge_shape s;
    ridge_shape_straight(&s, 2.0f, 2.7f, 10.0f, 20.0f);
    CHECK(ridge_sample(&s, 1300, &T1) == CORE_OK);
    // Synthetic scan: a slightly different ridge (h 2.2, w 2.5) on a 0.25 mm grid, with noise.
    ridge_shape truth;
    ridge_shape_straight(&truth, 2.2f, 2.5f, 12.0f, 24.0f);
    float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
    ridge_profile_controls(truth.h, truth.w, truth.a, cy, cz);
    unsigned n = 0;
    srand(5);
    for (int i = 0; i < 96; i++)
        for (int j = 0; j < 48 && n < 20000; j++) {
            double x = -12 + i * 0.25, y = -6 + j * 0.25;
            scan_x[n] = (float)x;
            scan_y[n] = (float)y;
            scan_z[n] = (float)(ref_z_at(cy, cz, y) + (rand() % 1001 - 500) * 1e-5);
            n++;
        }
    static float sx[20000], sy[20000], sz[20000];
    memcpy(sx, scan_x, sizeof sx); memcpy(sy, scan_y, sizeof sy); memcpy(sz, scan_z, sizeof sz);
    bins b;
    CHECK(bins_build(&b, sx, sy, sz, n, store.cell_start, store.cursor, BINS_CELLS_MAX, 0.0f) == CORE_OK);
    dist_query q = {T1.x, T1.y, T1.z, T1.weight, T1.m, INFINITY, NULL, 0.0f, NULL};
    dist_stats d0, d1;
    CHECK(dist_template_to_scan(&b, &q, &d0) == CORE_OK);
    // Move both by the same rigid motion (the template by geom_apply, as the fit does).
    pose p;
    geom_rotation_xyz(0.4f, -0.7f, 2.1f, p.R);
    p.t[0] = 130.0f; p.t[1] = -45.0f; p.t[2] = 12.5f;
    memcpy(sx, scan_x, sizeof sx); memcpy(sy, scan_y, sizeof sy); memcpy(sz, scan_z, sizeof sz);
    geom_apply(&p, sx, sy, sz, n, sx, sy, sz);
    geom_apply(&p, T1.x, T1.y, T1.z, T1.m, tx_, ty_, tz_);
    CHECK(bins_build(&b, sx, sy, sz, n, store.cell_start, store.cursor, BINS_CELLS_MAX, 0.0f) == CORE_OK);
    dist_query q1 = {tx_, ty_, tz_, T1.weight, T1.m, INFINITY, NULL, 0.0f, NULL};
    CHECK(dist_template_to_scan(&b, &q1, &d1) == CORE_OK);
    printf("  M before %.6f, after the motion %.6f (H %.5f / %.5f)\n", d0.M, d1.M, d0.H, d1.H);
    CHECK(d0.M > 0.01f); // the shapes differ: M is not trivially 0
    CHECK_NEAR(d1.M, d0.M, 2e-5 + 1e-4 * d0.M);
    CHECK_NEAR(d1.H, d0.H, 1e-4);
}

// The fullest member (s = RIDGE_S_MAX) is the corpus's trapezoid with flanks 0.2 of the FWHM wide
// (h 1.5, w 10/3: 66 deg) and fillets of 0.1 h: every point of the sampled profile within 0.02 h of the
// trapezoid (nearest of 4001 points on it), FWHM within 0.5 %, measured height within 0.1 % of h.
static void flat_end_is_trapezoid(void) {
    const double h = 1.5, w = 10.0 / 3.0, flank = atan(h / (0.2 * w)) * 180.0 / 3.14159265358979;
    ridge_shape s;
    ridge_shape_straight(&s, (float)h, (float)w, (float)(3.0 * w), 10.0f);
    s.s = RIDGE_S_MAX;
    float hm, wm;
    CHECK(ridge_measure(&s, &hm, &wm) == CORE_OK);
    CHECK_NEAR(hm, h, 1e-3 * h); // the middle is exactly h; the flat top's highest point, beside it, 0.07 % above
    CHECK_NEAR(wm, w, 1e-4 * w);
    CHECK(ridge_sample(&s, 64, &T1) == CORE_OK);
    double worst = 0.0;
    for (uint32_t k = 0; k < T1.prof_n; k++) {
        double best = 1e9;
        for (int i = 0; i <= 4000; i++) {
            double y = -1.6 * w + 3.2 * w * i / 4000.0;
            double dy = T1.prof_y[k] - y, dz = T1.prof_z[k] - synth_profile_eval(SYNTH_PROFILE_TRAPEZOID, h, w, flank, 0.1 * h, y);
            if (dy * dy + dz * dz < best) best = dy * dy + dz * dz;
        }
        if (sqrt(best) > worst) worst = sqrt(best);
    }
    printf("  s = %.0f: FWHM %.4f (trapezoid %.4f), worst distance to the trapezoid %.4f h\n", RIDGE_S_MAX, wm, w, worst / h);
    CHECK(worst < 0.02 * h); // 0.015 h at the foot's fillet
}

// Fullness s (ridge_shape.s): 0 is the cosine-like bump bit for bit; the outer bump points stay on the
// base for every s (flat wings); s = 1 is a semicircle of radius h (its FWHM sqrt(3) h) to 1e-4 h: every
// point of the sampled profile (the rational end, ridge_profile_weights) within 1e-4 h of the
// circle-on-base (measured 3.7e-5 h), FWHM within 1e-4, crest exactly h;
// s outside [RIDGE_S_MIN, RIDGE_S_MAX] or not finite is refused.
static void fullness_morph(void) {
    float cy0[RIDGE_PROFILE_CPS], cz0[RIDGE_PROFILE_CPS], cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
    ridge_profile_controls(2.1f, 2.7f, 10.0f, cy0, cz0);
    ridge_profile_controls_full(2.1f, 2.7f, 10.0f, 0.0f, cy, cz);
    CHECK(memcmp(cy0, cy, sizeof cy) == 0 && memcmp(cz0, cz, sizeof cz) == 0);
    const float ss[] = {-1.0f, -0.5f, -0.1f, 0.25f, 0.5f, 0.75f, 0.97f, 1.0f, 1.03f, 1.5f, 2.0f};
    for (int i = 0; i < (int)(sizeof ss / sizeof ss[0]); i++) {
        ridge_profile_controls_full(2.1f, 2.7f, 10.0f, ss[i], cy, cz);
        for (int k = 1; k <= 3; k++) CHECK(cz[k] == 0.0f && cz[RIDGE_PROFILE_CPS - 1 - k] == 0.0f);
        for (unsigned k = 1; k < RIDGE_PROFILE_CPS; k++) CHECK(cy[k] >= cy[k - 1]);
        // The crest mid-span between the crest pair: (w4 z4 + 23 w5 z5 + 23 w6 z6 + w7 z7) / (w4 + 23 w5 +
        // 23 w6 + w7) = h, with the rational weights (all 1 but near the bead, s = 1).
        float cw[RIDGE_PROFILE_CPS];
        bool rational = ridge_profile_weights(ss[i], cw);
        CHECK(rational == (fabs(ss[i] - 1.0) < 0.05)); // the bead's window (ridge_profile.c)
        for (unsigned k = 0; k < RIDGE_PROFILE_CPS; k++) CHECK(cw[k] > 0.0f && cw[k] == cw[RIDGE_PROFILE_CPS - 1 - k]);
        CHECK_NEAR((cw[4] * cz[4] + 23.0 * (cw[5] * cz[5] + cw[6] * cz[6]) + cw[7] * cz[7]) /
                       (cw[4] + 23.0 * (cw[5] + cw[6]) + cw[7]), 2.1, 1e-5);
    }
    const float h = 1.5f, w = (float)(sqrt(3.0) * 1.5);
    ridge_shape s;
    ridge_shape_straight(&s, h, w, 3.0f * w, 10.0f);
    s.s = 1.0f;
    float hm, wm;
    CHECK(ridge_measure(&s, &hm, &wm) == CORE_OK);
    CHECK_NEAR(hm, h, 1e-4 * h);
    CHECK_NEAR(wm, w, 1e-4 * w);
    CHECK(ridge_sample(&s, 64, &T1) == CORE_OK);
    double worst = 0.0;
    for (uint32_t k = 0; k < T1.prof_n; k++) {
        double y = T1.prof_y[k], z = T1.prof_z[k];
        double dc = fabs(sqrt(y * y + z * z) - h);           // to the circle
        double db = fabs(y) >= h ? fabs(z) : 1e9;           // to the base beside it
        double d = dc < db ? dc : db;
        if (d > worst) worst = d;
    }
    printf("  s = 1: FWHM %.5f (semicircle %.5f), worst distance to the semicircle %.2e h\n", wm, w, worst / h);
    CHECK(worst < 1e-4 * h);
    CHECK(ridge_a_over_w_min(RIDGE_S_MAX) == RIDGE_A_OVER_W_MIN);
    flat_end_is_trapezoid();
    // The long-tailed end needs wider wings: a at the default's least a is refused there, accepted at
    // ridge_a_over_w_min(s), and the least a grows monotonically towards s = -1.
    s.s = RIDGE_S_MIN;
    s.a = RIDGE_A_OVER_W_MIN * w;
    CHECK(ridge_sample(&s, 64, &T1) == CORE_ERR_ARG);
    s.a = ridge_a_over_w_min(s.s) * w;
    CHECK(ridge_sample(&s, 64, &T1) == CORE_OK);
    CHECK(ridge_a_over_w_min(0.0f) == RIDGE_A_OVER_W_MIN && ridge_a_over_w_min(1.0f) == RIDGE_A_OVER_W_MIN);
    CHECK(ridge_a_over_w_min(-0.5f) > RIDGE_A_OVER_W_MIN && ridge_a_over_w_min(-1.0f) > ridge_a_over_w_min(-0.5f));
    s.s = RIDGE_S_MIN - 0.01f;
    CHECK(ridge_sample(&s, 64, &T1) == CORE_ERR_ARG);
    s.s = RIDGE_S_MAX + 0.01f;
    CHECK(ridge_sample(&s, 64, &T1) == CORE_ERR_ARG);
    s.s = NAN;
    CHECK(ridge_sample(&s, 64, &T1) == CORE_ERR_NAN);
}

int main(void) {
    RUN(measure_equals_build);
    RUN(measure_on_sampled_polyline);
    RUN(measure_foreign_controls);
    RUN(profile_flat_outside_bump_and_symmetric);
    RUN(area_sampling_uniform_and_total);
    RUN(points_lie_on_surface);
    RUN(cross_curvature);
    RUN(straight_15_equals_8);
    RUN(bent_rows_perpendicular);
    RUN(dilation_semicircle_analytic);
    RUN(dilated_template_matches_brute_envelope);
    RUN(dilation_equals_brute_force_any_polyline);
    RUN(sample_with_profile_equals_sample);
    RUN(fullness_morph);
    RUN(bad_arguments);
    RUN(m_invariant_under_rigid_motion);
    CHECK_EXIT();
}
