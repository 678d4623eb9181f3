// The fit's driver: begin / step (bounded slices) / abort / suspend / resume, runs and stages.
// Each call to fit_step performs at most the requested number of evaluations, checking the whole-fit
// budgets and the stage's budget and timeout before each one, so a controller loop stays responsive.
#include "fit_internal.h" // fit_state, fit_begin, fit_step
#include "fmath.h"        // fm_isfinite, fm_absf, fm_maxf
#include "geom.h"         // vec3_dot
#include "fit/fit_no_ridge.h" // fit_as_tall_as_scan

#define FIT_TRACE_EVERY 8u // accepted improvements between trace rows within a stage
// A fallback candidate is on the refused one's feature within this many of the larger start width.
#define FIT_SAME_FEATURE_W 0.75f

static uint64_t now(const fit_state *st) { return st->cfg.now_us ? st->cfg.now_us(st->cfg.clock_ctx) : 0u; }

void fit_config_default(fit_config *cfg) {
    if (!cfg) return;
    uint8_t *p = (uint8_t *)cfg;
    for (uint32_t i = 0; i < (uint32_t)sizeof *cfg; i++) p[i] = 0u;
    cfg->strategy = FIT_STRATEGY_AUTO;
    cfg->probe = RIDGE_PROBE_SURFACE;
    cfg->m = TEMPLATE_POINTS_DEFAULT;
}

void fit_trace_add(fit_state *st, float M, float cost) {
    fit_result *r = &st->result;
    if (r->trace_n >= FIT_TRACE_MAX) return;
    fit_trace_row *t = &r->trace[r->trace_n++];
    uint64_t n = now(st);
    t->t_us = n >= st->t0 ? n - st->t0 : 0u;
    t->M = M;
    t->cost = cost;
    t->evals = st->evals;
    t->run = (uint16_t)st->run;
    t->stage = (uint16_t)st->stage;
    t->m = st->stage_m;
}

static void start_stage(fit_state *st) {
    const fit_stage *sg = &st->stages[st->stage];
    pose p;
    fit_pose_of(&st->ref, st->mn.v, &p);
    st->ref = p;
    for (uint32_t k = FIT_TX; k <= FIT_RZ; k++) st->mn.v[k] = 0.0f;
    uint32_t m = (uint32_t)(sg->template_fraction * (float)st->m_full + 0.5f);
    if (m < 8u) m = 8u;
    if (m > st->m_full) m = st->m_full;
    st->stage_surface = sg->surface_only && st->guard_weight > 0.0f && sg->scan_fraction > 0.0f;
    if (st->stage_surface) m = FIT_SURFACE_M; // the profile polyline is all it needs
    st->ls_ref = 0;
    if (m != st->stage_m)
        for (uint32_t i = 0; i < TEMPLATE_POINTS_MAX; i++) st->hints[i] = BINS_NO_HINT;
    st->stage_m = m;
    uint32_t sub = 0;
    if (st->guard_weight > 0.0f && sg->scan_fraction > 0.0f) {
        sub = (uint32_t)(sg->scan_fraction * (float)st->sub_n + 0.5f);
        if (sub < 32u) sub = 32u;
        if (sub > st->sub_n) sub = st->sub_n;
    }
    st->stage_sub = sub;
    st->stage_evals = 0;
    st->stage_t0 = now(st);
    fit_min_start(st, sg->free_mask, sg->step_scale, sg->tol_scale);
    fit_lm_start(st); // surface-only stages: Levenberg-Marquardt first (fit_lm.c)
}

// One evaluation of the stage's minimiser: the pattern search, or LM once the stage's first evaluation
// is done, handing the stage to the pattern search when LM gives up. 1 converged, 0 go on, or an error.
static int iterate(fit_state *st) {
    if (!st->mn.lm || !st->mn.cost_valid) return fit_min_iterate(st);
    fit_lm_outcome o;
    core_err e = fit_lm_iterate(st, &o);
    if (e != CORE_OK) return e;
    if (o == FIT_LM_HAND_OVER) fit_min_take_over(st, FIT_HANDOVER_STEP);
    return o == FIT_LM_CONVERGED ? 1 : 0;
}

