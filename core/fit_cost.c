// The objective: parameters -> (cached) template sample -> pose -> distances to the scan.
// Stages marked surface_only (AUTO's refinement) minimise instead the mean squared residual of the
// footprint's scan points to the template profile (the orthogonal distance, or with noise mostly along
// the base normal the height over the profile weighted by its slope: ls_residual; Huber beyond ls_cap,
// outliers beyond FIT_HUBER_FAR caps), which has no point-spacing floor and no bumps at sub-spacing scale,
// unlike the point-to-point M, plus the template's side (fit_cover.c: probes on the template to their
// nearest scan points), so that stage is two-sided like the M stages, and the bend's gauge.
// M is the paper's eq. 4 (plain mean over template points of the capped nearest distance, warm-started
// from each point's previous nearest: the reuse between nearby p of section 7). AUTO adds the footprint
// guard F: the mean distance from the scan points lying under the template (its footprint S_f) to
// the template's profile, so a template that flattens out (h -> 0) or slides off the ridge pays for
// the ridge points it no longer covers; the one-sided M alone rewards exactly that collapse.
#include "fit_cover.h"    // fit_cover_cost, fit_cover_rows, fit_local_deriv, fit_profile_height_at, fit_profile_segment
#include "fit_internal.h" // fit_state, fit_evaluate
#include "fit_pairs.h"    // fit_pair_partner
#include "fmath.h"        // fm_absf, fm_sqrtf
#include "spline.h"       // spline_basis, SPLINE_ORDER

// The surface stages' loss on the scan side: squares up to the cap, linear beyond (Huber), constant
// beyond FIT_HUBER_FAR caps. A hard cap made every point beyond it an outlier with no pull at all, so
// a template family that fits a profile poorly (a flat top and sharp corners against a rounded bump)
// let its crest fly over the dense points of the top, or its feet swell past the lower flanks, once
// they were a cap away (h +15 %, w +50 % on trapezoids): dense misfit points now keep pulling, each
// with the bounded force of an outlier, and a far stray still pulls by nothing.
#define FIT_HUBER_FAR 2.0f

static inline float huber_loss(float d, float cap) {
    float far = FIT_HUBER_FAR * cap;
    if (d <= cap) return d * d;
    return cap * (2.0f * fm_minf(d, far) - cap);
}

// The foot band the least squares leaves out, as fractions of |h| above the base.
#define FIT_FOOT_LO 0.04f
#define FIT_FOOT_HI 0.25f

void fit_pose_of(const pose *ref, const float v[FIT_PARAMS_MAX], pose *out) {
    float D[9];
    geom_rotation_xyz(v[FIT_RX], v[FIT_RY], v[FIT_RZ], D);
    geom_mat3_mul(ref->R, D, out->R);
    const float *R = ref->R;
    for (uint32_t i = 0; i < 3u; i++)
        out->t[i] = ref->t[i] + R[i * 3u] * v[FIT_TX] + R[i * 3u + 1u] * v[FIT_TY] + R[i * 3u + 2u] * v[FIT_TZ];
}

void fit_shape_of(const fit_state *st, const float v[FIT_PARAMS_MAX], ridge_shape *s) {
    ridge_shape_straight(s, v[FIT_H], v[FIT_W], v[FIT_A], v[FIT_LEN]);
    s->s = v[FIT_S];
    s->c1[0] = -0.5f * v[FIT_LEN];
    s->c1[1] = v[FIT_C1Y];
    s->c1[2] = v[FIT_C1Z];
    s->c2[0] = 0.0f, s->c2[1] = 0.0f, s->c2[2] = 0.0f;
    s->c3[0] = 0.5f * v[FIT_LEN];
    s->c3[1] = v[FIT_C3Y];
    s->c3[2] = v[FIT_C3Z];
    s->k = v[FIT_K];
    s->probe = st->cfg.probe;
    s->tip_r = st->cfg.tip_r;
}

bool fit_frame_from(const float axis[3], const float normal[3], float R[9]) {
    float n2 = normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2];
    if (!(n2 > 0.0f)) return false;
    float inv = 1.0f / fm_sqrtf(n2);
    float z[3] = {normal[0] * inv, normal[1] * inv, normal[2] * inv};
    float d = axis[0] * z[0] + axis[1] * z[1] + axis[2] * z[2];
    float x[3] = {axis[0] - d * z[0], axis[1] - d * z[1], axis[2] - d * z[2]};
    float x2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    if (!(x2 > 1e-12f)) return false;
    inv = 1.0f / fm_sqrtf(x2);
    for (uint32_t i = 0; i < 3u; i++) x[i] *= inv;
    float y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
    for (uint32_t i = 0; i < 3u; i++) {
        R[i * 3u] = x[i];
        R[i * 3u + 1u] = y[i];
        R[i * 3u + 2u] = z[i];
    }
    return true;
}

static bool intrinsics_equal(const float a[FIT_PARAMS_MAX], const float b[FIT_PARAMS_MAX]) {
    for (uint32_t p = FIT_H; p < FIT_PARAM_COUNT; p++)
        if (a[p] != b[p]) return false;
    return true;
}

// The footprint residuals' profile model. The undilated profile of (h, w) at the default fullness
// s = 0 is the unit bump (h = w = 1, sampled once by fit_profile_init) scaled by w across and h up (a
// fuller or long-tailed bump, s != 0, is sampled from its control points by unit_direct below, scaled the same way),
// with the flat base z = 0 beyond it (ridge.h: the curve is exactly z = 0 beyond the bump, whatever
// a), so a change of h or w costs a
// rescale of a short polyline (and, for a ball tip, its envelope by ridge_profile_dilate), never a
// template sample. Every FIT_UNIT_STRIDE-th vertex of the sampler's dense polyline is kept: the chord
// error of the coarser line is below 1e-3 of the bump's width, far under any fit tolerance, and the
// envelope's cost goes with the square of the vertex count.
#define FIT_UNIT_STRIDE 2u
void fit_profile_init(fit_state *st) {
    ridge_shape s;
    ridge_shape_straight(&s, 1.0f, 1.0f, RIDGE_A_OVER_W_MIN, 1.0f);
    ridge_template *t = &st->tmpl[0];
    st->tkey_valid[0] = false;
    st->unit_n = 0;
    st->ls_eps = 1.0f; // unweighted until a surface stage estimates the noise's shape
    st->ps.valid = st->ps_dh.valid = st->ps_dw.valid = st->ps_ds.valid = st->ps_s0.valid = false;
    st->direct_valid = false;
    // A fixed valid shape: the sampler cannot refuse it (unit_n = 0 would make every residual |z|).
    if (ridge_sample(&s, FIT_SURFACE_M, t) != CORE_OK || t->prof_n < 2u) return;
    uint32_t n = 0;
    for (uint32_t k = 0; k < t->prof_n; k += FIT_UNIT_STRIDE) st->unit_y[n] = t->prof_y[k], st->unit_z[n++] = t->prof_z[k];
    if (st->unit_y[n - 1u] < t->prof_y[t->prof_n - 1u])
        st->unit_y[n] = t->prof_y[t->prof_n - 1u], st->unit_z[n++] = t->prof_z[t->prof_n - 1u];
    st->unit_n = n;
}

// Builds into *pf the probed profile of (h, w) as a polyline (the config's probe: the profile itself,
// the ball-centre envelope, or that moved down by r), with its segment vectors, inverse squared
// lengths and the cell table (cached: nothing to do when pf already holds (h, w)).
// A fuller bump (s > 0, or direct) is sampled straight from its control points (cheap: no template
// sample; the unit bump of the last s is kept in st->direct_y / direct_z), then scaled the same way.
// The plain B-spline at FIT_DIRECT_N equal steps of its curve parameter; the rational one near the bead
// (ridge_profile_weights) at its two end vertices and FIT_DIRECT_N - 2 vertices over the bump's spans
// (the first and last spans, from an end to the third control point, are exactly flat: z = 0 on all
// four of their controls), at equal arclength as the chords of equal parameter steps measure it. The
// bead's weights slow the parameter at the foot and speed it over the crest, where chords of equal
// parameter steps over the whole curve cut inside it by 7.5e-4 of the bead's radius (and the fit's h
// rose by 0.05 %); at equal arclength over the bump 2.0e-4, the curve's own distance to the circle.
// The unit bump of fullness s into st->direct_y / direct_z; scratch: FIT_DIRECT_N floats.
static void direct_sample(fit_state *st, float s, float *scratch) {
    float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS], cw[RIDGE_PROFILE_CPS];
    ridge_profile_controls_full(1.0f, 1.0f, ridge_a_over_w_min(s), s, cy, cz);
    if (!ridge_profile_weights(s, cw)) { // the plain B-spline: equal parameter steps over the whole curve
        for (uint32_t j = 0; j < FIT_DIRECT_N; j++)
            ridge_profile_point(cy, cz, 0, (float)j / (float)(FIT_DIRECT_N - 1u), &st->direct_y[j], &st->direct_z[j]);
        return;
    }
    const uint32_t last = FIT_DIRECT_N - 1u, inner = FIT_DIRECT_N - 2u;
    const float t0 = 1.0f / (float)(RIDGE_PROFILE_CPS - 3u), dt = (1.0f - 2.0f * t0) / (float)(inner - 1u);
    // Equal parameter steps over the bump first; their chord sums place the vertices.
    float *cum = scratch, py = 0.0f, pz = 0.0f;
    for (uint32_t j = 0u; j < inner; j++) {
        float qy, qz;
        ridge_profile_point(cy, cz, cw, t0 + (float)j * dt, &qy, &qz);
        cum[j] = j == 0u ? 0.0f : cum[j - 1u] + fm_sqrtf((qy - py) * (qy - py) + (qz - pz) * (qz - pz));
        py = qy, pz = qz;
    }
    ridge_profile_point(cy, cz, cw, 0.0f, &st->direct_y[0], &st->direct_z[0]);
    ridge_profile_point(cy, cz, cw, 1.0f, &st->direct_y[last], &st->direct_z[last]);
    uint32_t i = 0u;
    for (uint32_t j = 0u; j < inner; j++) {
        float target = cum[inner - 1u] * (float)j / (float)(inner - 1u);
        while (i + 2u < inner && cum[i + 1u] < target) i++; // inner steps in all
        float d = cum[i + 1u] - cum[i];
        float f = d > 0.0f ? fm_clampf((target - cum[i]) / d, 0.0f, 1.0f) : 0.0f;
        float t = j + 1u == inner ? 1.0f - t0 : t0 + ((float)i + f) * dt;
        ridge_profile_point(cy, cz, cw, t, &st->direct_y[1u + j], &st->direct_z[1u + j]);
    }
}

