// The ridge template T(p) of the paper's section 5.2: a profile of RIDGE_PROFILE_CPS cubic B-spline
// control points in the plane across the ridge (set by height h, width w and total width a), swept
// through RIDGE_ROWS rows of control points in planes perpendicular to a trajectory through c1, c2, c3,
// evaluated as the tensor-product B-spline surface and sampled into m points by area (each point also
// carries its area weight). Local frame: x along the ridge, y across, z from the base towards the crest;
// the base surface is z = 0 and the default straight trajectory runs from (-len/2,0,0) through the
// origin to (len/2,0,0), so the origin is the contract's axis_point.
// A pose change never resamples: transform the local points with geom_apply.
#ifndef CORE_RIDGE_H
#define CORE_RIDGE_H

#include <stdint.h> // uint32_t
#include "config.h" // TEMPLATE_POINTS_MAX, RIDGE_PROFILE_SAMPLES_MAX
#include "err.h"    // core_err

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
    float a;        // total width across (mm), > w
    float c1[3];    // trajectory points in the local frame; c2 is the middle (usually the origin)
    float c2[3];
    float c3[3];
    ridge_probe probe;
    float tip_r;    // ball radius (mm) for the dilated probe modes, >= 0
} ridge_shape;

// The straight 8-parameter ridge of length len centred on the origin.
void ridge_shape_straight(ridge_shape *s, float h, float w, float a, float len);

typedef struct ridge_template {
    uint32_t m;                          // points sampled
    float x[TEMPLATE_POINTS_MAX];        // local frame
    float y[TEMPLATE_POINTS_MAX];
    float z[TEMPLATE_POINTS_MAX];
    float weight[TEMPLATE_POINTS_MAX];   // area each point stands for (mm^2); they sum to `area`
    float area;
    uint32_t prof_n;                     // dense polyline of the swept (possibly dilated) profile
    float prof_y[RIDGE_PROFILE_SAMPLES_MAX];
    float prof_z[RIDGE_PROFILE_SAMPLES_MAX];
} ridge_template;

// Samples T(shape) into m points by area (about uniform area per point, weights exact).
// @retval CORE_OK
// @retval CORE_ERR_ARG       NULL, m == 0, w <= 0, a <= w, tip_r < 0, coincident trajectory points
// @retval CORE_ERR_NAN       a parameter is not finite
// @retval CORE_ERR_CAPACITY  m > TEMPLATE_POINTS_MAX
core_err ridge_sample(const ridge_shape *s, uint32_t m, ridge_template *t);

// Measures, on the template's surface profile (before any tip dilation), the crest height above the
// base (signed: negative for a groove) and the full width at half that height, as the contract defines.
// @retval CORE_OK / CORE_ERR_ARG / CORE_ERR_DEGENERATE (flat profile: h == 0, w undefined)
core_err ridge_measure(const ridge_shape *s, float *h_out, float *w_out);

#endif
