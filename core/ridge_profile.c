// The ridge's cross-section: its B-spline control points, the contract's h / w measure on them, and
// the ball-tip envelope of a profile polyline (tip compensation). See ridge.h for the contracts.
#include "ridge.h"  // ridge_profile_controls, ridge_profile_weights, ridge_measure, ridge_profile_dilate
#include "spline.h" // spline_basis
#include "fmath.h"  // fm_sqrtf, fm_isfinite, fm_expf
#include <float.h>  // FLT_MAX
#include <stdbool.h> // bool
#include <stddef.h> // NULL

// The profile has 12 control points: the end, three on the base, the shoulder and the crest pair on
// each side. An even count puts the crest in the middle of the central span, where the curve is a
// single cubic: the paper's 11 points put it on a knot, where a cubic B-spline's third derivative
// jumps (its crest is h - a y^2 - b |y|^3, a cosine's h - a y^2 + c y^4), and no table of those could
// take a cosine's crest (the AUTO fit read it h +0.24 %).
// Each table below has six numbers: the five bump points' y over w (outermost first) and the shoulder's
// z over h; the crest pair's z then makes the crest exactly h. How they were chosen (offline, once, by
// tools/derive_profile_tables.py, no part of the build; its `check` reprints the readings below): the
// clamped uniform cubic B-spline of these controls, the target profile sampled at 801 points uniform
// in y over +-1.6 of its FWHM (the gaussian +-2.0, the bead +-1.6 radii), as a height map scans it.
// For a table, the member's scale in h and in w and its base height are fitted by least squares of
// the orthogonal distances to the target (what the fit does); a Nelder-Mead on the table then makes the
// member so fitted READ the target's h and FWHM (ridge_measure), the rms distance second, each y kept
// at or inside the one before (cy non-decreasing).
// - PROFILE_Y_OVER_W / PROFILE_SHOULDER_OVER_H (s = 0), the raised cosine h (1 + cos(pi y / w)) / 2:
//   reads h and w within 1e-5 on every point, rms 2.2e-4 h (the rms-best table reads w +0.09 %); then
//   the y are scaled so that the FWHM is exactly w (measured here: |FWHM / w - 1| < 1e-6 in float).
//   The curve is exactly z = 0 beyond |y| = 1.0108 w (ridge.h). On the points the fit's least squares
//   keeps (the foot band 0.04-0.25 h left out, core/fit_cost.c) it reads w +0.045 %, which the fit
//   shows (cosine w +0.04 .. +0.11 %, tests/test_profile_bias.c); the tool now judges tables so, and the
//   table it derives so (-0.01 .. +0.06 % in the fit) let the AUTO fit lean on a 1 mm step and report
//   it (corpus neg_step/0), so it is not taken.
// - PROFILE_LONG (s = -1), the gaussian of FWHM w: the outermost point kept within 1.66 w (the wings'
//   least width grows with it: ridge_a_over_w_min; the gaussian is 5e-4 of its crest there); reads h
//   and w within 1e-5 on every point (on the fit's points h -0.016 %, w +0.024 %), rms 5.5e-4 h.
// - PROFILE_FULL (s = 1), the semicircle of radius h on the base (FWHM sqrt(3) h), is rational (a
//   NURBS, as the paper's template is): control points 3, 4, 5 (the corner, the shoulder, the crest
//   pair) and their mirrors carry the weights PROFILE_FULL_LN_W (natural logarithms: 0.156, 0.066,
//   0.027; every other point 1). The three base points coincide: a sharp corner at the foot, the
//   shoulder stands almost over it (the wall leaves the base vertically, as a semicircle's does). Table
//   and weights are the member nearest the semicircle everywhere (`derive full`: the least largest
//   distance, both ways): 3.7e-5 of the radius. It reads the dense scan and rows at 0.2 and 0.13 radii,
//   on the foot and at phases 1/4, 1/3, 1/2, within 0.006 % in h and w (rms 1.6e-5 h). The plain
//   B-spline end before it, PROFILE_FULL_PLAIN, could not take the vertical foot: its best member missed
//   the circle by 0.57 % of h near the foot, and the fit read the bead h -0.10 .. -0.16 %, w -0.21 ..
//   +0.18 % with the grid's phase (tests/test_profile_bias.c, now within 0.08 %). That plain end
//   (the worst reading over four scans of the bead, `derive full_plain`) still ends the paths outside
//   a narrow window about s = 1 (bead_share): the rational end only replaces the bead's neighbourhood.
//   Past this end the family goes on to PROFILE_FLAT (s = 2, below): without it a trapezoid's flat
//   top and straight flanks were outside the family (at 90 % of h this end's half width is 0.25 FWHM, a
//   66 deg trapezoid's 0.40), the fullness ran to its bound 1 and the fit's w sat in a flat valley there
//   (corpus bases/12: w_sigma 0.59 mm, w +26 %; with the flat end s 1.49, w +14 %, h +3.4 %).
// - The middle controls are the straight lines' means (the paths are straight from the default to each
//   plain end: PROFILE_LONG, PROFILE_FULL_PLAIN): a table between two tables that keep their y in order
//   keeps them in order too.
#define PROFILE_BUMP_N 5u
static const float PROFILE_Y_OVER_W[PROFILE_BUMP_N] = {1.036724f, 1.03642f, 0.88232f, 0.629119f, 0.192599f};
#define PROFILE_SHOULDER_OVER_H 0.262647f