static uint32_t unit_direct(fit_state *st, float s, float h, float w, float *y, float *z) {
    if (!st->direct_valid || st->direct_s != s) {
        direct_sample(st, s, z); // z: free until scaled below
        st->direct_s = s;
        st->direct_valid = true;
    }
    for (uint32_t j = 0; j < FIT_DIRECT_N; j++) y[j] = w * st->direct_y[j], z[j] = h * st->direct_z[j];
    return FIT_DIRECT_N;
}

static void profile_build(fit_state *st, fit_profile *pf, float h, float w, float s, bool direct) {
    if (pf->valid && pf->h == h && pf->w == w && pf->s == s && pf->direct == direct) return;
    uint32_t n = st->unit_n;
    if (s != 0.0f || direct) n = unit_direct(st, s, h, w, pf->y, pf->z);
    else
        for (uint32_t k = 0; k < n; k++) pf->y[k] = w * st->unit_y[k], pf->z[k] = h * st->unit_z[k];
    if (st->cfg.probe != RIDGE_PROBE_SURFACE && st->cfg.tip_r > 0.0f && n >= 2u) {
        // ey / ez take the envelope, then it goes back (ridge_profile_dilate keeps <= n vertices).
        uint32_t n_env = 0;
        if (ridge_profile_dilate(pf->y, pf->z, n, st->cfg.tip_r, st->cfg.probe == RIDGE_PROBE_VERTICAL, pf->ey,
                                 pf->ez, RIDGE_PROFILE_SAMPLES_MAX, &n_env) == CORE_OK) {
            for (uint32_t k = 0; k < n_env; k++) pf->y[k] = pf->ey[k], pf->z[k] = pf->ez[k];
            n = n_env;
        }
    }
    pf->n = n;
    for (uint32_t k = 0; k + 1u < n; k++) {
        float ey = pf->y[k + 1u] - pf->y[k], ez = pf->z[k + 1u] - pf->z[k];
        float L2 = ey * ey + ez * ez;
        pf->ey[k] = ey, pf->ez[k] = ez;
        pf->il2[k] = L2 > 0.0f ? 1.0f / L2 : 0.0f;
    }
    // Flat ends (the base beside the bump): the runs of vertices at exactly the end vertices' heights.
    uint32_t lo = 0, hi = n ? n - 1u : 0u;
    while (lo + 1u < n && pf->z[lo + 1u] == pf->z[0]) lo++;
    while (hi > 0u && pf->z[hi - 1u] == pf->z[n - 1u]) hi--;
    pf->flat_lo = n ? pf->y[lo] : 0.0f;
    pf->flat_hi = n ? pf->y[hi] : 0.0f;
    // Cell table: lut[c] = the last vertex (at most n - 2) at or left of cell c's start.
    const uint32_t cells = RIDGE_PROFILE_SAMPLES_MAX;
    float span = n >= 2u ? pf->y[n - 1u] - pf->y[0] : 0.0f;
    pf->lut_y0 = n ? pf->y[0] : 0.0f;
    pf->lut_inv = span > 0.0f ? (float)cells / span : 0.0f;
    uint32_t k = 0;
    for (uint32_t c = 0; c < cells; c++) {
        float yc = pf->lut_y0 + (float)c * (span / (float)cells);
        while (k + 2u < n && pf->y[k + 1u] <= yc) k++; // k only grows: n steps in all
        pf->lut[c] = (uint16_t)k;
    }
    pf->h = h, pf->w = w, pf->s = s, pf->direct = direct;
    pf->valid = true;
}

// The profile of the current (h, w) in st->ps.
static void profile_scale(fit_state *st, float h, float w, float s) { profile_build(st, &st->ps, h, w, s, false); }

static inline float segment_d2(const fit_profile *pf, uint32_t k, float y, float z) {
    float qy = y - pf->y[k], qz = z - pf->z[k];
    float ey = pf->ey[k], ez = pf->ez[k];
    float f = fm_clampf((qy * ey + qz * ez) * pf->il2[k], 0.0f, 1.0f);
    float dy = qy - f * ey, dz = qz - f * ez;
    return dy * dy + dz * dz;
}

// The segment of *pf under y (inside the polyline's span): fit_profile_segment, inlined here for the
// footprint loops.
static inline uint32_t profile_segment(const fit_profile *pf, float y) {
    uint32_t n = pf->n;
    float cf = (y - pf->lut_y0) * pf->lut_inv;
    uint32_t c = cf > 0.0f ? (cf < (float)(RIDGE_PROFILE_SAMPLES_MAX - 1u) ? (uint32_t)cf : RIDGE_PROFILE_SAMPLES_MAX - 1u) : 0u;
    uint32_t k = pf->lut[c];
    for (uint32_t s = 0; s < n && k > 0u && pf->y[k] > y; s++) k--;        // rounding of the cell
    for (uint32_t s = 0; s < n && k + 2u < n && pf->y[k + 1u] <= y; s++) k++; // y[k] <= y < y[k + 1]
    return k;
}

// profile_nearest goes into each footprint loop whole (GCC and Clang keep it out of line otherwise, a
// call with the profile's fields reloaded for each of a fit's million queries: 2.6 % of a region
// scan's fit); other compilers only lose that layout.
#if defined(__GNUC__)
#define FIT_COST_INLINE inline __attribute__((always_inline))
#else
#define FIT_COST_INLINE inline
#endif

// Where profile_nearest found the nearest point: a segment index (below n - 1), or one of these.
#define PROFILE_NEAR_CAP UINT32_MAX         // nothing below the cap
#define PROFILE_NEAR_LO (UINT32_MAX - 1u)   // the flat continuation left of the polyline, at z[0]
#define PROFILE_NEAR_HI (UINT32_MAX - 2u)   // the flat continuation right of it, at z[n - 1]

// Orthogonal distance in the local (y, z) plane from (y, z) to the profile polyline *pf (flat
// continuation beyond its ends), at most cap: the segment under y (from the cell table), then a walk
// outwards on both sides that stops once a segment's nearer end is farther across than the best
// distance so far (or the cap): exact below the cap, usually a few segments (none over the flat base).
// Bounded by n. *where: the nearest point's place, for profile_near_point (most callers need the
// distance alone, so the point itself is not computed here).
static FIT_COST_INLINE float profile_nearest(const fit_profile *pf, float y, float z, float cap, uint32_t *where) {
    uint32_t n = pf->n;
    const float *py = pf->y, *pz = pf->z;
    *where = PROFILE_NEAR_CAP;
    if (n < 2u) return fm_minf(fm_absf(z), cap);
    // Over a flat end and nearer to it than to the rest (which lies beyond flat_lo / flat_hi across):
    // the distance to the flat line, with no search (most of the footprint is base).
    if (y <= pf->flat_lo) {
        float d = fm_absf(z - pz[0]);
        if (pf->flat_lo - y >= d) {
            *where = PROFILE_NEAR_LO;
            return fm_minf(d, cap);
        }
    } else if (y >= pf->flat_hi) {
        float d = fm_absf(z - pz[n - 1u]);
        if (y - pf->flat_hi >= d) {
            *where = PROFILE_NEAR_HI;
            return fm_minf(d, cap);
        }
    }
    float best2 = cap * cap;
    uint32_t kb = PROFILE_NEAR_CAP;
    uint32_t right, left; // first segment to try on each side (left: UINT32_MAX for none)
    if (y <= py[0]) {
        float d2 = (z - pz[0]) * (z - pz[0]);
        if (d2 < best2) best2 = d2, kb = PROFILE_NEAR_LO;
        right = 0u, left = UINT32_MAX;
    } else if (y >= py[n - 1u]) {
        float d2 = (z - pz[n - 1u]) * (z - pz[n - 1u]);
        if (d2 < best2) best2 = d2, kb = PROFILE_NEAR_HI;
        right = n, left = n - 2u;
    } else {
        uint32_t lo = profile_segment(pf, y);
        float d2 = segment_d2(pf, lo, y, z);
        if (d2 < best2) best2 = d2, kb = lo;
        right = lo + 1u, left = lo > 0u ? lo - 1u : UINT32_MAX;
    }
    for (uint32_t j = right; j + 1u < n; j++) {
        float dy = py[j] - y;
        if (dy > 0.0f && dy * dy >= best2) break;
        float d2 = segment_d2(pf, j, y, z);
        if (d2 < best2) best2 = d2, kb = j;
    }
    for (uint32_t j = left, s = 0; j != UINT32_MAX && s < n; j--, s++) {
        float dy = y - py[j + 1u];
        if (dy > 0.0f && dy * dy >= best2) break;
        float d2 = segment_d2(pf, j, y, z);
        if (d2 < best2) best2 = d2, kb = j;
        if (j == 0u) break;
    }
    *where = kb;
    return fm_sqrtf(best2);
}

