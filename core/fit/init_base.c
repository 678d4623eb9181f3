// The base surface under the feature: PCA frame, robust plane (least median of squares), quadric, noise.
#include "init_base.h"    // base_pca_frame, base_plane_robust, base_fit_quadric, base_robust_sigma
#include "../fmath.h"     // fm_sqrtf, fm_absf, fm_maxf, fm_minf, fm_clampf
#include "../geom.h"      // geom_eigen_sym3, vec3_dot, vec3_cross, vec3_normalise
#include "../select.h"    // select_nth

core_err base_pca_frame(fit_state *st, bool use_keep) {
    const bins *b = st->scan;
    float c[3] = {0.0f, 0.0f, 0.0f};
    uint32_t cnt = 0;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        if (use_keep && !(st->sub_c[j] > 0.0f)) continue;
        uint32_t i = st->sub_idx[j];
        c[0] += b->x[i], c[1] += b->y[i], c[2] += b->z[i];
        cnt++;
    }
    if (cnt < FIT_MIN_POINTS) return CORE_ERR_DEGENERATE;
    for (uint32_t k = 0; k < 3u; k++) c[k] /= (float)cnt;
    float C[9] = {0};
    for (uint32_t j = 0; j < st->sub_n; j++) {
        if (use_keep && !(st->sub_c[j] > 0.0f)) continue;
        uint32_t i = st->sub_idx[j];
        float d[3] = {b->x[i] - c[0], b->y[i] - c[1], b->z[i] - c[2]};
        for (uint32_t r = 0; r < 3u; r++)
            for (uint32_t q = r; q < 3u; q++) C[r * 3u + q] += d[r] * d[q];
    }
    // d[r] d[q] and d[q] d[r] are the same product (and so the same sums): the lower half mirrors.
    C[3] = C[1], C[6] = C[2], C[7] = C[5];
    for (uint32_t k = 0; k < 9u; k++) C[k] /= (float)cnt;
    float val[3], V[9];
    core_err e = geom_eigen_sym3(C, val, V);
    if (e != CORE_OK) return e;
    if (!(val[2] > 0.0f) || !(val[1] > 1e-6f * val[2])) return CORE_ERR_DEGENERATE;
    float n[3] = {V[0], V[3], V[6]};
    // Keep the previous orientation when re-fitting; first time: towards +z (fit_init.c orients the
    // normal for the feature inspected once the candidates are known).
    if (use_keep ? vec3_dot(n, st->plane_n) < 0.0f : n[2] < 0.0f)
        for (uint32_t k = 0; k < 3u; k++) n[k] = -n[k];
    float u[3] = {V[2], V[5], V[8]}, v[3];
    vec3_cross(n, u, v);
    for (uint32_t k = 0; k < 3u; k++) {
        st->centroid[k] = c[k];
        st->plane_n[k] = n[k];
        st->plane_u[k] = u[k];
        st->plane_v[k] = v[k];
    }
    return CORE_OK;
}

void base_project_subset(fit_state *st) {
    const bins *b = st->scan;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        uint32_t i = st->sub_idx[j];
        float d[3] = {b->x[i] - st->centroid[0], b->y[i] - st->centroid[1], b->z[i] - st->centroid[2]};
        st->sub_u[j] = vec3_dot(d, st->plane_u);
        st->sub_v[j] = vec3_dot(d, st->plane_v);
        st->sub_h[j] = vec3_dot(d, st->plane_n);
    }
}

// Points of a block: the loops over points that vectorise run over blocks of this fixed count (the
// vectoriser takes a fixed count whole, without a remainder loop), the remainder one by one.
#define FIT_INIT_BLOCK 16u

// Deterministic pseudo-random index in [0, n) (a 32-bit LCG: the same scan gives the same plane).
static uint32_t lcg_next(uint32_t *state, uint32_t n) {
    *state = *state * 1664525u + 1013904223u;
    return (uint32_t)(((uint64_t)(*state >> 8) * n) >> 24);
}

// Base plane by least quantile of squares: planes through FIT_LMEDS_TRIALS deterministic triples of
// subset points, each scored by the FIT_LQS_QUANTILE quantile of the squared heights of
// FIT_LMEDS_POINTS subset points; the best survives up to 1 - FIT_LQS_QUANTILE of the points being
// ridge or outliers (a tight crop's base is a quarter of its points, a median would take the ridge's
// crest for the base) and needs no threshold (scale-free); no trial is held near the scan's
// principal plane, which lies on its side when the feature is as tall as the region is wide. Then a
// PCA over its inliers (|height| within FIT_LMEDS_K robust sigmas, the sigma from the quantile
// itself), twice. PCA of everything is tilted by a ridge, by one-sided outliers and by the uneven
// density of a laser scan; this is not. The principal plane then competes on the same quantile, and
// the outline's level (outline_plane) last.
#define FIT_LQS_QUANTILE 0.25f
#define FIT_REFIT_COS 0.9f        // a refit turning the plane by more than 25 deg is refused
#define FIT_LQS_SIGMA 0.3186f // the 25 % quantile of |r| for gaussian r, in sigmas
#define FIT_LMEDS_K 3.0f
#define FIT_LMEDS_REFITS 2u
// The inlier band of a plane whose heights have the robust sigma sig: FIT_LMEDS_K sigmas, at least a
// tenth of the spacing (quantised or noise-free heights give a zero sigma; that keeps a flat base in
// without taking a ridge's flank).
static float inlier_band(const fit_state *st, float sig) { return fm_maxf(FIT_LMEDS_K * sig, 0.1f * st->spacing); }

