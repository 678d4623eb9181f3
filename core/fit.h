// The ridge fit of the paper's section 6: find the template parameters p that minimise the mean
// directed distance M(T(p), S) from the template to the scan, with an allocation-free coordinate-descent
// pattern search run in bounded slices (begin / step / result) so a single-loop controller keeps
// serving its bus between slices. Strategies are stage tables: the paper's A, B, C (naive starts,
// expected to fail sometimes, as in the paper), D (operator-guided: start pose and locks given,
// suspend / move / resume), and AUTO (automatic initialisation, core/fit/: a stratified subset, the
// base as a robust plane then a robust quadric with every feature's band left out, in-plane direction
// and offset by a Radon-like scan of binned height profiles, noise from the scatter within the bins,
// candidates that stand out by the standard error of a binned mean, ranked by that scale-free score
// and merged by distance, multi-start refinement with a guard against the flat-template collapse,
// and a no-ridge decision that refuses implausible results with a reason).
//
// Frames and units. Core works in the cloud's STORED coordinates (scan frame minus cloud.origin);
// fit_config.origin carries cloud.origin so that results come back in the scan's own frame. No length
// is assumed: point spacing, extents and the detected ridge width set every bin, step, bound,
// tolerance and threshold, so any unit works (the host converts metres to mm before).
//
// Parameters. The template's local frame: x along the ridge, y across, z along the base normal
// (from the base towards the crest); its origin is the contract's axis_point. The minimiser moves
// the pose in that LOCAL frame (small moves about the current pose, well conditioned):
//   FIT_TX along the ridge, FIT_TY across, FIT_TZ along the normal,
//   FIT_RX roll about the ridge axis, FIT_RY pitch about the across direction, FIT_RZ yaw about the normal;
// and the intrinsic parameters absolutely: FIT_H, FIT_W (the ridge_shape h, w), FIT_A (total width),
// FIT_C1Y, FIT_C1Z, FIT_C3Y, FIT_C3Z (trajectory ends' offsets: bend), FIT_LEN (template length),
// FIT_S (profile fullness, in [RIDGE_S_MIN, RIDGE_S_MAX], starts at 0; only AUTO's h / w and final stages free it),
// FIT_K (the base's curvature across the ridge, ridge_shape.k: no stage frees it; AUTO holds it at its
// base quadric's curvature across each run's axis, D at the start's, A-C at 0).
// Lock bits (1u << fit_param) forbid the corresponding move: e.g. locking FIT_RZ keeps the given axis
// direction within the base plane, locking FIT_H keeps h. The paper's 8 parameters are
// FIT_MASK_POSE | FIT_MASK_HW; a, len and the bend stay fixed unless a stage frees them.
//
// Memory: the caller declares one fit_state (static; sizeof(fit_state) is about 360 KB (host x86-64) at the default
// capacities, dominated by two ridge_template buffers and the transformed points). No allocation.
// Time: fit_begin only checks and sets up (O(1)). Everything else runs in fit_step(n), in units of
// about one evaluation's work each, at most n units per call: first the initialisation (the scale:
// O(n); for AUTO its steps, core/fit/fit_init.c: a few trial planes, a few angles of the scan over at
// most FIT_SUBSET_MAX points, or one base fit per unit), then the evaluations, each O(m_stage +
// subset) nearest-point queries plus at most one template resample (in a surface-only stage an
// evaluation is one pass over the footprint: the objective, or the least squares' normal equations,
// which take three profile distances per point), then the reported measures (core/fit_result.c: the
// full template's M and H, the footprint over the scan FIT_FINAL_STEP_POINTS points per unit, the
// uncertainty, one normal-equation pass in core/fit_cov.c). A call ends early when the
// initialisation or the search is over, so a slice never mixes those phases' different costs.
#ifndef CORE_FIT_H
#define CORE_FIT_H

#include <stdbool.h> // bool
#include <stdint.h>  // uint32_t, uint64_t
#include "bins.h"    // bins
#include "config.h"  // FIT_SUBSET_MAX, FIT_PARAMS_MAX, FIT_STAGES_MAX, FIT_TRACE_MAX, FIT_CANDIDATES_MAX, TEMPLATE_POINTS_MAX
#include "err.h"     // core_err
#include "geom.h"    // pose
#include "ridge.h"   // ridge_template, ridge_probe

// Capacities (core/config.h): FIT_SUBSET_MAX, FIT_PROFILE_BINS_MAX, FIT_TEMPLATE_CELLS_MAX, FIT_FOOTPRINT_MAX.