static void start_run(fit_state *st) {
    const fit_start *s = &st->runs[st->run];
    st->ref = s->pose;
    for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) st->mn.v[p] = p <= FIT_RZ ? 0.0f : s->intr[p];
    st->h_sign = s->h_sign;
    st->h_min_abs = s->h_min_abs;
    st->owner = s->owner;
    fit_init_limits(st);
    st->stage = 0;
    st->stage_m = 0;
    start_stage(st);
}

static core_err check_config(const fit_config *c) {
    if ((uint32_t)c->strategy >= (uint32_t)FIT_STRATEGY_COUNT) return CORE_ERR_ARG;
    if ((uint32_t)c->feature >= (uint32_t)FIT_FEATURE_COUNT) return CORE_ERR_ARG;
    if ((uint32_t)c->probe > (uint32_t)RIDGE_PROBE_VERTICAL) return CORE_ERR_ARG;
    if (!fm_isfinite(c->tip_r) || !fm_isfinite(c->tol) || !fm_isfinite(c->h_lo) || !fm_isfinite(c->h_hi) ||
        !fm_isfinite(c->w_lo) || !fm_isfinite(c->w_hi))
        return CORE_ERR_NAN;
    for (uint32_t k = 0; k < 3u; k++)
        if (!fm_isfinite(c->origin[k]) || !fm_isfinite(c->start_point[k])) return CORE_ERR_NAN;
    if (c->tip_r < 0.0f || c->tip_r > CORE_LENGTH_MAX || c->tol < 0.0f || c->tol >= 1.0f) return CORE_ERR_ARG;
    if (c->m > TEMPLATE_POINTS_MAX || c->evals_max > FIT_EVALS_MAX) return CORE_ERR_ARG;
    if ((c->time_us_max > 0u || c->slice_us_max > 0u) && !c->now_us) return CORE_ERR_ARG;
    if (c->strategy == FIT_STRATEGY_D && !c->has_start) return CORE_ERR_ARG;
    if (c->has_h_bounds && !(c->h_lo < c->h_hi)) return CORE_ERR_ARG;
    if (c->has_w_bounds && !(c->w_lo < c->w_hi && c->w_hi > 0.0f)) return CORE_ERR_ARG;
    return CORE_OK;
}

// Start from params: D always, AUTO or A-C when given. The guard stays on (no floor on |h|).
static core_err begin_from_params(fit_state *st, const fit_params *p) {
    if (!fit_start_from_params(st, p, &st->runs[0])) return CORE_ERR_ARG;
    st->runs_n = 1;
    float h = fm_absf(p->h), w = p->w;
    st->r_max = fm_maxf(fm_maxf(3.0f * h, 2.0f * w), 4.0f * st->spacing);
    st->ls_cap = fit_ls_cap(st, h);
    if (st->cfg.strategy == FIT_STRATEGY_AUTO || st->cfg.strategy == FIT_STRATEGY_D) st->guard_weight = 1.0f;
    else st->r_max = 2.0f * st->extent; // A-C: the paper's plain M, uncapped in effect
    return CORE_OK;
}