// The plane through three deterministic pseudo-random subset points: its unit normal in nn and the
// first point in p0; false for a thin triple (nearly collinear points give no plane).
static bool trial_plane(const fit_state *st, uint32_t *seed, float p0[3], float nn[3]) {
    const bins *b = st->scan;
    uint32_t n = st->sub_n;
    float min_area2 = 1e-4f * st->extent * st->extent * st->extent * st->extent; // |cross|^2 of a thin triple
    uint32_t i0 = st->sub_idx[lcg_next(seed, n)], i1 = st->sub_idx[lcg_next(seed, n)];
    uint32_t i2 = st->sub_idx[lcg_next(seed, n)];
    p0[0] = b->x[i0], p0[1] = b->y[i0], p0[2] = b->z[i0];
    float e1[3] = {b->x[i1] - p0[0], b->y[i1] - p0[1], b->z[i1] - p0[2]};
    float e2[3] = {b->x[i2] - p0[0], b->y[i2] - p0[1], b->z[i2] - p0[2]};
    vec3_cross(e1, e2, nn);
    return vec3_dot(nn, nn) > min_area2 && vec3_normalise(nn);
}

// The trial planes' points: every stride-th subset point, copied contiguous (x in wy, y in wz, z in wx:
// initialisation scratch) so the scoring reads them in blocks; their count, FIT_LMEDS_POINTS at most
// (stride = ceil(sub_n / FIT_LMEDS_POINTS)). The squares of a trial go to scratch.
_Static_assert(FIT_LMEDS_POINTS <= FIT_WORK_POINTS_MAX && FIT_LMEDS_POINTS <= TEMPLATE_POINTS_MAX,
               "the trial planes' points and their squares fit the scratch arrays");
static uint32_t lqs_points(fit_state *st) {
    const bins *b = st->scan;
    uint32_t stride = (st->sub_n + FIT_LMEDS_POINTS - 1u) / FIT_LMEDS_POINTS, n = 0;
    for (uint32_t j = 0; j < st->sub_n; j += stride, n++) {
        uint32_t i = st->sub_idx[j];
        st->wy[n] = b->x[i], st->wz[n] = b->y[i], st->wx[n] = b->z[i];
    }
    return n;
}

// The squared height above the plane (p0, nn) of trial point j (lqs_points).
static float trial_square(const fit_state *st, uint32_t j, const float p0[3], const float nn[3]) {
    float q[3] = {st->wy[j] - p0[0], st->wz[j] - p0[1], st->wx[j] - p0[2]};
    float d = vec3_dot(q, nn);
    return d * d;
}

// The squares of FIT_INIT_BLOCK trial points (coordinates x, y, z) above the plane (p, n) into r2, and
// how many are below bound: a fixed count over arrays that do not overlap, which the vectoriser takes
// whole (the operations of trial_square per point, in its order: the same bits).
static uint32_t block_below(const float *restrict x, const float *restrict y, const float *restrict z,
                            float *restrict r2, const float p[3], const float n[3], float bound) {
    const float p0 = p[0], p1 = p[1], p2 = p[2], n0 = n[0], n1 = n[1], n2 = n[2];
    uint32_t below = 0;
    for (uint32_t i = 0; i < FIT_INIT_BLOCK; i++) {
        float d = (x[i] - p0) * n0 + (y[i] - p1) * n1 + (z[i] - p2) * n2;
        r2[i] = d * d;
        below += r2[i] < bound ? 1u : 0u;
    }
    return below;
}

// The FIT_LQS_QUANTILE quantile of the squared heights above the plane (p0, nn) of the n trial points
// (lqs_points), or `bound` itself when that quantile is not below it. The callers keep only a
// quantile below their best so far: counting the squares below it tells (the quantile, index kth, is
// below bound exactly when more than kth are), and the count stops as soon as the points left could
// not make it more (most trials), so only a trial below bound selects. The count goes by blocks.
static float quantile_of_squares(fit_state *st, uint32_t n, const float p0[3], const float nn[3], float bound) {
    uint32_t kth = (uint32_t)(FIT_LQS_QUANTILE * (float)n), below = 0, j = 0;
    for (; j + FIT_INIT_BLOCK <= n && below + (n - j) > kth; j += FIT_INIT_BLOCK)
        below += block_below(st->wy + j, st->wz + j, st->wx + j, st->scratch + j, p0, nn, bound);
    if (below + (n - j) <= kth) return bound;
    for (; j < n; j++) {
        st->scratch[j] = trial_square(st, j, p0, nn);
        below += st->scratch[j] < bound ? 1u : 0u;
    }
    if (below <= kth) return bound;
    return select_nth(st->scratch, n, kth);
}

// The frame of the plane with unit normal n at offset off (n . p = off): plane_u made orthogonal to n,
// plane_v = n x plane_u, the centroid moved onto the plane.
static void frame_from_normal(fit_state *st, const float n[3], float off) {
    float u[3], v[3], d = vec3_dot(st->plane_u, n);
    for (uint32_t k = 0; k < 3u; k++) u[k] = st->plane_u[k] - d * n[k];
    if (!vec3_normalise(u)) { // plane_u along n: any direction across n
        float a[3] = {fm_absf(n[0]) < 0.9f ? 1.0f : 0.0f, fm_absf(n[0]) < 0.9f ? 0.0f : 1.0f, 0.0f};
        vec3_cross(n, a, u);
        (void)vec3_normalise(u); // a is not along n: |n x a| > 0.4
    }
    vec3_cross(n, u, v);
    float c = vec3_dot(st->centroid, n) - off;
    for (uint32_t k = 0; k < 3u; k++)
        st->plane_n[k] = n[k], st->plane_u[k] = u[k], st->plane_v[k] = v[k], st->centroid[k] -= c * n[k];
}