// The ends of the fullness morph and the middle controls of the paths to them (each table as above).
// Between the default (s = 0) and an end the table follows a quadratic Bezier path through the side's
// *_MID control; on the fuller side the weights go with it (ridge_profile_weights).
#define PROFILE_TABLE_N (PROFILE_BUMP_N + 1u)
static const float PROFILE_FULL[PROFILE_TABLE_N] = {0.577371f, 0.577371f, 0.577371f, 0.575650f, 0.376624f, 0.248801f};
// The plain cubic B-spline bead end before it (the best reading without weights; see above): the end
// of the family's fuller path and the start of the line to the flat end outside the bead's window.
static const float PROFILE_FULL_PLAIN[PROFILE_TABLE_N] = {0.579186f, 0.578943f, 0.578887f, 0.541619f, 0.234763f, 0.509643f};
// The bead end's rational weights of control points 3, 4 and 5 (the corner, the shoulder, the crest
// pair; the mirrored points alike, every other point 1): a NURBS profile, as the paper's template is.
#define PROFILE_WEIGHTED_N 3u
static const float PROFILE_FULL_LN_W[PROFILE_WEIGHTED_N] = {-1.854968f, -2.714818f, -3.601931f};
static const float PROFILE_FULL_MID[PROFILE_TABLE_N] = {0.807955f, 0.807682f, 0.730603f, 0.585369f, 0.213681f, 0.386145f};
static const float PROFILE_LONG[PROFILE_TABLE_N] = {1.653180f, 1.551974f, 1.369719f, 0.729064f, 0.190645f, 0.057967f};
static const float PROFILE_LONG_MID[PROFILE_TABLE_N] = {1.344952f, 1.294197f, 1.126019f, 0.679091f, 0.191622f, 0.160307f};
// PROFILE_FLAT (s = RIDGE_S_MAX = 2), fuller than the bead: a trapezoid of flat top and straight flanks
// each 0.2 of the FWHM wide (66 deg at h / w 0.45), fillets of 0.1 h at its four corners, as the corpus
// draws trapezoids (tools/derive_profile_tables.py derive flat, the y then scaled so that the FWHM is
// w, within 5e-7): the dense trapezoid read within 2e-5 in h and w, rms 8.3e-4 h (flanks 0.1 w wide at
// this end: h +0.46 %, w +0.48 %; 0.3 w: h -0.41 %, w -1.86 %, nearer the bead). Its outermost point
// at 1.103 w leaves flat wings of 0.147 w at the least a (RIDGE_A_OVER_W_MIN). Held at the default's
// 1.0367 w instead (h -0.011 %, w +0.054 %, rms 9.8e-4 h) corpus seed 2026's bases/12 read w +15.6 %
// (> 15 %: inexact; +14.4 % here). Between the bead (s = 1) and it the table runs along the straight
// line from PROFILE_FULL_PLAIN (bead_share says where the rational end adds to it). What the wider range costs (callgrind fit_begin +
// fit_step, before the flat end -> with it): corpus seed 2026 coverage/17 158.6 -> 235.5 M, probe/2
// 114.0 -> 158.9 M, coverage/20 159.0 -> 160.8; seed 7 coverage/14 233.6 -> 233.7, laser/21 130.8 both.
static const float PROFILE_FLAT[PROFILE_TABLE_N] = {1.103028f, 0.617194f, 0.591173f, 0.408129f, 0.383176f, 1.004280f};

