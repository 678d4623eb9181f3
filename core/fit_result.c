// The reported outcome of a fit: the measures of the full template at the best parameters (M, H,
// trimmed M, rms; D with the footprint part H(S_f, T); points_used = |S_f|), the contract's h and w
// measured on the fitted profile (ridge_measure), the pose in the scan frame, and the uncertainty of
// h and w (fit_cov.c: the least squares' covariance propagated to the measure, with U95).
#include "bins.h"         // bins_nearest, bins_build
#include "dist.h"         // dist_template_to_scan
#include "fit_internal.h" // fit_final_start, fit_final_step
#include "fit_cov.h"      // fit_uncertainty_of
#include "fmath.h"        // fm_sqrtf, fm_absf
#include "fit/fit_no_ridge.h" // fit_no_ridge_reason
#include "select.h"       // select_nth


void fit_params_of(const fit_state *st, const pose *p, const float intr[FIT_PARAMS_MAX], fit_params *out) {
    // Canonical sign (fit.h): the axis's largest-magnitude component positive. The template is
    // symmetric under x -> -x, y -> -y (the normal kept): the ends swap and their across offsets flip.
    uint32_t big = 0;
    for (uint32_t k = 1; k < 3u; k++)
        if (fm_absf(p->R[k * 3u]) > fm_absf(p->R[big * 3u])) big = k;
    float sg = p->R[big * 3u] < 0.0f ? -1.0f : 1.0f;
    for (uint32_t k = 0; k < 3u; k++) {
        out->axis_point[k] = p->t[k] + st->cfg.origin[k];
        out->axis_dir[k] = sg * p->R[k * 3u];
        out->normal[k] = p->R[k * 3u + 2u];
    }
    out->h = intr[FIT_H], out->w = intr[FIT_W], out->a = intr[FIT_A], out->len = intr[FIT_LEN];
    out->s = intr[FIT_S];
    out->k = intr[FIT_K]; // the same under the canonical sign's y -> -y
    if (sg > 0.0f) {
        out->c1[0] = intr[FIT_C1Y], out->c1[1] = intr[FIT_C1Z];
        out->c3[0] = intr[FIT_C3Y], out->c3[1] = intr[FIT_C3Z];
    } else {
        out->c1[0] = -intr[FIT_C3Y], out->c1[1] = intr[FIT_C3Z];
        out->c3[0] = -intr[FIT_C1Y], out->c3[1] = intr[FIT_C1Z];
    }
}

// Leaving out the worst share of the points, whatever they are, also forgave a template standing off
// the data across its whole section (slid past the recorded end of a ridge: M 1.4 mm at a 0.43 mm
// spacing, reported ok); a wall in the scanner's shadow takes one flank's points only.
float fit_m_without_flank(float *d, const float *y, uint32_t m, float flank) {
    if (m == 0u) return 0.0f;
    float side[2] = {0.0f, 0.0f};
    for (uint32_t i = 0; i < m; i++)
        if (fm_absf(y[i]) <= flank && y[i] != 0.0f) side[y[i] > 0.0f ? 1u : 0u] += d[i];
    const bool right = side[1] > side[0]; // the flank left out: the one farther from the data
    uint32_t n = 0;
    for (uint32_t i = 0; i < m; i++) {
        bool out = fm_absf(y[i]) <= flank && y[i] != 0.0f && (y[i] > 0.0f) == right;
        if (!out) d[n++] = d[i]; // in place: the kept distances move down, none is read twice
    }
    if (n == 0u) return 0.0f;
    uint32_t keep = n - (uint32_t)(FIT_M_TRIM * (float)n);
    if (keep == 0u) keep = 1u;
    if (keep < n) (void)select_nth(d, n, keep - 1u); // the keep smallest now lead
    float sum = 0.0f;
    for (uint32_t i = 0; i < keep; i++) sum += d[i];
    return sum / (float)keep;
}

static core_err no_ridge(fit_result *r, const char *why) {
    r->no_ridge_why = why;
    return CORE_ERR_NO_RIDGE;
}