void base_lqs_start(fit_lqs *s) {
    s->seed = 0x2545F491u;
    s->best = FIT_COST_INFEASIBLE;
    for (uint32_t q = 0; q < 3u; q++) s->best_n[q] = 0.0f, s->best_p[q] = 0.0f;
}

void base_lqs_trials(fit_state *st, fit_lqs *s, uint32_t trials) {
    uint32_t n = lqs_points(st);
    for (uint32_t t = 0; t < trials; t++) {
        float p0[3], nn[3];
        if (!trial_plane(st, &s->seed, p0, nn)) continue;
        float q = quantile_of_squares(st, n, p0, nn, s->best);
        if (!(q < s->best)) continue;
        s->best = q;
        for (uint32_t k = 0; k < 3u; k++) s->best_n[k] = nn[k], s->best_p[k] = p0[k];
    }
}

// The PCA refits of the plane (unit normal plane_n at offset off, heights of robust sigma *sig): the
// points within its inlier band, their PCA frame, FIT_LMEDS_REFITS times. Leaves the frame and the
// subset's coordinates in it, and *sig the sigma about it.
static core_err refit_plane(fit_state *st, float off, float *sig) {
    const bins *b = st->scan;
    for (uint32_t it = 0; it < FIT_LMEDS_REFITS; it++) {
        float lim = inlier_band(st, *sig);
        uint32_t kept = 0;
        for (uint32_t j = 0; j < st->sub_n; j++) {
            uint32_t i = st->sub_idx[j];
            float p[3] = {b->x[i], b->y[i], b->z[i]};
            bool keep = fm_absf(vec3_dot(p, st->plane_n) - off) <= lim;
            st->sub_c[j] = keep ? 1.0f : 0.0f;
            kept += keep ? 1u : 0u;
        }
        if (kept < FIT_MIN_POINTS) return CORE_ERR_DEGENERATE;
        float keep_n[3] = {st->plane_n[0], st->plane_n[1], st->plane_n[2]};
        core_err e = base_pca_frame(st, true);
        // The inliers of a tight crop may be one narrow strip of base, whose PCA takes its width
        // for its thinnest direction: the plane found by the quantile stays then.
        if (e != CORE_OK || fm_absf(vec3_dot(st->plane_n, keep_n)) < FIT_REFIT_COS) {
            frame_from_normal(st, keep_n, off);
            base_project_subset(st);
            return CORE_OK;
        }
        off = vec3_dot(st->centroid, st->plane_n);
        base_project_subset(st);
        float med;
        *sig = base_robust_sigma(st, &med);
    }
    return CORE_OK;
}

// Trial offsets of the plane with a given normal (heights of deterministic pseudo-random points).
#define FIT_OFFSET_TRIALS 64u

// The offset (n . p) of the plane with unit normal n whose trial points' (lqs_points, np of them)
// heights have the smallest FIT_LQS_QUANTILE quantile of squares, through one of FIT_OFFSET_TRIALS
// subset points, below bound (bound itself when none is: a trial that cannot get below it stops
// early); that quantile returned, the offset in *off.
static float best_offset_below(fit_state *st, const float n[3], uint32_t np, float bound, float *off) {
    const bins *b = st->scan;
    float best = bound;
    uint32_t seed = 0x9E3779B9u;
    *off = 0.0f;
    for (uint32_t t = 0; t < FIT_OFFSET_TRIALS; t++) {
        uint32_t i = st->sub_idx[lcg_next(&seed, st->sub_n)];
        float p0[3] = {b->x[i], b->y[i], b->z[i]};
        float q = quantile_of_squares(st, np, p0, n, best);
        if (q < best) best = q, *off = vec3_dot(p0, n);
    }
    return best;
}
static float best_offset(fit_state *st, const float n[3], uint32_t np, float *off) {
    return best_offset_below(st, n, np, FIT_COST_INFEASIBLE, off);
}

// The scan's outline: the subset points whose radius from the middle of the in-plane range, each axis
// scaled by its half range, is among the largest FIT_OUTLINE_SHARE (a box crop's corners, an
// ellipse's rim), copied like lqs_points' (at a stride, FIT_OUTLINE_POINTS at most: the outline's
// level and flatness need no more, and every scan pays for them); their count. All of them flagged
// in sub_c (free here: the refits' flags are spent).
#define FIT_OUTLINE_SHARE 0.25f
#define FIT_OUTLINE_POINTS 256u
static uint32_t outline_points(fit_state *st) {
    const bins *b = st->scan;
    float lo[2] = {FIT_COST_INFEASIBLE, FIT_COST_INFEASIBLE}, hi[2] = {-FIT_COST_INFEASIBLE, -FIT_COST_INFEASIBLE};
    for (uint32_t j = 0; j < st->sub_n; j++) {
        lo[0] = fm_minf(lo[0], st->sub_u[j]), hi[0] = fm_maxf(hi[0], st->sub_u[j]);
        lo[1] = fm_minf(lo[1], st->sub_v[j]), hi[1] = fm_maxf(hi[1], st->sub_v[j]);
    }
    float iu = 2.0f / fm_maxf(hi[0] - lo[0], 1e-6f * st->extent);
    float iv = 2.0f / fm_maxf(hi[1] - lo[1], 1e-6f * st->extent);
    for (uint32_t j = 0; j < st->sub_n; j++) {
        float a = (st->sub_u[j] - 0.5f * (lo[0] + hi[0])) * iu, c = (st->sub_v[j] - 0.5f * (lo[1] + hi[1])) * iv;
        st->sub_c[j] = a * a + c * c;
        st->wx[j] = st->sub_c[j];
    }
    uint32_t ring = (uint32_t)(FIT_OUTLINE_SHARE * (float)st->sub_n);
    float r2 = select_nth(st->wx, st->sub_n, st->sub_n - 1u - ring);
    uint32_t stride = (ring + FIT_OUTLINE_POINTS - 1u) / FIT_OUTLINE_POINTS, n = 0, seen = 0;
    for (uint32_t j = 0; j < st->sub_n && n < FIT_OUTLINE_POINTS; j++) {
        if (!(st->sub_c[j] > r2) || seen++ % stride != 0u) continue;
        uint32_t i = st->sub_idx[j];
        st->wy[n] = b->x[i], st->wz[n] = b->y[i], st->wx[n] = b->z[i];
        n++;
    }
    for (uint32_t j = 0; j < st->sub_n; j++) st->sub_c[j] = st->sub_c[j] > r2 ? 1.0f : 0.0f;
    return n;
}

