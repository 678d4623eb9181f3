// Private to core/fit/: the base surface under the feature (fit_init.c and init_scale.c call it).
// The plane frame of the subset (PCA), the subset's coordinates in it, the robust base plane, the
// robust base quadric with the feature bands left out, and the noise of the base.
#ifndef CORE_FIT_INIT_BASE_H
#define CORE_FIT_INIT_BASE_H

#include <stdbool.h>          // bool
#include "../fit_internal.h" // fit_state

#define FIT_INV_SQRT12 0.28867513f // sigma of a uniform rounding error, in steps

// Points the initialisation needs at least (scan, plane fit, noise estimate).
#define FIT_MIN_POINTS 16u

// PCA frame (centroid, plane_u/v/n) of the subset points, only those flagged in sub_c when use_keep.
// The normal keeps its previous orientation when use_keep, else points towards +z.
// @retval CORE_OK / CORE_ERR_DEGENERATE (too few points, or they do not span a plane) / CORE_ERR_NAN
core_err base_pca_frame(fit_state *st, bool use_keep);
// sub_u, sub_v, sub_h: the subset's plane coordinates and heights in the current frame.
void base_project_subset(fit_state *st);
// The base plane by least quantile of squares, then PCA of its inliers; the frame at entry (the scan's
// principal plane, as init_scale leaves it) competes on the same quantile, and either normal at the
// level of the scan's outline replaces the plane where the outline is flat and the plane misses it
// (a tight crop: the plane lay on the feature's top or a flank; base_on_outline set, else cleared).
// Sets the frame (normal towards +z) and noise_plane.
// @retval CORE_OK / CORE_ERR_DEGENERATE (no plane through the points)
core_err base_plane_robust(fit_state *st);
// The same in parts, so its trials can run a few per fit_step: base_lqs_start, then base_lqs_trials
// until FIT_LMEDS_TRIALS in all (each the next triples of the same sequence), then base_plane_refine.
// P(no triple all on a base of 25 % of the points) = (1 - 0.25^3)^256 < 2 %.
#define FIT_LMEDS_TRIALS 256u
#define FIT_LMEDS_POINTS 600u // subset points each trial plane is scored on (the subset at a stride)
void base_lqs_start(fit_lqs *s);
void base_lqs_trials(fit_state *st, fit_lqs *s, uint32_t trials);
// @retval CORE_OK / CORE_ERR_DEGENERATE (no trial gave a plane, or no plane through the points)
core_err base_plane_refine(fit_state *st, const fit_lqs *s);
// Least-squares quadric h = q0 + q1 u + q2 v + q3 u^2 + q4 u v + q5 v^2 over the subset points, each
// weighted by sub_c (0: left out). False when the system is singular (too few or collinear points).
bool base_fit_quadric(fit_state *st, float q[6]);
// Robust base quadric: Tukey-biweight iteratively reweighted least squares over the subset points
// flagged in sub_c at entry (the prior mask: every point, or all but the candidates' bands), started
// from the quadric q at the residual scale *sigma (the robust plane and its sigma, or the previous
// quadric), so other ridges, outliers and the feature's own points drop out by their residuals; and,
// when the masked points' residuals to the start spread far wider than that scale (a curved base
// the start covers a quarter of), also from that wider scale narrowed step by step: of the two the
// surface with more points within 3 sigmas stays; a surface that keeps less than half of the robust
// plane's inliers (sub_h: the heights above the plane at entry) within its own band is none.
// Out: q, and in *sigma the robust sigma of the inliers' residuals (floored at 1e-5 extent and at the
// rounding noise). Leaves the weights in sub_c (wx, wy, wz as scratch). False (q, *sigma as they came)
// when fewer than 32 points keep a weight or the system is singular.
bool base_quadric_robust(fit_state *st, float q[6], float *sigma);
// The quadric q at (u, v).
float base_quad_at(const float q[6], float u, float v);
// sub_h made the heights above the quadric q: sub_h - base_quad_at(q, sub_u, sub_v) (wz as scratch).
void base_heights_above(fit_state *st, const float q[6]);
// The base quadric's (st->quad) normal curvature along direction d (stored frame): the second
// derivative of its height along d's in-plane part, made unit (0 when d is along plane_n).
float base_quad_curvature(const fit_state *st, const float d[3]);
// The hand-over to the template's cross-curvature: each run's k (intr[FIT_K], held by every stage)
// is the quadric's curvature along the run's across axis (its pose's second column), with the sign
// of the run's normal against plane_n (a groove's template looks the other way), when it stands out
// of its own standard error by FIT_CROSS_SIGNIFICANCE (else 0: the flat base stays exactly flat, and
// a noisy scan's chance curvature does not bend the wings), and within a base slope of
// FIT_CROSS_SLOPE_MAX at the wings' ends (|k| a / 2 <= it: half what the template takes,
// RIDGE_CROSS_SLOPE_MAX, and five times the corpus's steepest, radius 100 mm under a template 20 mm
// across; a quadric that curves more there is not a base). The standard error is the 1-D least
// squares' of the height against s^2 over the base points (sub_owner -1; s their across offset in
// the plane): 2 quad_sigma / sqrt(sum (s^2 - mean s^2)^2). It counts the noise only, not the
// quadric's model error (a cropped feature's remnant beside the bands, a base that is no quadric),
// hence 10 of them: at 3, 13 of the corpus's 30 flat-based coverage cases (ridges crossing the edge,
// tight crops) took a curvature the base did not have; at 10, 3; every curved base keeps its (their
// sag over the template is hundreds of standard errors). After start_runs (and cand_tag_owners).
#define FIT_CROSS_SLOPE_MAX 0.5f
#define FIT_CROSS_SIGNIFICANCE 10.0f
void base_runs_cross_curvature(fit_state *st);
// Robust sigma (1.4826 MAD) and median of sub_h over the points flagged in sub_c (uses wx as scratch),
// at least the rounding noise of quantised heights (z_quant / sqrt(12)); 0 with fewer than FIT_MIN_POINTS.
float base_robust_sigma(fit_state *st, float *median_out);
// The z quantum of the heights (0: not quantised). See init_base.c.
float base_z_quantum(const fit_state *st);

#endif
