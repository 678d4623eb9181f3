// Goal: AUTO's refinement measures the ridge it has found right (issue 9, "measuring it right"): its
// objective is two-sided (the template may not stand where the scan has no points), a template
// family that fits a profile only approximately still follows the dense points (no point a cap away
// from it is dropped as an outlier while it pulls by nothing), and the bend of the trajectory cannot
// trade places with the pose's tilt.
// Method: white box on the surface stage's objective (core/fit_cost.c, core/fit_cover.c) after a fit
// of a synthesised scan: the template side is zero at the fit and rises for a crest grown above the
// data, but not for one the stage began with; the normal equations' gradient (scan side with its Huber weights, template side, bend gauge)
// matches central differences of the stage's cost; and black box, three corpus scans whose profiles
// the template family fits only approximately, measured within the corpus's tolerances.
#include <stdlib.h>                 // qsort, rand
#include "tests/check.h"            // RUN, CHECK, CHECK_NEAR
#include "tests/fit_harness.h"      // fh_load, fh_config, fh_run, fh_fit_corpus_case
#include "core/fit_cover.h"         // fit_cover_cost, fit_m_without_flank, fit_leave_out_steep_walls
#include "sim/synth/synth_corpus.h" // SYNTH_CORPUS_SEED

// A cosine ridge (h 2.1, w 2.7) on a 0.25 mm ideal grid with a little noise, fitted by AUTO: the
// state holds the fit (ref = the best pose, best_intr its shape).
static void fit_cosine(synth_truth *t, fit_result *r) {
    synth_spec s;
    CHECK(synth_case("cosine", 1, &s) == 0);
    s.grid_step = 0.25;
    s.noise_sigma = 0.005;
    CHECK(fh_load(&s, t) == 0);
    fit_config c;
    fh_config(&c, FIT_STRATEGY_AUTO);
    CHECK(fh_run(&c, r, 64) == CORE_OK);
}

// Puts the state into the surface stage at v (the least squares' point set taken there) and returns
// the stage's cost at v.
static float surface_cost_at(fit_state *st, const float v[FIT_PARAMS_MAX], int fresh) {
    st->stage_surface = true;
    st->stage_sub = st->sub_n;
    if (fresh) st->ls_ref = 0;
    float c, M;
    uint32_t buf;
    CHECK(fit_evaluate(st, v, st->stage_m ? st->stage_m : 16u, st->sub_n, &c, &M, &buf) == CORE_OK);
    return c;
}

static void fitted(const fit_state *st, float v[FIT_PARAMS_MAX]) {
    for (unsigned p = 0; p < FIT_PARAMS_MAX; p++) v[p] = p <= FIT_RZ ? 0.0f : st->best_intr[p];
}

// The template side. With the stage's first evaluation at the fit (every probe within its sampling
// gap of the data), the template side is zero there and, for a crest grown to 1.8 h, whose upper
// probes stand up to 0.8 h = 1.7 mm above the data's crest (over the gap, 0.71 x 0.25 mm plus the
// noise, and most of them over the cap), at least a quarter of the probes' mean at the full cap^2.
// With the stage begun at the grown crest, that crest costs nothing (a probe may stay as far from the
// data as the M stages left it), going back to the data costs nothing, growing on costs again.
static void template_side_keeps_to_the_data(void) {
    synth_truth t;
    fit_result r;
    fit_cosine(&t, &r);
    fit_state *st = &fh_state;
    float v[FIT_PARAMS_MAX], grown[FIT_PARAMS_MAX], more[FIT_PARAMS_MAX];
    fitted(st, v);
    memcpy(grown, v, sizeof grown);
    memcpy(more, v, sizeof more);
    grown[FIT_H] *= 1.8f, more[FIT_H] *= 2.2f;
    pose ps = st->ref;
    const float cap = st->ls_cap;
    surface_cost_at(st, v, 1); // the stage begins at the fit
    float at_fit = fit_cover_cost(st, &ps, v, false);
    surface_cost_at(st, grown, 0);
    float high = fit_cover_cost(st, &ps, grown, false);
    printf("  begun at the fit: %.3g at the fit, %.4g with h x 1.8 (cap^2 %.4g)\n", at_fit, high, cap * cap);
    CHECK(at_fit == 0.0f);
    CHECK(high >= 0.25f * cap * cap);
    CHECK(high <= cap * cap);
    // The whole stage's cost says the grown crest is worse, though the scan side alone sees only the few
    // crest points beyond the base.
    CHECK(surface_cost_at(st, grown, 0) > surface_cost_at(st, v, 0));
    surface_cost_at(st, grown, 1); // the stage begins at the grown crest
    float stay = fit_cover_cost(st, &ps, grown, false);
    surface_cost_at(st, v, 0);
    float back = fit_cover_cost(st, &ps, v, false);
    surface_cost_at(st, more, 0);
    float on = fit_cover_cost(st, &ps, more, false);
    printf("  begun at h x 1.8: %.3g there, %.3g back at the fit, %.4g at h x 2.2\n", stay, back, on);
    CHECK(stay == 0.0f);
    CHECK(back == 0.0f);
    CHECK(on > 0.0f);
}