// The trial points (lqs_points, np of them) more than band above and below the plane (unit normal n,
// offset off): the smaller count.
static uint32_t minority_side(const fit_state *st, uint32_t np, const float n[3], float off, float band) {
    uint32_t above = 0, below = 0;
    for (uint32_t j = 0; j < np; j++) {
        float d = st->wy[j] * n[0] + st->wz[j] * n[1] + st->wx[j] * n[2] - off;
        above += d > band ? 1u : 0u;
        below += d < -band ? 1u : 0u;
    }
    return above < below ? above : below;
}

// The base stands on the scan's outline. In a tight crop the feature's top (or, seen by a ball tip
// whose contacts crowd on its convex edges, a flank) can hold more points than the narrow strips of
// base beside it, and a gaussian's or a spline's flanks leave no flat quarter at all: the quantile
// then takes a plane on the feature. The alternatives: the normals found (n_alt[0], n_alt[1]), each
// at the level that fits the outline best. One replaces the plane (normal n, offset *off, quantile
// *q over the lqs_points) when it fits the outline FIT_OUTLINE_BETTER times better (squares: three
// times in sigma) and the scan stands on one side of it (a ridge above, a groove below: at most
// FIT_OUTLINE_OTHER of the points beyond its inlier band on the other side; a plane through a flank
// has the crest on one side and the base on the other), and the outline is flat: its scatter about
// that plane under FIT_OUTLINE_SCATTER of the scan's height span (a curved base's outline bends by
// its sag: corpus 4.6-13 %; a tight crop's base strips 0.5-2.1 %, a gaussian's tails the most). The
// comparison counts a scatter under FIT_OUTLINE_NOISE_MIN spacings as that (a noise-free scan's
// planes all fit to rounding). Of two, the one fitting the outline better. On a region wider than
// its feature the base plane fits the outline already. Returns the normal taken (NULL: none; *off,
// and *q as the outline's quantile: the base's own scatter).
#define FIT_OUTLINE_BETTER 9.0f
#define FIT_OUTLINE_NOISE_MIN 0.01f
#define FIT_OUTLINE_SCATTER 0.03f
#define FIT_OUTLINE_OTHER 0.05f
static const float *outline_plane(fit_state *st, const float n[3], float *off, float *q,
                                  const float *const n_alt[2]) {
    float p0[3], off_a[2], q_ring[2];
    for (uint32_t k = 0; k < 3u; k++) p0[k] = *off * n[k];
    uint32_t nr = outline_points(st);
    if (nr < FIT_MIN_POINTS) return 0;
    float q_cur = quantile_of_squares(st, nr, p0, n, FIT_COST_INFEASIBLE);
    // Bounded by the clear win: a level no better stops early (the same levels win as unbounded).
    for (uint32_t a = 0; a < 2u; a++)
        q_ring[a] = best_offset_below(st, n_alt[a], nr, q_cur / FIT_OUTLINE_BETTER, &off_a[a]);
    uint32_t np = lqs_points(st);
    const float *taken = 0;
    float best = q_cur / FIT_OUTLINE_BETTER;
    float floor = FIT_LQS_SIGMA * FIT_OUTLINE_NOISE_MIN * st->spacing;
    for (uint32_t a = 0; a < 2u; a++) {
        float sg = fm_sqrtf(q_ring[a]) / FIT_LQS_SIGMA;
        if (!(fm_maxf(q_ring[a], floor * floor) < best) || !(sg <= FIT_OUTLINE_SCATTER * st->zspan)) continue;
        float band = inlier_band(st, sg);
        if ((float)minority_side(st, np, n_alt[a], off_a[a], band) > FIT_OUTLINE_OTHER * (float)np) continue;
        best = q_ring[a], taken = n_alt[a];
        *off = off_a[a], *q = q_ring[a];
    }
    return taken;
}

// The outline's plane fitted to the outline itself: the PCA of the outline points (flagged in sub_c by
// outline_points) within band of the current plane (sub_h), whose normal the two narrow strips of a
// tight crop's base set better than the whole scan's principal plane or a flank's; kept unless it
// turns by more than the refits allow (too few points, or all on one strip).
static void outline_refit(fit_state *st, float band) {
    float keep_n[3] = {st->plane_n[0], st->plane_n[1], st->plane_n[2]};
    float keep_c[3] = {st->centroid[0], st->centroid[1], st->centroid[2]};
    for (uint32_t j = 0; j < st->sub_n; j++)
        st->sub_c[j] = st->sub_c[j] > 0.0f && fm_absf(st->sub_h[j]) <= band ? 1.0f : 0.0f;
    if (base_pca_frame(st, true) != CORE_OK || fm_absf(vec3_dot(st->plane_n, keep_n)) < FIT_REFIT_COS) {
        for (uint32_t k = 0; k < 3u; k++) st->centroid[k] = keep_c[k];
        frame_from_normal(st, keep_n, vec3_dot(keep_c, keep_n));
    }
    base_project_subset(st);
}