core_err fit_begin(fit_state *st, const fit_config *cfg, const bins *scan) {
    if (!st || !cfg || !scan) return CORE_ERR_ARG;
    st->phase = FIT_PHASE_IDLE;
    core_err e = check_config(cfg);
    if (e != CORE_OK) return e;
    st->cfg = *cfg;
    if (st->cfg.m == 0u) st->cfg.m = TEMPLATE_POINTS_DEFAULT;
    if (st->cfg.tol == 0.0f) st->cfg.tol = 1e-3f;
    st->m_full = st->cfg.m;
    st->evals_max = st->cfg.evals_max ? st->cfg.evals_max : FIT_EVALS_MAX;
    st->scan = scan;
    st->evals = 0;
    st->t0 = now(st);
    st->suspended = st->aborted = st->stepped = false;
    st->best_valid = false;
    st->stop = FIT_STOP_NONE;
    st->cand_n = 0;
    st->tcur = 0;
    st->tkey_valid[0] = st->tkey_valid[1] = false;
    st->guard_weight = 0.0f;
    st->fp_valid = false;
    st->ls_list = false;
    st->stage_surface = false;
    st->run = st->stage = 0;
    st->best_run = 0;
    st->refused_owners = 0;
    st->fallbacks = 0;
    st->mn.cost_valid = false;
    st->mn.M = FIT_COST_INFEASIBLE; // no M of an earlier fit reaches this one's progress
    st->scaled = false;
    {
        uint8_t *r = (uint8_t *)&st->result;
        for (uint32_t i = 0; i < (uint32_t)sizeof st->result; i++) r[i] = 0u;
    }
    st->result.strategy = st->cfg.strategy;
    fit_start given;
    if (st->cfg.has_start && !fit_start_from_params(st, &st->cfg.start, &given)) return CORE_ERR_ARG; // at once
    if (scan->n == 0u) return CORE_ERR_EMPTY;
    st->stages = fit_strategy_stages(st->cfg.strategy, &st->stages_n);
    st->phase = FIT_PHASE_INIT; // the scale and the start: fit_step's first slices
    return CORE_OK;
}

// Ends the fit as no ridge found, before the final measures: the result keeps its diagnostics and
// reason; it gets the stop and the time so far.
static int end_no_ridge(fit_state *st) {
    st->phase = FIT_PHASE_NO_RIDGE;
    st->stop = st->result.stop = FIT_STOP_NO_RIDGE;
    uint64_t n = now(st);
    st->result.elapsed_us = n >= st->t0 ? n - st->t0 : 0u;
    return CORE_ERR_NO_RIDGE;
}

// Ends the fit on an error of the initialisation: no ridge (diagnostics kept) or anything else.
static int init_failed(fit_state *st, core_err e) {
    if (e != CORE_ERR_NO_RIDGE) {
        st->phase = FIT_PHASE_IDLE;
        return e;
    }
    return end_no_ridge(st);
}

// The initialisation's figures the result reports (a no-ridge one too).
static void result_of_init(fit_state *st) {
    st->result.noise_sigma = st->noise_sigma;
    st->result.spacing = st->spacing;
    st->result.candidates = st->cand_n;
}

// AUTO's run j starts from a candidate as tall as the scan (fit_as_tall_as_scan of its start height):
// its normal is not the scan's (a tight crop whose base the plane fit took for a wall: the template
// stands on its side, its "height" the scan's width), the fit ends "as tall as the scan" or worse, and
// at full cost: every footprint point lies far from the template (coverage/29 of the corpus at seed
// 11: 1.32 G instructions, ten times any other 1,000-3,000-point fit). Such a run is not fitted.
static bool start_as_tall(const fit_state *st, uint32_t j) {
    const fit_start *s = &st->runs[j];
    return st->cfg.strategy == FIT_STRATEGY_AUTO && s->h_min_abs > 0.0f &&
           fit_as_tall_as_scan(s->intr[FIT_H], st->zspan, st->spacing);
}

static int finish(fit_state *st);

// The initialisation is done: the first run's first stage starts (its first evaluation in the next
// slice); a first run as tall as the scan goes to the final measures as it starts, which refuse it
// (its template's crest is its start height: "as tall as the scan", or an earlier reason).
static void init_done(fit_state *st) {
    result_of_init(st);
    start_run(st);
    st->phase = FIT_PHASE_STAGE;
    fit_trace_add(st, 0.0f, 0.0f);
    st->result.trace_n = 0; // the first real row comes after the first evaluation
    if (start_as_tall(st, 0u)) {
        st->stop = FIT_STOP_CONVERGED;
        (void)finish(st);
    }
}

