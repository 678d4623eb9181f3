// Candidates: the extremes of the binned profile that stand out of the noise (parallel ridges,
// grooves), each turned into an axis on the base quadric with a starting height, width and length.
#include "init_candidates.h" // cand_collect
#include "init_base.h"       // base_quad_at
#include "fit_no_ridge.h"    // FIT_WIDE_MAX
#include "../fmath.h"        // fm_absf, fm_clampf, fm_maxf, fm_minf, fm_sqrtf
#include "../geom.h"         // vec3_dot, vec3_normalise
#include "../select.h"       // select_nth

// Along-extent of the subset points within the band |across - c0| < half (their 2nd and 98th
// percentiles, so a stray point does not stretch it). Returns the band's point count.
static uint32_t band_along(fit_state *st, const profile_geom *g, float c0, float half, float *t_lo, float *t_hi) {
    float *tmp = st->wy; // initialisation scratch
    uint32_t k = 0;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        if (fm_absf(scan_across(st, g, j) - c0) >= half) continue;
        tmp[k++] = scan_along(st, g, j);
    }
    if (k < 4u) return k;
    *t_lo = select_nth(tmp, k, k / 50u);
    *t_hi = select_nth(tmp, k, k - 1u - k / 50u);
    return k;
}

// Across-coordinate percentiles (1st, 99th) of all subset points: the data's lateral limits.
static void across_limits(fit_state *st, const profile_geom *g, float *c_lo, float *c_hi) {
    float *tmp = st->wy;
    for (uint32_t j = 0; j < st->sub_n; j++) tmp[j] = scan_across(st, g, j);
    *c_lo = select_nth(tmp, st->sub_n, st->sub_n / 100u);
    *c_hi = select_nth(tmp, st->sub_n, st->sub_n - 1u - st->sub_n / 100u);
}

// The axis of a candidate at across offset c0, mid-along tm: the point on the base quadric under it,
// the quadric's normal there, and the direction made tangent to it.
static void candidate_axis(const fit_state *st, const profile_geom *g, float c0, float tm, fit_candidate *out) {
    float u0 = g->ct * tm - g->sn * c0, v0 = g->sn * tm + g->ct * c0;
    const float *q = st->quad;
    float h0b = base_quad_at(q, u0, v0);
    float gu = q[1] + 2.0f * q[3] * u0 + q[4] * v0, gv = q[2] + q[4] * u0 + 2.0f * q[5] * v0;
    float nrm[3], dir[3];
    for (uint32_t k = 0; k < 3u; k++) {
        out->point[k] = st->centroid[k] + u0 * st->plane_u[k] + v0 * st->plane_v[k] + h0b * st->plane_n[k];
        nrm[k] = st->plane_n[k] - gu * st->plane_u[k] - gv * st->plane_v[k];
        dir[k] = g->ct * st->plane_u[k] + g->sn * st->plane_v[k];
    }
    (void)vec3_normalise(nrm); // |nrm| >= 1: plane_n is a unit vector orthogonal to the gradient part
    float dd = vec3_dot(dir, nrm);
    for (uint32_t k = 0; k < 3u; k++) dir[k] -= dd * nrm[k];
    (void)vec3_normalise(dir); // dir is in the plane, nrm within 90 deg of plane_n: never parallel
    for (uint32_t k = 0; k < 3u; k++) out->normal[k] = nrm[k], out->dir[k] = dir[k];
}

// Builds the candidate for the profile extreme at bin kb (the profile for g must be current; cl, ch
// the data's lateral limits, across_limits).
static bool make_candidate(fit_state *st, const profile_geom *g, uint32_t kb, float base, float prom, float cl,
                           float ch, fit_candidate *out) {
    float shift;
    float w0 = scan_profile_fwhm(st, g, kb, base, prom, &shift);
    if (!(w0 > 0.0f)) return false;
    float c0 = g->c_lo + ((float)kb + 0.5f + shift) * g->bw;
    float t_lo = 0.0f, t_hi = 0.0f;
    if (band_along(st, g, c0, fm_maxf(0.5f * w0, 1.5f * g->bw), &t_lo, &t_hi) < 4u) return false;
    float room = 2.0f * fm_minf(c0 - cl, ch - c0);
    float len = 0.8f * (t_hi - t_lo);
    if (!(len > 0.0f)) return false;
    candidate_axis(st, g, c0, 0.5f * (t_lo + t_hi), out);
    out->h0 = prom;
    out->w0 = w0;
    out->len = len;
    out->a = fm_clampf(room, FIT_A_OVER_W0_MIN * w0, 4.0f * w0);
    out->score = st->noise_sigma > 0.0f ? fm_absf(prom) / st->noise_sigma : 0.0f;
    return true;
}

