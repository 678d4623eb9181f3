// Starts: the naive start of the paper's strategies A-C, a start from given params, AUTO's runs from
// its candidates, and every parameter's steps, tolerances and bounds for a run.
#include "fit_init.h"   // fit_init_naive, fit_start_from_params, fit_ls_cap, fit_init_limits
#include "init_start.h" // start_runs
#include "../check.h"   // CORE_ASSERT
#include "../fmath.h"   // fm_absf, fm_maxf, fm_minf
#include "../geom.h"    // geom_rotation_xyz, geom_mat3_mul, vec3_dot

// Default per-parameter steps, tolerances and bounds for the current start (runs[run]).
void fit_init_limits(fit_state *st) {
    const fit_start *s = &st->runs[st->run];
    float w = s->intr[FIT_W], a = s->intr[FIT_A], len = s->intr[FIT_LEN], h = fm_absf(s->intr[FIT_H]);
    float sf = fm_maxf(w, 2.0f * st->spacing); // feature scale
    float tol = st->cfg.tol;
    float ha = 0.5f * a, hl = 0.5f * len;
    float hs = fm_maxf(h, 0.05f * sf);
    // Fullness s's first step is an eighth of its range [RIDGE_S_MIN, RIDGE_S_MAX] (0.375; it was 0.125
    // before the flat end at s = 2): the coarse h / w stage is the one that places s, and from 0.125
    // it stopped at 0.41 on a trapezoid of s 1.83 (corpus seed 2026 coverage/17), leaving the final
    // stage to walk s the rest of the way, 135 evaluations (callgrind fit_begin+fit_step 235.6 M; at
    // 0.375: 153.3 M). Freeing s in the coarse all-parameter stage instead walked it there: 215-241 M.
    float base[FIT_PARAM_COUNT] = {0.2f * sf, 0.1f * sf, 0.1f * fm_minf(sf, hs), 0.1f * sf / ha,
                                   0.1f * sf / hl, 0.1f * sf / hl, 0.1f * hs, 0.1f * w, 0.05f * a,
                                   0.05f * sf, 0.05f * sf, 0.05f * sf, 0.05f * sf, 0.05f * len,
                                   (RIDGE_S_MAX - RIDGE_S_MIN) / 8.0f};
    // Fullness s stops at tol, not 10 tol: with the 12-point profile's straight paths a unit of s
    // moves the outer bump controls by up to 0.46 w at s = 0 (PROFILE_FULL minus the default table),
    // and h, w and s trade along a shallow valley in which the final stage's step falls below 10 tol
    // with s still 0.02 off: a 20 um x 0.2 mm cosine read h -0.34 % (tests/it_host_results.sh,
    // precision_small_ridge: s 0.021; at tol s 0.004, h -0.001 %). At 2-5 tol it read h -0.37 .. -0.04 %
    // (where the search stops in the valley is not set by s's tolerance); what tol costs is kept small
    // by the central difference of s's derivative (core/fit_cost.c: LM keeps the last stage instead of
    // handing it to the pattern search; shipped scan 277 evaluations, 323 with the forward one) and by
    // the coarse stages' ten times coarser tolerance on s (core/fit_pattern.c: 273).
    float tl[FIT_PARAM_COUNT] = {10.0f * tol * sf, tol * sf, tol * fm_minf(sf, hs), tol * sf / ha,
                                 tol * sf / hl, tol * sf / hl, tol * hs, tol * w, 10.0f * tol * a,
                                 3.0f * tol * sf, 3.0f * tol * sf, 3.0f * tol * sf, 3.0f * tol * sf,
                                 10.0f * tol * len, tol};
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++) {
        st->base_step[p] = base[p];
        st->base_tol[p] = tl[p];
        st->step_max[p] = 16.0f * base[p];
    }
    for (uint32_t p = 0; p < 3u; p++) {
        st->step_max[p] = fm_minf(st->step_max[p], 0.25f * st->extent);
        st->lo[p] = -st->extent, st->hi[p] = st->extent;
    }
    for (uint32_t p = FIT_RX; p <= FIT_RZ; p++) {
        st->step_max[p] = fm_minf(st->step_max[p], 0.5f);
        st->lo[p] = -FM_PI, st->hi[p] = FM_PI;
    }
    float hmax = 4.0f * fm_maxf(st->zspan, h) + sf;
    if (s->h_min_abs > 0.0f) { // AUTO's guard: keep the sign and a floor on |h|
        if (s->h_sign > 0.0f) st->lo[FIT_H] = s->h_min_abs, st->hi[FIT_H] = hmax;
        else st->lo[FIT_H] = -hmax, st->hi[FIT_H] = -s->h_min_abs;
    } else {
        st->lo[FIT_H] = -hmax, st->hi[FIT_H] = hmax;
    }
    if (st->cfg.has_h_bounds) st->lo[FIT_H] = st->cfg.h_lo, st->hi[FIT_H] = st->cfg.h_hi;
    st->lo[FIT_W] = fm_maxf(0.5f * st->spacing, 0.05f * w);
    st->hi[FIT_W] = a / (RIDGE_A_OVER_W_MIN * 1.001f);
    if (st->cfg.has_w_bounds) {
        st->lo[FIT_W] = fm_maxf(st->lo[FIT_W], st->cfg.w_lo);
        st->hi[FIT_W] = fm_minf(st->hi[FIT_W], st->cfg.w_hi);
    }
    st->lo[FIT_A] = a * 0.5f, st->hi[FIT_A] = a * 2.0f;
    for (uint32_t p = FIT_C1Y; p <= FIT_C3Z; p++) st->lo[p] = -0.25f * len, st->hi[p] = 0.25f * len;
    st->lo[FIT_LEN] = 0.2f * len, st->hi[FIT_LEN] = 2.0f * len;
    st->lo[FIT_S] = RIDGE_S_MIN, st->hi[FIT_S] = RIDGE_S_MAX;
}

