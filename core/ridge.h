// The ridge template T(p) of the paper's section 5.2: a profile of RIDGE_PROFILE_CPS cubic B-spline
// control points in the plane across the ridge (set by height h, width w and total width a), swept
// through RIDGE_ROWS rows of control points in planes perpendicular to a trajectory through c1, c2, c3,
// evaluated as the tensor-product B-spline surface and sampled into m points by area (each point also
// carries its area weight). Local frame: x along the ridge, y across, z from the base towards the crest;
// the base surface is z = 0 and the default straight trajectory runs from (-len/2,0,0) through the
// origin to (len/2,0,0), so the origin is the contract's axis_point. A base curving across the ridge
// (a cylinder or saddle under it) is the cross-curvature k: each row's profile point at across offset
// y (and its tip envelope) is raised by k y^2 / 2 along the row's normal, wings and bump alike, so h
// and w stay the bump's over the curved base (ridge_measure ignores k).
// A pose change never resamples: transform the local points with geom_apply.
#ifndef CORE_RIDGE_H
#define CORE_RIDGE_H

#include <stdbool.h> // bool
#include <stdint.h> // uint32_t
#include "config.h" // TEMPLATE_POINTS_MAX, RIDGE_PROFILE_SAMPLES_MAX, CORE_LENGTH_MAX
#include "err.h"    // core_err

// The default profile's bump (s >= 0) reaches z = 0 (with zero slope and curvature) at |y| = 1.011 w,
// and its outermost bump control point sits at 1.037 w (the flat end's, s = RIDGE_S_MAX, at 1.103 w);
// a must leave flat base on both sides of that, so a >= RIDGE_A_OVER_W_MIN * w (flat wings at least
// 0.21 w wide, 0.15 w at the flat end), else CORE_ERR_ARG. The long-tailed
// end (s < 0) reaches further out: there the least a is ridge_a_over_w_min(s) * w.
#define RIDGE_A_OVER_W_MIN 2.5f
// The trajectory tangent may not come closer to the local z axis than this (|T.z| above it):
// the rows' frames take "up" from z.
#define RIDGE_TANGENT_Z_MAX 0.99f
// The least a / w for fullness s: RIDGE_A_OVER_W_MIN for s >= 0; the long-tailed end (s < 0) moves the
// outermost bump control point out, and the flat wings' least width grows with it.
float ridge_a_over_w_min(float s);
// The range of the profile's fullness ridge_shape.s: RIDGE_S_MIN the long-tailed (gaussian-like) end,
// 0 the default cosine-like bump, 1 the semicircle-like bead, RIDGE_S_MAX a trapezoid (flat top, straight
// steep flanks). The fit's bounds on s are these.
#define RIDGE_S_MIN (-1.0f)
#define RIDGE_S_MAX 2.0f
// The cross-curvature's largest base slope at the wings' ends: |k| a / 2 at most this, else
// CORE_ERR_ARG. The curved base is the flat one sheared along the normal (z += k y^2 / 2), which is
// the true surface to second order in the slope; beyond 1 (45 deg) that stops being a base.
#define RIDGE_CROSS_SLOPE_MAX 1.0f
// True when cross-curvature k (1/mm) keeps the base slope at the wings' ends, |k| a / 2 for total
// width a, within RIDGE_CROSS_SLOPE_MAX (false for a NaN k): the one rule the sampler, the fit's
// feasibility and a given start share.
bool ridge_cross_slope_ok(float k, float a);

// How the scan points were recorded, and so which surface the template must be (tip compensation).
typedef enum ridge_probe {
    RIDGE_PROBE_SURFACE = 0,  // points lie on the part surface: the profile itself
    RIDGE_PROBE_CENTRES = 1,  // ball-centre points: the profile dilated by a ball of radius tip_r
    RIDGE_PROBE_VERTICAL = 2, // ball centre minus tip_r along z (a height-map probe): dilated, then -tip_r
} ridge_probe;

