// Coordinate-descent pattern search, one evaluation per call so a fit runs in bounded slices.
// Each free parameter in turn is tried at v + step, then v - step; a success keeps going the same way
// with the step doubled (up to step_max), a failure on both sides halves the step and moves on.
// Converged when every free step is below its tolerance; a success must clear FIT_GAIN_REL_MIN of
// the cost (FIT_GAIN_REL_MIN_SURFACE for the along-axis slide in the surface stages). No allocation,
// no gradients: M is not smooth (nearest-point switches), so a derivative-free search is the robust choice. The surface-only stages'
// least squares is smooth enough for Levenberg-Marquardt steps (fit_lm.c); fit.c chooses between the
// two for each stage and hands the stage over to this search (fit_min_take_over) when LM gives up.
#include "fit_internal.h" // fit_state, fit_min_iterate
#include "fmath.h"        // fm_clampf, fm_minf

// Halvings counted for the progress estimate (a step 2^64 times its tolerance is never reached).
#define FIT_HALVINGS_MAX 64u
// A trial counts as better only when it lowers the cost by more than this fraction of it: the cost is
// a float sum over hundreds to thousands of points, whose rounding alone moves it by about 1e-6 of
// its value, so a smaller "gain" is noise. Without the margin a parameter the objective barely sees (the
// template sliding along its own axis) keeps winning such gains, doubling its step each time, and the
// stage never converges: hundreds of evaluations for a change in the seventh digit.
#define FIT_GAIN_REL_MIN 1e-5f
// The fullness's tolerance in the coarse stages (tol_scale > 1) over the other parameters' factor.
#define FIT_S_COARSE_TOL 10.0f
// The along-axis slide in the surface stages: there the scan side's point set is fixed and keeps its
// cross-section distances beyond the template's ends (fit_cost.c), so the slide moves the cost only
// through the template's side (probes measured to their nearest scan points, switching from one point
// to the next in steps of a few 1e-5 of the cost) and the bend. The polish after LM (fit_lm.c hands
// it over at 1.5 tolerances) took those steps for gains on every sweep, doubling the slide up to
// 0.6 mm, 22 evaluations a sweep: coverage/29 of the corpus spent 110 of them after its last real
// gain. A slide's gain there must clear this (corpus seed 2026: coverage/29 503 -> 396 evaluations,
// h and w as before to 9 digits).
#define FIT_GAIN_REL_MIN_SURFACE 1e-4f

static uint32_t next_free(uint32_t mask, uint32_t k) {
    for (uint32_t i = 1; i <= FIT_PARAM_COUNT; i++) {
        uint32_t j = (k + i) % FIT_PARAM_COUNT;
        if (mask & FIT_BIT(j)) return j;
    }
    return k;
}

void fit_min_start(fit_state *st, uint32_t free_mask, float step_scale, float tol_scale) {
    fit_minimiser *mn = &st->mn;
    uint32_t all = FIT_BIT(FIT_PARAM_COUNT) - 1u;
    mn->free_mask = free_mask & ~st->cfg.lock_mask & all;
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++) {
        mn->step[p] = fm_minf(st->base_step[p] * step_scale, st->step_max[p]);
        mn->tol[p] = st->base_tol[p] * (tol_scale > 1.0f ? tol_scale : 1.0f);
        // The fullness converges at tol where it is measured (the last stage, core/fit/init_start.c);
        // AUTO's coarse stages only place it for that stage, at the ten times coarser step it had.
        if (p == FIT_S && tol_scale > 1.0f) mn->tol[p] *= FIT_S_COARSE_TOL;
        mn->lo[p] = st->lo[p];
        mn->hi[p] = st->hi[p];
        if (!(mn->step[p] > mn->tol[p])) mn->step[p] = 2.0f * mn->tol[p];
        uint8_t need = 0;
        for (float sz = mn->step[p]; sz >= mn->tol[p] && need < FIT_HALVINGS_MAX; sz *= 0.5f) need++;
        mn->need[p] = need;
        mn->halved[p] = 0;
    }
    mn->k = next_free(mn->free_mask, FIT_PARAM_COUNT - 1u);
    mn->dir = 1;
    mn->succeeded = false;
    mn->cost_valid = false;
}

void fit_min_take_over(fit_state *st, float steps_in_tol) {
    fit_minimiser *mn = &st->mn;
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++) mn->step[p] = fm_minf(steps_in_tol * mn->tol[p], st->step_max[p]);
}

static bool converged(const fit_minimiser *mn) {
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++)
        if ((mn->free_mask & FIT_BIT(p)) && mn->step[p] >= mn->tol[p]) return false;
    return true;
}

// Gives up on the current parameter for this visit and moves to the next one.
static void fail_move(fit_minimiser *mn) {
    if (!mn->succeeded && mn->dir > 0) {
        mn->dir = -1;
        return;
    }
    mn->step[mn->k] *= 0.5f;
    if (mn->halved[mn->k] < mn->need[mn->k]) mn->halved[mn->k]++;
    mn->k = next_free(mn->free_mask, mn->k);
    mn->dir = 1;
    mn->succeeded = false;
}

int fit_min_iterate(fit_state *st) {
    fit_minimiser *mn = &st->mn;
    uint32_t buf;
    if (!mn->cost_valid) {
        core_err e = fit_evaluate(st, mn->v, st->stage_m, st->stage_sub, &mn->cost, &mn->M, &buf);
        if (e != CORE_OK) return e;
        if (mn->cost < FIT_COST_INFEASIBLE) fit_accept_buffer(st, buf);
        mn->cost_valid = true;
        return mn->free_mask == 0u ? 1 : 0;
    }
    if (mn->free_mask == 0u || converged(mn)) return 1;
    // Moves pinned at a bound need no evaluation: skip them (at most two per parameter).
    for (uint32_t tries = 0; tries < 2u * FIT_PARAM_COUNT + 2u; tries++) {
        uint32_t k = mn->k;
        float trial_k = fm_clampf(mn->v[k] + (float)mn->dir * mn->step[k], mn->lo[k], mn->hi[k]);
        if (trial_k == mn->v[k]) {
            fail_move(mn);
            if (converged(mn)) return 1;
            continue;
        }
        float trial[FIT_PARAMS_MAX];
        for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) trial[p] = mn->v[p];
        trial[k] = trial_k;
        float c, M;
        core_err e = fit_evaluate(st, trial, st->stage_m, st->stage_sub, &c, &M, &buf);
        if (e != CORE_OK) return e;
        float gain_min = st->stage_surface && k == FIT_TX ? FIT_GAIN_REL_MIN_SURFACE : FIT_GAIN_REL_MIN;
        if (c < mn->cost - gain_min * mn->cost) {
            mn->v[k] = trial_k;
            mn->cost = c;
            mn->M = M;
            fit_accept_buffer(st, buf);
            mn->step[k] = fm_minf(2.0f * mn->step[k], st->step_max[k]);
            mn->succeeded = true;
        } else {
            fail_move(mn);
        }
        return converged(mn) ? 1 : 0;
    }
    return 1;
}