core_err base_plane_robust(fit_state *st) {
    fit_lqs s;
    base_lqs_start(&s);
    base_lqs_trials(st, &s, FIT_LMEDS_TRIALS);
    return base_plane_refine(st, &s);
}

// plane_n at entry is the scan's principal plane's (init_scale's; the trials only read it).
core_err base_plane_refine(fit_state *st, const fit_lqs *s) {
    float pca_n[3] = {st->plane_n[0], st->plane_n[1], st->plane_n[2]};
    float best = s->best;
    const float *best_n = s->best_n, *best_p = s->best_p;
    if (!(best < FIT_COST_INFEASIBLE)) return CORE_ERR_DEGENERATE;
    // Towards +z like the PCA start (the PCA's own normal only for a base seen exactly edge-on).
    float up = best_n[2] != 0.0f ? best_n[2] : vec3_dot(best_n, pca_n);
    float sgn = up < 0.0f ? -1.0f : 1.0f;
    for (uint32_t q = 0; q < 3u; q++) st->plane_n[q] = sgn * best_n[q];
    float sig = fm_sqrtf(best) / FIT_LQS_SIGMA;
    core_err e = refit_plane(st, vec3_dot(best_p, st->plane_n), &sig);
    if (e != CORE_OK) return e;
    // The scan's own principal plane competes on the same quantile: random triples seldom fall on
    // both narrow strips of base a tight crop leaves beside its ridge, where the flank's plane may be
    // the densest triple's; the principal plane of a crop centred on its ridge is the base's.
    uint32_t np = lqs_points(st);
    float found_off, pca_off, found_n[3] = {st->plane_n[0], st->plane_n[1], st->plane_n[2]};
    float found_q = best_offset(st, found_n, np, &found_off);
    float pca_q = best_offset(st, pca_n, np, &pca_off);
    const float *n = found_n;
    float off = found_off, q = found_q;
    if (pca_q < found_q) n = pca_n, off = pca_off, q = pca_q;
    const float *const alt[2] = {found_n, pca_n};
    const float *moved = outline_plane(st, n, &off, &q, alt);
    if (moved) n = moved;
    if (pca_q < found_q || moved) {
        frame_from_normal(st, n, off);
        base_project_subset(st);
        sig = fm_sqrtf(q) / FIT_LQS_SIGMA;
    }
    if (moved) outline_refit(st, inlier_band(st, sig));
    st->base_on_outline = moved != 0;
    st->noise_plane = sig;
    return CORE_OK;
}

bool base_fit_quadric(fit_state *st, float q[6]) {
    // Each row of the normal equations is padded to 8 columns (the 6 unknowns, the right-hand side,
    // a 0), so its update is two 4-wide lanes the vectoriser takes whole: per element the same
    // product (wgt f_r) f_c and the same sum as one at a time, so the same bits.
    float A[6][8];
    for (uint32_t r = 0; r < 6u; r++)
        for (uint32_t c = 0; c < 8u; c++) A[r][c] = 0.0f;
    float s = 1.0f / fm_maxf(st->extent, 1e-30f); // normalise u, v for conditioning
    for (uint32_t j = 0; j < st->sub_n; j++) {
        float wgt = st->sub_c[j];
        if (!(wgt > 0.0f)) continue;
        float u = st->sub_u[j] * s, v = st->sub_v[j] * s;
        const float f[8] = {1.0f, u, v, u * u, u * v, v * v, st->sub_h[j], 0.0f};
#pragma GCC unroll 6
        for (uint32_t r = 0; r < 6u; r++) {
            float wf = wgt * f[r];
            for (uint32_t c = 0; c < 8u; c++) A[r][c] += wf * f[c];
        }
    }
    for (uint32_t c = 0; c < 6u; c++) {
        uint32_t piv = c;
        for (uint32_t r = c + 1u; r < 6u; r++)
            if (fm_absf(A[r][c]) > fm_absf(A[piv][c])) piv = r;
        if (!(fm_absf(A[piv][c]) > 1e-12f)) return false;
        for (uint32_t k = 0; k < 7u; k++) {
            float t = A[c][k];
            A[c][k] = A[piv][k];
            A[piv][k] = t;
        }
        for (uint32_t r = 0; r < 6u; r++) {
            if (r == c) continue;
            float f = A[r][c] / A[c][c];
            for (uint32_t k = c; k < 7u; k++) A[r][k] -= f * A[c][k];
        }
    }
    float sc[6] = {1.0f, s, s, s * s, s * s, s * s};
    for (uint32_t r = 0; r < 6u; r++) q[r] = A[r][6] / A[r][r] * sc[r];
    return true;
}

float base_quad_at(const float q[6], float u, float v) {
    return q[0] + q[1] * u + q[2] * v + q[3] * u * u + q[4] * u * v + q[5] * v * v;
}

float base_quad_curvature(const fit_state *st, const float d[3]) {
    float du = vec3_dot(d, st->plane_u), dv = vec3_dot(d, st->plane_v), l2 = du * du + dv * dv;
    if (!(l2 > 0.0f)) return 0.0f;
    const float *q = st->quad;
    return 2.0f * (q[3] * du * du + q[4] * du * dv + q[5] * dv * dv) / l2;
}

