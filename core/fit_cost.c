// The objective: parameters -> (cached) template sample -> pose -> distances to the scan.
// M is the paper's eq. 4 (plain mean over template points of the capped nearest distance, warm-started
// from each point's previous nearest: the reuse between nearby p of section 7). AUTO adds the footprint
// guard F: the mean distance from the scan points lying under the template (its footprint S_f) to
// the template's profile, so a template that flattens out (h -> 0) or slides off the ridge pays for
// the ridge points it no longer covers; the one-sided M alone rewards exactly that collapse.
#include "fit_internal.h" // fit_state, fit_evaluate
#include "fmath.h"        // fm_absf, fm_sqrtf

// Binary search steps over the profile polyline: 2^16 > RIDGE_PROFILE_SAMPLES_MAX.
#define FIT_PROFILE_SEARCH_STEPS 16u

void fit_pose_of(const pose *ref, const float v[FIT_PARAMS_MAX], pose *out) {
    float D[9];
    geom_rotation_xyz(v[FIT_RX], v[FIT_RY], v[FIT_RZ], D);
    geom_mat3_mul(ref->R, D, out->R);
    const float *R = ref->R;
    for (uint32_t i = 0; i < 3u; i++)
        out->t[i] = ref->t[i] + R[i * 3u] * v[FIT_TX] + R[i * 3u + 1u] * v[FIT_TY] + R[i * 3u + 2u] * v[FIT_TZ];
}

void fit_shape_of(const fit_state *st, const float v[FIT_PARAMS_MAX], ridge_shape *s) {
    ridge_shape_straight(s, v[FIT_H], v[FIT_W], v[FIT_A], v[FIT_LEN]);
    s->c1[0] = -0.5f * v[FIT_LEN];
    s->c1[1] = v[FIT_C1Y];
    s->c1[2] = v[FIT_C1Z];
    s->c2[0] = 0.0f, s->c2[1] = 0.0f, s->c2[2] = 0.0f;
    s->c3[0] = 0.5f * v[FIT_LEN];
    s->c3[1] = v[FIT_C3Y];
    s->c3[2] = v[FIT_C3Z];
    s->probe = st->cfg.probe;
    s->tip_r = st->cfg.tip_r;
}

bool fit_frame_from(const float axis[3], const float normal[3], float R[9]) {
    float n2 = normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2];
    if (!(n2 > 0.0f)) return false;
    float inv = 1.0f / fm_sqrtf(n2);
    float z[3] = {normal[0] * inv, normal[1] * inv, normal[2] * inv};
    float d = axis[0] * z[0] + axis[1] * z[1] + axis[2] * z[2];
    float x[3] = {axis[0] - d * z[0], axis[1] - d * z[1], axis[2] - d * z[2]};
    float x2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    if (!(x2 > 1e-12f)) return false;
    inv = 1.0f / fm_sqrtf(x2);
    for (uint32_t i = 0; i < 3u; i++) x[i] *= inv;
    float y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
    for (uint32_t i = 0; i < 3u; i++) {
        R[i * 3u] = x[i];
        R[i * 3u + 1u] = y[i];
        R[i * 3u + 2u] = z[i];
    }
    return true;
}

static bool intrinsics_equal(const float a[FIT_PARAMS_MAX], const float b[FIT_PARAMS_MAX]) {
    for (uint32_t p = FIT_H; p < FIT_PARAM_COUNT; p++)
        if (a[p] != b[p]) return false;
    return true;
}

// Height of the profile polyline at y, and its slope there (flat continuation beyond the ends).
static float profile_at(const ridge_template *t, float y, float *slope) {
    uint32_t n = t->prof_n;
    *slope = 0.0f;
    if (n < 2u || y <= t->prof_y[0]) return n ? t->prof_z[0] : 0.0f;
    if (y >= t->prof_y[n - 1u]) return t->prof_z[n - 1u];
    uint32_t lo = 0, hi = n - 1u;
    for (uint32_t it = 0; it < FIT_PROFILE_SEARCH_STEPS && hi - lo > 1u; it++) {
        uint32_t mid = (lo + hi) / 2u;
        if (t->prof_y[mid] <= y) lo = mid;
        else hi = mid;
    }
    float dy = t->prof_y[hi] - t->prof_y[lo];
    if (!(dy > 0.0f)) return t->prof_z[hi];
    *slope = (t->prof_z[hi] - t->prof_z[lo]) / dy;
    return t->prof_z[lo] + *slope * (y - t->prof_y[lo]);
}