// The stage's gradient: away from the fit (h up 30 % so the crest's probes leave their gap, the pose
// and the bend moved, the ends' offsets unequal so the gauge is active), 2 b / N from the normal
// equations must match central differences of the stage's cost for the pose moves, h, w, the bend
// and the fullness: the Huber weights (crest points beyond the cap), the weighted residuals (the
// height over the profile scaled by the slope's weight), the template side's rows (J = g.(dq - dP),
// weighted N / probes) and the gauge's rows all enter b; a wrong weight, sign or chain rule shows at
// once.
static void surface_gradient_matches(void) {
    synth_truth t;
    fit_result r;
    fit_cosine(&t, &r);
    fit_state *st = &fh_state;
    float v[FIT_PARAMS_MAX];
    fitted(st, v);
    surface_cost_at(st, v, 1); // the stage begins at the fit: its point set and the probes' allowances
    // The scan's noise is vertical (a height map), so the stage weights its residuals (fit_cost.c's
    // ls_residual, eps well below 1): their chain rule is what the differences check below.
    printf("  noise across / along the normal: eps %.3f\n", (double)st->ls_eps);
    CHECK(st->ls_eps < 0.5f);
    v[FIT_H] *= 1.3f, v[FIT_W] *= 0.95f, v[FIT_TY] += 0.04f, v[FIT_TZ] -= 0.03f, v[FIT_RX] += 0.004f;
    v[FIT_C1Z] += 0.04f, v[FIT_C3Z] -= 0.06f;
    const uint8_t idx[FIT_PARAMS_MAX] = {FIT_TY, FIT_TZ, FIT_RX, FIT_RY, FIT_RZ, FIT_H, FIT_W, FIT_C1Z, FIT_C3Z, FIT_S};
    const float step[] = {2e-4f, 2e-4f, 2e-5f, 2e-5f, 2e-5f, 2e-4f, 2e-4f, 2e-4f, 2e-4f, 2e-3f};
    const uint32_t np = sizeof step / sizeof step[0];
    float A[FIT_PARAMS_MAX * FIT_PARAMS_MAX], b[FIT_PARAMS_MAX];
    CHECK(fit_footprint_normal_eq(st, v, np, idx, A, b) == CORE_OK);
    float ms;
    uint32_t rows;
    CHECK(fit_footprint_ms(st, v, 0, &ms, &rows) == CORE_OK); // the scan side's point count N
    CHECK(rows > 100u);
    // A point crossing the foot band's edge (fit_cost.c: left out of the least squares, so the cost
    // jumps there by design) within a step changes the scan side's count: the difference is then taken
    // on the side whose point set is v's (one-sided), never across the jump.
    const double f0 = surface_cost_at(st, v, 0);
    double g[FIT_PARAMS_MAX], gmax = 0.0;
    int one_sided = 0;
    for (uint32_t k = 0; k < np; k++) {
        double f[2];
        uint32_t n[2];
        for (int sgn = 0; sgn < 2; sgn++) {
            float w[FIT_PARAMS_MAX];
            memcpy(w, v, sizeof w);
            w[idx[k]] += (sgn ? -1 : 1) * step[k];
            f[sgn] = surface_cost_at(st, w, 0);
            CHECK(fit_footprint_ms(st, w, 0, &ms, &n[sgn]) == CORE_OK);
        }
        if (n[0] == rows && n[1] == rows) g[k] = (f[0] - f[1]) / (2.0 * step[k]);
        else if (n[0] == rows) g[k] = (f[0] - f0) / step[k], one_sided++;
        else if (n[1] == rows) g[k] = (f0 - f[1]) / step[k], one_sided++;
        else g[k] = NAN;
        CHECK(g[k] == g[k]); // a point set changing on both sides within a step: pick smaller steps
        gmax = fmax(gmax, fabs(g[k]));
    }
    printf("  one-sided differences (a point crossing the foot band's edge within the step): %d\n", one_sided);
    // 5 %, and beside it a floor of 0.2 % of the largest component: the template side's nearest points
    // switch within a difference's step, a noise far below what a wrong sign or weight makes.
    int bad = 0;
    for (uint32_t k = 0; k < np; k++) {
        double gb = 2.0 * b[k] / rows;
        int ok = fabs(gb - g[k]) <= 0.05 * fabs(g[k]) + 0.002 * gmax;
        printf("  d/d%-2u: normal equations %+10.5f, differences %+10.5f%s\n", idx[k], gb, g[k], ok ? "" : "  <-");
        bad += !ok;
    }
    CHECK(bad == 0);
}