// The standard error of the quadric's curvature along the in-plane direction of d (see init_base.h);
// FIT_COST_INFEASIBLE with no spread of s^2 (no base points, or all at one offset).
static float curvature_sigma(const fit_state *st, const float d[3]) {
    float du = vec3_dot(d, st->plane_u), dv = vec3_dot(d, st->plane_v), l = fm_sqrtf(du * du + dv * dv);
    if (!(l > 0.0f)) return FIT_COST_INFEASIBLE;
    du /= l, dv /= l;
    float n = 0.0f, m1 = 0.0f;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        if (st->sub_owner[j] >= 0) continue;
        float s = du * st->sub_u[j] + dv * st->sub_v[j];
        n += 1.0f, m1 += s * s;
    }
    if (!(n > 0.0f)) return FIT_COST_INFEASIBLE;
    m1 /= n;
    float ss = 0.0f;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        if (st->sub_owner[j] >= 0) continue;
        float s = du * st->sub_u[j] + dv * st->sub_v[j], e = s * s - m1;
        ss += e * e;
    }
    return ss > 0.0f ? 2.0f * st->quad_sigma / fm_sqrtf(ss) : FIT_COST_INFEASIBLE;
}

void base_runs_cross_curvature(fit_state *st) {
    for (uint32_t i = 0; i < st->runs_n; i++) {
        fit_start *r = &st->runs[i];
        const float across[3] = {r->pose.R[1], r->pose.R[4], r->pose.R[7]};
        const float normal[3] = {r->pose.R[2], r->pose.R[5], r->pose.R[8]};
        float sg = vec3_dot(normal, st->plane_n) < 0.0f ? -1.0f : 1.0f;
        float k = sg * base_quad_curvature(st, across);
        if (!(fm_absf(k) > FIT_CROSS_SIGNIFICANCE * curvature_sigma(st, across))) k = 0.0f;
        float k_max = FIT_CROSS_SLOPE_MAX / (0.5f * r->intr[FIT_A]); // a > 0: start_from_candidate
        r->intr[FIT_K] = fm_clampf(k, -k_max, k_max);
    }
}

// The z quantum of the heights: CMM software reports z rounded to a step (0.05 mm is common), and then
// most base residuals are equal and the MAD is 0 (a noise estimate of 0 makes every bump "stand out"
// and every cap too tight). The step is the smallest clearly nonzero |z difference| between successive
// subset points (cell order: neighbours) when at least FIT_QUANT_SHARE of all nonzero differences are
// integer multiples of it (within FIT_QUANT_TOL of the step), the heights themselves lie on its lattice
// and span at least FIT_QUANT_LEVELS_MIN steps; 0 when the heights are not quantised (continuous noise
// has no such common step). Float rounding of the stored coordinates is far below.
#define FIT_QUANT_SHARE 0.9f
#define FIT_QUANT_TOL 0.02f
#define FIT_QUANT_PAIRS_MIN 16u
#define FIT_QUANT_LEVELS_MIN 16.0f
float base_z_quantum(const fit_state *st) {
    const bins *b = st->scan;
    float eps = 1e-6f * st->extent, q = FIT_COST_INFEASIBLE;
    for (uint32_t j = 1; j < st->sub_n; j++) {
        float d = fm_absf(b->z[st->sub_idx[j]] - b->z[st->sub_idx[j - 1u]]);
        if (d > eps) q = fm_minf(q, d);
    }
    if (!(q < FIT_COST_INFEASIBLE)) return 0.0f;
    uint32_t nonzero = 0, multiple = 0;
    for (uint32_t j = 1; j < st->sub_n; j++) {
        float d = fm_absf(b->z[st->sub_idx[j]] - b->z[st->sub_idx[j - 1u]]);
        if (!(d > eps)) continue;
        nonzero++;
        float f = d / q, k = (float)(uint32_t)(f + 0.5f);
        if (fm_absf(f - k) <= FIT_QUANT_TOL) multiple++;
    }
    if (nonzero < FIT_QUANT_PAIRS_MIN || (float)multiple < FIT_QUANT_SHARE * (float)nonzero) return 0.0f;
    // Rounding makes many levels; a noise-free surface with a few distinct heights (a flat-topped rib:
    // base, top and a flank sample or two) or steps of one size (a base tilted along the grid) also
    // has a common step, but only a few of it across its height span, or heights off any lattice.
    float zlo = b->z[st->sub_idx[0]], zhi = zlo, z0 = zlo;
    uint32_t on = 0;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        float z = b->z[st->sub_idx[j]], f = (z - z0) / q, k = (float)(int32_t)(f + (f < 0.0f ? -0.5f : 0.5f));
        zlo = fm_minf(zlo, z), zhi = fm_maxf(zhi, z);
        if (fm_absf(f - k) <= FIT_QUANT_TOL) on++;
    }
    bool levels = zhi - zlo >= FIT_QUANT_LEVELS_MIN * q;
    return levels && (float)on >= FIT_QUANT_SHARE * (float)st->sub_n ? q : 0.0f;
}

float base_robust_sigma(fit_state *st, float *median_out) {
    float *tmp = st->wx; // free during the initialisation (it holds template points only during a fit)
    uint32_t k = 0;
    for (uint32_t j = 0; j < st->sub_n; j++)
        if (st->sub_c[j] > 0.0f) tmp[k++] = st->sub_h[j];
    if (k < FIT_MIN_POINTS) {
        *median_out = 0.0f;
        return 0.0f;
    }
    float med = select_nth(tmp, k, k / 2u);
    for (uint32_t j = 0; j < k; j++) tmp[j] = fm_absf(tmp[j] - med);
    float mad = select_nth(tmp, k, k / 2u);
    *median_out = med;
    return fm_maxf(1.4826f * mad, st->z_quant * FIT_INV_SQRT12);
}

// Iterations of the reweighting (the biweight settles in a few; the cap only bounds the loop), its
// tuning constant (95 % efficiency for gaussian noise), and the points a fit needs.
#define FIT_IRLS_ITERS 8u
#define FIT_TUKEY_C 4.685f
#define FIT_QUADRIC_POINTS_MIN 32u
#define FIT_WIDEN_MAX 24u

