// Cubic B-splines on clamped uniform knots, the form of the paper's template (section 5.2): n
// control points over the parameter t in [0, 1], knots 0,0,0,0, 1/(n-3), 2/(n-3), .., 1,1,1,1, so
// the curve starts at the first control point and ends at the last, tangent to the control polygon.
// Pure functions: no state, bounded loops (degree 3), float only.
#ifndef CORE_SPLINE_H
#define CORE_SPLINE_H

#include <stdint.h> // uint32_t

#define SPLINE_ORDER 4u // cubic: 4 control points act on any t

// Knot i (0 <= i < n + 4) of the clamped uniform knot vector of n >= 4 control points.
float spline_knot(uint32_t n, uint32_t i);

// Greville abscissa of control point i: the mean of knots i+1..i+3. Control points placed at
// P_i = f(greville(i)) reproduce any straight line f exactly (linear precision).
float spline_greville(uint32_t n, uint32_t i);

// The four basis functions that are non-zero at t (clamped to [0, 1]), and optionally (dN not NULL)
// their derivatives d/dt. Returns the index of the first of the four control points they weight:
// C(t) = sum_{r<4} N[r] * P[first + r]. The N sum to 1 (partition of unity), the dN to 0.
// n >= 4 (a programmer error otherwise: CORE_ASSERT).
uint32_t spline_basis(uint32_t n, float t, float N[SPLINE_ORDER], float dN[SPLINE_ORDER]);

// One coordinate of the curve with control values c[0..n-1] at t, and its derivative d/dt.
float spline_eval(const float *c, uint32_t n, float t);
float spline_deriv(const float *c, uint32_t n, float t);

// Bezier control points b[0..3] of span k (0 <= k < n - 3, t in [k, k+1] / (n - 3)) by blossoming
// (de Boor's algorithm with the span's end knots as arguments): on that span the curve is
// sum_r B_r,3(u) b[r], u = t (n - 3) - k in [0, 1]. Convex combinations only: accurate to rounding.
void spline_span_bezier(const float *c, uint32_t n, uint32_t k, float b[SPLINE_ORDER]);

// The uniform (unclamped) cubic B-spline segment's blending functions at local u in [0, 1]:
// (1-u)^3/6, (3u^3 - 6u^2 + 4)/6, (-3u^3 + 3u^2 + 3u + 1)/6, u^3/6. The interior spans of a clamped
// uniform spline (away from its first and last three knots) are exactly this.
void spline_uniform_basis(float u, float N[SPLINE_ORDER]);

#endif