// The nearest point (*near_y, *near_z) of profile_nearest's answer `where` for (y, z): (y, 0) when it
// found nothing below the cap.
static void profile_near_point(const fit_profile *pf, uint32_t where, float y, float z, float *near_y, float *near_z) {
    *near_y = y, *near_z = 0.0f;
    if (where == PROFILE_NEAR_LO) *near_z = pf->z[0];
    else if (where == PROFILE_NEAR_HI) *near_z = pf->z[pf->n - 1u];
    else if (where != PROFILE_NEAR_CAP) {
        float qy = y - pf->y[where], qz = z - pf->z[where];
        float f = fm_clampf((qy * pf->ey[where] + qz * pf->ez[where]) * pf->il2[where], 0.0f, 1.0f);
        *near_y = pf->y[where] + f * pf->ey[where], *near_z = pf->z[where] + f * pf->ez[where];
    }
}

static inline float profile_distance(const fit_state *st, float y, float z, float cap) {
    uint32_t where;
    return profile_nearest(&st->ps, y, z, cap, &where);
}

// The surface least squares' residual. Orthogonal residuals see a point's noise only across the
// profile: with noise of variance s_u^2 along the base normal u (the template's z) and s_t^2 across it
// (eps = s_t^2 / s_u^2), E[d^2] = d0^2 + s_u^2 (c^2 + eps (1 - c^2)), c = n . u the cosine of the
// profile's slope under the point. A height map's noise is vertical (eps near 0), so steep flanks carry
// less of it and the plain sum of squares bought noise away by steepening the template: h read high,
// growing with the noise's square (+1 % at 0.2 mm on a 2 mm cosine from the probe, +0.4 % from the
// laser, whose noise is along the camera ray). Dividing d by sqrt(c^2 + eps (1 - c^2)) (the first-order,
// Sampson, likelihood residual) took only half of it away: the orthogonal distance to a curved profile
// has a second-order part, the curvature times the noise's square along the tangent, which moves the
// optimum by as much (the geometric circle fit's radius bias, sigma^2 / 2R). So the residual is the
// height above the profile at the point's across position, v = z - g(y), over sqrt(1 + eps g'(y)^2):
// with noise along u, v is the noise itself whatever the profile's slope or curvature, E[r^2] = r0^2 +
// s_u^2 for eps 0; for a straight flank and any eps it is the Mahalanobis distance, whose square has
// the mean s_u^2 + r0^2 on every slope. eps is estimated from the scan (fit_footprint_noise_shape), 1
// (the plain orthogonal distance, as before) when the scan does not decide it, never below
// FIT_LS_EPS_MIN: there the noise is no longer along u (a probe's lateral error, a ball tip's
// envelope, a laser's oblique ray), and a wall's residual stays bounded. The weight 1 + eps g'^2 is
// linear between the vertices, so the objective stays continuous in the shape and pose.
#define FIT_LS_EPS_MIN 0.02f
// The squared slope a wall counts with (a vertical segment: 1 / tan^2 of 3 deg).
#define FIT_LS_SLOPE2_MAX 365.0f

// g'^2 of segment k, at most FIT_LS_SLOPE2_MAX.
static inline float segment_slope2(const fit_profile *pf, uint32_t k) {
    float ey = pf->ey[k], ez = pf->ez[k];
    return ez * ez < FIT_LS_SLOPE2_MAX * ey * ey ? ez * ez / (ey * ey) : FIT_LS_SLOPE2_MAX;
}

// Whether vertex k is an inner one on the bump, where g'^2 is the mean of its two segments'; 0 on
// the flat ends (the weight leaves the base continuously).
static inline bool vertex_sloped(const fit_profile *pf, uint32_t k) {
    return k > 0u && k + 1u < pf->n && pf->y[k] > pf->flat_lo && pf->y[k] < pf->flat_hi;
}

// g'^2 at the two vertices of segment k (*s0 at k, *s1 at k + 1), segment k's own computed once.
static inline void segment_vertex_slope2(const fit_profile *pf, uint32_t k, float *s0, float *s1) {
    float sk = segment_slope2(pf, k);
    *s0 = vertex_sloped(pf, k) ? 0.5f * (segment_slope2(pf, k - 1u) + sk) : 0.0f;
    *s1 = vertex_sloped(pf, k + 1u) ? 0.5f * (sk + segment_slope2(pf, k + 1u)) : 0.0f;
}

// The weighted residual (z - g(y)) / sqrt(1 + eps g'(y)^2) at (y, z) on *pf (signed: + above the
// profile), with its gradient in (y, z) in (*gy, *gz). For st->ls_eps < 1 only.
static float ls_residual(const fit_state *st, const fit_profile *pf, float y, float z, float *gy, float *gz) {
    uint32_t n = pf->n;
    *gy = 0.0f, *gz = 1.0f;
    if (n < 2u) return z;
    if (y <= pf->flat_lo) return z - pf->z[0];
    if (y >= pf->flat_hi) return z - pf->z[n - 1u];
    uint32_t k = profile_segment(pf, y);
    float ey = pf->ey[k];
    if (!(ey > 0.0f)) return z - pf->z[k];
    float t = fm_clampf((y - pf->y[k]) / ey, 0.0f, 1.0f), slope = pf->ez[k] / ey, eps = st->ls_eps;
    float g0, g1;
    segment_vertex_slope2(pf, k, &g0, &g1);
    float q0 = 1.0f + eps * g0, q1 = 1.0f + eps * g1;
    float q = q0 + t * (q1 - q0), s = 1.0f / fm_sqrtf(q), v = z - (pf->z[k] + t * pf->ez[k]);
    *gz = s;
    *gy = -slope * s - 0.5f * v * ((q1 - q0) / ey) * s * s * s;
    return v * s;
}

// The template's footprint in its bent local frame, shared by every footprint loop so they select the
// same points: |x| <= len/2 and |y - bend(x)| <= a/2, the bend being the trajectory offset
// w1(x) c1 + w3(x) c3 with w1 = x (x - len/2) / L2, w3 = x (x + len/2) / L2 (L2 = len^2 / 2), i.e.
// (q2 x + q1) x per coordinate. The base's cross-curvature k lowers the point by k y^2 / 2 (ridge.h:
// the template raises its profile by that), so the profile model stays the flat-based one.
typedef struct footprint_frame {
    float half_len, half_a, L2;
    float qy2, qy1, qz2, qz1;
    float k;
} footprint_frame;

static void footprint_frame_of(const float v[FIT_PARAMS_MAX], footprint_frame *f) {
    f->half_len = 0.5f * v[FIT_LEN], f->half_a = 0.5f * v[FIT_A];
    f->L2 = f->half_len > 0.0f ? 2.0f * f->half_len * f->half_len : 1.0f;
    float iL2 = 1.0f / f->L2;
    f->qy2 = (v[FIT_C1Y] + v[FIT_C3Y]) * iL2, f->qy1 = f->half_len * (v[FIT_C3Y] - v[FIT_C1Y]) * iL2;
    f->qz2 = (v[FIT_C1Z] + v[FIT_C3Z]) * iL2, f->qz1 = f->half_len * (v[FIT_C3Z] - v[FIT_C1Z]) * iL2;
    f->k = v[FIT_K];
}

// Local point l across the trajectory (*ly, *lz: from the bent centre line, lowered by the base's
// cross-curvature).
static inline void footprint_across(const footprint_frame *f, const float l[3], float *ly, float *lz) {
    *ly = l[1] - (f->qy2 * l[0] + f->qy1) * l[0];
    *lz = l[2] - (f->qz2 * l[0] + f->qz1) * l[0] - 0.5f * f->k * *ly * *ly;
}

// Scan point i in the local frame (l) and across the trajectory (footprint_across); true when it lies
// under the template.
static inline bool footprint_place(const footprint_frame *f, const pose *ps, const bins *b, uint32_t i, float l[3],
                                   float *ly, float *lz) {
    float q[3] = {b->x[i], b->y[i], b->z[i]};
    geom_apply_inverse_point(ps, q, l);
    footprint_across(f, l, ly, lz);
    return fm_absf(l[0]) <= f->half_len && fm_absf(*ly) <= f->half_a;
}

// The same, false (and *ly, *lz unset) when it is not under the template.
static inline bool footprint_local(const footprint_frame *f, const pose *ps, const bins *b, uint32_t i, float l[3],
                                   float *ly, float *lz) {
    float q[3] = {b->x[i], b->y[i], b->z[i]};
    geom_apply_inverse_point(ps, q, l);
    if (fm_absf(l[0]) > f->half_len) return false;
    footprint_across(f, l, ly, lz);
    return fm_absf(*ly) <= f->half_a;
}