// FIT_INIT_BLOCK residuals h - q(u, v) into res, over arrays that do not overlap: the vectoriser takes
// the block whole (per point the operations of base_quad_at in its order: the same bits).
static void block_residuals(const float *restrict u, const float *restrict v, const float *restrict h,
                            float *restrict res, const float q[6]) {
    const float q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3], q4 = q[4], q5 = q[5];
    for (uint32_t i = 0; i < FIT_INIT_BLOCK; i++)
        res[i] = h[i] - (q0 + q1 * u[i] + q2 * v[i] + q3 * u[i] * u[i] + q4 * u[i] * v[i] + q5 * v[i] * v[i]);
}

// The subset's residuals to the quadric q, into res (wz: initialisation scratch), by blocks. Each round
// of the reweighting takes its weights and its scale from one quadric's residuals: computed once per
// quadric.
static void residuals(fit_state *st, const float q[6], float *res) {
    uint32_t j = 0;
    for (; j + FIT_INIT_BLOCK <= st->sub_n; j += FIT_INIT_BLOCK)
        block_residuals(st->sub_u + j, st->sub_v + j, st->sub_h + j, res + j, q);
    for (; j < st->sub_n; j++) res[j] = st->sub_h[j] - base_quad_at(q, st->sub_u[j], st->sub_v[j]);
}

void base_heights_above(fit_state *st, const float q[6]) {
    residuals(st, q, st->wz);
    for (uint32_t j = 0; j < st->sub_n; j++) st->sub_h[j] = st->wz[j];
}

// Robust sigma (1.4826 MAD about 0: residuals of a fitted surface have a median near 0) of the k
// absolute residuals in wx, floored (float rounding of noise-free data; rounding of quantised heights).
static float abs_residual_sigma(fit_state *st, uint32_t k) {
    if (k == 0u) return 0.0f;
    float mad = select_nth(st->wx, k, k / 2u);
    return fm_maxf(fm_maxf(1.4826f * mad, 1e-5f * st->extent), st->z_quant * FIT_INV_SQRT12);
}

// Robust sigma of the residuals res over the points with weight > 0 in mask (wx as scratch).
static float residual_sigma(fit_state *st, const float *res, const float *mask) {
    uint32_t k = 0;
    for (uint32_t j = 0; j < st->sub_n; j++)
        if (mask[j] > 0.0f) st->wx[k++] = fm_absf(res[j]);
    return abs_residual_sigma(st, k);
}

// Tukey's biweight of the residuals res at scale sg, times the prior mask, into sub_c; the count kept.
static uint32_t biweights(fit_state *st, const float *res, float sg, const float *mask) {
    float inv = 1.0f / (FIT_TUKEY_C * sg);
    uint32_t kept = 0;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        float r = res[j] * inv;
        float t = 1.0f - r * r;
        st->sub_c[j] = mask[j] > 0.0f && t > 0.0f ? t * t : 0.0f;
        kept += st->sub_c[j] > 0.0f ? 1u : 0u;
    }
    return kept;
}

// residual_sigma over the points the biweights at scale sg keep (those biweights would give sub_c > 0:
// masked, 1 - r^2 > 0; the weights themselves are not needed).
static float kept_residual_sigma(fit_state *st, const float *res, float sg, const float *mask) {
    float inv = 1.0f / (FIT_TUKEY_C * sg);
    uint32_t k = 0;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        float r = res[j] * inv, t = 1.0f - r * r;
        if (mask[j] > 0.0f && t > 0.0f) st->wx[k++] = fm_absf(res[j]);
    }
    return abs_residual_sigma(st, k);
}

// A second start, at the robust scale of every masked point's residual to the start surface, when that
// exceeds the start's own scale FIT_WIDE_START times; from there the scale shrinks by FIT_ANNEAL a round
// for FIT_IRLS_WIDE_ITERS rounds at most (0.7^32 = 1e-5: a sag's scale down to the noise's).
#define FIT_WIDE_START 2.0f
#define FIT_ANNEAL 0.7f
#define FIT_IRLS_WIDE_ITERS 32u

// The reweighting from q at scale *sg over the points of mask, FIT_IRLS_ITERS rounds at most: q and
// *sg updated to the last fit. False when no quadric could be fitted. res holds q's residuals at entry
// and the last fit's at exit.
static bool reweight(fit_state *st, float q[6], float *sg, const float *mask, float *res) {
    bool fitted = false;
    for (uint32_t it = 0; it < FIT_IRLS_ITERS; it++) {
        float qn[6];
        if (biweights(st, res, *sg, mask) < FIT_QUADRIC_POINTS_MIN || !base_fit_quadric(st, qn)) break;
        for (uint32_t k = 0; k < 6u; k++) q[k] = qn[k];
        fitted = true;
        residuals(st, q, res);
        float sn = kept_residual_sigma(st, res, *sg, mask);
        bool settled = sn > 0.95f * *sg && sn < 1.05f * *sg;
        *sg = sn;
        if (settled) break;
    }
    return fitted;
}

// Graduated scale: weighted fits from q at scale *s, the scale shrinking by FIT_ANNEAL a round down to
// s_min, then the reweighting from there (the robust sigma alone settles with a ridge inside the
// weights when it starts wide). False when a round could not fit a quadric. res holds q's residuals
// at entry, the last fit's at exit.
static bool reweight_graduated(fit_state *st, float q[6], float *s, float s_min, const float *mask, float *res) {
    for (uint32_t it = 0; it < FIT_IRLS_WIDE_ITERS && *s > s_min; it++) {
        float qn[6];
        if (biweights(st, res, *s, mask) < FIT_QUADRIC_POINTS_MIN || !base_fit_quadric(st, qn)) return false;
        for (uint32_t k = 0; k < 6u; k++) q[k] = qn[k];
        residuals(st, q, res);
        *s = fm_maxf(s_min, FIT_ANNEAL * *s);
    }
    return reweight(st, q, s, mask, res);
}