// Turns the best pose into its canonical twin (fit.h: the axis's largest-magnitude component
// positive) before anything is measured: the template is the same surface under x -> -x, y -> -y,
// but its sample points are not placed symmetrically along x, so M, H and D must be taken on the
// sampling a user rebuilds from the reported parameters, not on its mirror image.
static void canonicalise_best(fit_state *st) {
    float *R = st->best_pose.R;
    uint32_t big = 0;
    for (uint32_t k = 1; k < 3u; k++)
        if (fm_absf(R[k * 3u]) > fm_absf(R[big * 3u])) big = k;
    if (!(R[big * 3u] < 0.0f)) return;
    for (uint32_t k = 0; k < 3u; k++) {
        R[k * 3u] = -R[k * 3u];
        R[k * 3u + 1u] = -R[k * 3u + 1u];
    }
    float *v = st->best_intr;
    float c1y = v[FIT_C1Y], c1z = v[FIT_C1Z];
    v[FIT_C1Y] = -v[FIT_C3Y], v[FIT_C1Z] = v[FIT_C3Z];
    v[FIT_C3Y] = -c1y, v[FIT_C3Z] = c1z;
}

// Sets the pose's across column to normal x axis (y = z x x, in this order of operations), as anyone
// rebuilding the template from the reported axis_dir and normal computes it (sim/template_build.c),
// so the reported measures are taken on exactly that pose; the iterated column differs by an ulp.
static void across_from_axes(fit_state *st) {
    float *R = st->best_pose.R;
    const float x[3] = {R[0], R[3], R[6]}, z[3] = {R[2], R[5], R[8]};
    R[1] = z[1] * x[2] - z[2] * x[1];
    R[4] = z[2] * x[0] - z[0] * x[2];
    R[7] = z[0] * x[1] - z[1] * x[0];
}

// The final measures' steps, in order (fit_final_step runs one per call).
enum final_step {
    FINAL_TEMPLATE,  // T(v) of the full template, transformed into wx, wy, wz (one evaluation)
    FINAL_M,         // M, H, trimmed M, rms over the template
    FINAL_OCCLUDED,  // M without one flank's share too; the pose reported; the template's own grid
    FINAL_FOOTPRINT, // S_f and H(S_f, T) over every scan point, FIT_FINAL_STEP_POINTS at a time
    FINAL_MEASURE,   // the contract's h, w on the fitted profile; the footprint's mean square
    FINAL_SIGMA,     // their uncertainty
    FINAL_DECIDE,    // the evidence and the no-ridge decision
};

// The intrinsic values of the best parameters, pose moves zero (the measures are taken at ref).
static void best_v(const fit_state *st, float v[FIT_PARAMS_MAX]) {
    for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) v[p] = p <= FIT_RZ ? 0.0f : st->best_intr[p];
}

void fit_final_start(fit_state *st) { st->fin.step = FINAL_TEMPLATE; }

// The best parameters made canonical, v their intrinsic values (out), and T(v) with the full template
// into wx, wy, wz (one evaluation) for the measures below.
static core_err final_template(fit_state *st, float v[FIT_PARAMS_MAX]) {
    canonicalise_best(st);
    across_from_axes(st);
    st->ref = st->best_pose;
    st->stage_surface = false; // the measures below are plain means over the footprint
    best_v(st, v); // after canonicalise_best: the ends' offsets may have swapped
    uint32_t m = st->m_full;
    for (uint32_t i = 0; i < TEMPLATE_POINTS_MAX; i++) st->hints[i] = BINS_NO_HINT;
    float c0, M0;
    uint32_t buf0;
    core_err e = fit_evaluate(st, v, m, 0u, &c0, &M0, &buf0);
    if (e != CORE_OK) return e;
    uint32_t buf = st->tcur;
    for (uint32_t k = 0; k < 2u; k++)
        if (st->tkey_valid[k] && st->tkey_m[k] == m) buf = k;
    const ridge_template *t = &st->tmpl[buf];
    st->fin.buf = buf;
    st->fin.mt = t->m < m ? t->m : m;
    return CORE_OK;
}

// M of the template, with `trim` of its points left out as dist_query says.
static core_err final_dist(fit_state *st, float trim, dist_stats *ds) {
    dist_query q = {st->wx, st->wy, st->wz, 0, st->fin.mt, 3.0e38f, st->hints, trim, st->scratch};
    return dist_template_to_scan(st->scan, &q, ds);
}