// The surface stages' least squares takes the points under the template where the stage's first
// evaluation put it (st->ls_pose, ls_v; the current template before that) and measures each against
// the current template (l, *ly, *lz as footprint_place). A fixed point set keeps the sum of squares
// continuous in the parameters: with the current footprint, points crossing its edges as the pose
// moves made each trial step's cost jump, by far more than a noise-free fit's whole residual sum, so
// the Levenberg-Marquardt steps were refused and the fit stopped short of its minimum. A point beyond
// the current template's ends keeps its cross-section distance, so sliding off still costs.
// The first evaluation lists those points (st->ls_idx): while the footprint list is not gathered
// again, a loop visits the listed points alone, with no second transform per point to test them
// against the first template, and the same points in the same order as the test would pass.
typedef struct ls_select {
    bool fixed, listed;
    footprint_frame f0;
    const pose *ps0;
    const uint32_t *idx; // the points to visit: idx[0], idx[stride], ... below n
    uint32_t n, stride;
} ls_select;

// The selection of a footprint loop at the given stride (after the footprint list is up to date).
static void ls_select_of(const fit_state *st, uint32_t stride, ls_select *sel) {
    if (stride == 0u) stride = 1u;
    sel->fixed = st->stage_surface && st->ls_ref != 0u;
    sel->listed = sel->fixed && st->ls_list && st->ls_stride == stride;
    // Set on every path (read only when fixed and not listed): -O3 cannot prove that and warns.
    footprint_frame_of(st->ls_v, &sel->f0);
    sel->ps0 = &st->ls_pose;
    sel->idx = sel->listed ? st->ls_idx : st->fp_idx;
    sel->n = sel->listed ? st->ls_ref : st->fp_n;
    sel->stride = sel->listed ? 1u : stride;
}

static inline bool ls_local(const ls_select *sel, const footprint_frame *f, const pose *ps, const bins *b, uint32_t i,
                            float l[3], float *ly, float *lz) {
    if (!sel->fixed) return footprint_local(f, ps, b, i, l, ly, lz);
    if (!sel->listed) {
        float l0[3], y0, z0;
        if (!footprint_local(&sel->f0, sel->ps0, b, i, l0, &y0, &z0)) return false;
    }
    (void)footprint_place(f, ps, b, i, l, ly, lz);
    return true;
}

// The least squares' foot band: data between *lo and *hi above the base (towards the crest, *hs the
// crest's side) is left out, since profile families differ most there (soft or sharp feet) and neither
// the crest height nor the FWHM depends on it; base, flanks and crest remain. Only beside the feature
// (across offset under *across, the base zone's inner edge): on a curved or tilted base, base points
// at those heights are base, and leaving them out let a pose that lifts them into the band hide them.
// The weighted least squares judges a point by its foot's height (foot_height), the others by its own.
static void foot_band(const fit_state *st, const float v[FIT_PARAMS_MAX], float *hs, float *lo, float *hi,
                      float *across) {
    float ha = fm_absf(v[FIT_H]);
    *hs = v[FIT_H] >= 0.0f ? 1.0f : -1.0f;
    *lo = fm_maxf(FIT_FOOT_LO * ha, 3.0f * st->noise_sigma);
    *hi = FIT_FOOT_HI * ha;
    *across = FIT_ZONE_BASE * v[FIT_W];
}

// Whether a point at across offset ly whose height is judged as z lies in the foot band (foot_band's
// hs, lo, hi, across).
static inline bool in_foot_band(float hs, float lo, float hi, float across, float ly, float z) {
    float zl = hs * z;
    return zl > lo && zl < hi && fm_absf(ly) < across;
}

// The height the weighted least squares' foot band judges a point by: that of its foot on the profile
// along the noise, z - r s with r the weighted residual and s = 1 / sqrt(1 + eps g'^2) (ls_residual's
// r and d r / d z), not its own height z. Noise with variances (eps, 1) s_n^2 across and along the base
// normal moves (y, z) by (a, b); to first order r moves by (b - g' a) s and this height by
// (eps g'^2 b + g' a) s^2, whose covariance is (eps g'^2 - g'^2 eps) s^3 s_n^2 = 0: which points the
// band leaves out is independent of their residuals. By the point's own height, a point just outside
// the band's edge was kept more often when its noise pushed it away from the band, so the points kept
// there leaned outwards on average (w +0.1 % at 0.05 mm of probe noise, +0.13 % at 0.2 mm of laser noise).
static inline float foot_height(float lz, float r, float s) { return lz - r * s; }

// A surface stage's list (ls_idx) marks with this bit the points its first evaluation found in the
// foot band: the band stays that evaluation's while the stage moves the template. Chosen by each
// evaluation's template, the foot's height moved with w and s, so points crossed the band's edges as the
// shape changed, each step's cost jumped and the least squares stopped short (laser w -1.2 % on a seed).
#define FIT_LS_IN_FOOT 0x80000000u
_Static_assert(CLOUD_POINTS_MAX <= FIT_LS_IN_FOOT, "scan point indices leave ls_idx's foot bit free");

// Subset point j lies in another AUTO candidate's band than the one this run fits.
static inline bool in_other_band(const fit_state *st, uint32_t j) {
    return st->owner >= 0 && st->sub_owner[j] >= 0 && st->sub_owner[j] != st->owner;
}

// Collects the subset points near the template at pose ps (within a margin of its footprint), except
// those in another AUTO candidate's band (a neighbouring ridge is not base), into
// st->fp_idx, decimated by a stride when more than FIT_FOOTPRINT_MAX lie there, and remembers the pose.
static void footprint_gather(fit_state *st, const pose *ps, const float v[FIT_PARAMS_MAX]) {
    const bins *b = st->scan;
    float margin = FIT_FOOTPRINT_MARGIN * v[FIT_A];
    float half_len = 0.5f * v[FIT_LEN] + margin, half_a = 0.5f * v[FIT_A] + margin;
    float bend = fm_maxf(fm_maxf(fm_absf(v[FIT_C1Y]), fm_absf(v[FIT_C3Y])), 0.0f);
    half_a += bend;
    uint32_t count = 0, owned = 0;
    // The first pass counts and lists every point; the second, only when they are more than
    // FIT_FOOTPRINT_MAX, lists every stride-th again.
    for (uint32_t pass = 0; pass < 2u; pass++) {
        uint32_t stride = pass == 0u ? 1u : (count + FIT_FOOTPRINT_MAX - 1u) / FIT_FOOTPRINT_MAX;
        if (stride == 0u) stride = 1u;
        uint32_t seen = 0, n = 0;
        for (uint32_t j = 0; j < st->sub_n; j++) {
            bool other = in_other_band(st, j);
            if (other && pass == 1u) continue;
            uint32_t i = st->sub_idx[j];
            float q[3] = {b->x[i], b->y[i], b->z[i]}, l[3];
            geom_apply_inverse_point(ps, q, l);
            if (fm_absf(l[0]) > half_len || fm_absf(l[1]) > half_a) continue;
            if (other) { // another candidate's band: counted (a neighbour beside the feature), not listed
                owned++;
                continue;
            }
            if (pass == 0u) {
                if (count < FIT_FOOTPRINT_MAX) st->fp_idx[count] = i;
                count++;
            } else if (seen++ % stride == 0u && n < FIT_FOOTPRINT_MAX) {
                st->fp_idx[n++] = i;
            }
        }
        st->fp_n = pass == 0u ? (count < FIT_FOOTPRINT_MAX ? count : FIT_FOOTPRINT_MAX) : n;
        if (count <= FIT_FOOTPRINT_MAX) break; // stride 1: the first pass's list is the whole one
    }
    st->fp_owned = owned;
    st->ls_list = false; // the surface stage's list may hold points this one has not: its test again
    st->fp_pose = *ps;
    st->fp_len = v[FIT_LEN], st->fp_a = v[FIT_A];
    st->fp_margin = margin;
    st->fp_valid = true;
}

// True when the gathered list still covers the footprint of the template at ps (it moved less than
// half the margin anywhere on its outline).
static bool footprint_covers(const fit_state *st, const pose *ps, const float v[FIT_PARAMS_MAX]) {
    if (!st->fp_valid || v[FIT_LEN] > st->fp_len || v[FIT_A] > st->fp_a) return false;
    float dt = 0.0f, dx = 0.0f, dy = 0.0f;
    for (uint32_t k = 0; k < 3u; k++) {
        float a = ps->t[k] - st->fp_pose.t[k], bx = ps->R[k * 3u] - st->fp_pose.R[k * 3u];
        float by = ps->R[k * 3u + 1u] - st->fp_pose.R[k * 3u + 1u];
        dt += a * a, dx += bx * bx, dy += by * by;
    }
    float moved = fm_sqrtf(dt) + 0.5f * v[FIT_LEN] * fm_sqrtf(dx) + 0.5f * v[FIT_A] * fm_sqrtf(dy);
    return moved < 0.5f * st->fp_margin;
}

// The squared in-plane distance within which two consecutive points of the list, taken every
// `stride`-th, are neighbours: the subset's and the list's strides through the scan apart,
// FIT_NEIGHBOUR_GAP times.
static float neighbour_gap2(const fit_state *st, uint32_t stride) {
    const bins *b = st->scan;
    float gap = FIT_NEIGHBOUR_GAP * st->spacing * (float)(b->n / (st->sub_n ? st->sub_n : 1u) + 1u) *
                (float)(st->sub_n / (st->fp_n ? st->fp_n : 1u) > 1u ? 2u : 1u) * (float)stride;
    return gap * gap;
}

