// The ridge's cross-section: its B-spline control points, the contract's h / w measure on them, and
// the ball-tip envelope of a profile polyline (tip compensation). See ridge.h for the contracts.
#include "ridge.h"  // ridge_profile_controls, ridge_measure, ridge_profile_dilate
#include "spline.h" // spline_basis
#include "fmath.h"  // fm_sqrtf, fm_isfinite
#include <float.h>  // FLT_MAX

// Bump control points as multiples of w (outermost first), and the shoulder height as a fraction of
// h. Chosen (once, offline, by a least-squares fit) so the curve stays within 0.36% of h of the
// cosine bump h (1 + cos(pi y / w)) / 2, then scaled so that the FWHM is exactly w: with the y of
// these points fixed multiples of w and the z multiples of h, the bump is one shape scaled by w and h,
// so the calibration holds for every w and h (measured here: |FWHM / w - 1| < 1e-6 in float).
static const float PROFILE_Y_OVER_W[4] = {1.077872607f, 1.047931701f, 0.898227172f, 0.643729473f};
#define PROFILE_SHOULDER_OVER_H 0.214f

void ridge_profile_controls(float h, float w, float a, float cy[RIDGE_PROFILE_CPS],
                            float cz[RIDGE_PROFILE_CPS]) {
    const uint32_t mid = RIDGE_PROFILE_CPS / 2u; // 5
    cy[0] = -0.5f * a;
    cy[RIDGE_PROFILE_CPS - 1u] = 0.5f * a;
    cz[0] = 0.0f;
    cz[RIDGE_PROFILE_CPS - 1u] = 0.0f;
    for (uint32_t i = 0u; i < 4u; i++) {
        cy[1u + i] = -w * PROFILE_Y_OVER_W[i];
        cy[RIDGE_PROFILE_CPS - 2u - i] = w * PROFILE_Y_OVER_W[i];
        cz[1u + i] = 0.0f;
        cz[RIDGE_PROFILE_CPS - 2u - i] = 0.0f;
    }
    // Shoulders, then the centre value that puts the curve at the middle knot exactly at h:
    // z(1/2) = (z4 + 4 z5 + z6) / 6 (uniform interior basis 1/6, 4/6, 1/6).
    float zs = PROFILE_SHOULDER_OVER_H * h;
    cz[mid - 1u] = zs;
    cz[mid + 1u] = zs;
    cz[mid] = (6.0f * h - 2.0f * zs) / 4.0f;
    cy[mid] = 0.0f;
}

_Static_assert(RIDGE_PROFILE_CPS == 11u, "the profile layout above is written for 11 control points");

// Curve point of the profile at t.
static void profile_eval(const float *cy, const float *cz, float t, float *y, float *z) {
    float N[SPLINE_ORDER];
    uint32_t f = spline_basis(RIDGE_PROFILE_CPS, t, N, 0);
    *y = N[0] * cy[f] + N[1] * cy[f + 1u] + N[2] * cy[f + 2u] + N[3] * cy[f + 3u];
    *z = N[0] * cz[f] + N[1] * cz[f + 1u] + N[2] * cz[f + 2u] + N[3] * cz[f + 3u];
}

// Samples of the curve the measure scans before refining (per span: the crest and the half-height
// crossings are bracketed between neighbouring samples), and the refinement steps (each bisection
// halves the bracket, 1/64 * 2^-30 is below float resolution of t).
#define MEASURE_COARSE (16u * (RIDGE_PROFILE_CPS - 3u))
#define MEASURE_REFINE_STEPS 30u

static float profile_z(const float *cy, const float *cz, float t) {
    float y, z;
    profile_eval(cy, cz, t, &y, &z);
    return z;
}

// Bisection for sign * (z(t) - level) changing from < 0 at lo to >= 0 at hi.
static float bisect_level(const float *cy, const float *cz, float lo, float hi, float level, float sign) {
    for (uint32_t it = 0u; it < MEASURE_REFINE_STEPS; it++) {
        float m = 0.5f * (lo + hi);
        if (sign * (profile_z(cy, cz, m) - level) < 0.0f) lo = m;
        else hi = m;
    }
    return 0.5f * (lo + hi);
}

