// Levenberg-Marquardt for the surface-only stages (AUTO's and D's refinement): the objective there is
// a least squares (the footprint's orthogonal residuals to the profile), smooth enough near the
// optimum for Gauss-Newton steps, which take a few passes where the coordinate pattern search needs
// two evaluations per parameter per halving of its step (about 170 on a region scan). Each call is one
// evaluation: a pass building the normal equations at v (fit_footprint_normal_eq), or the objective at
// a trial step v + dv with (A + lambda diag A) dv = -b. A trial that lowers the objective is taken (and
// lambda shrinks: closer to Gauss-Newton); one that does not grows lambda (towards a short gradient
// step) and is retried from the same equations. Converged when a taken, lightly damped step moves every
// parameter by less than its tolerance. When instead no step helps (refused at every damping, or
// refused although shorter than the tolerances): the objective is rough there (points crossing the
// foot band or the windows, outliers at the cap; laser scans with occlusion): it says FIT_LM_HAND_OVER,
// and fit.c lets the pattern search (fit_pattern.c) finish the stage from that point with steps of a
// few tolerances. LM never calls the pattern search, nor the other way round. Bounds are kept by clamping;
// a width held at the a-over-w bound leaves the pass's equations, so the others' step is solved without it.
#include "fit_internal.h" // fit_lm_start, fit_lm_iterate, fit_footprint_normal_eq
#include "fmath.h"        // fm_absf, fm_clampf, fm_maxf, fm_minf, fm_sqrtf
#include "ridge.h"        // ridge_a_over_w_min

// Normal-equation passes per stage (a stage normally converges in 3-6).
#define FIT_LM_PASSES_MAX 24u
// Passes the progress estimate counts as the Levenberg-Marquardt part of the stage.
#define FIT_LM_PASSES_TYPICAL 6u
// The halvings the pattern search's part of the stage counts for the progress estimate (it takes
// over with steps of FIT_HANDOVER_STEP tolerances: one halving below them).
#define FIT_LM_POLISH_HALVINGS 1u
#define FIT_LM_LAMBDA0 1e-3f
#define FIT_LM_LAMBDA_MIN 1e-7f
#define FIT_LM_LAMBDA_MAX 1e6f
#define FIT_LM_LAMBDA_UP 8.0f
#define FIT_LM_LAMBDA_DOWN 0.25f

void fit_lm_start(fit_state *st) {
    fit_minimiser *mn = &st->mn;
    mn->lm = st->stage_surface && mn->free_mask != 0u && (mn->free_mask & ~(uint32_t)FIT_DERIV_MASK) == 0u;
    mn->lm_have = false;
    mn->lm_passes = 0;
    mn->lm_lambda = FIT_LM_LAMBDA0;
    if (!mn->lm) return;
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++)
        mn->need[p] = FIT_LM_PASSES_TYPICAL + FIT_LM_POLISH_HALVINGS, mn->halved[p] = 0;
}

// Ends LM's part of the stage at v (cost kept): its progress counted as done. FIT_LM_HAND_OVER.
static fit_lm_outcome polish(fit_state *st) {
    fit_minimiser *mn = &st->mn;
    mn->lm = false;
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++)
        if (mn->halved[p] < FIT_LM_PASSES_TYPICAL) mn->halved[p] = FIT_LM_PASSES_TYPICAL; // progress: forward only
    return FIT_LM_HAND_OVER;
}