// The pairs fit_footprint_noise_shape needs, and the least variance of their c^2 (a footprint with
// next to no slope among its pairs cannot tell the noise across from the noise along u).
#define FIT_LS_SHAPE_PAIRS_MIN 32u
#define FIT_LS_SHAPE_XVAR_MIN 1e-3f

// The least-squares band the noise estimates read residuals in: the foot band left out (foot_band)
// and the outlier cap, in the footprint's frame at pose ps.
typedef struct noise_band {
    footprint_frame f;
    const pose *ps;
    float hs, foot_lo, foot_hi, foot_y, cap;
} noise_band;

static void noise_band_of(const fit_state *st, const pose *ps, const float v[FIT_PARAMS_MAX], noise_band *nb) {
    foot_band(st, v, &nb->hs, &nb->foot_lo, &nb->foot_hi, &nb->foot_y);
    footprint_frame_of(v, &nb->f);
    nb->ps = ps, nb->cap = st->ls_cap;
}

// The partner of list point j for the noise estimates (fit_pairs.h: the list's next on a single-layer
// grid, else its nearest in the base plane whatever its height), within the list's neighbour gap at
// `stride`; UINT32_MAX when none.
static uint32_t noise_partner(const fit_state *st, const pose *ps, uint32_t j, uint32_t stride) {
    const float normal[3] = {ps->R[2], ps->R[5], ps->R[8]};
    float near2 = neighbour_gap2(st, stride);
    return fit_pair_partner(st->scan, st->fp_idx, st->fp_n, stride, j, normal, near2, 2.0f * st->ls_cap);
}

// Scan point i's footprint coordinates (*ly, *lz) in nb's frame; false when it is outside the
// footprint or in the foot band (not in the least squares).
static inline bool band_local(const fit_state *st, const noise_band *nb, uint32_t i, float *ly, float *lz) {
    float l[3];
    *ly = *lz = 0.0f;
    bool used = footprint_local(&nb->f, nb->ps, st->scan, i, l, ly, lz);
    return used && !in_foot_band(nb->hs, nb->foot_lo, nb->foot_hi, nb->foot_y, *ly, *lz);
}

// Scan point i's signed orthogonal residual *r (+ above the profile) and the cos^2 *c2 of the
// profile's slope under it, for noise_shape; false when it is not in the least squares (outside it,
// in the foot band, or capped: an outlier).
static bool shape_residual(const fit_state *st, const noise_band *nb, uint32_t i, float *r, float *c2) {
    float ly, lz, ny, nz;
    uint32_t where = PROFILE_NEAR_CAP;
    bool used = band_local(st, nb, i, &ly, &lz);
    float d = used ? profile_nearest(&st->ps, ly, lz, nb->cap, &where) : nb->cap;
    if (!(d < nb->cap)) return false;
    profile_near_point(&st->ps, where, ly, lz, &ny, &nz);
    *r = lz >= nz ? d : -d, *c2 = 1.0f;
    if (ly > st->ps.flat_lo && ly < st->ps.flat_hi) // on the bump: its segment's cos^2 = 1 / (1 + g'^2)
        *c2 = 1.0f / (1.0f + segment_slope2(&st->ps, profile_segment(&st->ps, ly)));
    return true;
}

// fit_footprint_noise_shape at pose ps (footprint gathered, st->ps the profile of v). Half the squared
// difference of two neighbours' signed residuals is their noise's variance across the profile (the
// misfit, smooth, cancels), s_u^2 (c^2 + eps (1 - c^2)) = a + b c^2: a line in c^2 whose value at 0 over
// its value at 1 is eps. On a grid of several layers a point's neighbour is its nearest in the base
// plane (noise_partner), not its successor in the list: that shares its grid layer, so its height, and
// read vertical noise low (as isotropic, and as correlated in fit_footprint_residual_stats).
static void noise_shape(fit_state *st, const pose *ps, const float v[FIT_PARAMS_MAX]) {
    st->ls_eps = 1.0f;
    noise_band nb;
    noise_band_of(st, ps, v, &nb);
    uint32_t stride = st->sub_n / (st->stage_sub ? st->stage_sub : 1u);
    if (stride == 0u) stride = 1u;
    float n = 0.0f, sx = 0.0f, sxx = 0.0f, sq = 0.0f, sxq = 0.0f;
    for (uint32_t j = 0; j < st->fp_n; j += stride) {
        float r, c2, r_q, c2_q;
        if (!shape_residual(st, &nb, st->fp_idx[j], &r, &c2)) continue;
        uint32_t q = noise_partner(st, ps, j, stride);
        if (q == UINT32_MAX || !shape_residual(st, &nb, st->fp_idx[q], &r_q, &c2_q)) continue;
        float e = r - r_q, h = 0.5f * e * e, x = 0.5f * (c2 + c2_q);
        n += 1.0f, sx += x, sxx += x * x, sq += h, sxq += x * h;
    }
    if (n < (float)FIT_LS_SHAPE_PAIRS_MIN) return;
    float mx = sx / n, mq = sq / n, vx = sxx / n - mx * mx;
    if (!(vx > FIT_LS_SHAPE_XVAR_MIN)) return;
    float slope = (sxq / n - mx * mq) / vx, at0 = mq - slope * mx, at1 = at0 + slope;
    if (!(at1 > 0.0f)) return;
    st->ls_eps = fm_clampf(at0 / at1, FIT_LS_EPS_MIN, 1.0f);
}

// The stride through the footprint list at which the M stages' guard visits about nsub of the
// subset's sub_n points (the stage's scan fraction, fit_strategy.c), rounded: sub_n / nsub, rounded
// down, made a fraction of 0.5 visit every point (2,131 subset points, nsub 1,066: stride 1, not 2)
// and 0.25 a third, at the guard's full cost per evaluation (callgrind fit_begin+fit_step, corpus
// seed 7 coverage/20: 187.9 -> 113.6 M). The surface stages' least squares keeps sub_n / nsub: it is
// the measurement, and its point set is the stage's (ls_select).
static uint32_t guard_stride(const fit_state *st, uint32_t nsub) {
    if (nsub == 0u) return 1u;
    uint32_t stride = (st->sub_n + nsub / 2u) / nsub;
    return stride ? stride : 1u;
}

// Footprint residuals of T(v) at pose ps: over the listed subset points lying under the template
// (|x| <= len/2, |y - bend| <= a/2), every `stride`-th, the orthogonal (y, z) distance to the profile,
// capped at `cap`; the mean of d (squared = false) or d^2 (true), and the count. A template with no
// scan point under it scores the cap.
static float footprint_term(fit_state *st, const pose *ps, const float v[FIT_PARAMS_MAX], uint32_t nsub,
                            bool squared, float cap, uint32_t *count_out) {
    // Least squares (squared) leaves the foot band out; the plain mean keeps every point.
    float hs, foot_lo, foot_hi, foot_y;
    foot_band(st, v, &hs, &foot_lo, &foot_hi, &foot_y);
    if (!squared) foot_lo = foot_hi = 0.0f;
    if (!footprint_covers(st, ps, v)) footprint_gather(st, ps, v);
    profile_scale(st, v[FIT_H], v[FIT_W], v[FIT_S]);
    const bins *b = st->scan;
    footprint_frame f;
    footprint_frame_of(v, &f);
    float sum = 0.0f;
    uint32_t count = 0, under = 0;
    const bool surface_ls = squared && st->stage_surface;
    const bool record = surface_ls && st->ls_ref == 0u; // the stage's first evaluation lists its points
    if (record) noise_shape(st, ps, v);                  // the stage's weights, fixed with its points
    ls_select sel;
    ls_select_of(st, surface_ls ? st->sub_n / (nsub ? nsub : 1u) : guard_stride(st, nsub), &sel);
    if (!surface_ls) sel.fixed = sel.listed = false, sel.idx = st->fp_idx, sel.n = st->fp_n;
    const bool weighted = surface_ls && st->ls_eps < 1.0f;
    for (uint32_t j = 0; j < sel.n; j += sel.stride) {
        float l[3], ly, lz;
        uint32_t i = sel.idx[j] & ~FIT_LS_IN_FOOT;
        if (!ls_local(&sel, &f, ps, b, i, l, &ly, &lz)) continue;
        if (record) st->ls_idx[under] = i; // under < fp_n <= FIT_FOOTPRINT_MAX <= FIT_SUBSET_MAX
        under++;
        float d, gy, gz;
        if (weighted) {
            if (sel.listed && (sel.idx[j] & FIT_LS_IN_FOOT)) continue;
            float r = ls_residual(st, &st->ps, ly, lz, &gy, &gz);
            if (!sel.listed && in_foot_band(hs, foot_lo, foot_hi, foot_y, ly, foot_height(lz, r, gz))) {
                if (record) st->ls_idx[under - 1u] |= FIT_LS_IN_FOOT;
                continue;
            }
            d = fm_absf(r);
        } else {
            if (in_foot_band(hs, foot_lo, foot_hi, foot_y, ly, lz)) continue;
            d = profile_distance(st, ly, lz, surface_ls ? FIT_HUBER_FAR * cap : cap);
        }
        sum += surface_ls ? huber_loss(d, cap) : squared ? d * d : d;
        count++;
    }
    *count_out = count;
    if (surface_ls) {
        // A template sliding off the scan would lose its worst points and look better: in the least
        // squares, each point under the template short of the stage's first such count counts as a
        // capped residual. Points under it but in the foot band are not lost (the template still
        // covers scan there): the band's edges move with h and the pose, and counting its points as
        // lost outliers made every step that moves a few points across an edge cost cap^2 each,
        // far above a noise-free fit's whole residual sum, so the least squares stopped short.
        if (record) {
            st->ls_ref = under;
            st->ls_pose = *ps;
            for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) st->ls_v[p] = v[p];
            st->ls_list = true, st->ls_stride = sel.stride;
        }
        uint32_t lost = under < st->ls_ref ? st->ls_ref - under : 0u;
        if (lost) return (sum + cap * cap * (float)lost) / (float)(count + lost);
    }
    return count ? sum / (float)count : (squared ? cap * cap : cap);
}

