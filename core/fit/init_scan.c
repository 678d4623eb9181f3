// The Radon-like scan: at each angle the subset's heights above the base are binned by their across
// coordinate (trimmed bin means: outliers drop out), and the profile's most significant extreme
// (distance from the median in standard errors) scores the angle. A ridge seen along its own direction
// is a tall narrow peak; any other angle smears it.
#include "init_scan.h"  // scan_profile_bin, scan_profile_best, scan_angles
#include "../fmath.h"   // fm_sinf, fm_cosf, fm_absf, fm_sqrtf, fm_clampf
#include "../select.h"  // select_nth

void scan_set_angle(profile_geom *g, float deg) {
    float r = deg * (FM_PI / 180.0f);
    g->ct = fm_cosf(r), g->sn = fm_sinf(r);
}

float scan_across(const fit_state *st, const profile_geom *g, uint32_t j) {
    return -g->sn * st->sub_u[j] + g->ct * st->sub_v[j];
}

float scan_along(const fit_state *st, const profile_geom *g, uint32_t j) {
    return g->ct * st->sub_u[j] + g->sn * st->sub_v[j];
}

// The bin coordinate (across - c_lo) / bw of every subset point into f: a pass of its own, apart from
// the binning's scatter, in blocks of 4 the vectoriser takes whole (per point the operations of
// scan_across in its order: the same bits).
static void bin_coords(const fit_state *st, const profile_geom *g, float *f) {
    float inv = 1.0f / g->bw, ns = -g->sn, ct = g->ct, lo = g->c_lo;
    uint32_t n = st->sub_n, n4 = n & ~3u;
    for (uint32_t j = 0; j < n4; j += 4u)
        for (uint32_t i = 0; i < 4u; i++) f[j + i] = (ns * st->sub_u[j + i] + ct * st->sub_v[j + i] - lo) * inv;
    for (uint32_t j = n4; j < n; j++) f[j] = (scan_across(st, g, j) - lo) * inv;
}

uint32_t scan_profile_bin(fit_state *st, const profile_geom *g, uint32_t stride) {
    for (uint32_t k = 0; k < g->nb; k++) {
        st->prof_sum[k] = 0.0f, st->prof_cnt[k] = 0.0f;
        st->prof_max[k] = -FIT_COST_INFEASIBLE, st->prof_min[k] = FIT_COST_INFEASIBLE;
    }
    float *fc = st->wx; // initialisation scratch
    bin_coords(st, g, fc);
    float nb = (float)g->nb;
    for (uint32_t j = 0; j < st->sub_n; j += stride) {
        float f = fc[j];
        if (!(f >= 0.0f) || f >= nb) continue;
        uint32_t k = (uint32_t)f;
        float h = st->sub_h[j];
        st->prof_sum[k] += h, st->prof_cnt[k] += 1.0f;
        st->prof_max[k] = fm_maxf(st->prof_max[k], h), st->prof_min[k] = fm_minf(st->prof_min[k], h);
    }
    uint32_t filled = 0;
    float last = 0.0f;
    bool have = false;
    for (uint32_t k = 0; k < g->nb; k++) {
        if (st->prof_cnt[k] >= 5.0f) {
            st->prof_sum[k] -= st->prof_max[k] + st->prof_min[k];
            st->prof_cnt[k] -= 2.0f;
        }
        float cnt = st->prof_cnt[k];
        if (cnt >= 1.0f) {
            last = st->prof_sum[k] / cnt;
            if (!have) // back-fill the leading empty bins
                for (uint32_t q = 0; q < k; q++) st->prof_mean[q] = last;
            have = true;
            filled++;
        }
        st->prof_mean[k] = last;
    }
    // Light smoothing [1 2 1] / 4 (prof_min as scratch).
    for (uint32_t k = 0; k < g->nb; k++) st->prof_min[k] = st->prof_mean[k];
    for (uint32_t k = 1; k + 1u < g->nb; k++)
        st->prof_mean[k] = 0.25f * (st->prof_min[k - 1u] + 2.0f * st->prof_min[k] + st->prof_min[k + 1u]);
    return filled;
}

float scan_profile_median(fit_state *st, uint32_t nb) {
    uint32_t n = 0;
    for (uint32_t k = 0; k < nb; k++)
        if (st->prof_cnt[k] >= 1.0f) st->prof_max[n++] = st->prof_sum[k] / st->prof_cnt[k];
    return n ? select_nth(st->prof_max, n, n / 2u) : 0.0f;
}