// The rational bead end's share of a member at fullness s: 1 at the bead (s = 1), 0 outside the window
// PROFILE_BEAD_WINDOW on either side of it, where the family is the plain B-spline one through
// PROFILE_FULL_PLAIN as it was before the rational end, bit for bit: a cosine's fit (s 0.002-0.005)
// and a trapezoid's (s 1.3-2) take the members they took. Why a narrow window: a fit of a trapezoid
// walks s from 0 past the bead, and the semicircle's vertical foot fits a trapezoid worse than the
// members beside it, so a wide window is a wall the fit's trials stop at (window 0.25: corpus seed
// 2026 probe/29 stopped at s 0.749, bases/12 at 0.95, w +15.6 %, inexact; the rational end on the
// whole path: probe/29 at s 0.17, bases/12 at 0.96, w +16.4 %); at 0.05 both as before. Below the bead
// the share is q^2 (q from 0 at the window's edge to 1 at the bead); above it (1 - q^2)^2 (q from 0 at
// the bead), and the line to the flat end starts at second order there too (profile_morph), so that a
// member just past the bead differs from it only to second order: with a first-order departure the
// fit of a bead scanned along a 0.3 mm grid with a row on its foot stopped at s 1.009 and read w
// -0.17 %, since nothing scans the wall between the foot and 0.6 h there (the foot band is left out
// too) and the first step towards the flat end traded with h and w on the rows left.
// (Still -0.19 % on a 0.5 mm grid over it, three rows a radius; a plateau, the member held at the bead
// over the first half of the window past it, read -0.08 % there but let corpus seed 2026 probe/24's
// fit end elsewhere, w +51 %, inexact.)
#define PROFILE_BEAD_WINDOW 0.05f
static float bead_share(float s) {
    if (!(s > 1.0f - PROFILE_BEAD_WINDOW && s < 1.0f + PROFILE_BEAD_WINDOW)) return 0.0f;
    if (s <= 1.0f) {
        const float q = 1.0f - (1.0f - s) / PROFILE_BEAD_WINDOW;
        return q * q;
    }
    const float q = (s - 1.0f) / PROFILE_BEAD_WINDOW, r = 1.0f - q * q;
    return r * r;
}