// One step of the initialisation: the scale (and the unit profile), then the start: from params, AUTO's
// steps (core/fit/fit_init.c) or the naive one. FIT_RUNNING while there is more, else as fit_step.
static int init_step(fit_state *st) {
    if (!st->scaled) {
        core_err e = fit_init_scale(st);
        if (e != CORE_OK) return init_failed(st, e);
        fit_profile_init(st);
        st->scaled = true;
        if (st->cfg.has_start) {
            e = begin_from_params(st, &st->cfg.start);
            if (e != CORE_OK) return init_failed(st, e);
            init_done(st);
        } else if (st->cfg.strategy == FIT_STRATEGY_AUTO) {
            fit_init_auto_start(st);
        } else {
            fit_init_naive(st);
            init_done(st);
        }
        return FIT_RUNNING;
    }
    int r = fit_init_auto_step(st);
    if (r == FIT_RUNNING) return r;
    result_of_init(st);
    if (r != CORE_OK) return init_failed(st, (core_err)r);
    init_done(st);
    return FIT_RUNNING;
}

// True when the call that began at t_call has run its cfg.slice_us_max.
static bool slice_over(const fit_state *st, uint64_t t_call) {
    return st->cfg.slice_us_max > 0u && now(st) - t_call >= st->cfg.slice_us_max;
}

// Up to `units` steps of the initialisation; ends the slice when it is done (evaluations cost more).
static int init_slice(fit_state *st, uint32_t units) {
    uint64_t t_call = now(st);
    for (uint32_t i = 0; i < units; i++) {
        if (i > 0u && slice_over(st, t_call)) return FIT_RUNNING;
        int r = init_step(st);
        if (r != FIT_RUNNING) return r;
        if (st->phase != FIT_PHASE_INIT) return FIT_RUNNING;
    }
    return FIT_RUNNING;
}

static void save_run_best(fit_state *st) {
    fit_pose_of(&st->ref, st->mn.v, &st->best_pose);
    for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) st->best_intr[p] = p <= FIT_RZ ? 0.0f : st->mn.v[p];
    st->best_cost = st->mn.cost;
    st->best_valid = true;
    st->best_run = st->run;
}

// A run failed when AUTO's h ended pinned at its floor (the collapse the guard resists) or the
// template sits where the scan is not (M near the cap).
static bool run_failed(const fit_state *st) {
    if (st->h_min_abs > 0.0f && fm_absf(st->mn.v[FIT_H]) <= 1.05f * st->h_min_abs) return true;
    return st->mn.M > 0.5f * st->r_max;
}

// AUTO's first run failed (run_failed: h at its floor, or the template off the data) where more runs
// would follow (yaw perturbations, other candidates). Over the acceptance corpus at seeds 2026, 7, 11,
// 3 and 5 (2,030 cases) such a chain never ended in a correct measurement: every one was refused after
// up to five whole fits but seed 3's bases/30, reported with a wrong h (0.026 for 0.229, at its
// floor). The fit is refused after the first run instead (seed 7's neg_flat/3: 4 fits, 175.5 M
// instructions, for a refusal).
static bool chain_refused(const fit_state *st, bool failed) {
    return st->cfg.strategy == FIT_STRATEGY_AUTO && failed && st->run == 0u && st->runs_n > 1u;
}

// Ends the fit refused after a failed first run (chain_refused).
static int refuse_collapsed(fit_state *st) {
    fit_result *r = &st->result;
    r->no_ridge_why = "the fit from the candidate's start fails (its height collapses to its floor, or the "
                      "template leaves the data: nothing stands out as a ridge there; crop the scan to the "
                      "feature, or give --start)";
    r->evaluations = st->evals;
    return end_no_ridge(st);
}

// What follows a run's end: the next run (started), the final measures, or a refusal (chain_refused).
typedef enum run_next { RUN_NEXT_STARTED, RUN_NEXT_FINISH, RUN_NEXT_REFUSED } run_next;

