// The template's side of the surface stages (see fit_cover.h): probes on the template profile, each
// measured to its nearest scan point beyond the gap a correct template leaves on a sampled surface.
// A correct fit leaves every probe within its gap, so the term is zero there and the scan side's
// least squares alone sets the measure (no sampling-floor bias, unlike M); it rises only where the
// template stands off the data.
#include "fit_cover.h" // fit_cover_cost, fit_cover_rows
#include "fmath.h"     // fm_absf, fm_maxf, fm_minf, fm_sqrtf

// One cross-section's probes in the profile's (y, z), with each probe's gap.
typedef struct cover_section {
    uint32_t n;
    float y[FIT_COVER_ACROSS], z[FIT_COVER_ACROSS], gap[FIT_COVER_ACROSS];
} cover_section;

// Across position of probe a on profile *pf: uniform over the bump (between the flat ends), so a
// change of h, w or fullness moves each probe by the same rule (its derivative below is exact).
static float probe_y(const fit_profile *pf, uint32_t a) {
    return pf->flat_lo + ((float)a + 0.5f) * (pf->flat_hi - pf->flat_lo) / (float)FIT_COVER_ACROSS;
}

// The probes of *pf with their gaps.
static void cover_section_of(const fit_state *st, const fit_profile *pf, cover_section *cs) {
    cs->n = 0;
    if (pf->n < 2u || !(pf->flat_hi > pf->flat_lo)) return;
    const float noise = FIT_COVER_NOISE_K * st->noise_sigma, sp = FIT_COVER_GAP * st->spacing;
    for (uint32_t a = 0; a < FIT_COVER_ACROSS; a++) {
        float y = probe_y(pf, a);
        uint32_t k = fit_profile_segment(pf, y);
        float len = fm_sqrtf(pf->ey[k] * pf->ey[k] + pf->ez[k] * pf->ez[k]);
        float nz = len > 0.0f ? fm_maxf(fm_absf(pf->ey[k]) / len, FIT_COVER_NZ_MIN) : 1.0f;
        cs->y[a] = y;
        cs->z[a] = fit_profile_height_at(pf, y);
        // Along the surface a height map samples a flank of slope angle t every spacing / cos t (nz =
        // cos t); along the ridge every spacing: the farthest a surface point lies from a sample is
        // half of each, combined.
        cs->gap[a] = sp * fm_sqrtf(1.0f + 1.0f / (nz * nz)) + noise;
        cs->n++;
    }
}

// The trajectory's bend at x along the ridge (fit_cost.c's footprint frame): the weights of the two
// end offsets, w1(x) = x (x - len/2) / L2 and w3(x) = x (x + len/2) / L2 with L2 = len^2 / 2.
static void bend_weights(float x, float half_len, float *w1, float *w3) {
    float L2 = half_len > 0.0f ? 2.0f * half_len * half_len : 1.0f;
    *w1 = x * (x - half_len) / L2;
    *w3 = x * (x + half_len) / L2;
}

// Probe (station j, across a) in the template's local frame: on the profile, raised by the base's
// cross-curvature (k y^2 / 2, as ridge.c places the template's points) and moved by the bend.
static void probe_local(const float v[FIT_PARAMS_MAX], const cover_section *cs, uint32_t j, uint32_t a, float P[3],
                        float *w1, float *w3) {
    float half_len = 0.5f * v[FIT_LEN];
    float x = -half_len + ((float)j + 0.5f) * v[FIT_LEN] / (float)FIT_COVER_STATIONS;
    bend_weights(x, half_len, w1, w3);
    P[0] = x;
    P[1] = cs->y[a] + *w1 * v[FIT_C1Y] + *w3 * v[FIT_C3Y];
    P[2] = cs->z[a] + 0.5f * v[FIT_K] * cs->y[a] * cs->y[a] + *w1 * v[FIT_C1Z] + *w3 * v[FIT_C3Z];
}

// Distance from probe P (local) to its nearest scan point, searched no farther than r_max, with the
// nearest point's local coordinates in q when one lies within r_max. hint: the probe's warm start.
static float probe_nearest(const fit_state *st, const pose *ps, const float P[3], float r_max, uint32_t *hint,
                           float q[3], bool *found) {
    const float *R = ps->R;
    float w[3];
    for (uint32_t i = 0; i < 3u; i++) w[i] = R[i * 3u] * P[0] + R[i * 3u + 1u] * P[1] + R[i * 3u + 2u] * P[2] + ps->t[i];
    const bins *b = st->scan;
    float d = bins_nearest(b, w[0], w[1], w[2], r_max, hint);
    *found = d < r_max && *hint < b->n;
    if (*found) {
        float p3[3] = {b->x[*hint], b->y[*hint], b->z[*hint]};
        geom_apply_inverse_point(ps, p3, q);
    }
    return d;
}

// Probe k's allowance: its sampling gap beyond its distance at the stage's first evaluation
// (st->scratch holds those while a surface stage runs; nothing else uses it before finalise). The
// least squares' own steps, a fraction of a spacing, and the noise's reshuffling of which scan point
// is nearest, stay free; only a move of the template surface away from the data costs.
static float probe_gap(const fit_state *st, const cover_section *cs, uint32_t k, uint32_t a) {
    return st->ls_ref != 0u ? cs->gap[a] + st->scratch[k] : cs->gap[a];
}