typedef enum fit_param {
    FIT_TX = 0, FIT_TY, FIT_TZ, FIT_RX, FIT_RY, FIT_RZ, // pose moves, local frame (see above)
    FIT_H, FIT_W, FIT_A,                                 // profile height, width (FWHM), total width
    FIT_C1Y, FIT_C1Z, FIT_C3Y, FIT_C3Z,                  // trajectory bend
    FIT_LEN,                                             // template length along the ridge
    FIT_S,                                               // profile fullness (ridge_shape.s): -1 gaussian-like, 0 cosine-like, 1 bead, 2 trapezoid
    FIT_K,                                               // base curvature across the ridge (ridge_shape.k, 1/mm)
    FIT_PARAM_COUNT
} fit_param;
_Static_assert(FIT_PARAM_COUNT <= FIT_PARAMS_MAX, "fit parameters over FIT_PARAMS_MAX");

#define FIT_BIT(p) (1u << (p))
#define FIT_MASK_TRANS (FIT_BIT(FIT_TX) | FIT_BIT(FIT_TY) | FIT_BIT(FIT_TZ))
#define FIT_MASK_ROT (FIT_BIT(FIT_RX) | FIT_BIT(FIT_RY) | FIT_BIT(FIT_RZ))
#define FIT_MASK_POSE (FIT_MASK_TRANS | FIT_MASK_ROT)
#define FIT_MASK_HW (FIT_BIT(FIT_H) | FIT_BIT(FIT_W))
#define FIT_MASK_PAPER (FIT_MASK_POSE | FIT_MASK_HW) // the paper's 8 effective parameters

typedef enum fit_strategy {
    FIT_STRATEGY_AUTO = 0,
    FIT_STRATEGY_A,   // 2 stages, all 8 parameters, reduced points first (naive start)
    FIT_STRATEGY_B,   // 5 stages: position, orientation, h and w, two fine stages (naive start)
    FIT_STRATEGY_C,   // 3 stages: translation + orientation twice, then all; template 1% -> 100%
    FIT_STRATEGY_D,   // operator-guided: start params given, locks honoured, suspend / resume
    FIT_STRATEGY_COUNT
} fit_strategy;

typedef enum fit_stop {
    FIT_STOP_NONE = 0,   // still running (or never started)
    FIT_STOP_CONVERGED,  // every free step fell below its tolerance in the last stage
    FIT_STOP_EVALS,      // the fit's evaluation budget ran out (best so far reported)
    FIT_STOP_TIMEOUT,    // the fit's time budget ran out (best so far reported)
    FIT_STOP_ABORTED,    // fit_abort (best so far reported)
    FIT_STOP_NO_RIDGE,   // no ridge in the scan (fit_step returned CORE_ERR_NO_RIDGE)
} fit_stop;

// Which feature the user inspects (contract: `--feature ridge|groove|any`). For every kind, the reported
// normal points out of the part; RIDGE reports a feature standing out of it (h > 0), GROOVE one cut into
// it (h < 0), ANY the more prominent of either. Out of the part is taken as towards the scanner's +z
// side of the base, unless the scan holds no feature of the kind asked for that way: then the part is
// read as turned over (a ridge whose base normal points away from +z is still a ridge). ANY keeps the
// +z reading.
typedef enum fit_feature {
    FIT_FEATURE_RIDGE = 0,
    FIT_FEATURE_GROOVE,
    FIT_FEATURE_ANY,
    FIT_FEATURE_COUNT
} fit_feature;

// Short lower-case names for reports: "auto", "A".. / "converged", "max_evals", "timeout", "aborted", "no_ridge".
const char *fit_strategy_name(fit_strategy s);
// "ridge", "groove", "any" ("?" for a value out of range).
const char *fit_feature_name(fit_feature f);
const char *fit_stop_name(fit_stop s);

// The fitted (or start) feature, scan frame. Used for the start of D (and optionally of AUTO), and
// returned by fit_get_params.
typedef struct fit_params {
    float axis_point[3]; // template origin: where the centre line meets the base, mid-length
    float axis_dir[3];   // unit, along the ridge (local x); reported (fit_get_params, fit_result) with
                         // its largest-magnitude component positive (ties: the first of x, y, z), so
                         // the same ridge always gets the same sign (the ends c1, c3 swap accordingly)
    float normal[3];     // unit, base normal from base towards crest (local z); made orthogonal to axis_dir
    float h, w;          // ridge_shape profile parameters (not the measured h, w: see fit_result)
    float a, len;        // total width across, length along
    float c1[2], c3[2];  // (y, z) offsets of the trajectory ends in the local frame; 0 = straight
    float s;             // profile fullness (ridge_shape.s) of the fit; output only: a start (D, or
                         // AUTO's given start) begins at the default shape, 0, whatever it holds
    float k;             // the base's curvature across the ridge (ridge_shape.k, 1/scan unit: the base
                         // is z = k y^2 / 2 in the local frame); a start's k (D) is held
} fit_params;