// Entry k of the morphed table at fullness s (s != 0): the quadratic Bezier from the default table
// through the side's middle control to its end (the fuller side's: PROFILE_FULL_PLAIN); past it (s > 1)
// the straight line on to the flat end; near the bead the rational end's share of the difference.
static float profile_morph(float s, uint32_t k) {
    float v;
    if (s > 1.0f) { // past the bead: the straight line to the flat end
        float t = fm_minf(s - 1.0f, 1.0f);
        if (t < PROFILE_BEAD_WINDOW) { // in the window: leaves the bead at second order, t(s) C1 at its edge
            const float q = t / PROFILE_BEAD_WINDOW;
            t = PROFILE_BEAD_WINDOW * q * q * (2.0f - q);
        }
        v = (1.0f - t) * PROFILE_FULL_PLAIN[k] + t * PROFILE_FLAT[k];
    } else {
        const float *mid = s < 0.0f ? PROFILE_LONG_MID : PROFILE_FULL_MID;
        const float *end = s < 0.0f ? PROFILE_LONG : PROFILE_FULL_PLAIN;
        const float t = fm_minf(fm_absf(s), 1.0f), u = 1.0f - t;
        const float base = k < PROFILE_BUMP_N ? PROFILE_Y_OVER_W[k] : PROFILE_SHOULDER_OVER_H;
        v = u * u * base + 2.0f * t * u * mid[k] + t * t * end[k];
    }
    const float share = bead_share(s);
    if (share > 0.0f) v += share * (PROFILE_FULL[k] - PROFILE_FULL_PLAIN[k]);
    return v;
}

void ridge_profile_controls(float h, float w, float a, float cy[RIDGE_PROFILE_CPS],
                            float cz[RIDGE_PROFILE_CPS]) {
    ridge_profile_controls_full(h, w, a, 0.0f, cy, cz);
}

bool ridge_profile_weights(float s, float cw[RIDGE_PROFILE_CPS]) {
    for (uint32_t i = 0u; i < RIDGE_PROFILE_CPS; i++) cw[i] = 1.0f;
    const float share = bead_share(s);
    if (!(share > 0.0f)) return false;
    // The bead's weights to the power of its share (geometric: at weights on the straight line from 1 the
    // fit's least squares on a bead flattened out over s = 0.9 .. 0.98, a shelf on which a fit coming
    // from s = 0 stopped, h -0.6 %).
    for (uint32_t k = 0u; k < PROFILE_WEIGHTED_N; k++) {
        float v = fm_expf(share * PROFILE_FULL_LN_W[k]);
        cw[3u + k] = v;
        cw[RIDGE_PROFILE_CPS - 4u - k] = v;
    }
    return true;
}

void ridge_profile_controls_full(float h, float w, float a, float s, float cy[RIDGE_PROFILE_CPS],
                                 float cz[RIDGE_PROFILE_CPS]) {
    const uint32_t last = RIDGE_PROFILE_CPS - 1u; // 11
    cy[0] = -0.5f * a;
    cy[last] = 0.5f * a;
    cz[0] = 0.0f;
    cz[last] = 0.0f;
    for (uint32_t i = 0u; i < PROFILE_BUMP_N; i++) {
        // s == 0 takes the cosine-like table as it is (bit-identical to the shape before the morph).
        float yw = s == 0.0f ? PROFILE_Y_OVER_W[i] : profile_morph(s, i);
        cy[1u + i] = -w * yw;
        cy[last - 1u - i] = w * yw;
        cz[1u + i] = 0.0f;
        cz[last - 1u - i] = 0.0f;
    }
    // Shoulders (points 4 and 7), then the crest pair's value that puts the curve at the middle of
    // the central span exactly at h: z(1/2) = (z4 + 23 z5 + 23 z6 + z7) / 48 (uniform interior span).
    // Weighted (ridge_profile_weights): z(1/2) = (w4 z4 + 23 w5 z5 + 23 w6 z6 + w7 z7) / (w4 + 23 w5 + 23 w6 + w7).
    float zs = (s == 0.0f ? PROFILE_SHOULDER_OVER_H : profile_morph(s, PROFILE_BUMP_N)) * h;
    float zc = (48.0f * h - 2.0f * zs) / 46.0f;
    float cw[RIDGE_PROFILE_CPS];
    if (bead_share(s) > 0.0f && ridge_profile_weights(s, cw))
        zc = (h * (2.0f * cw[4] + 46.0f * cw[5]) - 2.0f * cw[4] * zs) / (46.0f * cw[5]);
    cz[4] = zs;
    cz[last - 4u] = zs;
    cz[5] = zc;
    cz[last - 5u] = zc;
}