// Each 3-bin window scores (window mean - median) * sqrt(window points): the mean's distance from the
// base in units of its own standard error (times the noise). Sparse windows (crowded scans' thin
// ends, lone outliers) cannot win against a ridge seen along its length.
float scan_profile_best(fit_state *st, uint32_t nb, uint32_t *kb, float *score) {
    float med = scan_profile_median(st, nb);
    float best = 0.0f;
    *kb = nb / 2u;
    for (uint32_t k = 1; k + 1u < nb; k++) {
        float c = st->prof_cnt[k - 1u] + st->prof_cnt[k] + st->prof_cnt[k + 1u];
        if (c < FIT_WINDOW_POINTS_MIN) continue;
        float m = (st->prof_sum[k - 1u] + st->prof_sum[k] + st->prof_sum[k + 1u]) / c;
        float sc = (m - med) * fm_sqrtf(c);
        if (fm_absf(sc) > fm_absf(best)) best = sc, *kb = k;
    }
    *score = best;
    return st->prof_mean[*kb] - med;
}

float scan_profile_fwhm(const fit_state *st, const profile_geom *g, uint32_t kb, float base, float prom,
                        float *shift) {
    const float *p = st->prof_mean;
    float half = base + 0.5f * prom, sg = prom > 0.0f ? 1.0f : -1.0f;
    float left = -1.0f, right = -1.0f;
    for (uint32_t d = 1; d <= kb; d++) {
        uint32_t k = kb - d;
        if (sg * (p[k] - half) <= 0.0f) {
            float f = (half - p[k]) / (p[k + 1u] - p[k]);
            left = (float)k + f;
            break;
        }
    }
    for (uint32_t k = kb + 1u; k < g->nb; k++) {
        if (sg * (p[k] - half) <= 0.0f) {
            float f = (half - p[k - 1u]) / (p[k] - p[k - 1u]);
            right = (float)(k - 1u) + f;
            break;
        }
    }
    *shift = 0.0f;
    if (kb > 0u && kb + 1u < g->nb) {
        float den = p[kb - 1u] - 2.0f * p[kb] + p[kb + 1u];
        if (den != 0.0f) *shift = fm_clampf(0.5f * (p[kb - 1u] - p[kb + 1u]) / den, -0.5f, 0.5f);
    }
    float c = (float)kb;
    float wl = left >= 0.0f ? c - left : -1.0f, wr = right >= 0.0f ? right - c : -1.0f;
    float wb;
    if (wl > 0.0f && wr > 0.0f) wb = wl + wr;
    else if (wl > 0.0f) wb = 2.0f * wl;
    else if (wr > 0.0f) wb = 2.0f * wr;
    else wb = 0.5f * (float)g->nb;
    return wb * g->bw;
}

uint32_t scan_angle_count(float lo, float hi, float d) {
    uint32_t steps = (uint32_t)((hi - lo) / d + 0.5f) + 1u;
    return steps < FIT_ANGLE_STEPS_MAX ? steps : FIT_ANGLE_STEPS_MAX;
}

float scan_angles_part(fit_state *st, profile_geom *g, float lo, float d, uint32_t from, uint32_t to, uint32_t stride,
                       float best, float *best_deg) {
    for (uint32_t s = from; s < to && s < FIT_ANGLE_STEPS_MAX; s++) {
        float deg = lo + d * (float)s;
        scan_set_angle(g, deg);
        if (scan_profile_bin(st, g, stride) < 3u) continue;
        uint32_t kb;
        float score;
        (void)scan_profile_best(st, g->nb, &kb, &score);
        if (fm_absf(score) > best) best = fm_absf(score), *best_deg = deg;
    }
    return best;
}

float scan_angles(fit_state *st, profile_geom *g, float lo, float hi, float d, uint32_t stride, float *best_deg) {
    return scan_angles_part(st, g, lo, d, 0u, scan_angle_count(lo, hi, d), stride, -1.0f, best_deg);
}

// Trimmed mean of bin k, or -1e38 when it has fewer than FIT_NOISE_BIN_POINTS_MIN points.
static float bin_mean(const fit_state *st, uint32_t k) {
    return st->prof_cnt[k] >= FIT_NOISE_BIN_POINTS_MIN ? st->prof_sum[k] / st->prof_cnt[k] : -FIT_COST_INFEASIBLE;
}

float scan_local_noise(fit_state *st, const profile_geom *g) {
    float *tmp = st->wx; // initialisation scratch
    float inv = 1.0f / g->bw;
    uint32_t k = 0;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        float f = (scan_across(st, g, j) - g->c_lo) * inv;
        if (!(f >= 1.0f) || f >= (float)(g->nb - 1u)) continue; // a bin with both neighbours
        uint32_t b = (uint32_t)f;
        float m = bin_mean(st, b), ml = bin_mean(st, b - 1u), mr = bin_mean(st, b + 1u);
        if (m < -1e37f || ml < -1e37f || mr < -1e37f) continue; // a lone point is its own mean
        // About the profile's local line through the bin (its slope from the neighbours), so a flank's
        // slope across the bin does not count as noise (a tight crop is mostly flank).
        float slope = 0.5f * (mr - ml), off = f - (float)b - 0.5f;
        tmp[k++] = fm_absf(st->sub_h[j] - (m + slope * off));
    }
    if (k < 16u) return 0.0f;
    return 1.4826f * select_nth(tmp, k, k / 2u);
}