// The template buffer holding T(v) with m points: one of the two cached samples, or a new sample into
// the other buffer. *buf is the buffer; returns CORE_OK, CORE_ERR_ARG for a shape the sampler refuses
// (cusp, too bent: the caller treats it as infeasible) or another ridge_sample error.
static core_err template_for(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t m, uint32_t *buf) {
    for (uint32_t k = 0; k < 2u; k++) {
        uint32_t bi = (st->tcur + k) & 1u;
        if (st->tkey_valid[bi] && st->tkey_m[bi] == m && intrinsics_equal(st->tkey[bi], v)) {
            *buf = bi;
            return CORE_OK;
        }
    }
    uint32_t use = st->tcur ^ 1u;
    ridge_shape s;
    fit_shape_of(st, v, &s);
    // A move of the bend (or of m) keeps the cross-section: the sampler then reuses the dilated profile
    // of the current sample (or of the buffer's own last one; it checks the cross-section matches).
    const ridge_template *prof = &st->tmpl[use];
    const float *kc = st->tkey[st->tcur];
    if (st->tkey_valid[st->tcur] && kc[FIT_H] == v[FIT_H] && kc[FIT_W] == v[FIT_W] && kc[FIT_A] == v[FIT_A] &&
        kc[FIT_S] == v[FIT_S])
        prof = &st->tmpl[st->tcur];
    st->tkey_valid[use] = false;
    core_err e = ridge_sample_with_profile(&s, m, prof, &st->tmpl[use]);
    if (e != CORE_OK) return e;
    st->tkey_valid[use] = true;
    st->tkey_m[use] = m;
    for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) st->tkey[use][p] = v[p];
    *buf = use;
    return CORE_OK;
}

// Whether v is a shape the template accepts and its pose lies near the scan's box.
static bool feasible(const fit_state *st, const float v[FIT_PARAMS_MAX], pose *ps) {
    // Not finite, or a length whose square the profile model and the sampler could overflow (a step
    // far out): infeasible, so no evaluation computes with it.
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++)
        if (!(fm_absf(v[p]) <= CORE_LENGTH_MAX)) return false;
    if (!(v[FIT_W] > 0.0f) || v[FIT_A] < ridge_a_over_w_min(v[FIT_S]) * v[FIT_W] || !(v[FIT_LEN] > 0.0f)) return false;
    if (!(v[FIT_S] >= RIDGE_S_MIN && v[FIT_S] <= RIDGE_S_MAX)) return false;
    if (!ridge_cross_slope_ok(v[FIT_K], v[FIT_A])) return false; // as ridge_sample
    fit_pose_of(&st->ref, v, ps);
    for (uint32_t i = 0; i < 3u; i++) {
        float margin = 0.25f * st->extent;
        if (ps->t[i] < st->bb_lo[i] - margin || ps->t[i] > st->bb_hi[i] + margin) return false;
    }
    return true;
}

// The subset's points over each flank zone, whoever's band they lie in, and those in other candidates'
// bands. The footprint list leaves the latter out, so a flank another band claimed (the low side of a
// step, read as a groove beside this "ridge") looked as empty as one in the scanner's shadow.
static void flank_columns(const fit_state *st, const footprint_frame *f, const pose *ps, float w, fit_evidence *ev) {
    for (uint32_t k = 0; k < 2u; k++) ev->flank_column[k] = ev->flank_claimed[k] = 0u;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        float l[3], ly, lz;
        if (!footprint_local(f, ps, st->scan, st->sub_idx[j], l, &ly, &lz)) continue;
        float ay = fm_absf(ly);
        if (ay < FIT_ZONE_FLANK_LO * w || ay > FIT_ZONE_FLANK_HI * w) continue;
        uint32_t side = ly < 0.0f ? 0u : 1u;
        ev->flank_column[side] += 1u;
        if (in_other_band(st, j)) ev->flank_claimed[side] += 1u;
    }
}

// The evidence's residual cap, as a fraction of |h| (fit_footprint_evidence).
#define FIT_EXPLAIN_CAP_H 0.5f

core_err fit_footprint_evidence(fit_state *st, const float v[FIT_PARAMS_MAX], fit_evidence *ev) {
    for (uint32_t k = 0; k < 4u; k++) ev->zone[k] = 0;
    ev->base_level[0] = ev->base_level[1] = 0.0f;
    ev->base_across[0] = ev->base_across[1] = 0.0f;
    ev->neighbours = 0;
    for (uint32_t k = 0; k < 2u; k++) ev->flank_column[k] = ev->flank_claimed[k] = 0u;
    ev->ms_feature = ev->ms_base = -1.0f;
    ev->count = 0;
    ev->crest[0] = ev->crest[1] = 0u;
    pose ps;
    if (!feasible(st, v, &ps)) return CORE_OK;
    if (!footprint_covers(st, &ps, v)) footprint_gather(st, &ps, v);
    profile_scale(st, v[FIT_H], v[FIT_W], v[FIT_S]);
    const bins *b = st->scan;
    float w = v[FIT_W], cap = st->ls_cap;
    // What the feature explains is weighed at its own scale: capped at the fit's robust cap (0.1 h on a
    // clean scan), the base's residual over the feature saturates at the cap while the profile
    // family's own misfit of a flat-topped or lopsided ridge (a few % of h) does not, and a ridge out of
    // the family read as explaining too little.
    float cap_explain = fm_maxf(cap, FIT_EXPLAIN_CAP_H * fm_absf(v[FIT_H]));
    footprint_frame f;
    footprint_frame_of(v, &f);
    float sf = 0.0f, sb = 0.0f, level[2] = {0.0f, 0.0f}, across[2] = {0.0f, 0.0f};
    float sg = v[FIT_H] < 0.0f ? -1.0f : 1.0f, half_h = 0.5f * fm_absf(v[FIT_H]);
    uint32_t count = 0, explained = 0;
    for (uint32_t j = 0; j < st->fp_n; j++) {
        float l[3], ly, lz;
        if (!footprint_local(&f, &ps, b, st->fp_idx[j], l, &ly, &lz)) continue;
        float ay = fm_absf(ly);
        float df = profile_distance(st, ly, lz, cap_explain), db = fm_minf(fm_absf(lz), cap_explain);
        // A point neither the feature nor the base comes near (another feature crossing the footprint,
        // clutter, a mixed pixel) is evidence for neither: it would only pull the ratio towards 1.
        if (df < cap || db < cap) sf += df * df, sb += db * db, explained++;
        count++;
        uint32_t side = ly < 0.0f ? 0u : 1u;
        if (ay >= FIT_ZONE_BASE * w) ev->zone[side * 2u] += 1u, level[side] += lz, across[side] += ly;
        else if (ay >= FIT_ZONE_FLANK_LO * w && ay <= FIT_ZONE_FLANK_HI * w) ev->zone[side * 2u + 1u] += 1u;
        else if (ay < FIT_ZONE_FLANK_LO * w) ev->crest[0] += 1u, ev->crest[1] += lz * sg < half_h ? 1u : 0u;
    }
    ev->count = count;
    ev->neighbours = st->fp_owned;
    flank_columns(st, &f, &ps, w, ev);
    for (uint32_t k = 0; k < 2u; k++) {
        float n = (float)ev->zone[2u * k];
        ev->base_level[k] = n > 0.0f ? level[k] / n : 0.0f;
        ev->base_across[k] = n > 0.0f ? across[k] / n : 0.0f;
    }
    if (explained) ev->ms_feature = sf / (float)explained, ev->ms_base = sb / (float)explained;
    return CORE_OK;
}

// The bend's gauge. A linear part of the trajectory's offsets (c3 - c1 unequal) tilts the template
// along its length, which a pitch (or yaw) of the pose does as well, to first order exactly: the two
// cancel with no change of the surface, so a search drifts along that valley and reports the pose's
// normal (and axis) tilted by it, bent back by the trajectory (a slot with one wall shadowed came out
// 5.9 deg off). Penalising the linear part, half the ends' difference, fixes the gauge: the pose then
// carries the slope, its normal and axis are the template's at the axis point, and the bend only its
// curvature. The cost is no fit criterion (it is zero at the start and costs nothing the surface
// could not get by the pose instead). In mm: its square in the least squares' units.
static float bend_gauge2(const float v[FIT_PARAMS_MAX]) {
    float ry = 0.5f * (v[FIT_C3Y] - v[FIT_C1Y]), rz = 0.5f * (v[FIT_C3Z] - v[FIT_C1Z]);
    return ry * ry + rz * rz;
}