// Most significant first (insertion sort of at most FIT_CANDIDATES_MAX entries).
static void sort_by_score(fit_state *st) {
    for (uint32_t i = 1; i < st->cand_n; i++)
        for (uint32_t j = i; j > 0u && st->cand[j].score > st->cand[j - 1u].score; j--) {
            fit_candidate t = st->cand[j];
            st->cand[j] = st->cand[j - 1u];
            st->cand[j - 1u] = t;
        }
}

// An extreme of the profile: its bin, signed prominence over the median and significance.
typedef struct extreme {
    uint32_t k;
    float d, se_score;
} extreme;

// The profile's local extremes whose window mean stands at least FIT_SE_K standard errors
// (sigma / sqrt(window points)) from the median; the FIT_CANDIDATES_MAX most significant (a
// scale-free score: a ridge seen along its length is a mean of many points, a gap's edge, a lone
// outlier or a crowded stripe's end of few), in ex, most significant first.
static uint32_t significant_extremes(const fit_state *st, const profile_geom *g, float med, float sigma,
                                     extreme ex[FIT_CANDIDATES_MAX]) {
    uint32_t n = 0;
    const float *p = st->prof_mean;
    for (uint32_t k = 1; k + 1u < g->nb; k++) {
        float d = p[k] - med;
        bool ext = (d > 0.0f && p[k] >= p[k - 1u] && p[k] > p[k + 1u]) ||
                   (d < 0.0f && p[k] <= p[k - 1u] && p[k] < p[k + 1u]);
        float cnt = st->prof_cnt[k - 1u] + st->prof_cnt[k] + st->prof_cnt[k + 1u];
        if (!ext || cnt < FIT_WINDOW_POINTS_MIN) continue;
        float se = sigma / fm_sqrtf(cnt);
        if (fm_absf(d) < FIT_SE_K * se || fm_absf(d) < FIT_POINT_K * sigma) continue;
        // Kept by significance: a full list drops its weakest.
        extreme e = {k, d, fm_absf(d) / se};
        if (n < FIT_CANDIDATES_MAX) ex[n++] = e;
        else if (e.se_score > ex[n - 1u].se_score) ex[n - 1u] = e;
        else continue;
        for (uint32_t i = n - 1u; i > 0u && ex[i].se_score > ex[i - 1u].se_score; i--) {
            extreme t = ex[i];
            ex[i] = ex[i - 1u];
            ex[i - 1u] = t;
        }
    }
    return n;
}

// True when candidate c lies on a feature already listed (same sign, axes closer than FIT_MERGE_W of
// their mean width: their half-height bands overlap): the extremes of one dimpled, noisy or
// partly occluded crest, not two ridges (ridges side by side stand 1.5 widths apart or more).
#define FIT_MERGE_W 1.0f
static bool duplicate(const fit_state *st, const fit_candidate *c) {
    for (uint32_t i = 0; i < st->cand_n; i++) {
        const fit_candidate *o = &st->cand[i];
        if ((o->h0 > 0.0f) != (c->h0 > 0.0f)) continue;
        float d[3];
        for (uint32_t k = 0; k < 3u; k++) d[k] = c->point[k] - o->point[k];
        float along = vec3_dot(d, o->dir), off2 = vec3_dot(d, d) - along * along;
        float lim = FIT_MERGE_W * 0.5f * (o->w0 + c->w0);
        if (off2 < lim * lim) return true;
    }
    return false;
}