// Reads the clock in microseconds (any epoch, monotonic). ctx is fit_config.clock_ctx.
typedef uint64_t (*fit_clock_fn)(void *ctx);

typedef struct fit_config {
    fit_strategy strategy;
    fit_feature feature;      // which feature is inspected (default FIT_FEATURE_RIDGE)
    ridge_probe probe;        // how the points were recorded (tip compensation: the template is dilated)
    float tip_r;              // ball radius, >= 0 (scan units)
    uint32_t m;               // template points at 100% (0: TEMPLATE_POINTS_DEFAULT); <= TEMPLATE_POINTS_MAX
    float origin[3];          // cloud.origin: added to every reported position
    bool has_start;           // start params given (required for D; for AUTO: skip the initialisation)
    fit_params start;         // scan frame
    uint32_t lock_mask;       // FIT_BIT(p) for each parameter that must not move
    bool has_start_point;     // choose the ridge nearest to start_point (AUTO)
    float start_point[3];     // scan frame
    bool has_h_bounds;        // optional bounds on the h parameter (else derived from the scan)
    float h_lo, h_hi;
    bool has_w_bounds;        // optional bounds on the w parameter (else derived from the scan)
    float w_lo, w_hi;
    uint32_t evals_max;       // whole fit; 0: FIT_EVALS_MAX; > FIT_EVALS_MAX is an error
    uint64_t time_us_max;     // whole fit; 0: no limit (needs now_us otherwise)
    uint32_t slice_us_max;    // each fit_step call returns once this long (us) has passed, one unit done at
                              // least, even with units left: the units' costs vary (0: units alone;
                              // needs now_us otherwise). Changes where slices end, never the result.
    float tol;                // convergence tolerance relative to the scan scale; 0: 1e-3
    fit_clock_fn now_us;      // NULL: no time budgets, stage timeouts or elapsed times
    void *clock_ctx;
} fit_config;

// Fills cfg with the defaults above (AUTO, surface probe, m = TEMPLATE_POINTS_DEFAULT, no budgets).
void fit_config_default(fit_config *cfg);

// One stage of a strategy: the paper's grouping of parameters, fractions of points and timeout.
typedef struct fit_stage {
    uint32_t free_mask;       // parameters this stage moves (minus the config's locks)
    float template_fraction;  // of cfg.m template points, (0, 1]
    float scan_fraction;      // of the footprint-guard subset, (0, 1] (AUTO's guard; 0 elsewhere = off)
    float step_scale;         // initial steps relative to the scan scale
    float guard;              // weight of the footprint guard in the objective (times the strategy's)
    uint32_t evals_max;       // stage budget; running out forces the next stage
    float time_fraction;      // stage timeout as a fraction of cfg.time_us_max (0: none; none when
                              // the fit has no time budget); forces the next stage, as in the paper
    bool surface_only;        // objective: the footprint's orthogonal least squares alone, no M (AUTO's
                              // and D's refinement; needs scan_fraction > 0 and the footprint guard on);
                              // minimised by Levenberg-Marquardt steps, then the pattern search from
                              // steps of 1.5 tolerances (core/fit_lm.c)
    float tol_scale;          // convergence tolerances times this (>= 1: a coarse stage that only hands
                              // a near optimum to a finer one stops sooner; 0 counts as 1)
} fit_stage;

// The stage table of a strategy (count written to *n). Never NULL for a valid strategy.
const fit_stage *fit_strategy_stages(fit_strategy s, uint32_t *n);

// One ridge the initialisation found (scan stored frame).
typedef struct fit_candidate {
    float point[3], dir[3], normal[3]; // axis point, direction, base normal
    float h0, w0;                       // prominence (signed) and FWHM of the binned profile
    float len, a;                       // along-extent of its points, total width chosen for the template
    float score;                        // significance: |prominence| in standard errors of its binned mean
} fit_candidate;

typedef struct fit_trace_row {
    uint64_t t_us;   // since fit_begin
    float M;         // plain M(T, S) of the best parameters at that time (stage's template points)
    float cost;      // the objective the minimiser uses (M + footprint guard for AUTO)
    uint32_t evals;  // evaluations so far
    uint16_t run;    // multi-start run
    uint16_t stage;  // stage index in the strategy table
    uint32_t m;      // template points in use
} fit_trace_row;