core_err ridge_measure_controls(const float cy[RIDGE_PROFILE_CPS], const float cz[RIDGE_PROFILE_CPS],
                                float *h_out, float *w_out) {
    if (!cy || !cz || !h_out || !w_out) return CORE_ERR_ARG;
    for (uint32_t i = 0u; i < RIDGE_PROFILE_CPS; i++)
        if (!fm_isfinite(cy[i]) || !fm_isfinite(cz[i])) return CORE_ERR_NAN;
    const float base = 0.5f * (cz[0] + cz[RIDGE_PROFILE_CPS - 1u]);
    // Coarse scan for the sample farthest from the base; its sign says ridge or groove.
    uint32_t j_best = 0u;
    float dev_best = 0.0f;
    for (uint32_t j = 0u; j <= MEASURE_COARSE; j++) {
        float d = profile_z(cy, cz, (float)j / (float)MEASURE_COARSE) - base;
        if (fm_absf(d) > fm_absf(dev_best)) {
            dev_best = d;
            j_best = j;
        }
    }
    if (dev_best == 0.0f) return CORE_ERR_DEGENERATE;
    const float sign = dev_best > 0.0f ? 1.0f : -1.0f;
    // Golden-section refinement of the extreme inside the neighbouring samples.
    const float step = 1.0f / (float)MEASURE_COARSE;
    float lo = fm_maxf(0.0f, (float)j_best * step - step), hi = fm_minf(1.0f, (float)j_best * step + step);
    const float g = 0.381966011f;
    float t1 = lo + g * (hi - lo), t2 = hi - g * (hi - lo);
    float f1 = sign * profile_z(cy, cz, t1), f2 = sign * profile_z(cy, cz, t2);
    for (uint32_t it = 0u; it < 2u * MEASURE_REFINE_STEPS; it++) {
        if (f1 < f2) { // the maximum of f lies in [t1, hi]
            lo = t1;
            t1 = t2;
            f1 = f2;
            t2 = hi - g * (hi - lo);
            f2 = sign * profile_z(cy, cz, t2);
        } else {
            hi = t2;
            t2 = t1;
            f2 = f1;
            t1 = lo + g * (hi - lo);
            f1 = sign * profile_z(cy, cz, t1);
        }
    }
    float t_crest = 0.5f * (lo + hi);
    float h = profile_z(cy, cz, t_crest) - base;
    if (fm_absf(h) < fm_absf(dev_best)) h = dev_best; // the refinement may not lose the sample's height
    if (h == 0.0f) return CORE_ERR_DEGENERATE;
    const float level = base + 0.5f * h;
    // Half-height crossings: walk out from the crest sample to the first sample below half height.
    uint32_t jl = j_best, jr = j_best;
    while (jl > 0u && sign * (profile_z(cy, cz, (float)jl * step) - level) >= 0.0f) jl--;
    while (jr < MEASURE_COARSE && sign * (profile_z(cy, cz, (float)jr * step) - level) >= 0.0f) jr++;
    if (sign * (profile_z(cy, cz, (float)jl * step) - level) >= 0.0f ||
        sign * (profile_z(cy, cz, (float)jr * step) - level) >= 0.0f)
        return CORE_ERR_DEGENERATE;
    float tl = bisect_level(cy, cz, (float)jl * step, (float)(jl + 1u) * step, level, sign);
    // Right side: z falls through the level going right, so bisect with the roles swapped.
    float tr = bisect_level(cy, cz, (float)jr * step, (float)(jr - 1u) * step, level, sign);
    float yl, yr, z;
    profile_eval(cy, cz, tl, &yl, &z);
    profile_eval(cy, cz, tr, &yr, &z);
    *h_out = h;
    *w_out = yr - yl;
    return CORE_OK;
}

core_err ridge_measure(const ridge_shape *s, float *h_out, float *w_out) {
    if (!s || !h_out || !w_out) return CORE_ERR_ARG;
    if (!fm_isfinite(s->h) || !fm_isfinite(s->w)) return CORE_ERR_NAN;
    if (!(s->w > 0.0f)) return CORE_ERR_ARG;
    if (s->h == 0.0f) return CORE_ERR_DEGENERATE;
    float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
    // The bump does not depend on a (only the flat wings do): measure with the narrowest legal a.
    ridge_profile_controls(s->h, s->w, RIDGE_A_OVER_W_MIN * s->w, cy, cz);
    return ridge_measure_controls(cy, cz, h_out, w_out);
}