float ridge_a_over_w_min(float s) {
    if (!(s < 0.0f)) return RIDGE_A_OVER_W_MIN;
    return RIDGE_A_OVER_W_MIN * fm_maxf(1.0f, profile_morph(s, 0u) / PROFILE_Y_OVER_W[0]);
}

_Static_assert(RIDGE_PROFILE_CPS == 12u, "the profile layout above is written for 12 control points");

void ridge_profile_point(const float cy[RIDGE_PROFILE_CPS], const float cz[RIDGE_PROFILE_CPS],
                         const float *cw, float t, float *y, float *z) {
    float N[SPLINE_ORDER];
    uint32_t f = spline_basis(RIDGE_PROFILE_CPS, t, N, 0);
    if (cw) { // rational: the weighted basis, normalised
        float d = 0.0f;
        for (uint32_t r = 0u; r < SPLINE_ORDER; r++) N[r] *= cw[f + r], d += N[r];
        for (uint32_t r = 0u; r < SPLINE_ORDER; r++) N[r] /= d;
    }
    *y = N[0] * cy[f] + N[1] * cy[f + 1u] + N[2] * cy[f + 2u] + N[3] * cy[f + 3u];
    *z = N[0] * cz[f] + N[1] * cz[f + 1u] + N[2] * cz[f + 2u] + N[3] * cz[f + 3u];
}

// Samples of the curve the measure scans before refining (per span: the crest and the half-height
// crossings are bracketed between neighbouring samples), and the refinement steps (each bisection
// halves the bracket, 1/64 * 2^-30 is below float resolution of t).
#define MEASURE_COARSE (16u * (RIDGE_PROFILE_CPS - 3u))
#define MEASURE_REFINE_STEPS 30u

static float profile_z(const float *cy, const float *cz, const float *cw, float t) {
    float y, z;
    ridge_profile_point(cy, cz, cw, t, &y, &z);
    return z;
}

// Bisection for sign * (z(t) - level) changing from < 0 at lo to >= 0 at hi.
static float bisect_level(const float *cy, const float *cz, const float *cw, float lo, float hi, float level, float sign) {
    for (uint32_t it = 0u; it < MEASURE_REFINE_STEPS; it++) {
        float m = 0.5f * (lo + hi);
        if (sign * (profile_z(cy, cz, cw, m) - level) < 0.0f) lo = m;
        else hi = m;
    }
    return 0.5f * (lo + hi);
}