// The scale sg doubled until `want` masked points keep a biweight (FIT_WIDEN_MAX times at most): a
// point keeps one at 2^w sg exactly when its square (res / (FIT_TUKEY_C sg))^2 is below 4^w (powers of
// two scale the quotient and its square exactly), so the want-th smallest square tells w at once
// (wx as scratch).
static float widened_scale(fit_state *st, const float *res, float sg, const float *mask, uint32_t want) {
    float *r2 = st->wx, inv = 1.0f / (FIT_TUKEY_C * sg);
    uint32_t k = 0;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        float r = res[j] * inv;
        if (mask[j] > 0.0f) r2[k++] = r * r;
    }
    float m = k >= want ? select_nth(r2, k, want - 1u) : FIT_COST_INFEASIBLE, lim = 1.0f;
    for (uint32_t w = 0; w < FIT_WIDEN_MAX && !(m < lim); w++) sg *= 2.0f, lim *= 4.0f;
    return sg;
}

// The masked points within band of the quadric q.
static uint32_t within(const fit_state *st, const float q[6], float band, const float *mask) {
    uint32_t n = 0;
    for (uint32_t j = 0; j < st->sub_n; j++)
        if (mask[j] > 0.0f && fm_absf(st->sub_h[j] - base_quad_at(q, st->sub_u[j], st->sub_v[j])) <= band) n++;
    return n;
}

// A base quadric extends the robust plane, it does not replace it: the plane's inliers (the masked
// points within its inlier band: the flattest quarter of the scan at least, base on any scan the
// plane found) lie on the base, and the base quadric keeps at least FIT_PLANE_KEPT of them within its
// own band. In a tight crop the base is two narrow strips beside the feature, and a quadric that
// bends over the feature (its curvature about 2 h over the crop's half width squared) meets more
// points than the flat base yet crosses those strips; a curved base's quadric runs through them.
// sub_h holds the heights above the plane (base_project_subset).
#define FIT_PLANE_KEPT 0.5f
static bool keeps_plane(const fit_state *st, const float q[6], float sg, const float *mask) {
    float plane_band = inlier_band(st, st->noise_plane), band = inlier_band(st, sg);
    uint32_t in_plane = 0, kept = 0;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        if (!(mask[j] > 0.0f) || !(fm_absf(st->sub_h[j]) <= plane_band)) continue;
        in_plane++;
        kept += fm_absf(st->sub_h[j] - base_quad_at(q, st->sub_u[j], st->sub_v[j])) <= band ? 1u : 0u;
    }
    return (float)kept >= FIT_PLANE_KEPT * (float)in_plane;
}

bool base_quadric_robust(fit_state *st, float q[6], float *sigma) {
    float *mask = st->wy; // the prior mask, kept while sub_c holds the weights
    float *res = st->wz;  // the residuals to the current quadric
    for (uint32_t j = 0; j < st->sub_n; j++) mask[j] = st->sub_c[j] > 0.0f ? 1.0f : 0.0f;
    float sg = fm_maxf(*sigma, fm_maxf(1e-5f * st->extent, st->z_quant * FIT_INV_SQRT12));
    // A start scale too tight for this mask (the previous fit leaned on points now left out) keeps too
    // few points: widen it until a quarter of the mask is in (2^FIT_WIDEN_MAX covers any start).
    uint32_t prior = 0;
    for (uint32_t j = 0; j < st->sub_n; j++) prior += mask[j] > 0.0f ? 1u : 0u;
    uint32_t want = prior / 4u > FIT_QUADRIC_POINTS_MIN ? prior / 4u : FIT_QUADRIC_POINTS_MIN;
    residuals(st, q, res);
    sg = widened_scale(st, res, sg, mask, want);
    float q_wide[6], s_wide = residual_sigma(st, res, mask);
    for (uint32_t k = 0; k < 6u; k++) q_wide[k] = q[k];
    bool wide = s_wide > FIT_WIDE_START * sg;
    float s_start = sg;
    bool fitted = reweight(st, q, &sg, mask, res) && keeps_plane(st, q, sg, mask);
    // The robust plane's scale is that of the flattest quarter of the scan: on a curved base whose sag
    // exceeds the ridge the rest of the base lies beyond every weight and the reweighting stays on that
    // quarter. Started from the scale of all the residuals it takes the whole base and narrows to its
    // inliers; the start that ends with more points within a few sigmas of its surface stays (across a
    // step's two levels the wide one ends between them, with fewer).
    bool q_res = true; // res holds q's residuals
    if (wide) {
        residuals(st, q_wide, res);
        q_res = false;
        if (reweight_graduated(st, q_wide, &s_wide, s_start, mask, res) &&
            keeps_plane(st, q_wide, s_wide, mask)) {
            float band = FIT_LMEDS_K * fm_minf(sg, s_wide);
            if (!fitted || within(st, q_wide, band, mask) > within(st, q, band, mask)) {
                for (uint32_t k = 0; k < 6u; k++) q[k] = q_wide[k];
                sg = s_wide;
                fitted = true;
                q_res = true;
            }
        }
    }
    if (fitted) { // the weights of the surface kept
        if (!q_res) residuals(st, q, res);
        (void)biweights(st, res, sg, mask);
    }
    *sigma = sg;
    return fitted;
}
