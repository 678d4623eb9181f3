// The template's side of the surface stages' objective (fit_cover.c): the footprint's least squares
// measures only scan-to-template distances, so nothing in it stops template surface from standing
// where the scan has no points (a crest grown above the data, a flank swollen into a probe's shadow, a
// template slid off the recorded end of a ridge). This term measures the other way, from points on
// the template profile to their nearest scan points, so the surface stages are two-sided as the M
// stages are. Private to fit_cost.c (the objective) and its tests.
#ifndef CORE_FIT_COVER_H
#define CORE_FIT_COVER_H

#include <stdbool.h>      // bool
#include <stdint.h>       // uint32_t, uint8_t
#include "fit_internal.h" // fit_state, fit_profile, pose, FIT_PARAMS_MAX

// Probe points on the template: FIT_COVER_STATIONS cross-sections along its length, each with
// FIT_COVER_ACROSS points evenly across the profile polyline's bump (the base beside it is
// the scan side's business: a curved base leaves flat wings off the data without the template
// standing anywhere wrong).
#define FIT_COVER_STATIONS 8u
#define FIT_COVER_ACROSS 24u
#define FIT_COVER_POINTS (FIT_COVER_STATIONS * FIT_COVER_ACROSS)
_Static_assert(FIT_COVER_POINTS <= TEMPLATE_POINTS_MAX, "cover probes use the template hints");

// A probe's residual is its distance to the nearest scan point less the gap a correct template leaves
// on a sampled surface (half the sampling gap along the surface and along the ridge, so steeper
// flanks, sampled more sparsely by a height map, get more room; plus FIT_COVER_NOISE_K noise sigmas),
// and at most the cap beyond that (a probe over a hole costs a constant: it is not pulled towards the
// hole's rim). Probes searched no farther than FIT_COVER_FAR caps (their allowance's reach).
#define FIT_COVER_GAP 0.5f
#define FIT_COVER_FAR 8.0f
#define FIT_COVER_NZ_MIN 0.2f
#define FIT_COVER_NOISE_K 2.0f

// Mean over the probes of the squared residual of T(v) at pose ps, st->ps holding v's profile. first:
// the stage's first evaluation, whose distances each probe adds to its sampling gap as its allowance
// (kept in st->scratch; st->ls_ref != 0 marks them valid): the M stages placed the template
// two-sided already, and where a probe stood off the data then (an occluded wall, a laser's sparse
// lines, a family that rounds the crest) the least squares may keep it there but not move it farther
// than a sampling gap. The stage can refine the measure; it cannot grow the template away from the data.
float fit_cover_cost(fit_state *st, const pose *ps, const float v[FIT_PARAMS_MAX], bool first);

// Derivatives of the probe's profile height with respect to h, w and fullness: the profiles at
// h + dh, w + dw, and (s + ds, s - ds) by the direct sampler (ds: their distance, the central
// difference of core/fit_cost.c); NULL for a parameter not needed.
typedef struct fit_cover_diff {
    const fit_profile *dh_prof, *dw_prof, *ds_prof, *s0_prof;
    float dh, dw, ds;
} fit_cover_diff;

// Adds the probes' Gauss-Newton rows to the upper triangle of A (np x np) and to b over the parameters
// idx, weighted scan_rows / probes (the objective is the sum of the two sides' means, and A, b hold
// the scan side's sums over scan_rows points):
// residual r, J = g . (dq - dP) with g the unit vector from the probe P to its nearest scan point q,
// dq the scan point's local motion under a pose move (fit_local_deriv), dP the probe's own motion
// under a shape or bend change (nearest points held fixed, as in ICP).
void fit_cover_rows(fit_state *st, const pose *ps, const float v[FIT_PARAMS_MAX], uint32_t np,
                    const uint8_t idx[FIT_PARAMS_MAX], const float D[9], const float G[3][9], const fit_cover_diff *df,
                    float scan_rows, float *A, float *b);

// Height of the profile polyline *pf at y (flat continuation beyond its ends; fit_cost.c).
float fit_profile_height_at(const fit_profile *pf, float y);
// The segment k of *pf (at least 2 vertices) with y[k] <= y < y[k + 1] for y inside the polyline, by
// its cell table and at most n steps of correction each way (fit_cost.c).
uint32_t fit_profile_segment(const fit_profile *pf, float y);

// d(local point l)/d(pose parameter p) for the local frame's moves: the translations move every
// point by minus a row of D, the rotations by G[p - FIT_RX] l (fit_cost.c builds D and G).
static inline void fit_local_deriv(uint32_t p, const float D[9], const float G[3][9], const float l[3], float dl[3]) {
    dl[0] = dl[1] = dl[2] = 0.0f;
    if (p <= FIT_TZ) {
        for (uint32_t c = 0; c < 3u; c++) dl[c] = -D[(p - FIT_TX) * 3u + c];
    } else if (p <= FIT_RZ) {
        const float *g = G[p - FIT_RX];
        for (uint32_t c = 0; c < 3u; c++) dl[c] = g[c * 3u] * l[0] + g[c * 3u + 1u] * l[1] + g[c * 3u + 2u] * l[2];
    }
}

#endif
