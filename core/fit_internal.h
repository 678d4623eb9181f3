// Functions shared between the fit's source files (fit_*.c); not API (see fit.h).
#ifndef CORE_FIT_INTERNAL_H
#define CORE_FIT_INTERNAL_H

#include "fit.h" // fit_state, fit_params

// A value larger than any objective: infeasible parameters (outside the bounds or the scan's box).
#define FIT_COST_INFEASIBLE 3.0e38f
// Template points sampled when only the profile polyline is needed (surface-only stages, finalise).
#define FIT_SURFACE_M 16u
// The footprint list covers the template's outline grown by this fraction of its total width a.
#define FIT_FOOTPRINT_MARGIN 0.25f

// --- fit_cost.c: parameters -> template -> objective ---
// Pose of parameter vector v: ref followed by the local moves v[FIT_TX..FIT_RZ].
void fit_pose_of(const pose *ref, const float v[FIT_PARAMS_MAX], pose *out);
// The ridge_shape of the intrinsic entries of v, with the config's probe and tip radius.
void fit_shape_of(const fit_state *st, const float v[FIT_PARAMS_MAX], ridge_shape *s);
// Samples the unit profile bump the footprint residuals use (fit_begin, after fit_init_scale).
void fit_profile_init(fit_state *st);
// Evaluates the objective at v with m template points and nsub footprint-guard points (0: plain M).
// On success *buf is the template buffer holding T(v) (st->tcur, or the other when v resampled).
// Counts one evaluation. Returns CORE_OK (cost FIT_COST_INFEASIBLE when v is out of the scan's box)
// or a ridge_sample error.
core_err fit_evaluate(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t m, uint32_t nsub,
                      float *cost, float *M, uint32_t *buf);
// Mean squared orthogonal distance (capped at ls_cap) from the footprint's scan points (whole list) to
// the profile of T(v), and how many there are (not counted as an evaluation; m is unused: the profile
// alone is sampled). *ms < 0 when v is infeasible.
core_err fit_footprint_ms(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t m, float *ms, uint32_t *count);
// Parameters with derivatives in fit_footprint_normal_eq: the pose moves, h, w, the bend offsets, fullness.
#define FIT_DERIV_MASK                                                                                   \
    (FIT_MASK_POSE | FIT_MASK_HW | FIT_BIT(FIT_C1Y) | FIT_BIT(FIT_C1Z) | FIT_BIT(FIT_C3Y) | FIT_BIT(FIT_C3Z) | FIT_BIT(FIT_S))
// The Gauss-Newton normal equations of the footprint's least squares at v over the np parameters
// idx[0..np-1] (pose moves, h, w, the bend offsets): A = sum J^T J (np x np, row-major), b = sum J^T r
// over the points footprint_term's least squares uses below the cap (r its residual: the weighted
// height over the profile, or the orthogonal distance; pose and bend derivatives by the chain rule
// through the profile point under it or the nearest one, h and w by forward
// differences of the profile model). One pass over the footprint, counted as one evaluation. A, b
// zero when v is infeasible. Returns CORE_OK.
core_err fit_footprint_normal_eq(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t np,
                                 const uint8_t idx[FIT_PARAMS_MAX], float A[FIT_PARAMS_MAX * FIT_PARAMS_MAX],
                                 float b[FIT_PARAMS_MAX]);
// The noise's shape for the footprint's least squares at v (st->ls_eps): the variance across the base
// normal over the variance along it, from the half squared differences of neighbouring points' signed
// residuals (neighbours in the base plane, fit_pairs.h) regressed on (n . u)^2 (n the profile's normal
// under them, u the base normal), over the footprint list at the stage's stride; in [FIT_LS_EPS_MIN, 1],
// and 1 (isotropic: unweighted) when the pairs do not decide it (too few, too little slope among them,
// no variance along u). fit_cost.c's surface stages take it at their first evaluation; the
// covariance's passes at the optimum. Not counted as an evaluation. Returns CORE_OK (ls_eps 1 when v is infeasible).
core_err fit_footprint_noise_shape(fit_state *st, const float v[FIT_PARAMS_MAX]);
// The pass of fit_footprint_normal_eq (stride as the caller sets it) with each row's own residual: for
// the two np-vectors u[0..np-1], u[np..2np-1], acc[k] = sum over its points of r^2 (J u_k)^2 (k = 0,
// 1), acc[2] = sum r^2, acc[3] the points.
// Not counted as an evaluation (the final measures' part, as the residual statistics below). Zeros
// when v is infeasible. Returns CORE_OK.
core_err fit_footprint_noise_rows(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t np,
                                  const uint8_t idx[FIT_PARAMS_MAX], const float u[2 * FIT_PARAMS_MAX], float acc[4]);