// First index i with py[i] >= y (n if none), by bisection (py non-decreasing).
static uint32_t lower_bound(const float *py, uint32_t n, float y) {
    uint32_t lo = 0u, hi = n;
    while (lo < hi) { // halves each pass: at most 32 passes
        uint32_t mid = lo + (hi - lo) / 2u;
        if (py[mid] < y) lo = mid + 1u;
        else hi = mid;
    }
    return lo;
}

// z_env(y) for one y: the highest ball centre over the vertices and over the segments' offset lines
// within reach (the top of the union of capsules), plus the flat continuation beyond the ends.
static float envelope_at(const float *py, const float *pz, uint32_t n, float r, float y) {
    float best = -FLT_MAX;
    if (y <= py[0]) best = pz[0] + r;
    if (y >= py[n - 1u]) best = fm_maxf(best, pz[n - 1u] + r);
    const uint32_t lo = lower_bound(py, n, y - r);
    for (uint32_t i = lo; i < n && py[i] <= y + r; i++) {
        float dy = y - py[i];
        best = fm_maxf(best, pz[i] + fm_sqrtf(fm_maxf(0.0f, r * r - dy * dy)));
    }
    for (uint32_t j = lo > 0u ? lo - 1u : 0u; j + 1u < n && py[j] <= y + r; j++) {
        float ey = py[j + 1u] - py[j], ez = pz[j + 1u] - pz[j];
        float len = fm_sqrtf(ey * ey + ez * ez);
        if (!(ey > 0.0f) || !(len > 0.0f)) continue; // vertical: its top is a vertex term
        float ny = -ez / len, nz = ey / len;           // upward unit normal
        float ya = py[j] + r * ny, yb = py[j + 1u] + r * ny;
        if (y < ya || y > yb) continue;
        float f = (y - ya) / ey;
        best = fm_maxf(best, pz[j] + r * nz + f * ez);
    }
    return best;
}

core_err ridge_profile_dilate(const float *py, const float *pz, uint32_t n, float r, int minus_r,
                              float *oy, float *oz, uint32_t out_max, uint32_t *n_out) {
    if (!py || !pz || !oy || !oz || !n_out) return CORE_ERR_ARG;
    if (!fm_isfinite(r)) return CORE_ERR_NAN;
    if (n < 2u || r < 0.0f || out_max < n) return CORE_ERR_ARG;
    for (uint32_t i = 0u; i < n; i++) {
        if (!fm_isfinite(py[i]) || !fm_isfinite(pz[i])) return CORE_ERR_NAN;
        if (i > 0u && py[i] < py[i - 1u]) return CORE_ERR_ARG;
    }
    const float y0 = py[0], y1 = py[n - 1u];
    const float eps = 1e-6f * (y1 - y0);
    const float sub = minus_r ? r : 0.0f;
    uint32_t k = 0u;
    oy[k] = y0;
    oz[k] = envelope_at(py, pz, n, r, y0) - sub;
    k++;
    for (uint32_t i = 1u; i + 1u < n; i++) {
        // Vertex normal: mean of the two segments' upward unit normals.
        float ny = 0.0f, nz = 0.0f;
        for (uint32_t side = 0u; side < 2u; side++) {
            uint32_t a = i - 1u + side;
            float ey = py[a + 1u] - py[a], ez = pz[a + 1u] - pz[a];
            float len = fm_sqrtf(ey * ey + ez * ez);
            if (len > 0.0f) {
                ny -= ez / len;
                nz += ey / len;
            }
        }
        float nl = fm_sqrtf(ny * ny + nz * nz);
        float q = nl > 0.0f ? py[i] + r * ny / nl : py[i];
        if (q <= oy[k - 1u] + eps || q >= y1 - eps) continue; // folded back (swallowtail) or past the end
        oy[k] = q;
        oz[k] = envelope_at(py, pz, n, r, q) - sub;
        k++;
    }
    oy[k] = y1;
    oz[k] = envelope_at(py, pz, n, r, y1) - sub;
    k++;
    *n_out = k;
    return CORE_OK;
}