// Solves (A + lambda diag(A)) x = -b by Cholesky (n <= FIT_PARAMS_MAX). A parameter the residuals do
// not see (zero diagonal) gets x = 0. Returns false when the damped matrix is not positive definite.
static bool damped_solve(const float *A, const float *b, uint32_t n, float lambda, float *x) {
    float L[FIT_PARAMS_MAX * FIT_PARAMS_MAX];
    float dmax = 0.0f;
    for (uint32_t k = 0; k < n; k++) dmax = fm_maxf(dmax, A[k * n + k]);
    if (!(dmax > 0.0f)) return false;
    const float floor = 1e-9f * dmax;
    for (uint32_t r = 0; r < n; r++) {
        for (uint32_t c = 0; c <= r; c++) {
            float s = A[r * n + c];
            if (r == c) s += lambda * fm_maxf(A[r * n + r], floor) + floor;
            for (uint32_t k = 0; k < c; k++) s -= L[r * n + k] * L[c * n + k];
            if (r == c) {
                if (!(s > 0.0f)) return false;
                L[r * n + r] = fm_sqrtf(s);
            } else {
                L[r * n + c] = s / L[c * n + c];
            }
        }
    }
    float y[FIT_PARAMS_MAX];
    for (uint32_t r = 0; r < n; r++) {
        float s = -b[r];
        for (uint32_t k = 0; k < r; k++) s -= L[r * n + k] * y[k];
        y[r] = s / L[r * n + r];
    }
    for (uint32_t i = 0; i < n; i++) {
        uint32_t r = n - 1u - i;
        float s = y[r];
        for (uint32_t k = r + 1u; k < n; k++) s -= L[k * n + r] * x[k];
        x[r] = s / L[r * n + r];
    }
    return true;
}

// Takes parameter p out of the stored equations: its row and column zeroed (it gets x = 0).
static void hold_param(fit_minimiser *mn, uint32_t p) {
    const uint32_t np = mn->lm_np;
    for (uint32_t k = 0; k < np; k++) {
        if (mn->lm_idx[k] != p) continue;
        for (uint32_t c = 0; c < np; c++) mn->lm_A[k * np + c] = 0.0f, mn->lm_A[c * np + k] = 0.0f;
        mn->lm_b[k] = 0.0f;
    }
}

// Bisections of the fullness's step towards the a-over-w bound: 2^-24 of the step, below a float's
// resolution of the fullness (|s| <= 1).
#define FIT_LM_PROJECT_MAX 24u

// The fullness on the segment from s_ok (feasible: a >= ridge_a_over_w_min(s_ok) w) towards s_want
// nearest s_want that keeps a >= ridge_a_over_w_min(s) w, by bisection (the feasible end kept).
static float project_fullness(float a, float w, float s_ok, float s_want) {
    float lo = 0.0f, hi = 1.0f; // fractions of the step: lo feasible, hi not
    for (uint32_t i = 0; i < FIT_LM_PROJECT_MAX; i++) {
        float t = 0.5f * (lo + hi);
        if (a >= ridge_a_over_w_min(s_ok + t * (s_want - s_ok)) * w) lo = t;
        else hi = t;
    }
    return s_ok + lo * (s_want - s_ok);
}

// A new pass: the normal equations at v over the free parameters. Nothing free: converged.
static core_err build_pass(fit_state *st, fit_lm_outcome *out) {
    fit_minimiser *mn = &st->mn;
    uint32_t np = 0;
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++)
        if (mn->free_mask & FIT_BIT(p)) mn->lm_idx[np++] = (uint8_t)p;
    mn->lm_np = np;
    if (np == 0u) return *out = FIT_LM_CONVERGED, CORE_OK; // nothing free
    core_err e = fit_footprint_normal_eq(st, mn->v, np, mn->lm_idx, mn->lm_A, mn->lm_b);
    if (e != CORE_OK) return e;
    mn->lm_have = true;
    mn->lm_hold_s = false;
    mn->lm_hold_w = false;
    mn->lm_passes++;
    for (uint32_t k = 0; k < np; k++) {
        uint32_t p = mn->lm_idx[k];
        if (mn->halved[p] < mn->need[p]) mn->halved[p]++;
    }
    return *out = FIT_LM_GO_ON, CORE_OK;
}

// The damped step x of the stored equations; false when no damping up to LAMBDA_MAX solves them.
static bool solve_step(fit_minimiser *mn, float *x) {
    // A singular system at this damping: damp harder (no evaluation spent; bounded by LAMBDA_MAX).
    for (uint32_t tries = 0; !damped_solve(mn->lm_A, mn->lm_b, mn->lm_np, mn->lm_lambda, x); tries++) {
        mn->lm_lambda *= FIT_LM_LAMBDA_UP;
        if (mn->lm_lambda > FIT_LM_LAMBDA_MAX || tries > 32u) return false;
    }
    return true;
}