// The lowest (ridge, sg > 0) or highest (groove) bin mean on one side (side = -1, +1) of bin kb,
// between FIT_SIDE_LO and FIT_SIDE_HI widths w0 from it, over bins of at least
// FIT_NOISE_BIN_POINTS_MIN points and their own (trimmed) means: a laser's lone outliers at the
// fringe of a scan are no level of its base, and the smoothing would spread them into the bins
// beside. Once the stretch has come down to the base (a level below the feature's half height, half)
// it ends at a gap, empty bins wider than FIT_GAP_SPACINGS point spacings: points past a gap across
// the scan's whole length (a few stray returns just past a crop's edge) are no level of the base
// beside this feature. A gap before that is passed over (a laser's shadow beside the flank, a steep
// flank a ball tip does not touch; a single empty bin is a grid aligned with the bins). False when
// that stretch holds none (the scan ends there).
#define FIT_SIDE_LO 0.5f
#define FIT_SIDE_HI 3.0f
#define FIT_GAP_SPACINGS 2.0f
static bool side_level(const fit_state *st, const profile_geom *g, uint32_t kb, float w0, float sg, int side,
                       float half, float *out) {
    uint32_t lo = (uint32_t)(FIT_SIDE_LO * w0 / g->bw), hi = (uint32_t)(FIT_SIDE_HI * w0 / g->bw) + 1u;
    bool any = false;
    float v = 0.0f, empty = 0.0f;
    for (uint32_t d = lo; d <= hi && d < g->nb; d++) {
        if (side < 0 ? d > kb : kb + d >= g->nb) break;
        uint32_t k = side < 0 ? kb - d : kb + d;
        empty = st->prof_cnt[k] >= 1.0f ? 0.0f : empty + g->bw;
        if (any && v <= sg * half && empty > FIT_GAP_SPACINGS * st->spacing) break;
        if (!(st->prof_cnt[k] >= FIT_NOISE_BIN_POINTS_MIN)) continue;
        float p = sg * st->prof_sum[k] / st->prof_cnt[k];
        v = any ? fm_minf(v, p) : p;
        any = true;
    }
    *out = sg * v;
    return any;
}

// The edge of a step: its residual about a smooth base is a lobe whose two sides lie at levels that
// differ by more than FIT_STEP_K of the lobe (a ridge drops to one base level on both sides, or to
// the valley before a neighbour, well within that); med is the profile's median, d the lobe's
// prominence over it.
#define FIT_STEP_K 0.5f
static bool step_edge(const fit_state *st, const profile_geom *g, uint32_t kb, float med, float d, float w0,
                      float sigma) {
    float sg = d > 0.0f ? 1.0f : -1.0f, left, right, half = med + 0.5f * d;
    if (!side_level(st, g, kb, w0, sg, -1, half, &left) || !side_level(st, g, kb, w0, sg, 1, half, &right))
        return false;
    return fm_absf(left - right) > FIT_STEP_K * fm_absf(d) + 3.0f * sigma;
}

// True when the profile comes back to half the extreme's prominence over the median on both sides
// of bin kb, in bins holding points: a ridge or a groove. Where a tight crop ends, its base beside the
// ridge lies below the profile's median (most of the profile is ridge) and reads as a groove with one
// wall, the other side being no data at all.
static bool two_sided(const fit_state *st, const profile_geom *g, uint32_t kb, float med, float prom) {
    float half = med + 0.5f * prom, sg = prom > 0.0f ? 1.0f : -1.0f;
    bool left = false, right = false;
    for (uint32_t k = 0; k < kb && !left; k++)
        left = st->prof_cnt[k] >= 1.0f && sg * (st->prof_mean[k] - half) <= 0.0f;
    for (uint32_t k = kb + 1u; k < g->nb && !right; k++)
        right = st->prof_cnt[k] >= 1.0f && sg * (st->prof_mean[k] - half) <= 0.0f;
    return left && right;
}

uint32_t cand_collect(fit_state *st, const profile_geom *g, float med, float sigma) {
    st->cand_n = 0;
    st->steps = 0;
    extreme ex[FIT_CANDIDATES_MAX];
    uint32_t n = significant_extremes(st, g, med, sigma, ex);
    float cl = 0.0f, ch = 0.0f; // the same for every extreme of this profile
    if (n > 0u) across_limits(st, g, &cl, &ch);
    for (uint32_t i = 0; i < n; i++) { // most significant first: a duplicate is the weaker
        fit_candidate c;
        if (!make_candidate(st, g, ex[i].k, med, ex[i].d, cl, ch, &c)) continue;
        if (c.w0 < st->spacing) continue;       // a spike, not a ridge
        if (c.w0 > FIT_WIDE_MAX * st->extent) continue; // the base's own shape, not a ridge
        // The most significant extreme may be a ridge the scan's edge cuts; the others must be whole.
        if (st->cand_n > 0u && !two_sided(st, g, ex[i].k, med, ex[i].d)) continue;
        if (step_edge(st, g, ex[i].k, med, ex[i].d, c.w0, sigma)) {
            st->steps++;
            continue;
        }
        if (duplicate(st, &c)) continue;
        c.score = ex[i].se_score;
        st->cand[st->cand_n++] = c;
    }
    sort_by_score(st);
    return st->cand_n;
}