// Scans of the acceptance corpus (sim/synth/synth_corpus.h, seeded: the same points everywhere) whose
// profile the cosine-to-bead family fits only approximately, so points of the crest or the flanks lie
// a cap (0.1 h) or more from the family's best template: with the hard cap they pulled by nothing and
// the fit drifted (sizes/19, a triangle on a 2 mm grid: h -12 %, w +12 %; probe/29, a flat top under
// a 1.5 mm ball, centres reported: h +15 %; bases/12, a trapezoid's contact points with its feet in
// the ball's shadow: w +50 %); with the Huber loss, and the template side keeping the feet by the
// data, each is within the corpus's tolerance (h 10 %, w 15 %).
static void family_misfit_points_keep_pulling(void) {
    static const char *const names[] = {"sizes/19", "probe/29", "bases/12"};
    for (unsigned k = 0; k < sizeof names / sizeof names[0]; k++) {
        synth_truth t;
        fit_result r;
        int st = fh_fit_corpus_case(names[k], SYNTH_CORPUS_SEED, &t, &r);
        fh_err e = fh_compare(&r, &t);
        printf("  %-9s h %8.4f / %8.4f (%+5.1f %%), w %8.4f / %8.4f (%+5.1f %%), axis %.2f deg\n", names[k], r.h, t.h,
               100 * e.dh / t.h, r.w, t.w, 100 * e.dw / t.w, e.angle_deg);
        CHECK(st == CORE_OK);
        CHECK(fabs(e.dh) <= 0.10 * t.h);
        CHECK(fabs(e.dw) <= 0.15 * t.w);
        CHECK(e.angle_deg <= 5.0);
    }
}