typedef struct ridge_shape {
    float h;        // profile height parameter (mm); negative makes a groove
    float w;        // profile width parameter (mm), > 0; chosen so that the measured FWHM equals w for
                    // the undilated B-spline profile
    float a;        // total width across (mm), >= RIDGE_A_OVER_W_MIN * w
    float s;        // fullness in [RIDGE_S_MIN, RIDGE_S_MAX]: 0 the cosine-like bump (FWHM exactly w),
                    // 1 a semicircle-like bump (a bead), 2 a trapezoid (flat top, flanks 0.2 w wide),
                    // -1 a gaussian-like long-tailed one; between,
                    // the control points morph along a smooth path and the FWHM is only about w
                    // (ridge_measure gives it). ridge_shape_straight sets 0.
    float c1[3];    // trajectory points in the local frame; c2 is the middle (usually the origin)
    float c2[3];
    float c3[3];
    float k;        // base curvature across the ridge (1/mm; + the base bends towards the crest, as the
                    // inside of a cylinder): profile points rise by k y^2 / 2; |k| a / 2 <= RIDGE_CROSS_SLOPE_MAX.
                    // ridge_shape_straight sets 0 (the flat base).
    ridge_probe probe;
    float tip_r;    // ball radius (mm) for the dilated probe modes, >= 0
} ridge_shape;

// The straight 8-parameter ridge of length len centred on the origin (flat base: k = 0).
void ridge_shape_straight(ridge_shape *s, float h, float w, float a, float len);

typedef struct ridge_template {
    uint32_t m;                          // points sampled
    float x[TEMPLATE_POINTS_MAX];        // local frame
    float y[TEMPLATE_POINTS_MAX];
    float z[TEMPLATE_POINTS_MAX];
    float weight[TEMPLATE_POINTS_MAX];   // area each point stands for (mm^2); they sum to `area`
    float area;
    float prof_len;                      // arclength of the swept profile polyline (mm)
    float traj_len;                      // arclength of the trajectory (mm)
    uint32_t rows;                       // sample rows along the trajectory (nu*rows ~ m)
    uint32_t prof_n;                     // dense polyline of the swept (possibly dilated) profile
    float prof_y[RIDGE_PROFILE_SAMPLES_MAX];
    float prof_z[RIDGE_PROFILE_SAMPLES_MAX];
    float prof_key[5];                   // h, w, a, tip_r, s the profile was made for (ridge_sample_with_profile)
    ridge_probe prof_probe;
} ridge_template;

// Samples T(shape) into exactly m points by area: `rows` rows at equal trajectory arclength, each
// of n_k points (n_k differs by at most one between rows) at equal profile arclength; a row's
// trajectory extent is proportional to n_k, so every cell covers the same parameter area and, for
// a straight ridge, the same surface area (area / m). weight[i] = |S_u x S_v| du dv at the point.
// Deterministic; never resamples on a pose change (that is geom_apply's job).
// @retval CORE_OK
// @retval CORE_ERR_ARG       NULL, m == 0, w <= 0, a < ridge_a_over_w_min(s) * w, tip_r < 0, s outside [RIDGE_S_MIN, RIDGE_S_MAX], probe not
//                            one of ridge_probe, coincident trajectory points, a trajectory that
//                            nearly stops (cusp) or turns within RIDGE_TANGENT_Z_MAX of local z, |h|, w, a,
//                            tip_r or a trajectory coordinate over CORE_LENGTH_MAX (config.h),
//                            |k| a / 2 over RIDGE_CROSS_SLOPE_MAX
// @retval CORE_ERR_NAN       a parameter is not finite
// @retval CORE_ERR_CAPACITY  m > TEMPLATE_POINTS_MAX
// On an error *t is left unspecified (partly overwritten): resample before using it.
core_err ridge_sample(const ridge_shape *s, uint32_t m, ridge_template *t);

// ridge_sample, taking the profile polyline from `prof` (a template ridge_sample or this function
// filled successfully) when the probe is dilated and prof was made for the same h, w, a, tip_r and
// probe: only the trajectory differs (a bend), so the dense polyline and its ball envelope, most of
// a small sample's cost, are not rebuilt. Otherwise (prof NULL, another cross-section, the surface
// probe, whose samples go back to the curve itself) exactly ridge_sample. The result is the same
// either way (k is applied after the polyline: it never stops a reuse). prof may be t itself. Same return values as ridge_sample.
core_err ridge_sample_with_profile(const ridge_shape *s, uint32_t m, const ridge_template *prof, ridge_template *t);

// Measures, on the template's surface profile (before any tip dilation), the crest height above the
// base (signed: negative for a groove) and the full width at half that height, as the contract defines.
// @retval CORE_OK / CORE_ERR_ARG / CORE_ERR_DEGENERATE (flat profile: h == 0, w undefined)
// h and w must be finite with w > 0 (a is not needed: the bump does not depend on it).
core_err ridge_measure(const ridge_shape *s, float *h_out, float *w_out);