// ridge_measure_controls on the rational curve of weights cw (NULL: the plain B-spline).
static core_err measure_weighted(const float *cy, const float *cz, const float *cw, float *h_out, float *w_out) {
    for (uint32_t i = 0u; i < RIDGE_PROFILE_CPS; i++)
        if (!fm_isfinite(cy[i]) || !fm_isfinite(cz[i])) return CORE_ERR_NAN;
    const float base = 0.5f * (cz[0] + cz[RIDGE_PROFILE_CPS - 1u]);
    // Coarse scan for the sample farthest from the base; its sign says ridge or groove.
    uint32_t j_best = 0u;
    float dev_best = 0.0f;
    for (uint32_t j = 0u; j <= MEASURE_COARSE; j++) {
        float d = profile_z(cy, cz, cw, (float)j / (float)MEASURE_COARSE) - base;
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
    float f1 = sign * profile_z(cy, cz, cw, t1), f2 = sign * profile_z(cy, cz, cw, t2);
    for (uint32_t it = 0u; it < 2u * MEASURE_REFINE_STEPS; it++) {
        if (f1 < f2) { // the maximum of f lies in [t1, hi]
            lo = t1;
            t1 = t2;
            f1 = f2;
            t2 = hi - g * (hi - lo);
            f2 = sign * profile_z(cy, cz, cw, t2);
        } else {
            hi = t2;
            t2 = t1;
            f2 = f1;
            t1 = lo + g * (hi - lo);
            f1 = sign * profile_z(cy, cz, cw, t1);
        }
    }
    float t_crest = 0.5f * (lo + hi);
    float h = profile_z(cy, cz, cw, t_crest) - base;
    if (fm_absf(h) < fm_absf(dev_best)) h = dev_best; // the refinement may not lose the sample's height
    if (h == 0.0f) return CORE_ERR_DEGENERATE;
    const float level = base + 0.5f * h;
    // Half-height crossings: walk out from the crest sample to the first sample below half height.
    uint32_t jl = j_best, jr = j_best;
    while (jl > 0u && sign * (profile_z(cy, cz, cw, (float)jl * step) - level) >= 0.0f) jl--;
    while (jr < MEASURE_COARSE && sign * (profile_z(cy, cz, cw, (float)jr * step) - level) >= 0.0f) jr++;
    if (sign * (profile_z(cy, cz, cw, (float)jl * step) - level) >= 0.0f ||
        sign * (profile_z(cy, cz, cw, (float)jr * step) - level) >= 0.0f)
        return CORE_ERR_DEGENERATE;
    float tl = bisect_level(cy, cz, cw, (float)jl * step, (float)(jl + 1u) * step, level, sign);
    // Right side: z falls through the level going right, so bisect with the roles swapped.
    float tr = bisect_level(cy, cz, cw, (float)jr * step, (float)(jr - 1u) * step, level, sign);
    float yl, yr, z;
    ridge_profile_point(cy, cz, cw, tl, &yl, &z);
    ridge_profile_point(cy, cz, cw, tr, &yr, &z);
    *h_out = h;
    *w_out = yr - yl;
    return CORE_OK;
}

core_err ridge_measure_controls(const float cy[RIDGE_PROFILE_CPS], const float cz[RIDGE_PROFILE_CPS],
                                float *h_out, float *w_out) {
    if (!cy || !cz || !h_out || !w_out) return CORE_ERR_ARG;
    return measure_weighted(cy, cz, NULL, h_out, w_out);
}

core_err ridge_measure(const ridge_shape *s, float *h_out, float *w_out) {
    if (!s || !h_out || !w_out) return CORE_ERR_ARG;
    if (!fm_isfinite(s->h) || !fm_isfinite(s->w)) return CORE_ERR_NAN;
    if (!(s->w > 0.0f)) return CORE_ERR_ARG;
    if (s->h == 0.0f) return CORE_ERR_DEGENERATE;
    float cy[RIDGE_PROFILE_CPS], cz[RIDGE_PROFILE_CPS];
    // The bump does not depend on a (only the flat wings do): measure with the narrowest legal a.
    ridge_profile_controls_full(s->h, s->w, ridge_a_over_w_min(s->s) * s->w, s->s, cy, cz);
    float cw[RIDGE_PROFILE_CPS];
    return measure_weighted(cy, cz, ridge_profile_weights(s->s, cw) ? cw : NULL, h_out, w_out);
}

// The ball-centre envelope is max(V, S): V(y) the upper envelope of the vertices' semicircles
// f_i(y) = pz_i + sqrt(r^2 - (y - py_i)^2) on |y - py_i| <= r, S(y) the highest segment offset line
// (segment moved by r along its upward normal) over y. The f_i are translates of one strictly concave
// function, so f_j - f_i (py_i < py_j) strictly increases where both exist: any two cross at most once
// and the later one wins to the right of the crossing (pseudo-lines). Their upper envelope is then
// built like a convex hull, in one pass over the vertices with a stack (each vertex pushed and popped
// at most once), and read at the sorted output abscissae with one forward cursor. Each segment's offset
// line covers an interval of width ey, so it is scattered onto the few outputs inside it (found by a
// cursor that moves little from one segment to the next). About O(n) instead of O(n * vertices within r).

// The vertex i's semicircle at y; -FLT_MAX outside its reach [py_i - r, py_i + r] (tested as written,
// so a y rounded onto the reach's end counts as inside).
static float disc_top(const float *py, const float *pz, uint32_t i, float r, float y) {
    if (!(py[i] >= y - r && py[i] <= y + r)) return -FLT_MAX;
    float dy = y - py[i];
    return pz[i] + fm_sqrtf(fm_maxf(0.0f, r * r - dy * dy));
}

// Bisection steps for a crossing the closed form misses (rounding): 2^-40 of the overlap.
#define DISC_CROSS_BISECT 40u

// Where f_j starts to beat f_i (py_i < py_j): the overlap's start when j is above i there, its end
// when i is still above at the end (or the reaches do not overlap), else their crossing inside.
static float disc_cross(const float *py, const float *pz, uint32_t i, uint32_t j, float r) {
    const float lo = py[j] - r, hi = py[i] + r;
    if (!(lo < hi)) return hi; // reaches only touch (or there is a gap): j takes over where i ends
    if (pz[j] >= disc_top(py, pz, i, r, lo)) return lo;
    if (disc_top(py, pz, j, r, hi) < pz[i]) return hi;
    // Equal circles meet on the bisector; the crossing of the upper halves is the upper meeting point.
    float dy = py[j] - py[i], dz = pz[j] - pz[i], d2 = dy * dy + dz * dz;
    float q = r * r - 0.25f * d2;
    if (q > 0.0f && d2 > 0.0f) {
        float k = fm_sqrtf(q / d2);
        return fm_clampf(0.5f * (py[i] + py[j]) - k * dz, lo, hi);
    }
    float a = lo, b = hi; // j below at a, above at b
    for (uint32_t it = 0u; it < DISC_CROSS_BISECT; it++) {
        float m = 0.5f * (a + b);
        if (disc_top(py, pz, j, r, m) >= disc_top(py, pz, i, r, m)) b = m;
        else a = m;
    }
    return b;
}

// V at the n_out sorted abscissae oy into oz: stack envelope of the vertices' semicircles. stk / brk:
// scratch of n entries (envelope function indices and the abscissae where each starts).
static void vertex_envelope(const float *py, const float *pz, uint32_t n, float r, const float *oy, float *oz,
                            uint32_t n_out, uint32_t *stk, float *brk) {
    uint32_t top = 0u; // entries on the stack
    for (uint32_t j = 0u; j < n; j++) {
        float x = -FLT_MAX;
        bool skip = false;
        while (top > 0u) { // pops at most n in all
            uint32_t i = stk[top - 1u];
            if (py[i] == py[j]) { // same centre: the higher one dominates everywhere
                if (pz[j] <= pz[i]) {
                    skip = true;
                    break;
                }
                top--;
                continue;
            }
            x = disc_cross(py, pz, i, j, r);
            if (x <= brk[top - 1u]) {
                top--;
                x = -FLT_MAX;
                continue;
            }
            break;
        }
        if (skip) continue;
        stk[top] = j;
        brk[top] = top == 0u ? -FLT_MAX : x;
        top++;
    }
    uint32_t k = 0u;
    for (uint32_t o = 0u; o < n_out; o++) {
        float y = oy[o];
        while (k + 1u < top && brk[k + 1u] <= y) k++;
        // Neighbouring pieces too: a breakpoint rounded across y costs nothing then.
        float best = disc_top(py, pz, stk[k], r, y);
        if (k > 0u) best = fm_maxf(best, disc_top(py, pz, stk[k - 1u], r, y));
        if (k + 1u < top) best = fm_maxf(best, disc_top(py, pz, stk[k + 1u], r, y));
        oz[o] = best;
    }
}

// Upward unit normal of segment j (false for a vertical or empty one: its top is a vertex term).
static bool segment_normal(const float *py, const float *pz, uint32_t j, float *ny, float *nz) {
    float ey = py[j + 1u] - py[j], ez = pz[j + 1u] - pz[j];
    float len = fm_sqrtf(ey * ey + ez * ez);
    if (!(len > 0.0f)) return false;
    *ny = -ez / len, *nz = ey / len;
    return ey > 0.0f;
}

core_err ridge_profile_dilate(const float *py, const float *pz, uint32_t n, float r, int minus_r,
                              float *oy, float *oz, uint32_t out_max, uint32_t *n_out) {
    if (!py || !pz || !oy || !oz || !n_out) return CORE_ERR_ARG;
    if (!fm_isfinite(r)) return CORE_ERR_NAN;
    if (n < 2u || r < 0.0f || out_max < n) return CORE_ERR_ARG;
    if (n > RIDGE_PROFILE_SAMPLES_MAX) return CORE_ERR_CAPACITY;
    for (uint32_t i = 0u; i < n; i++) {
        if (!fm_isfinite(py[i]) || !fm_isfinite(pz[i])) return CORE_ERR_NAN;
        if (i > 0u && py[i] < py[i - 1u]) return CORE_ERR_ARG;
    }
    const float y0 = py[0], y1 = py[n - 1u];
    const float eps = 1e-6f * (y1 - y0);
    const float sub = minus_r ? r : 0.0f;
    // Output abscissae: the ends and each inner vertex's offset point (vertex + r * mean normal).
    uint32_t k = 0u;
    oy[k++] = y0;
    float ny0 = 0.0f, nz0 = 0.0f, ny1, nz1;
    bool has0 = segment_normal(py, pz, 0u, &ny0, &nz0) || (ny0 != 0.0f || nz0 != 0.0f);
    for (uint32_t i = 1u; i + 1u < n; i++) {
        ny1 = 0.0f, nz1 = 0.0f;
        bool has1 = segment_normal(py, pz, i, &ny1, &nz1) || (ny1 != 0.0f || nz1 != 0.0f);
        float ny = (has0 ? ny0 : 0.0f) + (has1 ? ny1 : 0.0f), nz = (has0 ? nz0 : 0.0f) + (has1 ? nz1 : 0.0f);
        ny0 = ny1, nz0 = nz1, has0 = has1;
        float nl = fm_sqrtf(ny * ny + nz * nz);
        float q = nl > 0.0f ? py[i] + r * ny / nl : py[i];
        if (q <= oy[k - 1u] + eps || q >= y1 - eps) continue; // folded back (swallowtail) or past the end
        oy[k++] = q;
    }
    oy[k++] = y1;
    // V at every output, then the flat continuation at the ends, then the segments' offset lines.
    uint32_t stk[RIDGE_PROFILE_SAMPLES_MAX];
    float brk[RIDGE_PROFILE_SAMPLES_MAX];
    vertex_envelope(py, pz, n, r, oy, oz, k, stk, brk);
    oz[0] = fm_maxf(oz[0], pz[0] + r);
    oz[k - 1u] = fm_maxf(oz[k - 1u], pz[n - 1u] + r);
    uint32_t o0 = 0u; // first output at or right of the segment's offset start: moves little between segments
    for (uint32_t j = 0u; j + 1u < n; j++) {
        float ny, nz;
        if (!segment_normal(py, pz, j, &ny, &nz)) continue;
        float ey = py[j + 1u] - py[j], ez = pz[j + 1u] - pz[j];
        float ya = py[j] + r * ny, yb = py[j + 1u] + r * ny;
        for (uint32_t s = 0u; s < k && o0 > 0u && oy[o0 - 1u] >= ya; s++) o0--;
        for (uint32_t s = 0u; s < k && o0 < k && oy[o0] < ya; s++) o0++;
        for (uint32_t o = o0; o < k && oy[o] <= yb; o++)
            oz[o] = fm_maxf(oz[o], pz[j] + r * nz + (oy[o] - ya) / ey * ez);
    }
    for (uint32_t o = 0u; o < k; o++) oz[o] -= sub;
    *n_out = k;
    return CORE_OK;
}
