// Cox-de Boor recurrence on the clamped uniform knot vector (The NURBS Book, algorithms A2.2/A2.3,
// first derivative from the degree-2 basis). Knots are computed, not stored: k_i = clamp(i-3, 0, n-3)
// in span units, so the evaluator needs no table and any n works.
#include "spline.h" // spline_basis
#include "check.h"  // CORE_ASSERT

// Knot i in span units (0 .. n-3).
static float knot_units(uint32_t n, uint32_t i) {
    uint32_t spans = n - 3u;
    if (i < 3u) return 0.0f;
    uint32_t k = i - 3u;
    return (float)(k < spans ? k : spans);
}

float spline_knot(uint32_t n, uint32_t i) {
    CORE_ASSERT(n >= SPLINE_ORDER && i < n + SPLINE_ORDER);
    return knot_units(n, i) / (float)(n - 3u);
}

float spline_greville(uint32_t n, uint32_t i) {
    CORE_ASSERT(n >= SPLINE_ORDER && i < n);
    float s = knot_units(n, i + 1u) + knot_units(n, i + 2u) + knot_units(n, i + 3u);
    return s / (3.0f * (float)(n - 3u));
}

uint32_t spline_basis(uint32_t n, float t, float N[SPLINE_ORDER], float dN[SPLINE_ORDER]) {
    CORE_ASSERT(n >= SPLINE_ORDER);
    const uint32_t spans = n - 3u;
    const float spans_f = (float)spans;
    // A NaN t compares false everywhere: it lands in span 0 with NaN values, never out of bounds.
    float u = t * spans_f;
    u = u > 0.0f ? (u < spans_f ? u : spans_f) : 0.0f;
    uint32_t k = (uint32_t)u; // span [k, k+1] in units; t = 1 belongs to the last span
    if (k >= spans) k = spans - 1u;
    const uint32_t s = k + 3u; // knot index of the span's left end
    float left[SPLINE_ORDER], right[SPLINE_ORDER], N2[3] = {0.0f, 0.0f, 0.0f};
    N[0] = 1.0f;
    for (uint32_t j = 1u; j < SPLINE_ORDER; j++) {
        left[j] = u - knot_units(n, s + 1u - j);
        right[j] = knot_units(n, s + j) - u;
        float saved = 0.0f;
        for (uint32_t r = 0u; r < j; r++) {
            float temp = N[r] / (right[r + 1u] + left[j - r]); // knots of a span never coincide
            N[r] = saved + right[r + 1u] * temp;
            saved = left[j - r] * temp;
        }
        N[j] = saved;
        if (j == 2u) {
            N2[0] = N[0];
            N2[1] = N[1];
            N2[2] = N[2];
        }
    }
    if (dN) {
        // N'_{i,3} = 3 N_{i,2} / (k_{i+3} - k_i) - 3 N_{i+1,2} / (k_{i+4} - k_{i+1}), i = k .. k+3;
        // the degree-2 functions alive here are N_{k+1,2} .. N_{k+3,2} = N2[0..2].
        for (uint32_t r = 0u; r < SPLINE_ORDER; r++) {
            uint32_t i = k + r;
            float d = 0.0f;
            if (r >= 1u) d += N2[r - 1u] / (knot_units(n, i + 3u) - knot_units(n, i));
            if (r <= 2u) d -= N2[r] / (knot_units(n, i + 4u) - knot_units(n, i + 1u));
            dN[r] = 3.0f * d * spans_f; // d/du -> d/dt
        }
    }
    return k;
}

float spline_eval(const float *c, uint32_t n, float t) {
    float N[SPLINE_ORDER];
    uint32_t f = spline_basis(n, t, N, 0);
    return N[0] * c[f] + N[1] * c[f + 1u] + N[2] * c[f + 2u] + N[3] * c[f + 3u];
}

float spline_deriv(const float *c, uint32_t n, float t) {
    float N[SPLINE_ORDER], dN[SPLINE_ORDER];
    uint32_t f = spline_basis(n, t, N, dN);
    return dN[0] * c[f] + dN[1] * c[f + 1u] + dN[2] * c[f + 2u] + dN[3] * c[f + 3u];
}

void spline_uniform_basis(float u, float N[SPLINE_ORDER]) {
    float u2 = u * u, u3 = u2 * u, v = 1.0f - u;
    N[0] = v * v * v / 6.0f;
    N[1] = (3.0f * u3 - 6.0f * u2 + 4.0f) / 6.0f;
    N[2] = (-3.0f * u3 + 3.0f * u2 + 3.0f * u + 1.0f) / 6.0f;
    N[3] = u3 / 6.0f;
}

// Blossom f(t1, t2, t3) of span k's polynomial: three de Boor levels, level j using argument t_j.
static float span_blossom(const float *c, uint32_t n, uint32_t k, const float targ[3]) {
    const uint32_t s = k + 3u; // knot index of the span's left end
    float d[SPLINE_ORDER] = {c[k], c[k + 1u], c[k + 2u], c[k + 3u]};
    for (uint32_t lev = 1u; lev <= 3u; lev++) {
        float x = targ[lev - 1u];
        for (uint32_t j = 3u; j >= lev; j--) { // in place, from the top: d[j-1] still old
            uint32_t i = s - 3u + j;           // control point index of d[j]
            float lo = knot_units(n, i), hi = knot_units(n, i + 4u - lev);
            float a = (x - lo) / (hi - lo);
            d[j] = (1.0f - a) * d[j - 1u] + a * d[j];
        }
    }
    return d[3];
}

void spline_span_bezier(const float *c, uint32_t n, uint32_t k, float b[SPLINE_ORDER]) {
    CORE_ASSERT(n >= SPLINE_ORDER && k + 3u < n);
    const float a = (float)k, e = (float)(k + 1u);
    const float args[SPLINE_ORDER][3] = {{a, a, a}, {a, a, e}, {a, e, e}, {e, e, e}};
    for (uint32_t r = 0u; r < SPLINE_ORDER; r++) b[r] = span_blossom(c, n, k, args[r]);
}