// Turns candidate c over: the same surface read from the other side (normal flipped, h0 negated).
static void flip(fit_candidate *c) {
    for (uint32_t k = 0; k < 3u; k++) c->normal[k] = -c->normal[k];
    c->h0 = -c->h0;
}

// Candidate i (with its tag) moves to slot k <= i.
static void move_to(fit_state *st, uint32_t k, uint32_t i) {
    st->cand[k] = st->cand[i];
    st->cand_tag[k] = st->cand_tag[i];
}

bool cand_is_feature(const fit_state *st, uint32_t i) {
    float top = 0.0f;
    for (uint32_t k = 0; k < st->cand_n; k++) top = fm_maxf(top, fm_absf(st->cand[k].h0));
    return fm_absf(st->cand[i].h0) >= FIT_CAND_REL_MIN * top;
}

void cand_tag_owners(fit_state *st, const profile_geom *g) {
    bool feature[FIT_CANDIDATES_MAX];
    for (uint32_t i = 0; i < st->cand_n; i++) st->cand_tag[i] = (uint8_t)i, feature[i] = cand_is_feature(st, i);
    for (uint32_t j = 0; j < st->sub_n; j++) {
        int8_t owner = -1;
        float best = FIT_COST_INFEASIBLE, c = scan_across(st, g, j);
        for (uint32_t i = 0; i < st->cand_n; i++) {
            if (!feature[i]) continue; // a noise extreme owns nothing
            float d = fm_absf(c - st->cand_across[i]);
            if (d < FIT_OWN_W * st->cand[i].w0 && d < best) best = d, owner = (int8_t)i;
        }
        st->sub_owner[j] = owner;
    }
}

void cand_room_to_neighbours(fit_state *st) {
    for (uint32_t j = 0; j < st->cand_n; j++) {
        fit_candidate *c = &st->cand[j];
        float gap = FIT_COST_INFEASIBLE;
        for (uint32_t i = 0; i < st->cand_n; i++)
            if (i != j && cand_is_feature(st, i))
                gap = fm_minf(gap, fm_absf(st->cand_across[i] - st->cand_across[j]) - FIT_OWN_W * st->cand[i].w0);
        c->a = fm_maxf(fm_minf(c->a, 2.0f * gap), FIT_A_OVER_W0_MIN * c->w0);
    }
}

uint32_t cand_select_feature(fit_state *st, fit_feature f) {
    // Features of each kind: a noise extreme beside a clear groove is no ridge to look for, nor is a
    // short cluster of outliers or a gap's edge, which may stand as high but is seen along a sliver of
    // the scan: of comparable significance too (the score is in standard errors of the binned mean).
    uint32_t ridges = 0, grooves = 0;
    float top_score = 0.0f;
    for (uint32_t i = 0; i < st->cand_n; i++) top_score = fm_maxf(top_score, st->cand[i].score);
    for (uint32_t i = 0; i < st->cand_n; i++) {
        if (!cand_is_feature(st, i) || st->cand[i].score < FIT_CAND_REL_MIN * top_score) continue;
        ridges += st->cand[i].h0 > 0.0f ? 1u : 0u;
        grooves += st->cand[i].h0 > 0.0f ? 0u : 1u;
    }
    if (f != FIT_FEATURE_ANY) {
        // Seen from +z (a height map's view) a ridge stands up; when the scan holds no feature of the
        // requested kind that way, the part is turned over (its outside faces away from +z): read
        // every candidate from the other side.
        bool want_ridge = f == FIT_FEATURE_RIDGE;
        if ((want_ridge ? ridges : grooves) == 0u)
            for (uint32_t i = 0; i < st->cand_n; i++) flip(&st->cand[i]);
        uint32_t kept = 0;
        for (uint32_t i = 0; i < st->cand_n; i++)
            if ((st->cand[i].h0 > 0.0f) == want_ridge) move_to(st, kept++, i);
        st->cand_n = kept;
    }
    // Only features of a size comparable to the most prominent one: noise extremes and the base's
    // leftovers beside a clear ridge are not worth a run. (Sorted: cand[0] is the most significant.)
    uint32_t kept = st->cand_n ? 1u : 0u;
    for (uint32_t i = 1; i < st->cand_n; i++)
        if (fm_absf(st->cand[i].h0) >= FIT_CAND_REL_MIN * fm_absf(st->cand[0].h0)) move_to(st, kept++, i);
    st->cand_n = kept;
    return kept;
}