// Its Gauss-Newton rows (weight times the residuals' J^T J and J^T r) over the parameters idx.
static void bend_gauge_rows(const float v[FIT_PARAMS_MAX], uint32_t np, const uint8_t idx[FIT_PARAMS_MAX], float weight,
                            float *A, float *b) {
    for (uint32_t axis = 0; axis < 2u; axis++) {
        uint32_t p1 = axis ? FIT_C1Z : FIT_C1Y, p3 = axis ? FIT_C3Z : FIT_C3Y;
        float r = 0.5f * (v[p3] - v[p1]);
        float J[FIT_PARAMS_MAX];
        bool any = false;
        for (uint32_t k = 0; k < np; k++) {
            J[k] = idx[k] == p1 ? -0.5f : idx[k] == p3 ? 0.5f : 0.0f;
            any |= J[k] != 0.0f;
        }
        if (!any) continue;
        for (uint32_t rr = 0; rr < np; rr++) {
            b[rr] += weight * J[rr] * r;
            for (uint32_t c = rr; c < np; c++) A[rr * np + c] += weight * J[rr] * J[c];
        }
    }
}

// Relative steps of the forward differences in h and w (the profile model is rebuilt at h + dh, w + dw),
// and the central-difference step of the rotation angles (radians).
#define FIT_LM_DHW 1e-3f
// Fullness step of its central difference (the direct samplers at s - ds and s + ds, clamped to the
// range): a forward difference's error (the profile bends with s) made LM refuse its steps near the
// optimum and leave the last stage to the pattern search, which crept along the h/w/s valley. At 0.01
// the cosine of tests/test_profile_bias.c read w up to +0.105 % over the grid's phases (0.005: +0.085 %).
#define FIT_LM_DS 0.005f
#define FIT_LM_DANGLE 1e-3f

// The residual of the least squares at (y, z) on *pf: the weighted one (ls_residual) or the orthogonal
// distance capped at lim.
static inline float residual_on(const fit_state *st, const fit_profile *pf, bool weighted, float y, float z, float lim) {
    if (weighted) {
        float gy, gz;
        return ls_residual(st, pf, y, z, &gy, &gz);
    }
    uint32_t where;
    return profile_nearest(pf, y, z, lim, &where);
}

// fit_footprint_normal_eq's pass; with u (2 x np, row-major), also each point's squared residual d^2
// times (J u_k)^2 into acc[k], d^2 into acc[2] and the count into acc[3].
static core_err normal_eq_pass(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t np,
                               const uint8_t idx[FIT_PARAMS_MAX], float A[FIT_PARAMS_MAX * FIT_PARAMS_MAX],
                               float b[FIT_PARAMS_MAX], const float *u, float acc[4]) {
    for (uint32_t k = 0; k < np * np; k++) A[k] = 0.0f;
    for (uint32_t k = 0; k < np; k++) b[k] = 0.0f;
    pose ps;
    if (!feasible(st, v, &ps)) return CORE_OK;
    // The point selection of footprint_term's least squares (same foot band, windows, stride, cap).
    float hs, foot_lo, foot_hi, foot_y, ha = fm_absf(v[FIT_H]);
    foot_band(st, v, &hs, &foot_lo, &foot_hi, &foot_y);
    if (!footprint_covers(st, &ps, v)) footprint_gather(st, &ps, v);
    profile_scale(st, v[FIT_H], v[FIT_W], v[FIT_S]);
    bool need_h = false, need_w = false, need_s = false;
    for (uint32_t k = 0; k < np; k++) need_h |= idx[k] == FIT_H, need_w |= idx[k] == FIT_W, need_s |= idx[k] == FIT_S;
    float dh = FIT_LM_DHW * fm_maxf(ha, v[FIT_W]), dw = FIT_LM_DHW * v[FIT_W];
    float s_hi = fm_minf(v[FIT_S] + FIT_LM_DS, RIDGE_S_MAX), s_lo = fm_maxf(v[FIT_S] - FIT_LM_DS, RIDGE_S_MIN);
    float ds = s_hi - s_lo;
    if (need_h) profile_build(st, &st->ps_dh, v[FIT_H] + dh, v[FIT_W], v[FIT_S], false);
    if (need_w) profile_build(st, &st->ps_dw, v[FIT_H], v[FIT_W] + dw, v[FIT_S], false);
    if (need_s) {
        profile_build(st, &st->ps_ds, v[FIT_H], v[FIT_W], s_hi, true);
        profile_build(st, &st->ps_s0, v[FIT_H], v[FIT_W], s_lo, true);
    }
    // d(local point)/d(parameter): translations -row k of D; rotations G l with G = (dD/da)^T D.
    float D[9], G[3][9];
    geom_rotation_xyz(v[FIT_RX], v[FIT_RY], v[FIT_RZ], D);
    for (uint32_t a = 0; a < 3u; a++) {
        float ang[3] = {v[FIT_RX], v[FIT_RY], v[FIT_RZ]}, Dp[9], Dm[9];
        ang[a] += FIT_LM_DANGLE;
        geom_rotation_xyz(ang[0], ang[1], ang[2], Dp);
        ang[a] -= 2.0f * FIT_LM_DANGLE;
        geom_rotation_xyz(ang[0], ang[1], ang[2], Dm);
        for (uint32_t i = 0; i < 3u; i++)
            for (uint32_t j = 0; j < 3u; j++) {
                float g = 0.0f;
                for (uint32_t k = 0; k < 3u; k++) g += (Dp[k * 3u + i] - Dm[k * 3u + i]) * D[k * 3u + j];
                G[a][i * 3u + j] = g / (2.0f * FIT_LM_DANGLE);
            }
    }
    const bins *bn = st->scan;
    // The surface stages' Huber loss reaches FIT_HUBER_FAR caps (footprint_term); the covariance's
    // least squares (finalise) keeps the hard cap.
    float cap = st->ls_cap, lim = st->stage_surface ? FIT_HUBER_FAR * cap : cap;
    footprint_frame f;
    footprint_frame_of(v, &f);
    float half_len = f.half_len, L2 = f.L2;
    ls_select sel;
    ls_select_of(st, st->sub_n / (st->stage_sub ? st->stage_sub : 1u), &sel);
    const bool weighted = st->ls_eps < 1.0f;
    uint32_t rows = 0; // the scan side's points in the least squares (capped ones too: they count in its mean)
    for (uint32_t j = 0; j < sel.n; j += sel.stride) {
        float l[3], ly, lz;
        if (!ls_local(&sel, &f, &ps, bn, sel.idx[j] & ~FIT_LS_IN_FOOT, l, &ly, &lz)) continue;
        // Bend weights at l[0], for the Jacobian only.
        float w1 = l[0] * (l[0] - half_len) / L2, w3 = l[0] * (l[0] + half_len) / L2;
        float r, gy, gz; // the residual (signed for the weighted one) and its gradient in (ly, lz)
        if (weighted) {
            if (sel.listed && (sel.idx[j] & FIT_LS_IN_FOOT)) continue; // footprint_term's band
            r = ls_residual(st, &st->ps, ly, lz, &gy, &gz);
            if (!sel.listed && in_foot_band(hs, foot_lo, foot_hi, foot_y, ly, foot_height(lz, r, gz))) continue;
            rows++;
            if (!(fm_absf(r) < lim)) continue; // capped (constant)
        } else {
            if (in_foot_band(hs, foot_lo, foot_hi, foot_y, ly, lz)) continue;
            rows++;
            uint32_t where;
            float cy, cz;
            r = profile_nearest(&st->ps, ly, lz, lim, &where);
            if (!(r < lim) || !(r > 0.0f)) continue; // capped (constant) or on the profile (no direction)
            profile_near_point(&st->ps, where, ly, lz, &cy, &cz);
            gy = (ly - cy) / r, gz = (lz - cz) / r;
        }
        float ar = fm_absf(r), wt = ar <= cap ? 1.0f : cap / ar; // the surface stages' Huber loss: its IRLS weight
        float w1d = (2.0f * l[0] - half_len) / L2, w3d = (2.0f * l[0] + half_len) / L2;
        float ycd = w1d * v[FIT_C1Y] + w3d * v[FIT_C3Y], zcd = w1d * v[FIT_C1Z] + w3d * v[FIT_C3Z];
        // The cross-curvature's share: lz falls by k ly^2 / 2, so a move of ly by d moves lz by -k ly d.
        float gyk = gy - gz * f.k * ly;
        float J[FIT_PARAMS_MAX];
        for (uint32_t k = 0; k < np; k++) {
            uint32_t p = idx[k];
            float dl[3];
            fit_local_deriv(p, D, G, l, dl);
            if (p <= FIT_RZ) {
                J[k] = gyk * (dl[1] - ycd * dl[0]) + gz * (dl[2] - zcd * dl[0]);
            } else if (p == FIT_H || p == FIT_W) {
                const fit_profile *pf = p == FIT_H ? &st->ps_dh : &st->ps_dw;
                J[k] = (residual_on(st, pf, weighted, ly, lz, lim) - r) / (p == FIT_H ? dh : dw);
            } else if (p == FIT_S) {
                float r_hi = residual_on(st, &st->ps_ds, weighted, ly, lz, lim);
                J[k] = (r_hi - residual_on(st, &st->ps_s0, weighted, ly, lz, lim)) / ds;
            } else if (p == FIT_C1Y) {
                J[k] = -gyk * w1;
            } else if (p == FIT_C1Z) {
                J[k] = -gz * w1;
            } else if (p == FIT_C3Y) {
                J[k] = -gyk * w3;
            } else if (p == FIT_C3Z) {
                J[k] = -gz * w3;
            } else {
                J[k] = 0.0f; // a, len, k: no derivative (fit_lm runs only without them)
            }
        }
        for (uint32_t q = 0; q < np; q++) {
            b[q] += wt * J[q] * r;
            for (uint32_t c = q; c < np; c++) A[q * np + c] += wt * J[q] * J[c];
        }
        if (u) {
            float ju0 = 0.0f, ju1 = 0.0f;
            for (uint32_t q = 0; q < np; q++) ju0 += J[q] * u[q], ju1 += J[q] * u[np + q];
            acc[0] += r * r * ju0 * ju0, acc[1] += r * r * ju1 * ju1, acc[2] += r * r, acc[3] += 1.0f;
        }
    }
    if (st->stage_surface) { // the objective's template side (fit_evaluate); not the final covariance's
        fit_cover_diff df = {need_h ? &st->ps_dh : 0, need_w ? &st->ps_dw : 0, need_s ? &st->ps_ds : 0, need_s ? &st->ps_s0 : 0, dh,
                             dw, ds};
        fit_cover_rows(st, &ps, v, np, idx, D, G, &df, (float)rows, A, b);
        bend_gauge_rows(v, np, idx, (float)rows, A, b);
    }
    for (uint32_t r = 0; r < np; r++)
        for (uint32_t c = 0; c < r; c++) A[r * np + c] = A[c * np + r];
    return CORE_OK;
}