// Probe (station j, across a): its local point, bend weights, nearest scan point (local) and index.
typedef struct probe_hit {
    float P[3], q[3], w1, w3;
    bool found;
    uint32_t k;
} probe_hit;

// Places probe (j, a) and finds its nearest scan point within reach; returns the distance.
static float probe_at(fit_state *st, const pose *ps, const float v[FIT_PARAMS_MAX], const cover_section *cs,
                      uint32_t j, uint32_t a, float reach, probe_hit *h) {
    h->k = j * FIT_COVER_ACROSS + a;
    probe_local(v, cs, j, a, h->P, &h->w1, &h->w3);
    return probe_nearest(st, ps, h->P, reach, &st->hints[h->k], h->q, &h->found);
}

float fit_cover_cost(fit_state *st, const pose *ps, const float v[FIT_PARAMS_MAX], bool first) {
    cover_section cs;
    cover_section_of(st, &st->ps, &cs);
    if (cs.n == 0u) return 0.0f;
    const float cap = st->ls_cap, far = FIT_COVER_FAR * cap;
    float sum = 0.0f;
    for (uint32_t j = 0; j < FIT_COVER_STATIONS; j++)
        for (uint32_t a = 0; a < cs.n; a++) {
            probe_hit h;
            float d = probe_at(st, ps, v, &cs, j, a, far, &h);
            if (first) st->scratch[h.k] = d;
            float r = fm_minf(fm_maxf(d - probe_gap(st, &cs, h.k, a), 0.0f), cap);
            sum += r * r;
        }
    return sum / (float)(FIT_COVER_STATIONS * cs.n);
}

// Forward difference of probe a's (y, z) from profile *p0 to *p1 over step d, into dP[1], dP[2].
static void probe_diff(const fit_profile *p0, const fit_profile *p1, uint32_t a, float d, float dP[3]) {
    float y0 = probe_y(p0, a), y1 = probe_y(p1, a);
    dP[1] = (y1 - y0) / d;
    dP[2] = (fit_profile_height_at(p1, y1) - fit_profile_height_at(p0, y0)) / d;
}

// The probe's motion under shape parameter p (h, w, fullness: the probe rule on the profiles at the
// stepped value, and the rise k y^2 / 2 following the probe's move across; the bend offsets: the
// trajectory's shift). Pose parameters move the scan instead; k no stage frees (fit_strategy.c).
static void probe_motion(const fit_state *st, uint32_t p, const float v[FIT_PARAMS_MAX], const cover_section *cs,
                         uint32_t a, float w1, float w3, const fit_cover_diff *df, float dP[3]) {
    dP[0] = dP[1] = dP[2] = 0.0f;
    if (p == FIT_H && df->dh_prof) probe_diff(&st->ps, df->dh_prof, a, df->dh, dP);
    else if (p == FIT_W && df->dw_prof) probe_diff(&st->ps, df->dw_prof, a, df->dw, dP);
    else if (p == FIT_S && df->ds_prof && df->s0_prof) probe_diff(df->s0_prof, df->ds_prof, a, df->ds, dP);
    else if (p == FIT_C1Y) dP[1] = w1;
    else if (p == FIT_C1Z) dP[2] = w1;
    else if (p == FIT_C3Y) dP[1] = w3;
    else if (p == FIT_C3Z) dP[2] = w3;
    if (p == FIT_H || p == FIT_W || p == FIT_S) dP[2] += v[FIT_K] * cs->y[a] * dP[1];
}

void fit_cover_rows(fit_state *st, const pose *ps, const float v[FIT_PARAMS_MAX], uint32_t np,
                    const uint8_t idx[FIT_PARAMS_MAX], const float D[9], const float G[3][9], const fit_cover_diff *df,
                    float scan_rows, float *A, float *b) {
    cover_section cs;
    cover_section_of(st, &st->ps, &cs);
    if (cs.n == 0u || !(scan_rows > 0.0f)) return;
    const float weight = scan_rows / (float)(FIT_COVER_STATIONS * cs.n);
    const float cap = st->ls_cap;
    for (uint32_t j = 0; j < FIT_COVER_STATIONS; j++)
        for (uint32_t a = 0; a < cs.n; a++) {
            probe_hit h;
            float gap = probe_gap(st, &cs, j * FIT_COVER_ACROSS + a, a);
            float d = probe_at(st, ps, v, &cs, j, a, gap + cap, &h);
            float r = d - gap;
            if (!h.found || !(r > 0.0f) || !(r < cap) || !(d > 0.0f)) continue; // within the gap, or capped: constant
            const float *P = h.P, *q = h.q;
            float g[3] = {(q[0] - P[0]) / d, (q[1] - P[1]) / d, (q[2] - P[2]) / d};
            float J[FIT_PARAMS_MAX];
            for (uint32_t k = 0; k < np; k++) {
                float dq[3], dP[3];
                fit_local_deriv(idx[k], D, G, q, dq);
                probe_motion(st, idx[k], v, &cs, a, h.w1, h.w3, df, dP);
                J[k] = g[0] * (dq[0] - dP[0]) + g[1] * (dq[1] - dP[1]) + g[2] * (dq[2] - dP[2]);
            }
            for (uint32_t rr = 0; rr < np; rr++) {
                b[rr] += weight * J[rr] * r;
                for (uint32_t c = rr; c < np; c++) A[rr * np + c] += weight * J[rr] * J[c];
            }
        }
}