typedef struct fit_result {
    fit_stop stop;
    fit_strategy strategy;
    float h, w;              // MEASURED with ridge_measure on the fitted surface profile (contract meaning)
    float h_sigma, w_sigma;  // standard uncertainty (1 sigma) of h, w: the final least squares' covariance
                             // (correlated parameters, neighbour correlation) propagated to the measure
    float h_U95, w_U95;      // expanded uncertainty at 95 % (GUM: Student's t for the effective degrees of freedom)
    float axis_point[3];     // scan frame
    float axis_dir[3];
    float normal[3];
    fit_params params;       // the fitted parameters (scan frame)
    float M, H, D;           // at the fit, full template: M (eq. 4), H (eq. 3), D = max(H(T,S), H(S_f,T))
    float M_trim;            // M over the best 90% of template points
    float rms;               // rms of the template-to-scan distances
    float noise_sigma;       // robust sigma of the scan about its base (initialisation estimate; 0 if none)
    float spacing;           // scan point spacing estimate
    uint32_t evaluations;
    uint64_t elapsed_us;     // fit_begin to the end (0 without a clock)
    uint32_t points_used;    // scan points in the template's footprint (S_f)
    uint32_t m;              // template points of the final evaluation
    uint32_t candidates;     // ridges found by the initialisation (AUTO)
    uint32_t trace_n;
    fit_trace_row trace[FIT_TRACE_MAX];
    const char *no_ridge_why; // FIT_STOP_NO_RIDGE: why (a static string, lower case, no full stop); else NULL
} fit_result;

// Return of fit_step while there is more to do (positive so it never collides with core_err).
#define FIT_RUNNING 1
#define FIT_SUSPENDED 2

#include "fit_state.h" // fit_state (the private working storage, declared by the caller)

// Starts a fit on the scan held in `scan` (stored coordinates; the grid must stay valid and unchanged
// until the fit ends). Copies cfg and checks it; the scale and the initialisation run in fit_step's
// first slices (fit_get_params says CORE_ERR_STATE until the fit has a template).
// @retval CORE_OK             fit_step may be called
// @retval CORE_ERR_ARG        NULL, m == 0 / over capacity, tip_r < 0, bad strategy or feature, D without has_start,
//                             evals_max > FIT_EVALS_MAX, time budget without a clock, bad bounds, tip_r or a
//                             start length or position (relative to origin) over CORE_LENGTH_MAX (config.h),
//                             an unusable start (w <= 0, a too small, len <= 0, axis along the normal)
// @retval CORE_ERR_NAN        a non-finite number in cfg
// @retval CORE_ERR_EMPTY      the scan has no points
core_err fit_begin(fit_state *st, const fit_config *cfg, const bins *scan);

// Advances the fit by at most evals_max units (>= 1): evaluations, or steps of the initialisation or of
// the final measures of about one evaluation's work each (see Time above; they do not count towards
// cfg.evals_max). Returns FIT_RUNNING at the end of the initialisation and of the search.
// @retval FIT_RUNNING        more to do; call again
// @retval FIT_SUSPENDED      suspended: nothing done (call fit_resume)
// @retval CORE_OK            done; fit_get_result gives the outcome (stop reason in it)
// @retval CORE_ERR_EMPTY     the scan has too few points (< 16)
// @retval CORE_ERR_DEGENERATE the points do not span a surface (collinear / coincident), or no base plane
// @retval CORE_ERR_NAN       a non-finite point
// @retval CORE_ERR_NO_RIDGE  AUTO's initialisation: no candidate of the feature asked for stands out of the
//                            noise, or the only ones are a step's edges (the result's no_ridge_why says which);
//                            or the fit is not a ridge to report (also on later calls): h within the noise
//                            or within 3 of its own sigmas, no ridge shape (a flank missing with the base
//                            not level, a step), too little explained, as wide or tall as the scan, narrower
//                            than two spacings, not followed by the surface, the other polarity than
//                            cfg.feature; for AUTO also M beyond 5x the noise combined with 0.38 spacing
//                            (over the best 90 % of the template's points; over all of them with the base
//                            unseen on one side; without one flank with the base level on both sides),
//                            an h or w uncertainty of w/2 or more (core/fit/fit_no_ridge.c; the result's
//                            no_ridge_why says which)
// @retval CORE_ERR_STATE     fit_begin did not succeed
// @retval CORE_ERR_ARG       st NULL or evals_max == 0
int fit_step(fit_state *st, uint32_t evals_max);

// Ends the fit at the next fit_step (which finalises the best parameters so far, stop = ABORTED; while
// initialising, the initialisation ends first and its start is what is measured).
// @retval CORE_OK / CORE_ERR_ARG / CORE_ERR_STATE (not running, or already being measured)
core_err fit_abort(fit_state *st);