core_err fit_footprint_normal_eq(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t np,
                                 const uint8_t idx[FIT_PARAMS_MAX], float A[FIT_PARAMS_MAX * FIT_PARAMS_MAX],
                                 float b[FIT_PARAMS_MAX]) {
    st->evals++;
    return normal_eq_pass(st, v, np, idx, A, b, 0, 0);
}

core_err fit_footprint_noise_rows(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t np,
                                  const uint8_t idx[FIT_PARAMS_MAX], const float u[2 * FIT_PARAMS_MAX], float acc[4]) {
    float A[FIT_PARAMS_MAX * FIT_PARAMS_MAX], b[FIT_PARAMS_MAX];
    for (uint32_t k = 0; k < 4u; k++) acc[k] = 0.0f;
    return normal_eq_pass(st, v, np, idx, A, b, u, acc);
}

uint32_t fit_profile_segment(const fit_profile *pf, float y) { return profile_segment(pf, y); }

// Height of the profile polyline *pf at y (flat continuation beyond its ends): the profile is a graph
// over y, so a point lies above it (outside the ridge) exactly when its z exceeds this.
float fit_profile_height_at(const fit_profile *pf, float y) {
    uint32_t n = pf->n;
    if (n < 2u) return 0.0f;
    if (y <= pf->y[0]) return pf->z[0];
    if (y >= pf->y[n - 1u]) return pf->z[n - 1u];
    uint32_t k = profile_segment(pf, y);
    float ey = pf->ey[k];
    return ey > 0.0f ? pf->z[k] + (y - pf->y[k]) / ey * pf->ez[k] : pf->z[k];
}

// Scan point i's residual *r as the least squares weighs it (ls_residual, or the signed orthogonal
// distance for isotropic noise), for fit_footprint_residual_stats; *base when it lies on the flat base,
// where the model is exact and r is the noise alone. False when it is not in the least squares.
static bool stats_residual(const fit_state *st, const noise_band *nb, uint32_t i, float *r, bool *base) {
    float l[3], ly = 0.0f, lz = 0.0f, gy, gz, d = nb->cap;
    *r = 0.0f;
    if (st->ls_eps < 1.0f) { // the weighted least squares' band: by the foot's height (foot_height)
        if (footprint_local(&nb->f, nb->ps, st->scan, i, l, &ly, &lz)) {
            float rw = ls_residual(st, &st->ps, ly, lz, &gy, &gz);
            if (!in_foot_band(nb->hs, nb->foot_lo, nb->foot_hi, nb->foot_y, ly, foot_height(lz, rw, gz)))
                *r = rw, d = fm_absf(rw);
        }
    } else if (band_local(st, nb, i, &ly, &lz)) {
        d = profile_distance(st, ly, lz, nb->cap), *r = lz >= fit_profile_height_at(&st->ps, ly) ? d : -d;
    }
    *base = ly <= st->ps.flat_lo || ly >= st->ps.flat_hi;
    return d < nb->cap;
}

core_err fit_footprint_residual_stats(fit_state *st, const float v[FIT_PARAMS_MAX], fit_residual_stats *out) {
    out->n = 0, out->pairs = 0;
    out->ss = 0.0f, out->rho = 0.0f;
    pose ps;
    if (!feasible(st, v, &ps)) return CORE_OK;
    if (!footprint_covers(st, &ps, v)) footprint_gather(st, &ps, v);
    profile_scale(st, v[FIT_H], v[FIT_W], v[FIT_S]);
    noise_band nb;
    noise_band_of(st, &ps, v, &nb);
    float ss = 0.0f, s_pp = 0.0f, s_00 = 0.0f, s_11 = 0.0f;
    uint32_t n = 0, pairs = 0;
    for (uint32_t j = 0; j < st->fp_n; j++) {
        float r, r_q;
        bool base, base_q;
        if (!stats_residual(st, &nb, st->fp_idx[j], &r, &base)) continue;
        ss += r * r;
        n++;
        if (!base) continue;
        // The nearest neighbour in the base plane (a 3D one, or the list's next, would prefer pairs
        // of similar noise: similar heights).
        uint32_t q = noise_partner(st, &ps, j, 1u);
        if (q == UINT32_MAX || !stats_residual(st, &nb, st->fp_idx[q], &r_q, &base_q) || !base_q) continue;
        s_pp += r * r_q, s_00 += r_q * r_q, s_11 += r * r, pairs++;
    }
    out->n = n, out->ss = ss, out->pairs = pairs;
    out->rho = s_00 > 0.0f && s_11 > 0.0f ? s_pp / fm_sqrtf(s_00 * s_11) : 0.0f;
    return CORE_OK;
}

core_err fit_footprint_noise_shape(fit_state *st, const float v[FIT_PARAMS_MAX]) {
    st->ls_eps = 1.0f;
    pose ps;
    if (!feasible(st, v, &ps)) return CORE_OK;
    if (!footprint_covers(st, &ps, v)) footprint_gather(st, &ps, v);
    profile_scale(st, v[FIT_H], v[FIT_W], v[FIT_S]);
    noise_shape(st, &ps, v);
    return CORE_OK;
}

core_err fit_footprint_ms(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t m, float *ms, uint32_t *count) {
    (void)m;
    *ms = -1.0f;
    *count = 0;
    pose ps;
    if (!feasible(st, v, &ps)) return CORE_OK;
    *ms = footprint_term(st, &ps, v, st->sub_n, true, st->ls_cap, count);
    return CORE_OK;
}

void fit_accept_buffer(fit_state *st, uint32_t buf) { st->tcur = buf & 1u; }

core_err fit_evaluate(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t m, uint32_t nsub,
                      float *cost, float *M, uint32_t *buf) {
    st->evals++;
    float M_carried = st->mn.M;
    *cost = FIT_COST_INFEASIBLE;
    *M = FIT_COST_INFEASIBLE;
    *buf = st->tcur;
    pose ps;
    if (!feasible(st, v, &ps)) return CORE_OK;
    if (st->stage_surface && nsub > 0u) {
        // The refinement's objective: least squares of the footprint's orthogonal residuals alone
        // (a Gaussian associated feature); M is not evaluated (the stage's start value is carried),
        // nor is a template sampled (the profile model needs none).
        uint32_t count;
        bool first = st->ls_ref == 0u; // footprint_term takes the stage's point set at its first evaluation
        *cost = footprint_term(st, &ps, v, nsub, true, st->ls_cap, &count);
        *cost += fit_cover_cost(st, &ps, v, first); // two-sided: no template surface grows away from the data
        *cost += bend_gauge2(v);
        *M = M_carried;
        return CORE_OK;
    }
    uint32_t use;
    core_err e = template_for(st, v, m, &use);
    if (e == CORE_ERR_ARG) return CORE_OK; // a shape the sampler refuses (cusp, too bent): infeasible
    if (e != CORE_OK) return e;
    const ridge_template *t = &st->tmpl[use];
    uint32_t mt = t->m < m ? t->m : m;
    geom_apply(&ps, t->x, t->y, t->z, mt, st->wx, st->wy, st->wz);
    float sum = 0.0f;
    for (uint32_t i = 0; i < mt; i++)
        sum += bins_nearest(st->scan, st->wx[i], st->wy[i], st->wz[i], st->r_max, &st->hints[i]);
    float mean = mt ? sum / (float)mt : st->r_max;
    if (!fm_isfinite(mean)) return CORE_OK;
    float c = mean;
    if (nsub > 0u && st->guard_weight > 0.0f) {
        uint32_t count;
        c += st->guard_weight * st->stages[st->stage].guard *
             footprint_term(st, &ps, v, nsub, false, st->r_max, &count);
        c += fm_sqrtf(bend_gauge2(v)); // a mean distance: the gauge in mm
    }
    *M = mean;
    *cost = c;
    *buf = use;
    return CORE_OK;
}