static run_next end_run(fit_state *st) {
    bool better = !st->best_valid || st->mn.cost < st->best_cost;
    bool failed = run_failed(st);
    if (better) save_run_best(st);
    if (chain_refused(st, failed)) return RUN_NEXT_REFUSED;
    // The runs after a failed one, until one as tall as the scan (start_as_tall): the best so far stands.
    if (st->cfg.strategy == FIT_STRATEGY_AUTO && failed && st->run + 1u < st->runs_n &&
        !start_as_tall(st, st->run + 1u)) {
        st->run++;
        start_run(st);
        return RUN_NEXT_STARTED;
    }
    return RUN_NEXT_FINISH;
}

// The search is over: the reported measures follow in the next slices (they cost more than an evaluation).
static int finish(fit_state *st) {
    if (!st->best_valid) save_run_best(st);
    st->ls_ref = 0; // the final measures select points by the reported template (fit_cost.c)
    fit_final_start(st);
    st->phase = FIT_PHASE_FINAL;
    return FIT_RUNNING;
}

// True when run j starts on the feature run i started on: its axis within FIT_SAME_FEATURE_W of the
// larger start width from run i's axis (in-plane distance; neighbouring ridges stand 1.5 w apart or
// more, duplicates of one feature a spacing or a bin).
static bool same_feature(const fit_state *st, uint32_t i, uint32_t j) {
    const fit_start *a = &st->runs[i], *b = &st->runs[j];
    float d[3], dir[3] = {a->pose.R[0], a->pose.R[3], a->pose.R[6]};
    for (uint32_t k = 0; k < 3u; k++) d[k] = b->pose.t[k] - a->pose.t[k];
    float along = vec3_dot(d, dir), off2 = vec3_dot(d, d) - along * along;
    float lim = FIT_SAME_FEATURE_W * fm_maxf(a->intr[FIT_W], b->intr[FIT_W]);
    return off2 <= lim * lim;
}

_Static_assert(FIT_CANDIDATES_MAX <= 32u, "refused_owners holds one bit per candidate tag");

// The bit of a run's candidate tag in refused_owners; 0 for a run of no candidate.
static uint32_t owner_bit(int32_t o) { return o >= 0 && o < (int32_t)FIT_CANDIDATES_MAX ? 1u << (uint32_t)o : 0u; }

// The next run of a candidate no refusal has met yet on the refused feature (runs follow the
// candidates' order: nearest the start point or most significant first), or runs_n when there is none.
static uint32_t next_unrefused_run(const fit_state *st) {
    for (uint32_t j = st->run + 1u; j < st->runs_n; j++) {
        uint32_t bit = owner_bit(st->runs[j].owner);
        if (bit == 0u || (st->refused_owners & bit)) continue;
        if (same_feature(st, st->refused_run, j)) return j;
    }
    return st->runs_n;
}

// The final step refused AUTO's best (not plausible as a ridge: fit_no_ridge.c). Candidates a few
// spacings apart on one feature split its evidence, and the chosen one (nearest the start point, or
// the most significant) may be the weak duplicate whose run ends off the feature: the next other
// candidate on that feature gets a whole run and final step of its own, up to FIT_FALLBACK_STARTS_MAX
// of them. Never a candidate on another feature: the user pointed at this one, or it was the most
// significant, and a neighbour's ridge reported instead would be a wrong measurement, not a fallback. Its
// best stands alone (a refused best must not win again on cost). True when a fallback run started; when
// none is left, the first refusal's result is reported, so a fallback never changes why a fit is refused.
static bool fall_back(fit_state *st) {
    if (st->cfg.strategy != FIT_STRATEGY_AUTO || st->cfg.has_start) return false;
    uint32_t bit = owner_bit(st->runs[st->best_run].owner);
    if (st->refused_owners == 0u) st->refused = st->result, st->refused_run = st->best_run;
    st->refused_owners |= bit;
    uint32_t j = bit ? next_unrefused_run(st) : st->runs_n;
    bool out_of_time = st->cfg.time_us_max > 0u && now(st) - st->t0 >= st->cfg.time_us_max;
    if (st->aborted || out_of_time || st->fallbacks >= FIT_FALLBACK_STARTS_MAX || j >= st->runs_n ||
        st->evals >= st->evals_max) {
        if (st->fallbacks > 0u) { // the first refusal, with the whole fit's trace and totals
            fit_result *r = &st->result, *f = &st->refused;
            for (uint32_t k = 0; k < r->trace_n; k++) f->trace[k] = r->trace[k];
            f->trace_n = r->trace_n, f->evaluations = r->evaluations, f->elapsed_us = r->elapsed_us;
            *r = *f;
        }
        return false;
    }
    st->fallbacks++;
    st->best_valid = false;
    st->stop = FIT_STOP_NONE;
    st->result.no_ridge_why = 0;
    st->run = j;
    start_run(st);
    st->phase = FIT_PHASE_STAGE;
    return true;
}