void fit_init_naive(fit_state *st) {
    fit_start *s = &st->runs[0];
    float axis[3] = {1.0f, 0.0f, 0.0f}, up[3] = {0.0f, 0.0f, 1.0f};
    bool framed = fit_frame_from(axis, up, s->pose.R);
    CORE_ASSERT(framed); // x and z: orthogonal unit vectors
    for (uint32_t k = 0; k < 3u; k++) s->pose.t[k] = 0.5f * (st->bb_lo[k] + st->bb_hi[k]);
    for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) s->intr[p] = 0.0f;
    float ex = st->bb_hi[0] - st->bb_lo[0], ey = st->bb_hi[1] - st->bb_lo[1];
    float zr = st->bb_hi[2] - st->bb_lo[2];
    s->intr[FIT_W] = 0.1f * fm_maxf(fm_minf(ex, ey), 1e-6f * st->extent);
    s->intr[FIT_H] = 0.5f * fm_maxf(zr, 0.1f * s->intr[FIT_W]);
    s->intr[FIT_A] = 3.0f * s->intr[FIT_W];
    s->intr[FIT_LEN] = 0.6f * fm_maxf(ex, 1e-6f * st->extent);
    s->pose.t[2] = st->bb_lo[2] + 0.25f * zr;
    s->h_sign = 1.0f;
    s->h_min_abs = 0.0f;
    s->owner = -1;
    st->runs_n = 1;
    st->r_max = 2.0f * st->extent;
    st->guard_weight = 0.0f; // the paper's objective: plain M
}


static void start_from_candidate(fit_state *st, uint32_t i, float yaw, fit_start *s) {
    const fit_candidate *c = &st->cand[i];
    float R[9];
    bool framed = fit_frame_from(c->dir, c->normal, R);
    CORE_ASSERT(framed); // candidate_axis makes dir a unit vector orthogonal to the unit normal
    float Y[9];
    geom_rotation_xyz(0.0f, 0.0f, yaw, Y);
    geom_mat3_mul(R, Y, s->pose.R);
    for (uint32_t k = 0; k < 3u; k++) s->pose.t[k] = c->point[k];
    for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) s->intr[p] = 0.0f;
    float w = c->w0;
    // A ball tip widens what the scan shows; start nearer the true width.
    if (st->cfg.probe != RIDGE_PROBE_SURFACE) w = fm_maxf(0.5f * w, w - st->cfg.tip_r);
    s->intr[FIT_H] = c->h0;
    s->intr[FIT_W] = w;
    s->intr[FIT_A] = fm_maxf(c->a, RIDGE_A_OVER_W_MIN * 1.2f * w);
    s->intr[FIT_LEN] = c->len;
    s->h_sign = c->h0 >= 0.0f ? 1.0f : -1.0f;
    s->h_min_abs = 0.25f * fm_absf(c->h0);
    s->owner = st->cand_tag[i];
}

// Squared distance from the start point (scan frame) to candidate c's axis segment.
static float start_distance2(const fit_state *st, const fit_candidate *c) {
    float d[3];
    for (uint32_t k = 0; k < 3u; k++) d[k] = st->cfg.start_point[k] - st->cfg.origin[k] - c->point[k];
    float along = vec3_dot(d, c->dir);
    float off2 = vec3_dot(d, d) - along * along;
    float over = fm_maxf(fm_absf(along) - 0.5f * c->len, 0.0f);
    return off2 + over * over;
}

// The candidate nearest the start point moves to the front.
static void nearest_first(fit_state *st) {
    uint32_t chosen = 0;
    float best_d = FIT_COST_INFEASIBLE;
    for (uint32_t i = 0; i < st->cand_n; i++) {
        float d2 = start_distance2(st, &st->cand[i]);
        if (d2 < best_d) best_d = d2, chosen = i;
    }
    fit_candidate t = st->cand[0];
    st->cand[0] = st->cand[chosen];
    st->cand[chosen] = t;
    uint8_t tag = st->cand_tag[0];
    st->cand_tag[0] = st->cand_tag[chosen];
    st->cand_tag[chosen] = tag;
}