// The next FIT_FINAL_STEP_POINTS scan points of the footprint S_f and H(S_f, T) against the
// template in its own grid; true when every point is done.
static bool final_footprint(fit_state *st, const float v[FIT_PARAMS_MAX]) {
    fit_final_cursor *c = &st->fin;
    const bins *b = st->scan;
    float half_len = 0.5f * v[FIT_LEN], half_a = 0.5f * v[FIT_A];
    uint32_t to = b->n - c->at > FIT_FINAL_STEP_POINTS ? c->at + FIT_FINAL_STEP_POINTS : b->n;
    for (uint32_t i = c->at; i < to; i++) {
        float p3[3] = {b->x[i], b->y[i], b->z[i]}, l[3];
        geom_apply_inverse_point(&st->best_pose, p3, l);
        if (fm_absf(l[0]) > half_len || fm_absf(l[1]) > half_a) continue;
        c->used++;
        c->hsf = fm_maxf(c->hsf, bins_nearest(&c->tb, p3[0], p3[1], p3[2], 3.0e38f, &c->hint));
    }
    c->at = to;
    return c->at >= b->n;
}

// The contract's h, w measured on the fitted surface profile, and the footprint's mean square.
static core_err final_measure(fit_state *st, const float v[FIT_PARAMS_MAX]) {
    fit_result *r = &st->result;
    ridge_shape s;
    fit_shape_of(st, v, &s);
    float hm = 0.0f, wm = 0.0f;
    st->fin.measured = ridge_measure(&s, &hm, &wm) == CORE_OK;
    r->h = hm, r->w = wm;
    uint32_t fp_count = 0;
    float F0;
    core_err se = fit_footprint_ms(st, v, st->m_full, &F0, &fp_count);
    if (se != CORE_OK) return se;
    st->fin.ms_fp = F0 > 0.0f ? F0 : 0.0f;
    return CORE_OK;
}

// The uncertainty of the measured h, w.
static core_err final_sigma(fit_state *st, const float v[FIT_PARAMS_MAX]) {
    fit_result *r = &st->result;
    fit_uncertainty u;
    core_err se = fit_uncertainty_of(st, v, r->h, r->w, &u);
    if (se != CORE_OK) return se;
    st->fin.h_determined = u.determined;
    r->h_sigma = u.h_sigma, r->w_sigma = u.w_sigma, r->h_U95 = u.h_U95, r->w_U95 = u.w_U95;
    return CORE_OK;
}

// The rest of the result, the evidence and the no-ridge decision: CORE_OK or CORE_ERR_NO_RIDGE.
static core_err final_decide(fit_state *st, const float v[FIT_PARAMS_MAX]) {
    fit_result *r = &st->result;
    r->evaluations = st->evals;
    uint64_t n = st->cfg.now_us ? st->cfg.now_us(st->cfg.clock_ctx) : 0u;
    r->elapsed_us = n >= st->t0 ? n - st->t0 : 0u;
    r->noise_sigma = st->noise_sigma;
    r->spacing = st->spacing;
    r->candidates = st->cand_n;
    fit_evidence ev;
    core_err se = fit_footprint_evidence(st, v, &ev);
    if (se != CORE_OK) return se;
    st->evidence = ev;
    no_ridge_in in = {.ev = ev, .measured = st->fin.measured, .h = r->h, .w = r->w, .h_sigma = r->h_sigma,
                      .w_sigma = r->w_sigma, .h_determined = st->fin.h_determined, .rms_fp = fm_sqrtf(st->fin.ms_fp),
                      .M = r->M, .M_trim = r->M_trim, .M_occluded = st->fin.M_occluded,
                      .noise = st->noise_sigma, .spacing = st->spacing, .extent = st->extent, .zspan = st->zspan,
                      .feature = st->cfg.feature, .automatic = st->cfg.strategy == FIT_STRATEGY_AUTO};
    const char *why = fit_no_ridge_reason(&in);
    if (why) return no_ridge(r, why);
    return CORE_OK;
}