// Up to `units` steps of the final measures (core/fit_result.c).
static int final_slice(fit_state *st, uint32_t units) {
    uint64_t t_call = now(st);
    for (uint32_t i = 0; i < units; i++) {
        if (i > 0u && slice_over(st, t_call)) return FIT_RUNNING;
        int r = fit_final_step(st);
        if (r == FIT_RUNNING) continue;
        if (r == CORE_ERR_NO_RIDGE) {
            if (fall_back(st)) return FIT_RUNNING;
            st->phase = FIT_PHASE_NO_RIDGE;
            st->result.stop = FIT_STOP_NO_RIDGE;
            return CORE_ERR_NO_RIDGE;
        }
        if (r != CORE_OK) {
            st->phase = FIT_PHASE_IDLE;
            return r;
        }
        st->result.stop = st->stop;
        st->phase = FIT_PHASE_DONE;
        return CORE_OK;
    }
    return FIT_RUNNING;
}

int fit_step(fit_state *st, uint32_t evals_max) {
    if (!st || evals_max == 0u) return CORE_ERR_ARG;
    switch (st->phase) {
    case FIT_PHASE_IDLE: return CORE_ERR_STATE;
    case FIT_PHASE_DONE: return CORE_OK;
    case FIT_PHASE_NO_RIDGE: return CORE_ERR_NO_RIDGE;
    case FIT_PHASE_INIT: return init_slice(st, evals_max);
    case FIT_PHASE_FINAL: return final_slice(st, evals_max);
    case FIT_PHASE_STAGE:
    default: break;
    }
    if (st->aborted) {
        st->stop = FIT_STOP_ABORTED;
        return finish(st);
    }
    if (st->suspended) return FIT_SUSPENDED;
    st->stepped = true;
    const uint64_t t_call = now(st);
    for (uint32_t i = 0; i < evals_max; i++) {
        uint64_t t = now(st);
        if (i > 0u && st->cfg.slice_us_max > 0u && t - t_call >= st->cfg.slice_us_max) return FIT_RUNNING;
        if (st->evals >= st->evals_max) {
            st->stop = FIT_STOP_EVALS;
            fit_trace_add(st, st->mn.M, st->mn.cost);
            return finish(st);
        }
        if (st->cfg.time_us_max > 0u && t - st->t0 >= st->cfg.time_us_max) {
            st->stop = FIT_STOP_TIMEOUT;
            fit_trace_add(st, st->mn.M, st->mn.cost);
            return finish(st);
        }
        uint32_t before = st->evals;
        float cost_before = st->mn.cost;
        bool valid_before = st->mn.cost_valid;
        int r = iterate(st);
        if (r < 0) {
            st->phase = FIT_PHASE_IDLE;
            return r;
        }
        st->stage_evals += st->evals - before;
        if (!valid_before || st->mn.cost < cost_before) {
            static const uint32_t every = FIT_TRACE_EVERY;
            if (!valid_before || st->stage_evals % every == 0u) fit_trace_add(st, st->mn.M, st->mn.cost);
        }
        const fit_stage *sg = &st->stages[st->stage];
        uint64_t stage_to = (st->cfg.time_us_max > 0u && sg->time_fraction > 0.0f)
                                ? (uint64_t)(sg->time_fraction * (float)st->cfg.time_us_max)
                                : 0u;
        bool stage_timeout = stage_to > 0u && now(st) - st->stage_t0 >= stage_to;
        bool stage_budget = st->stage_evals >= sg->evals_max;
        if (r == 1 || stage_timeout || stage_budget) {
            fit_trace_add(st, st->mn.M, st->mn.cost);
            if (st->stage + 1u < st->stages_n) {
                st->stage++;
                start_stage(st);
                continue;
            }
            st->stop = r == 1 ? FIT_STOP_CONVERGED : (stage_timeout ? FIT_STOP_TIMEOUT : FIT_STOP_EVALS);
            run_next next = end_run(st);
            if (next == RUN_NEXT_STARTED) continue;
            return next == RUN_NEXT_REFUSED ? refuse_collapsed(st) : finish(st);
        }
    }
    return FIT_RUNNING;
}

