// The fit's private working storage, declared by the caller (static) and handled only through
// core/fit.h. Split out so fit.h reads as the contract; nothing here is API.
#ifndef CORE_FIT_STATE_H
#define CORE_FIT_STATE_H

// Included from fit.h after fit_config, fit_stage, fit_candidate and fit_result are declared.
#include <stdbool.h> // bool
#include <stdint.h>  // uint32_t
#include "bins.h"    // bins
#include "geom.h"    // pose
#include "ridge.h"   // ridge_template

// Multi-start runs AUTO may try (the chosen candidate, then yaw perturbations, then other candidates).
#define FIT_RUNS_MAX (FIT_CANDIDATES_MAX + 2u)
// Other candidates AUTO fits after the final step refused the chosen one (fit.c): each is a whole run
// and final step, so the bound keeps a refused fit within (1 + this) fits' time.
#define FIT_FALLBACK_STARTS_MAX 2u


typedef enum fit_phase {
    FIT_PHASE_IDLE = 0, // not begun (or begin failed)
    FIT_PHASE_INIT,     // the scale and the start (AUTO: the initialisation), one step per slice unit
    FIT_PHASE_STAGE,    // running the stage table of the current run
    FIT_PHASE_FINAL,    // computing the reported measures, one step per slice unit
    FIT_PHASE_DONE,     // result ready
    FIT_PHASE_NO_RIDGE, // ended with no ridge
} fit_phase;

// Where a binned profile is taken (core/fit/init_scan.h): the direction (cos, sin in the plane frame)
// and the bins across it. Here because the initialisation keeps it between its steps.
typedef struct profile_geom {
    float ct, sn;   // direction cos/sin in the plane frame
    float c_lo, bw; // first bin's lower edge and bin width
    uint32_t nb;    // bins, <= FIT_PROFILE_BINS_MAX
} profile_geom;

// The robust base plane's search so far (core/fit/init_base.c): the trials' generator and the best
// plane, so its trials can run a few per step.
typedef struct fit_lqs {
    uint32_t seed;
    float best;                 // lowest quantile of squared heights so far (FIT_COST_INFEASIBLE: none)
    float best_n[3], best_p[3]; // its plane: unit normal and a point on it
} fit_lqs;

// The initialisation between its steps (core/fit/fit_init.c): which step comes next, the chunked
// step's position (a trial or an angle), and the values one step hands the next.
typedef struct fit_init_cursor {
    uint32_t step;        // fit_init.c's step
    uint32_t at, count;   // the chunked step: next index, and how many in all
    fit_lqs lqs;
    profile_geom g;       // the profile's direction and bins
    float deg;            // best angle so far (degrees from plane_u)
    float best;           // its score (-1: no angle had 3 filled bins yet)
    float lo, d;          // the angle scan: first angle and step (degrees)
    uint32_t stride;      // the angle scan's subset stride
    float base_sigma;     // the last base quadric's inlier sigma (0: not fitted)
} fit_init_cursor;

// The final measures between their steps (core/fit_result.c).
typedef struct fit_final_cursor {
    uint32_t step;        // fit_result.c's step
    uint32_t mt;          // template points of the measures
    uint32_t buf;         // the template buffer holding them
    float M_occluded;     // M with one flank's share left out
    bins tb;              // the template's own grid (H(S_f, T))
    uint32_t at;          // the footprint pass over the scan: next point
    uint32_t used, hint;  // footprint points so far, the warm start into tb
    float hsf;            // H(S_f, T) so far
    bool measured;        // the fitted profile's h, w could be measured
    float ms_fp;          // the footprint's mean square residual (>= 0)
    bool h_determined;    // h's uncertainty follows from the data (fit_cov.h)
} fit_final_cursor;