// Candidates 1.. in order of their distance from the start point (insertion sort of at most
// FIT_CANDIDATES_MAX entries, tags moved along).
static void by_start_distance(fit_state *st) {
    for (uint32_t i = 2; i < st->cand_n; i++)
        for (uint32_t j = i; j > 1u && start_distance2(st, &st->cand[j]) < start_distance2(st, &st->cand[j - 1u]); j--) {
            fit_candidate t = st->cand[j];
            st->cand[j] = st->cand[j - 1u];
            st->cand[j - 1u] = t;
            uint8_t tag = st->cand_tag[j];
            st->cand_tag[j] = st->cand_tag[j - 1u];
            st->cand_tag[j - 1u] = tag;
        }
}

// The base's sag along the first candidate's axis as the initial bend (curved bases), for every run.
static void runs_bend(fit_state *st) {
    const fit_candidate *c = &st->cand[0];
    const float *q = st->quad;
    float du = vec3_dot(c->dir, st->plane_u), dv = vec3_dot(c->dir, st->plane_v);
    float curv = 2.0f * (q[3] * du * du + q[4] * du * dv + q[5] * dv * dv);
    float sg = vec3_dot(c->normal, st->plane_n) < 0.0f ? -1.0f : 1.0f;
    for (uint32_t i = 0; i < st->runs_n; i++) {
        float hl = 0.5f * st->runs[i].intr[FIT_LEN];
        float sag = 0.5f * curv * hl * hl * sg;
        st->runs[i].intr[FIT_C1Z] = sag;
        st->runs[i].intr[FIT_C3Z] = sag;
    }
}

void start_runs(fit_state *st) {
    CORE_ASSERT(st->cand_n >= 1u);
    if (st->cfg.has_start_point) nearest_first(st);
    // Runs: the chosen candidate, then small yaw perturbations, then the others (tried only when the
    // previous runs failed: see fit.c), nearest the start point first when one is given.
    st->runs_n = 0;
    const fit_candidate *c0 = &st->cand[0];
    float yaw = 2.0f * c0->w0 / fm_maxf(c0->len, c0->w0);
    float yaws[3] = {0.0f, yaw, -yaw};
    for (uint32_t i = 0; i < 3u && st->runs_n < FIT_RUNS_MAX; i++)
        start_from_candidate(st, 0u, yaws[i], &st->runs[st->runs_n++]);
    // With a start point the others follow nearest first: a fallback when the chosen one fails.
    if (st->cfg.has_start_point) by_start_distance(st);
    for (uint32_t i = 1; i < st->cand_n && st->runs_n < FIT_RUNS_MAX; i++)
        start_from_candidate(st, i, 0.0f, &st->runs[st->runs_n++]);
    runs_bend(st);
    float sig = st->noise_sigma;
    st->r_max = fm_maxf(fm_maxf(3.0f * fm_absf(c0->h0), 2.0f * c0->w0), fm_maxf(6.0f * sig, 4.0f * st->spacing));
    st->ls_cap = fit_ls_cap(st, c0->h0);
    st->guard_weight = 1.0f;
}

float fit_ls_cap(const fit_state *st, float h) {
    return fm_maxf(fm_maxf(5.0f * st->noise_sigma, 0.5f * st->spacing), 0.1f * fm_absf(h));
}

bool fit_start_from_params(fit_state *st, const fit_params *p, fit_start *out) {
    float pt[3];
    for (uint32_t k = 0; k < 3u; k++) pt[k] = p->axis_point[k] - st->cfg.origin[k];
    if (!fit_frame_from(p->axis_dir, p->normal, out->pose.R)) return false;
    for (uint32_t k = 0; k < 3u; k++) out->pose.t[k] = pt[k];
    for (uint32_t q = 0; q < FIT_PARAMS_MAX; q++) out->intr[q] = 0.0f;
    out->intr[FIT_H] = p->h;
    out->intr[FIT_W] = p->w;
    out->intr[FIT_A] = p->a;
    out->intr[FIT_LEN] = p->len;
    out->intr[FIT_C1Y] = p->c1[0], out->intr[FIT_C1Z] = p->c1[1];
    out->intr[FIT_C3Y] = p->c3[0], out->intr[FIT_C3Z] = p->c3[1];
    out->intr[FIT_K] = p->k;
    out->h_sign = p->h >= 0.0f ? 1.0f : -1.0f;
    out->h_min_abs = 0.0f;
    out->owner = -1;
    if (!(p->w > 0.0f) || p->a < RIDGE_A_OVER_W_MIN * p->w || !(p->len > 0.0f)) return false;
    if (!ridge_cross_slope_ok(p->k, p->a)) return false; // a base the template cannot be
    for (uint32_t q = 0; q < FIT_PARAM_COUNT; q++)
        if (!(fm_absf(out->intr[q]) <= CORE_LENGTH_MAX)) return false; // non-finite, or too long to square
    for (uint32_t k = 0; k < 3u; k++)
        if (!(fm_absf(pt[k]) <= CORE_LENGTH_MAX)) return false;
    return true;
}