core_err fit_abort(fit_state *st) {
    if (!st) return CORE_ERR_ARG;
    // During the initialisation: it ends first (there is nothing to report before), then the start is measured.
    if (st->phase != FIT_PHASE_STAGE && st->phase != FIT_PHASE_INIT) return CORE_ERR_STATE;
    st->aborted = true;
    st->suspended = false;
    return CORE_OK;
}

core_err fit_suspend(fit_state *st) {
    if (!st) return CORE_ERR_ARG;
    if (st->phase != FIT_PHASE_STAGE || st->aborted) return CORE_ERR_STATE;
    st->suspended = true;
    return CORE_OK;
}

static bool may_edit(const fit_state *st) {
    return st->phase == FIT_PHASE_STAGE && !st->aborted && (st->suspended || !st->stepped);
}

core_err fit_set_params(fit_state *st, const fit_params *p) {
    if (!st || !p) return CORE_ERR_ARG;
    if (!may_edit(st)) return CORE_ERR_STATE;
    const float *f = (const float *)p;
    for (uint32_t i = 0; i < (uint32_t)(sizeof *p / sizeof(float)); i++)
        if (!fm_isfinite(f[i])) return CORE_ERR_NAN;
    float n2 = p->normal[0] * p->normal[0] + p->normal[1] * p->normal[1] + p->normal[2] * p->normal[2];
    float d2 = p->axis_dir[0] * p->axis_dir[0] + p->axis_dir[1] * p->axis_dir[1] + p->axis_dir[2] * p->axis_dir[2];
    if (fm_absf(n2 - 1.0f) > 1e-3f || fm_absf(d2 - 1.0f) > 1e-3f) return CORE_ERR_ARG;
    fit_start s;
    if (!fit_start_from_params(st, p, &s)) return CORE_ERR_ARG;
    st->runs[0] = s;
    st->runs_n = 1;
    st->run = 0;
    st->best_valid = false;
    start_run(st);
    return CORE_OK;
}

core_err fit_set_locks(fit_state *st, uint32_t lock_mask) {
    if (!st) return CORE_ERR_ARG;
    if (!may_edit(st)) return CORE_ERR_STATE;
    st->cfg.lock_mask = lock_mask;
    st->mn.free_mask &= ~lock_mask;
    return CORE_OK;
}

core_err fit_resume(fit_state *st) {
    if (!st) return CORE_ERR_ARG;
    if (st->phase != FIT_PHASE_STAGE || !st->suspended) return CORE_ERR_STATE;
    // Restart the stage table from the current parameters, one run, fresh steps.
    fit_start s;
    fit_pose_of(&st->ref, st->mn.v, &s.pose);
    for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) s.intr[p] = p <= FIT_RZ ? 0.0f : st->mn.v[p];
    s.h_sign = st->h_sign;
    s.h_min_abs = st->h_min_abs;
    s.owner = st->owner;
    st->runs[0] = s;
    st->runs_n = 1;
    st->run = 0;
    st->best_valid = false;
    st->suspended = false;
    start_run(st);
    return CORE_OK;
}

