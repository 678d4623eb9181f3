// Where a fit starts: the interface of core/fit/ to the rest of the fit (fit.c, fit_result.c); the
// files behind it (init_scale, init_base, init_scan, init_candidates, init_start) are private.
#ifndef CORE_FIT_FIT_INIT_H
#define CORE_FIT_FIT_INIT_H

#include <stdbool.h> // bool
#include "../fit.h"  // fit_state, fit_params, fit_start

// --- fit_init.c ---
// Scale (spacing, extent, bbox) and the subset; always run by fit_begin.
// @retval CORE_OK / CORE_ERR_EMPTY (too few points) / CORE_ERR_DEGENERATE (no surface) / CORE_ERR_NAN
core_err fit_init_scale(fit_state *st);
// AUTO: base, angle scan, candidates, runs, in steps of about one evaluation's work each (a few trial
// planes or angles, or one base fit): fit_init_auto_start once (after fit_init_scale), then
// fit_init_auto_step until it returns anything but FIT_RUNNING (at most FIT_INIT_STEPS_MAX calls).
// @retval FIT_RUNNING         call again
// @retval CORE_OK             runs[0..runs_n) hold the starts
// @retval CORE_ERR_NO_RIDGE   nothing stands out (st->result.no_ridge_why says why)
// @retval CORE_ERR_DEGENERATE no base surface could be fitted
void fit_init_auto_start(fit_state *st);
int fit_init_auto_step(fit_state *st);
// Steps at most: FIT_LMEDS_TRIALS planes at one or more per step, three angle scans of at most
// FIT_ANGLE_STEPS_MAX angles each at one or more per step, and eight single steps.
#define FIT_INIT_STEPS_MAX (256u + 3u * 1024u + 8u)

// --- init_start.c ---
// A-C: the naive start (centroid, horizontal, default h, w).
void fit_init_naive(fit_state *st);
// Fills *out from params given in the scan frame. Returns false when they are unusable.
bool fit_start_from_params(fit_state *st, const fit_params *p, fit_start *out);
// Cap of the least-squares residuals (outliers beyond count as the cap): 5 noise sigmas, half the
// spacing or a tenth of |h|, whichever is largest.
float fit_ls_cap(const fit_state *st, float h);
// Steps, tolerances and bounds of every parameter for the current run.
void fit_init_limits(fit_state *st);

#endif