// Pauses a running fit (fit_step returns FIT_SUSPENDED); the operator may then read the current
// params, set new ones and change the locks, and resume.
// @retval CORE_OK / CORE_ERR_ARG / CORE_ERR_STATE (not running, still initialising, aborted or being measured)
core_err fit_suspend(fit_state *st);
// Sets the current params (scan frame). Only while suspended, or after the initialisation before the
// first evaluation.
// @retval CORE_OK / CORE_ERR_ARG (NULL, non-unit or parallel axis_dir/normal, w <= 0, a <= w, len <= 0,
//         |h|, w, a, len, a bend offset or axis_point - origin over CORE_LENGTH_MAX)
// @retval CORE_ERR_NAN / CORE_ERR_STATE
core_err fit_set_params(fit_state *st, const fit_params *p);
// Replaces the lock mask. Only while suspended or before the first step. CORE_OK / CORE_ERR_ARG / CORE_ERR_STATE.
core_err fit_set_locks(fit_state *st, uint32_t lock_mask);
// Resumes: the strategy's refinement stages restart from the current params with fresh steps (AUTO:
// one run, no new initialisation), with the remaining whole-fit budget.
// @retval CORE_OK / CORE_ERR_ARG / CORE_ERR_STATE (not suspended)
core_err fit_resume(fit_state *st);

// The best params so far (scan frame). CORE_OK / CORE_ERR_ARG / CORE_ERR_STATE (no params yet: not
// begun, initialising, or no ridge).
core_err fit_get_params(const fit_state *st, fit_params *out);

// The outcome, once fit_step returned CORE_OK.
// @retval CORE_OK
// @retval CORE_ERR_ARG       NULL
// @retval CORE_ERR_STATE     the fit has not finished
// @retval CORE_ERR_NO_RIDGE  the fit ended with no ridge (out->stop == FIT_STOP_NO_RIDGE; other fields
//                            hold the diagnostics: noise_sigma, spacing, evaluations, elapsed_us)
core_err fit_get_result(const fit_state *st, fit_result *out);

// Where a fit stands, for a display or a progress register (read-only; any time after fit_begin).
typedef struct fit_progress_info {
    uint32_t stage;       // index in the strategy's stage table (fit_strategy_stages)
    uint32_t stages_n;    // stages in that table
    uint32_t run;         // multi-start run, from 0 (AUTO starts another when a run failed, or when the
                          // final step refused its candidate: the next on that feature, fit.c)
    uint32_t runs_n;      // runs prepared (most fits use only the first)
    uint32_t evaluations; // objective evaluations so far (the fit's evals_max counts these)
    uint16_t permille;    // 0..999 while running: (stage + fraction of the stage) / stages_n of the current
                          // run, the fraction being the share of the free steps' halvings to their
                          // tolerances done (never decreases within a stage); a further AUTO run starts
                          // again from its first stage, so it may step back then. 1000 once finished.
    float M;              // plain M of the current best parameters (the stage's template points; the
                          // reported M once finished); 0 before the first evaluation
    bool running;         // fit_step has more to do (suspended or not)
    bool initialising;    // the scale and the start are still being worked out (no template yet)
    bool measuring;       // the search is over; the reported measures are being taken
    bool suspended;       // fit_suspend without fit_resume yet
    fit_stop stop;        // FIT_STOP_NONE while running, else the outcome (FIT_STOP_NO_RIDGE included)
} fit_progress_info;

// Fills *out from the state.
// @retval CORE_OK
// @retval CORE_ERR_ARG    NULL
// @retval CORE_ERR_STATE  fit_begin did not succeed (no fit to report on)
core_err fit_get_progress(const fit_state *st, fit_progress_info *out);

// The initialisation's candidates (AUTO), best first; returns how many (0 before or for other strategies).
uint32_t fit_get_candidates(const fit_state *st, fit_candidate *out, uint32_t max);

// Evaluates the plain measures of one parameter set against the scan without running a fit (sweeps,
// Figs. 6 and 7): M, H (template -> scan) of T(p) with m template points. Uses st's buffers, so st
// must not be fitting (call once the initialisation is done and before the first evaluation, while
// suspended, or after the fit ended); it does not change the fit's
// result. Returns CORE_OK, or CORE_ERR_ARG (also: a length over CORE_LENGTH_MAX, as fit_set_params) /
// CORE_ERR_NAN / CORE_ERR_STATE / a ridge_sample error.
core_err fit_measure_params(fit_state *st, const fit_params *p, uint32_t m, float *M_out, float *H_out);

#endif