int fit_final_step(fit_state *st) {
    fit_result *r = &st->result;
    fit_final_cursor *c = &st->fin;
    float v[FIT_PARAMS_MAX];
    best_v(st, v);
    core_err e = CORE_OK;
    switch ((enum final_step)c->step) {
    case FINAL_TEMPLATE: e = final_template(st, v); break;
    case FINAL_M: {
        dist_stats ds;
        e = final_dist(st, FIT_M_TRIM, &ds);
        r->M = ds.M, r->H = ds.H, r->M_trim = ds.M_trim, r->rms = ds.rms, r->m = c->mt;
        break;
    }
    case FINAL_OCCLUDED: {
        // M with one flank of the template left out: an occluded wall (fit_no_ridge.c).
        const ridge_template *t = &st->tmpl[c->buf];
        for (uint32_t i = 0; i < c->mt; i++)
            st->scratch[i] = bins_nearest(st->scan, st->wx[i], st->wy[i], st->wz[i], 3.0e38f, &st->hints[i]);
        c->M_occluded = fit_m_without_flank(st->scratch, t->y, c->mt, FIT_ZONE_BASE * v[FIT_W]);
        fit_params_of(st, &st->best_pose, v, &r->params);
        for (uint32_t k = 0; k < 3u; k++) {
            r->axis_point[k] = r->params.axis_point[k];
            r->axis_dir[k] = r->params.axis_dir[k];
            r->normal[k] = r->params.normal[k];
        }
        if (e == CORE_OK)
            e = bins_build(&c->tb, st->wx, st->wy, st->wz, c->mt, st->tcell_start, st->tcursor, FIT_TEMPLATE_CELLS_MAX,
                           0.0f);
        c->at = c->used = 0, c->hint = BINS_NO_HINT, c->hsf = 0.0f;
        break;
    }
    case FINAL_FOOTPRINT:
        if (!final_footprint(st, v)) return FIT_RUNNING;
        r->points_used = c->used;
        r->D = fm_maxf(r->H, c->hsf);
        break;
    case FINAL_MEASURE: e = final_measure(st, v); break;
    case FINAL_SIGMA: e = final_sigma(st, v); break;
    case FINAL_DECIDE:
    default: return final_decide(st, v);
    }
    if (e != CORE_OK) return e;
    c->step++;
    return FIT_RUNNING;
}

core_err fit_measure_params(fit_state *st, const fit_params *p, uint32_t m, float *M_out, float *H_out) {
    if (!st || !p || !M_out || !H_out || m == 0u || m > TEMPLATE_POINTS_MAX) return CORE_ERR_ARG;
    if (st->phase == FIT_PHASE_IDLE || st->phase == FIT_PHASE_INIT || st->phase == FIT_PHASE_FINAL ||
        (st->phase == FIT_PHASE_STAGE && st->stepped && !st->suspended))
        return CORE_ERR_STATE;
    const float *f = (const float *)p;
    for (uint32_t i = 0; i < (uint32_t)(sizeof *p / sizeof(float)); i++)
        if (!fm_isfinite(f[i])) return CORE_ERR_NAN;
    fit_start s;
    if (!fit_start_from_params(st, p, &s)) return CORE_ERR_ARG;
    pose keep = st->ref;
    st->ref = s.pose;
    float v[FIT_PARAMS_MAX];
    for (uint32_t q = 0; q < FIT_PARAMS_MAX; q++) v[q] = q <= FIT_RZ ? 0.0f : s.intr[q];
    float c, M;
    uint32_t buf;
    uint32_t evals = st->evals;
    core_err e = fit_evaluate(st, v, m, 0u, &c, &M, &buf);
    st->evals = evals;
    st->ref = keep;
    if (e != CORE_OK) return e;
    const ridge_template *t = &st->tmpl[buf];
    uint32_t mt = t->m < m ? t->m : m;
    // Re-transform (fit_evaluate may have left the points of an infeasible pose untransformed).
    geom_apply(&s.pose, t->x, t->y, t->z, mt, st->wx, st->wy, st->wz);
    dist_query q = {st->wx, st->wy, st->wz, 0, mt, 3.0e38f, 0, 0.0f, 0};
    dist_stats ds;
    e = dist_template_to_scan(st->scan, &q, &ds);
    if (e != CORE_OK) return e;
    *M_out = ds.M;
    *H_out = ds.H;
    return CORE_OK;
}