// The template's total width a (no stage's LM frees it) bounds w and the fullness jointly: a >=
// ridge_a_over_w_min(s) w (ridge.h). A step past that bound is infeasible at every damping along
// the same direction, so damping alone shrank every parameter's step to nothing (coverage/14 of
// the corpus: eight passes at lambda up to 2e3, then a pattern search of 170 evaluations doing LM's
// work). The trial keeps w where it is when the bound would be crossed even at the current
// fullness, and moves the fullness as far towards its step as the bound lets it (project_fullness).
// Holding the fullness where it was instead froze it for the whole stage whenever its step pointed
// at the bound: LM then "converged" with the others and the pattern search after it did the
// fullness's work at 1.5 tolerances, doubling (coverage/29 of the corpus, from a stage 3 that
// skipped converged parameters: a fullness step of -0.67 wanted on every pass, none taken, LM's
// end at 1.9 times the cost the pattern search then reached, 181 evaluations, most of the gain
// the fullness's). True when w is held there (the step wanted it past the bound).
static bool keep_width_bound(const fit_minimiser *mn, float *trial) {
    if (!(trial[FIT_A] < ridge_a_over_w_min(trial[FIT_S]) * trial[FIT_W])) return false;
    bool pinned = trial[FIT_A] < ridge_a_over_w_min(mn->v[FIT_S]) * trial[FIT_W];
    if (pinned) trial[FIT_W] = mn->v[FIT_W];
    trial[FIT_S] = project_fullness(trial[FIT_A], trial[FIT_W], mn->v[FIT_S], trial[FIT_S]);
    return pinned;
}

// The trial v + x within the bounds (see keep_width_bound); *small when every parameter moves by less
// than its tolerance, *moved when one moves at all. True when w was held at the a-over-w bound.
static bool trial_of(const fit_minimiser *mn, const float *x, float *trial, bool *small, bool *moved) {
    const uint32_t np = mn->lm_np;
    for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) trial[p] = mn->v[p];
    for (uint32_t k = 0; k < np; k++) {
        uint32_t p = mn->lm_idx[k];
        if (!(mn->free_mask & FIT_BIT(p))) continue; // locked since the equations were built
        if ((p == FIT_S && mn->lm_hold_s) || (p == FIT_W && mn->lm_hold_w)) continue;
        trial[p] = fm_clampf(mn->v[p] + x[k], mn->lo[p], mn->hi[p]);
    }
    bool pinned = keep_width_bound(mn, trial);
    *small = true, *moved = false;
    for (uint32_t k = 0; k < np; k++) {
        uint32_t p = mn->lm_idx[k];
        *small &= fm_absf(trial[p] - mn->v[p]) < mn->tol[p];
        *moved |= trial[p] != mn->v[p];
    }
    return pinned;
}

// The trial of this pass at its damping in trial (*small, *moved as trial_of). False when no damping
// solves the equations.
static bool next_trial(fit_minimiser *mn, float *trial, bool *small, bool *moved) {
    float x[FIT_PARAMS_MAX];
    // Fullness held at a bound it presses against (the flat end's RIDGE_S_MAX, the long tail's -1) leaves the
    // system: a clamped step would no longer be the solution for the others, and every trial would
    // fail.
    for (uint32_t k = 0; k < mn->lm_np; k++) {
        uint32_t p = mn->lm_idx[k];
        if (p != FIT_S) continue;
        bool pressing = (mn->v[p] <= mn->lo[p] && mn->lm_b[k] > 0.0f) || (mn->v[p] >= mn->hi[p] && mn->lm_b[k] < 0.0f);
        if (pressing) hold_param(mn, FIT_S);
    }
    if (!solve_step(mn, x)) return false;
    if (!trial_of(mn, x, trial, small, moved) || mn->lm_hold_w) return true;
    bool s_cut = false; // the bound cut the fullness's step short too
    for (uint32_t k = 0; k < mn->lm_np; k++)
        if (mn->lm_idx[k] == FIT_S && !mn->lm_hold_s)
            s_cut = trial[FIT_S] != fm_clampf(mn->v[FIT_S] + x[k], mn->lo[FIT_S], mn->hi[FIT_S]);
    // w held at the bound, and the fullness with it when the bound cut its step: the others' step
    // was solved with them moving, so it is not theirs (on coverage/29 of the corpus every pass's first
    // trial was refused for it, and lambda climbed until the step was short enough not to matter). They
    // leave this pass's equations and the others' step is solved again (no evaluation spent).
    mn->lm_hold_w = true;
    hold_param(mn, FIT_W);
    if (s_cut) mn->lm_hold_s = true, hold_param(mn, FIT_S);
    if (!solve_step(mn, x)) return false;
    (void)trial_of(mn, x, trial, small, moved);
    return true;
}