// The residuals of the footprint's least squares at v, over the points fit_footprint_normal_eq uses
// (whole list, stride 1; capped points left out): their count, sum of squares, and the lag-1
// correlation of the signed residuals (+ above the profile) between each list point and its nearest
// list point in the base plane (fit_pairs.h: whatever grid layer its height fell into; the list's
// successor shares the point's layer, so its height) on the flat base beside the profile, where the
// model is exact and the residuals are the noise alone (a misfit of the profile is smooth, and would
// pass for dependent noise), within FIT_NEIGHBOUR_GAP of the list's own point gaps (pairs: how many).
// Not counted as an evaluation. Zeros when v is infeasible. Returns CORE_OK.
#define FIT_NEIGHBOUR_GAP 1.5f
typedef struct fit_residual_stats {
    uint32_t n, pairs;
    float ss, rho;
} fit_residual_stats;
core_err fit_footprint_residual_stats(fit_state *st, const float v[FIT_PARAMS_MAX], fit_residual_stats *out);
// Fills the evidence (fit_state.h) that the footprint holds a ridge, over the whole list (no evaluation counted).
// Zones across, in units of the w parameter: base beyond FIT_ZONE_BASE, flanks between the other two.
#define FIT_ZONE_BASE 1.1f
#define FIT_ZONE_FLANK_LO 0.25f
#define FIT_ZONE_FLANK_HI 0.8f
core_err fit_footprint_evidence(fit_state *st, const float v[FIT_PARAMS_MAX], fit_evidence *ev);
// Marks buffer buf as the current sample (after an accepted move).
void fit_accept_buffer(fit_state *st, uint32_t buf);
// Builds a rotation whose columns are axis (x), normal x axis (y), normal (z); axis made orthogonal.
// Returns false when the vectors are degenerate.
bool fit_frame_from(const float axis[3], const float normal[3], float R[9]);

// --- fit_pattern.c: the pattern search ---
// fit.c runs it, or LM (below), for each stage, and makes the handover; neither calls the other.
void fit_min_start(fit_state *st, uint32_t free_mask, float step_scale, float tol_scale);
// One evaluation of the search (the stage's first evaluation too, for LM's stages). Returns 1 when
// converged, 0 to go on, a negative core_err on error.
int fit_min_iterate(fit_state *st);
// Takes the stage over at mn->v (its cost kept) with steps of steps_in_tol tolerances (capped at step_max).
void fit_min_take_over(fit_state *st, float steps_in_tol);
// The pattern search's steps when it takes over from LM, in tolerances: a few halvings to finish.
#define FIT_HANDOVER_STEP 1.5f

// --- fit_lm.c: Levenberg-Marquardt for the surface-only stages ---
// Sets mn->lm (and its progress counts) when the stage's free parameters all have derivatives.
// After fit_min_start (it overrides the progress counts).
void fit_lm_start(fit_state *st);
typedef enum fit_lm_outcome {
    FIT_LM_GO_ON = 0,   // call again
    FIT_LM_CONVERGED,   // the stage is done
    FIT_LM_HAND_OVER,   // no step helps here (rough objective): the pattern search should finish the stage
} fit_lm_outcome;
// One evaluation (a normal-equation pass or a trial step), its outcome in *out (mn->lm cleared on
// FIT_LM_HAND_OVER). Returns CORE_OK or an evaluation error.
core_err fit_lm_iterate(fit_state *st, fit_lm_outcome *out);

// --- fit/fit_init.h: scale of the scan, automatic and naive starts, limits ---
#include "fit/fit_init.h" // fit_init_scale, fit_init_auto_start/_step, fit_init_naive, fit_start_from_params, fit_ls_cap, fit_init_limits

// --- fit_result.c: final measures ---
// Computes st->result from the best parameters in steps of about one evaluation's work each (the
// template's M and H, the footprint pass over the scan FIT_FINAL_STEP_POINTS points at a time, the
// uncertainty, the no-ridge decision): fit_final_start once, then fit_final_step until it returns
// anything but FIT_RUNNING (at most FIT_FINAL_STEPS_MAX calls).
// fit_final_step returns FIT_RUNNING (call again), CORE_OK, CORE_ERR_NO_RIDGE, or an evaluation error.
#define FIT_FINAL_STEP_POINTS 2048u
#define FIT_FINAL_STEPS_MAX (CLOUD_POINTS_MAX / FIT_FINAL_STEP_POINTS + 8u)
void fit_final_start(fit_state *st);
int fit_final_step(fit_state *st);
// The share of the template's points M_trim leaves out (its worst).
#define FIT_M_TRIM 0.1f
// M of a template whose one wall the scanner could not see: the mean of the distances d[0..m) of its
// points, their local across positions y[0..m), leaving out the points of one flank (0 < |y| <= flank
// on the side with the larger sum of distances), then the worst FIT_M_TRIM of the rest, as M_trim.
// Points whose d[i] is negative (fit_leave_out_steep_walls) are left out before anything else.
// Reorders d (scratch). 0 for m == 0 or when every point is left out.
float fit_m_without_flank(float *d, const float *y, uint32_t m, float flank);
// Marks (d[i] = -1) the points of a template sampled as ridge_sample lays them out (m points in
// `rows` rows across the profile; y, z local) that lie on a wall steeper than 70 deg from the base
// plane, where a scanner looking along the base normal records next to nothing (fit_result.c).
void fit_leave_out_steep_walls(float *d, const float *y, const float *z, uint32_t m, uint32_t rows);
// Scan-frame params of a pose and intrinsic vector.
void fit_params_of(const fit_state *st, const pose *p, const float intr[FIT_PARAMS_MAX], fit_params *out);

// --- fit.c: trace ---
void fit_trace_add(fit_state *st, float M, float cost);

#endif