// The same measure on any RIDGE_PROFILE_CPS control points (y must not decrease): the base is the
// mean z of the two end points, the crest the extreme of the curve (by refinement, not a sample),
// the half-height crossings found by bisection on the curve on either side of the crest.
// @retval CORE_OK / CORE_ERR_ARG (NULL) / CORE_ERR_NAN / CORE_ERR_DEGENERATE (flat, or the curve
//         does not come back down to half height on both sides)
core_err ridge_measure_controls(const float cy[RIDGE_PROFILE_CPS], const float cz[RIDGE_PROFILE_CPS],
                                float *h_out, float *w_out);

// The profile's control points (clamped uniform cubic B-spline of RIDGE_PROFILE_CPS = 12 points, knots
// at 0,0,0,0,1,..,8,9,9,9,9): y = -a/2, then +-w times fixed multiples (calibrated once so the FWHM
// is w); z = 0 except the shoulders (points 4 and 7) and the crest pair (5 and 6), whose values make
// the crest, in the middle of the central span, exactly h ((z4 + 23 z5 + 23 z6 + z7) / 48). The curve
// is C2, symmetric, and is exactly z = 0 for |y| >= 1.011 w. No checks: ridge_sample validates.
void ridge_profile_controls(float h, float w, float a, float cy[RIDGE_PROFILE_CPS],
                            float cz[RIDGE_PROFILE_CPS]);
// The same with fullness s (ridge_shape.s, in [RIDGE_S_MIN, RIDGE_S_MAX]; 0 is exactly
// ridge_profile_controls): for s > 0 the five bump points on each side move in towards a
// semicircle-like set (s = 1) and the shoulder rises, then on along a straight line to a trapezoid
// (s = RIDGE_S_MAX); for s < 0 they move out towards a gaussian-like
// long-tailed set and the shoulder falls (each along a quadratic Bezier path in the table). The outer
// three stay at z = 0 (the curve is exactly flat beyond the bump, whatever a >= ridge_a_over_w_min(s) w:
// for s >= 0 from |y| = 1.011 w) and the crest pair still makes the crest exactly h.
void ridge_profile_controls_full(float h, float w, float a, float s, float cy[RIDGE_PROFILE_CPS],
                                 float cz[RIDGE_PROFILE_CPS]);
// The profile's rational weights at fullness s into cw: every point 1 but near the bead (within a
// narrow window about s = 1, ridge_profile.c), where the corner, shoulder and crest pair (points 3-5
// and 8-6) carry weights that make s = 1 a semicircle on the base. Returns true when some weight is
// not 1 (the curve is rational: evaluate it with them), false when cw is all 1 (the plain B-spline,
// evaluated as before bit for bit). ridge_profile_controls_full's crest pair already accounts for them.
bool ridge_profile_weights(float s, float cw[RIDGE_PROFILE_CPS]);
// The profile curve of controls (cy, cz) and weights cw (NULL: all 1, the plain B-spline) at curve
// parameter t in [0, 1]: sum N_i cw_i c_i / sum N_i cw_i.
void ridge_profile_point(const float cy[RIDGE_PROFILE_CPS], const float cz[RIDGE_PROFILE_CPS],
                         const float *cw, float t, float *y, float *z);

// Upper envelope of a ball of radius r rolled over a profile polyline (y non-decreasing; beyond its
// ends the base continues flat): z_env(y) = max over the polyline (every point of every segment, not
// only vertices) within |y - yp| <= r of zp + sqrt(r^2 - (y - yp)^2), the ball-centre locus.
// Evaluated at the y of each vertex's offset point (vertex + r * normal), so flanks stay dense;
// offset points that fold back (concave parts tighter than the ball) are dropped. The first and last
// output vertices are at py[0] and py[n-1]. minus_r != 0 subtracts r (the vertical probe).
// Cost about O(n) (an exact upper envelope of the vertices' circles plus each segment's offset line
// over the few outputs it covers), whatever r; 8 bytes of stack per RIDGE_PROFILE_SAMPLES_MAX.
// @retval CORE_OK
// @retval CORE_ERR_ARG       NULL, n < 2, r < 0, y decreasing somewhere, out_max < n
// @retval CORE_ERR_CAPACITY  n > RIDGE_PROFILE_SAMPLES_MAX
// @retval CORE_ERR_NAN       a coordinate or r is not finite
core_err ridge_profile_dilate(const float *py, const float *pz, uint32_t n, float r, int minus_r,
                              float *oy, float *oz, uint32_t out_max, uint32_t *n_out);

#endif