// The coordinate-descent pattern search over the parameter vector v.
typedef struct fit_minimiser {
    float v[FIT_PARAMS_MAX];    // pose moves (local, relative to fit_state.ref) and intrinsic values
    float step[FIT_PARAMS_MAX]; // current step per parameter
    float tol[FIT_PARAMS_MAX];  // a parameter has converged when its step is below this
    float lo[FIT_PARAMS_MAX], hi[FIT_PARAMS_MAX];
    uint32_t free_mask;         // stage mask minus locks
    uint32_t k;                 // parameter under trial
    int32_t dir;                // +1 then -1
    bool succeeded;             // the current parameter improved during this visit
    float cost;                 // objective at v
    float M;                    // plain M at v
    bool cost_valid;
    uint8_t need[FIT_PARAMS_MAX];   // halvings from the start step to below the tolerance (progress)
    uint8_t halved[FIT_PARAMS_MAX]; // halvings done so far, at most need (progress: never decreases)
    // Levenberg-Marquardt (fit_lm.c) of the surface-only stages instead of the pattern search.
    bool lm;                        // this stage runs it
    bool lm_have;                   // A, b hold the normal equations at v
    bool lm_hold_s;                 // this pass's trials leave the fullness where it is (fit_lm.c)
    bool lm_hold_w;                 // this pass's trials leave w where it is: held at the a-over-w bound (fit_lm.c)
    uint32_t lm_np;                 // free parameters, in lm_idx
    uint8_t lm_idx[FIT_PARAMS_MAX];
    uint32_t lm_passes;             // normal-equation passes so far
    float lm_lambda;                // damping (relative to diag(A))
    float lm_A[FIT_PARAMS_MAX * FIT_PARAMS_MAX], lm_b[FIT_PARAMS_MAX];
} fit_minimiser;

// A probed profile polyline (y increasing) with its segments (vectors and inverse squared lengths)
// and a uniform-in-y table of the segment under each of RIDGE_PROFILE_SAMPLES_MAX cells.
typedef struct fit_profile {
    bool valid;
    float h, w, s;              // the (h, w, fullness) it was built for
    bool direct;                // built by the direct sampler (fit_cost.c) even at s == 0
    uint32_t n;                 // vertices
    float y[RIDGE_PROFILE_SAMPLES_MAX], z[RIDGE_PROFILE_SAMPLES_MAX];
    float ey[RIDGE_PROFILE_SAMPLES_MAX], ez[RIDGE_PROFILE_SAMPLES_MAX], il2[RIDGE_PROFILE_SAMPLES_MAX];
    float lut_y0, lut_inv;      // cell of y: (y - lut_y0) * lut_inv
    float flat_lo, flat_hi;     // the polyline is flat at z[0] for y <= flat_lo, at z[n-1] for y >= flat_hi
    uint16_t lut[RIDGE_PROFILE_SAMPLES_MAX]; // last vertex at or left of each cell's start
} fit_profile;
_Static_assert(RIDGE_PROFILE_SAMPLES_MAX <= 65535u, "fit_profile.lut holds vertex indices in 16 bits");
// A fuller bump (s != 0, or direct) is sampled straight from its control points at FIT_DIRECT_N
// uniform curve parameters (fit_cost.c).
#define FIT_DIRECT_PER_SPAN 16u
#define FIT_DIRECT_N (FIT_DIRECT_PER_SPAN * (RIDGE_PROFILE_CPS - 3u) + 1u)
_Static_assert(FIT_DIRECT_N <= RIDGE_PROFILE_SAMPLES_MAX, "direct profile samples over capacity");

// Evidence that the footprint holds a ridge (fit_result.c's no-ridge decision).
typedef struct fit_evidence {
    float ms_feature;  // mean squared orthogonal residual to the template profile (< 0: infeasible),
                       // capped at the larger of the fit's cap and |h| / 2 (the feature's own scale),
                       // over the points within the fit's cap of the profile or of the base (the others
                       // are evidence for neither: another feature crossing the footprint, clutter)
    float ms_base;     // the same to the base alone (the template's z = 0)
    uint32_t count;    // footprint points
    uint32_t zone[4];  // points in the zones [base y<0, flank y<0, base y>0, flank y>0]
    float base_level[2]; // mean local z of the base zones' points [y<0, y>0] (0 when empty)
    float base_across[2]; // their mean local y (0 when empty): the lever arm of a level difference
    uint32_t neighbours; // points near the footprint left out as other candidates' bands (AUTO)
    uint32_t flank_column[2];  // subset points over each flank zone [y<0, y>0], whoever's band they lie in
    uint32_t flank_claimed[2]; // those of them in other candidates' bands: a flank the scanner did not see
                               // has none, one that another band claimed has them
    uint32_t crest[2];   // footprint points over the crest (|y| < FIT_ZONE_FLANK_LO w), and those of them
                         // nearer the base than half the template's height
} fit_evidence;