core_err fit_get_params(const fit_state *st, fit_params *out) {
    if (!st || !out) return CORE_ERR_ARG;
    if (st->phase == FIT_PHASE_IDLE || st->phase == FIT_PHASE_INIT || st->phase == FIT_PHASE_NO_RIDGE)
        return CORE_ERR_STATE;
    if (st->phase == FIT_PHASE_DONE) {
        *out = st->result.params;
        return CORE_OK;
    }
    if (st->phase == FIT_PHASE_FINAL) { // being measured: the best parameters
        fit_params_of(st, &st->best_pose, st->best_intr, out);
        return CORE_OK;
    }
    pose p;
    fit_pose_of(&st->ref, st->mn.v, &p);
    fit_params_of(st, &p, st->mn.v, out);
    return CORE_OK;
}

core_err fit_get_result(const fit_state *st, fit_result *out) {
    if (!st || !out) return CORE_ERR_ARG;
    if (st->phase == FIT_PHASE_NO_RIDGE) {
        *out = st->result;
        return CORE_ERR_NO_RIDGE;
    }
    if (st->phase != FIT_PHASE_DONE) return CORE_ERR_STATE;
    *out = st->result;
    return CORE_OK;
}

core_err fit_get_progress(const fit_state *st, fit_progress_info *out) {
    if (!st || !out) return CORE_ERR_ARG;
    if (st->phase == FIT_PHASE_IDLE) return CORE_ERR_STATE;
    out->stage = st->stage;
    out->stages_n = st->stages_n;
    out->run = st->run;
    out->runs_n = st->runs_n;
    out->evaluations = st->evals;
    out->suspended = st->suspended;
    bool finished = st->phase == FIT_PHASE_DONE || st->phase == FIT_PHASE_NO_RIDGE;
    out->running = !finished;
    out->initialising = st->phase == FIT_PHASE_INIT;
    out->measuring = st->phase == FIT_PHASE_FINAL;
    out->stop = finished ? st->result.stop : FIT_STOP_NONE;
    if (finished) {
        out->permille = 1000u;
        out->M = st->result.M;
        return CORE_OK;
    }
    const fit_minimiser *mn = &st->mn;
    if (st->phase != FIT_PHASE_STAGE) { // initialising (nothing evaluated yet), or being measured
        out->permille = st->phase == FIT_PHASE_FINAL ? 999u : 0u;
        out->M = st->phase == FIT_PHASE_FINAL && mn->cost_valid && mn->M < FIT_COST_INFEASIBLE ? mn->M : 0.0f;
        return CORE_OK;
    }
    uint32_t need = 0, done = 0;
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++)
        if (mn->free_mask & FIT_BIT(p)) need += mn->need[p], done += mn->halved[p];
    float in_stage = need ? (float)done / (float)need : 0.0f;
    float f = st->stages_n ? ((float)st->stage + in_stage) / (float)st->stages_n : 0.0f;
    uint32_t pm = (uint32_t)(f * 1000.0f);
    out->permille = (uint16_t)(pm > 999u ? 999u : pm);
    // A stage's set-up invalidates its cost until its first evaluation; a slice that ends right there
    // reports the M the previous stage ended at (mn->M, written by this fit once it has evaluated),
    // not 0, which reads as no progress (tests/test_fit.c progress_reported).
    bool have_m = mn->cost_valid || st->evals > 0u;
    out->M = have_m && mn->M < FIT_COST_INFEASIBLE ? mn->M : 0.0f;
    return CORE_OK;
}

uint32_t fit_get_candidates(const fit_state *st, fit_candidate *out, uint32_t max) {
    if (!st || !out) return 0;
    uint32_t n = st->cand_n < max ? st->cand_n : max;
    for (uint32_t i = 0; i < n; i++) {
        out[i] = st->cand[i];
        for (uint32_t k = 0; k < 3u; k++) out[i].point[k] += st->cfg.origin[k];
    }
    return n;
}