// The occluded-wall M (fit_m_without_flank): a template whose left flank has no scan points near it
// (a wall in the shadow) is judged by the rest, which lies on the data: 0.1 mm. One that stands off the
// data across its whole section over a fifth of its length (slid past the recorded end of a ridge)
// keeps the far points of the other flank and of the base: M stays near 3 mm x (the far share).
// Random distances agree with a sorted reference (the same leave-out rule, the worst 10 % trimmed).
static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void occluded_flank_m(void) {
    enum { M = 400 };
    static float d[M], y[M];
    const float flank = 2.2f;
    for (int i = 0; i < M; i++) y[i] = -5.0f + 10.0f * (float)(i % 100) / 99.0f, d[i] = 0.1f;
    for (int i = 0; i < M; i++)
        if (y[i] < 0.0f && y[i] >= -flank) d[i] = 3.0f;
    float shadowed = fit_m_without_flank(d, y, M, flank);
    for (int i = 0; i < M; i++) d[i] = i < M / 5 ? 3.0f : 0.1f; // rows are along: the first fifth is one end
    float slid = fit_m_without_flank(d, y, M, flank);
    printf("  one flank in shadow: %.4f; a fifth of the length off the data: %.4f\n", shadowed, slid);
    CHECK_NEAR(shadowed, 0.1, 1e-6);
    // Each flank holds 22 of every 100 points (0 < |y| <= 2.2 at a 0.101 step): the left one's 88
    // leave, 312 stay, 58 of them far (the first fifth's 80 less its 22 left-flank points); the worst
    // 31 trimmed, 27 far of 281 remain.
    CHECK_NEAR(slid, (27 * 3.0 + 254 * 0.1) / 281.0, 1e-5);
    srand(7);
    for (int rep = 0; rep < 20; rep++) {
        double ref[M], side[2] = {0, 0};
        for (int i = 0; i < M; i++) {
            y[i] = (float)(rand() % 2001 - 1000) / 200.0f;
            d[i] = (float)(rand() % 1000) / 500.0f;
            if (fabsf(y[i]) <= flank && y[i] != 0.0f) side[y[i] > 0.0f] += d[i];
        }
        int right = side[1] > side[0], n = 0;
        for (int i = 0; i < M; i++)
            if (!(fabsf(y[i]) <= flank && y[i] != 0.0f && (y[i] > 0.0f) == right)) ref[n++] = d[i];
        qsort(ref, (size_t)n, sizeof ref[0], cmp_double);
        int keep = n - (int)(0.1f * (float)n);
        double sum = 0;
        for (int i = 0; i < keep; i++) sum += ref[i];
        CHECK_NEAR(fit_m_without_flank(d, y, M, flank), sum / keep, 1e-5);
    }
}

// The steep walls' leave-out (fit_leave_out_steep_walls): a 12 mm deep trapezoidal groove 8 mm wide
// (flanks 1.6 mm across, 82 deg) has its wall points marked and nothing else: every mark lies within
// the flanks (0.4-0.6 w from the axis), the floor and lands keep their distances. The same groove 2 mm
// deep (51 deg walls, which a scanner looking along the normal samples well) has none marked.
static void steep_walls_left_out(void) {
    static ridge_template t;
    static float d[TEMPLATE_POINTS_MAX];
    const float deep[2] = {-12.0f, -2.0f};
    for (int k = 0; k < 2; k++) {
        ridge_shape sh;
        ridge_shape_straight(&sh, deep[k], 8.0f, 28.0f, 35.0f);
        sh.s = 2.0f;
        CHECK(ridge_sample(&sh, 1300u, &t) == CORE_OK);
        for (uint32_t i = 0; i < t.m; i++) d[i] = 0.5f;
        fit_leave_out_steep_walls(d, t.y, t.z, t.m, t.rows);
        uint32_t marked = 0, outside = 0;
        for (uint32_t i = 0; i < t.m; i++) {
            if (d[i] >= 0.0f) continue;
            marked++;
            if (fabsf(t.y[i]) < 0.4f * 8.0f || fabsf(t.y[i]) > 0.6f * 8.0f) outside++;
        }
        printf("  h %.0f: %u of %u points on walls, %u of them outside the flanks\n", (double)deep[k], marked,
               t.m, outside);
        CHECK(outside == 0u);
        if (k == 0) CHECK(marked > t.m / 3u); // two 12 mm walls: nearly half of the profile's arclength
        else CHECK(marked == 0u);
    }
}

int main(void) {
    RUN(template_side_keeps_to_the_data);
    RUN(surface_gradient_matches);
    RUN(family_misfit_points_keep_pulling);
    RUN(occluded_flank_m);
    RUN(steep_walls_left_out);
    CHECK_EXIT();
}