// A starting point for one run.
typedef struct fit_start {
    pose pose;                  // template local -> stored coordinates
    float intr[FIT_PARAMS_MAX]; // values of FIT_H..FIT_LEN (pose entries unused)
    float h_sign;               // +1 ridge, -1 groove (AUTO's guard keeps it)
    float h_min_abs;            // AUTO guard: |h| may not go below this during the search (0: none)
    int32_t owner;              // AUTO: tag of the candidate this run fits (its footprint leaves out the
                                // subset points of the other candidates: sub_owner); -1: none
} fit_start;

typedef struct fit_state {
    fit_phase phase;
    fit_config cfg;
    const bins *scan;
    uint32_t m_full;

    // Scale of the scan (stored frame).
    float spacing, extent, noise_sigma, zspan;
    float noise_plane;          // robust sigma about the base plane (AUTO; other ridges do not inflate it)
    bool base_on_outline;       // AUTO: the base plane is the scan's outline's (a tight crop; fit_init.c)
    float z_quant;              // z step of quantised heights (AUTO's noise floor: step / sqrt(12)); 0: none
    float bb_lo[3], bb_hi[3];
    float r_max;                // distance cap for the nearest-point queries
    float guard_weight;         // weight of the footprint term (0: plain M, the paper's objective)
    float base_step[FIT_PARAMS_MAX]; // initial step of each parameter at step_scale 1
    float step_max[FIT_PARAMS_MAX];  // steps never grow beyond this
    float base_tol[FIT_PARAMS_MAX];  // convergence threshold of each step
    float lo[FIT_PARAMS_MAX], hi[FIT_PARAMS_MAX]; // bounds (pose entries: per-stage moves)

    // Base plane of the initialisation.
    float centroid[3], plane_u[3], plane_v[3], plane_n[3];

    // Stratified scan subset (core/fit/init_scale.c; strays left out): initialisation and footprint guard.
    uint32_t sub_n;
    uint32_t sub_idx[FIT_SUBSET_MAX];
    float sub_h[FIT_SUBSET_MAX];   // initialisation scratch: heights above the base
    float sub_u[FIT_SUBSET_MAX];   // initialisation scratch: in-plane coordinates
    float sub_v[FIT_SUBSET_MAX];
    // The initialisation's scratch sub_c is dead once the stages run: its storage holds the surface
    // stage's point list ls_idx then (FIT_FOOTPRINT_MAX <= FIT_SUBSET_MAX entries, config.h).
    union {
        float sub_c[FIT_SUBSET_MAX]; // initialisation scratch: keep flags, quadric weights, raster cells
        uint32_t ls_idx[FIT_SUBSET_MAX];
    };

    // Footprint list: subset points near the template at fp_pose (fit_cost.c), re-gathered when the
    // template moves by more than half the margin.
    uint32_t fp_n;
    uint32_t fp_idx[FIT_FOOTPRINT_MAX];
    uint32_t fp_owned;           // subset points near the template left out as other candidates' bands
    pose fp_pose;
    float fp_len, fp_a, fp_margin;
    bool fp_valid;
    fit_evidence evidence;       // of the last finalise (the no-ridge decision)

    // Profile model of the footprint residuals (fit_cost.c): the unit bump (h = w = 1, s = 0, undilated,
    // sampled once by fit_begin), the probed profile of the current (h, w, s) built from it (s > 0:
    // sampled from the control points), and two more at h + dh and w + dw for the least squares'
    // derivatives (fit_footprint_normal_eq).
    uint32_t unit_n;
    float unit_y[RIDGE_PROFILE_SAMPLES_MAX], unit_z[RIDGE_PROFILE_SAMPLES_MAX];
    // The direct sampler's unit bump (h = w = 1) of fullness direct_s, the last it sampled: a search
    // step of h or w (most of them) rescales it instead of evaluating the spline again.
    bool direct_valid;
    float direct_s;
    float direct_y[FIT_DIRECT_N], direct_z[FIT_DIRECT_N];
    // ps_ds at s + ds and ps_s0 at s - ds (each clamped to the fullness range) by the direct sampler,
    // for the fullness derivative's central difference (at s == 0 the unit bump and the direct sampler
    // differ by their discretisation).
    fit_profile ps, ps_dh, ps_dw, ps_ds, ps_s0;
    float ls_cap;                // cap of the least-squares residuals (outliers): from noise and spacing

    // Initialisation scratch: binned profile.
    float prof_sum[FIT_PROFILE_BINS_MAX];
    float prof_cnt[FIT_PROFILE_BINS_MAX];
    float prof_mean[FIT_PROFILE_BINS_MAX];
    float prof_max[FIT_PROFILE_BINS_MAX];
    float prof_min[FIT_PROFILE_BINS_MAX];
    float quad[6];               // base quadric h(u, v) over the plane frame (AUTO)
    float quad_sigma;            // robust sigma of its inliers' residuals (AUTO)

    uint32_t cand_n;
    fit_candidate cand[FIT_CANDIDATES_MAX];
    float cand_across[FIT_CANDIDATES_MAX]; // initialisation: each candidate's across offset in the profile frame
    uint32_t steps;                        // initialisation: extremes left out as the edge of a step
    uint8_t cand_tag[FIT_CANDIDATES_MAX];  // each candidate's tag (its index when collected: sub_owner's values)
    // The candidate (tag) whose band each subset point lies in, -1 for the base (AUTO; -1 otherwise).
    int8_t sub_owner[FIT_SUBSET_MAX];

    // Runs and stages.
    uint32_t runs_n, run;
    fit_start runs[FIT_RUNS_MAX];
    const fit_stage *stages;
    uint32_t stages_n, stage;
    uint32_t stage_evals;
    uint64_t stage_t0;
    uint32_t stage_m;            // template points of the current stage
    uint32_t stage_sub;          // subset points of the current stage's guard
    bool stage_surface;          // the current stage minimises the footprint least squares alone
    uint32_t ls_ref;             // points under the template at the surface stage's first evaluation (0: not yet)
    // Where that first evaluation put the template: the least squares' points are those under it there
    // (fit_cost.c), so the point set stays fixed while the stage moves the template.
    pose ls_pose;
    float ls_v[FIT_PARAMS_MAX];
    // The noise's variance across the base normal over its variance along it, estimated at that first
    // evaluation (fit_footprint_noise_shape): the least squares' gradient weights (1: isotropic, none).
    float ls_eps;
    // Those points in footprint-list order, ls_idx[0..ls_ref) (taken at stride ls_stride), while ls_list:
    // until the footprint list is gathered again (fit_cost.c); with eps < 1 the top bit marks the points
    // that first evaluation left in the foot band (FIT_LS_IN_FOOT).
    bool ls_list;
    uint32_t ls_stride;
    fit_minimiser mn;
    pose ref;                    // reference pose of the current stage (moves are relative to it)
    float h_sign, h_min_abs;
    int32_t owner;               // the current run's fit_start.owner

    // Best over runs (complete parameter sets).
    bool best_valid;
    float best_cost;
    pose best_pose;
    float best_intr[FIT_PARAMS_MAX];
    bool run_best_valid;
    uint32_t best_run;           // the run the best came from

    // Fallback after a refusal of the final step (fit.c): the candidates (tags, as bits) refused so far,
    // how many fallback runs were started, and the first refusal's result, reported if all are refused.
    uint32_t refused_owners;
    uint32_t refused_run;        // the run of the first refusal: fallbacks stay on its feature
    uint32_t fallbacks;
    fit_result refused;

    // Template buffers: tmpl[tcur] holds the sample for (tkey, tkey_m); the other takes trials.
    ridge_template tmpl[2];
    uint32_t tcur;
    bool tkey_valid[2];
    float tkey[2][FIT_PARAMS_MAX];
    uint32_t tkey_m[2];
    float wx[FIT_WORK_POINTS_MAX], wy[FIT_WORK_POINTS_MAX], wz[FIT_WORK_POINTS_MAX]; // also init scratch
    uint32_t hints[TEMPLATE_POINTS_MAX];
    float scratch[TEMPLATE_POINTS_MAX];
    uint32_t tcell_start[FIT_TEMPLATE_CELLS_MAX + 1u];
    uint32_t tcursor[FIT_TEMPLATE_CELLS_MAX];

    bool scaled;                 // FIT_PHASE_INIT: the scale is measured (the start comes next)
    fit_init_cursor init;        // FIT_PHASE_INIT
    fit_final_cursor fin;        // FIT_PHASE_FINAL

    // Budgets, control, outcome.
    uint32_t evals, evals_max;
    uint64_t t0;
    bool suspended, aborted, stepped;
    fit_stop stop;
    fit_result result;
} fit_state;

#endif