// Mean distance from the footprint's scan points (every stride-th subset point) to the template profile,
// each capped at r_max; r_max when no scan point lies under the template.
static float footprint_term(const fit_state *st, const pose *ps, const ridge_template *t,
                            const float v[FIT_PARAMS_MAX], uint32_t nsub, bool squared, uint32_t *count_out) {
    const bins *b = st->scan;
    float half_len = 0.5f * v[FIT_LEN], half_a = 0.5f * v[FIT_A];
    float L2 = half_len > 0.0f ? 2.0f * half_len * half_len : 1.0f; // (len^2)/2
    uint32_t stride = st->sub_n / (nsub ? nsub : 1u);
    if (stride == 0u) stride = 1u;
    float sum = 0.0f;
    uint32_t count = 0;
    for (uint32_t j = 0; j < st->sub_n; j += stride) {
        uint32_t i = st->sub_idx[j];
        float q[3] = {b->x[i], b->y[i], b->z[i]}, l[3];
        geom_apply_inverse_point(ps, q, l);
        if (fm_absf(l[0]) > half_len) continue;
        // Trajectory offset at l[0]: the quadratic through the ends' offsets and the origin.
        float w1 = l[0] * (l[0] - half_len) / L2, w3 = l[0] * (l[0] + half_len) / L2;
        float yc = w1 * v[FIT_C1Y] + w3 * v[FIT_C3Y], zc = w1 * v[FIT_C1Z] + w3 * v[FIT_C3Z];
        float ly = l[1] - yc;
        if (fm_absf(ly) > half_a) continue;
        float slope;
        float dz = fm_absf(l[2] - zc - profile_at(t, ly, &slope));
        float d = dz / fm_sqrtf(1.0f + slope * slope);
        d = fm_minf(d, st->r_max);
        sum += squared ? d * d : d;
        count++;
    }
    *count_out = count;
    return count ? sum / (float)count : (squared ? st->r_max * st->r_max : st->r_max);
}

core_err fit_footprint_ms(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t m, float *ms, uint32_t *count) {
    float c, M;
    uint32_t buf;
    core_err e = fit_evaluate(st, v, m, 0u, &c, &M, &buf);
    if (e != CORE_OK) return e;
    if (!(c < FIT_COST_INFEASIBLE)) {
        *ms = -1.0f;
        *count = 0;
        return CORE_OK;
    }
    pose ps;
    fit_pose_of(&st->ref, v, &ps);
    *ms = footprint_term(st, &ps, &st->tmpl[buf], v, st->sub_n, true, count);
    return CORE_OK;
}

void fit_accept_buffer(fit_state *st, uint32_t buf) { st->tcur = buf & 1u; }

core_err fit_evaluate(fit_state *st, const float v[FIT_PARAMS_MAX], uint32_t m, uint32_t nsub,
                      float *cost, float *M, uint32_t *buf) {
    st->evals++;
    *cost = FIT_COST_INFEASIBLE;
    *M = FIT_COST_INFEASIBLE;
    *buf = st->tcur;
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++)
        if (!fm_isfinite(v[p])) return CORE_OK;
    if (!(v[FIT_W] > 0.0f) || v[FIT_A] < RIDGE_A_OVER_W_MIN * v[FIT_W] || !(v[FIT_LEN] > 0.0f)) return CORE_OK;
    pose ps;
    fit_pose_of(&st->ref, v, &ps);
    for (uint32_t i = 0; i < 3u; i++) {
        float margin = 0.25f * st->extent;
        if (ps.t[i] < st->bb_lo[i] - margin || ps.t[i] > st->bb_hi[i] + margin) return CORE_OK;
    }
    uint32_t use = 2u;
    for (uint32_t k = 0; k < 2u; k++) {
        uint32_t bi = (st->tcur + k) & 1u;
        if (st->tkey_valid[bi] && st->tkey_m[bi] == m && intrinsics_equal(st->tkey[bi], v)) {
            use = bi;
            break;
        }
    }
    if (use == 2u) {
        use = st->tcur ^ 1u;
        ridge_shape s;
        fit_shape_of(st, v, &s);
        st->tkey_valid[use] = false;
        core_err e = ridge_sample(&s, m, &st->tmpl[use]);
        if (e == CORE_ERR_ARG) return CORE_OK; // a shape the sampler refuses (cusp, too bent): infeasible
        if (e != CORE_OK) return e;
        st->tkey_valid[use] = true;
        st->tkey_m[use] = m;
        for (uint32_t p = 0; p < FIT_PARAMS_MAX; p++) st->tkey[use][p] = v[p];
    }
    const ridge_template *t = &st->tmpl[use];
    uint32_t mt = t->m < m ? t->m : m;
    geom_apply(&ps, t->x, t->y, t->z, mt, st->wx, st->wy, st->wz);
    float sum = 0.0f;
    for (uint32_t i = 0; i < mt; i++)
        sum += bins_nearest(st->scan, st->wx[i], st->wy[i], st->wz[i], st->r_max, &st->hints[i]);
    float mean = mt ? sum / (float)mt : st->r_max;
    if (!fm_isfinite(mean)) return CORE_OK;
    float c = mean;
    if (nsub > 0u && st->guard_weight > 0.0f) {
        uint32_t count;
        c += st->guard_weight * st->stages[st->stage].guard * footprint_term(st, &ps, t, v, nsub, false, &count);
    }
    *M = mean;
    *cost = c;
    *buf = use;
    return CORE_OK;
}