// One evaluation; its outcome (FIT_LM_GO_ON, FIT_LM_CONVERGED or FIT_LM_HAND_OVER) in *out.
static core_err lm_iterate(fit_state *st, fit_lm_outcome *out) {
    fit_minimiser *mn = &st->mn;
    if (!mn->lm_have) {
        if (mn->lm_passes >= FIT_LM_PASSES_MAX) return *out = polish(st), CORE_OK;
        return build_pass(st, out);
    }
    float trial[FIT_PARAMS_MAX];
    bool small, moved;
    if (!next_trial(mn, trial, &small, &moved)) return *out = polish(st), CORE_OK;
    if (!moved) return *out = polish(st), CORE_OK; // pinned at the bounds
    float c, M;
    uint32_t buf;
    core_err e = fit_evaluate(st, trial, st->stage_m, st->stage_sub, &c, &M, &buf);
    if (e != CORE_OK) return e;
    if (c < mn->cost) {
        for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) mn->v[p] = trial[p];
        mn->cost = c;
        mn->M = M;
        fit_accept_buffer(st, buf);
        mn->lm_lambda = fm_maxf(mn->lm_lambda * FIT_LM_LAMBDA_DOWN, FIT_LM_LAMBDA_MIN);
        mn->lm_have = false;
        // A short, lightly damped step taken is Gauss-Newton's own end: the stage has converged. Handing
        // it to the pattern search instead polished at 1.5 tolerances, two evaluations per free
        // parameter and sweep for gains within the tolerances (corpus seed 2026 coverage/20: 16 LM
        // evaluations, then 38 of polish; callgrind 182.7 -> 167.8 M; every verdict at seeds 2026, 7,
        // 11 as before). A heavily damped step is short, not converged; but with w held at its bound a
        // short step is the others' (their damping grew from the refused trials that moved w off the
        // bound): without this, seed 7's coverage/14 took 11 passes at lambda 1-16 for a cost 0.7 % lower.
        if (small && mn->lm_lambda < 1.0f) *out = FIT_LM_CONVERGED;
        else *out = (small && mn->lm_hold_w) ? polish(st) : FIT_LM_GO_ON;
        return CORE_OK;
    }
    // A trial the objective cannot take at all (infeasible, not merely worse) while the fullness moves:
    // its step crossed where the profile family has no shape (on coverage/29 of the corpus a fullness
    // step of 0.03 already, while the same step of the other parameters halves the cost). Damping would
    // shorten every step for it, to nothing (four passes, then a pattern search of some 200
    // evaluations): this pass's trials leave the fullness where it is instead, at the same damping;
    // the next pass has it again.
    if (!(c < FIT_COST_INFEASIBLE) && !mn->lm_hold_s && (mn->free_mask & FIT_BIT(FIT_S))) {
        mn->lm_hold_s = true;
        hold_param(mn, FIT_S); // and the others' step solved without it: the one that moved it is not theirs
        return *out = FIT_LM_GO_ON, CORE_OK;
    }
    mn->lm_lambda *= FIT_LM_LAMBDA_UP;
    *out = (small || mn->lm_lambda > FIT_LM_LAMBDA_MAX) ? polish(st) : FIT_LM_GO_ON;
    return CORE_OK;
}

core_err fit_lm_iterate(fit_state *st, fit_lm_outcome *out) {
    *out = FIT_LM_GO_ON;
    return lm_iterate(st, out);
}
