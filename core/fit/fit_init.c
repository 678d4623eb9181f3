// Where a fit starts. The scale of the scan for every fit (init_scale.c), and AUTO's initialisation,
// which needs no start at all:
//  1. base plane: least median of squares, then PCA of its inliers (init_base.c);
//  2. in-plane direction and offset: an angle scan of binned height profiles, coarse then fine
//     (init_scan.c);
//  3. the base again, as a quadric fitted away from the found band (tilted and gently curved bases;
//     on the outline's plane only where the bands leave more than slivers: a tight crop keeps the
//     plane), and the scan repeated on the quadric's residuals; robust noise sigma of the base;
//  4. candidates: the profile's extremes standing out of the noise (init_candidates.c);
//  5. the runs: the chosen candidate and its neighbours in yaw, then the others (init_start.c).
// Each as steps of about one evaluation's work (fit_init_auto_step), so fit_step runs them in slices.
#include "fit_init.h"        // fit_init_scale, fit_init_auto_start, fit_init_auto_step
#include "init_base.h"       // base_lqs_trials, base_plane_refine, base_quadric_robust, base_heights_above, base_z_quantum, base_runs_cross_curvature
#include "init_candidates.h" // cand_collect, cand_select_feature
#include "init_scale.h"      // scale_measure
#include "init_scan.h"       // scan_angles_part, scan_profile_bin, scan_local_noise, scan_profile_median
#include "init_start.h"      // start_runs
#include "../fmath.h"        // fm_absf, fm_maxf, fm_clampf, fm_sqrtf
#include "../geom.h"         // vec3_dot

#define FIT_COARSE_DEG 3.0f
#define FIT_FINE_DEG 0.5f
#define FIT_COARSE_POINTS 2048u
// The base quadric leaves out each candidate's band: this many of its widths either side of its axis.
#define FIT_BAND_EXCLUDE 1.5f
// On a base found on the scan's outline, the quadric beside the bands needs this share of the subset
// (the corpus's tight crops leave 0-6 %, its curved bases whose outline took the plane 21-56 %).
#define FIT_OUTLINE_BASE_SHARE 0.125f

core_err fit_init_scale(fit_state *st) { return scale_measure(st); }

// The robust base quadric over the subset points outside the features' bands (every point when
// there are none yet), from the plane heights; leaves sub_h as the heights above it and returns the
// robust sigma of its inliers (0 when it could not be fitted: the previous base then stays, or with
// candidates' bands left out, the robust plane).
static float fit_base(fit_state *st, const profile_geom *g) {
    base_project_subset(st);
    bool feature[FIT_CANDIDATES_MAX];
    for (uint32_t i = 0; i < st->cand_n; i++) feature[i] = cand_is_feature(st, i); // a noise extreme keeps its base
    uint32_t kept = 0;
    for (uint32_t j = 0; j < st->sub_n; j++) {
        bool keep = true;
        for (uint32_t i = 0; i < st->cand_n && keep; i++) {
            if (!feature[i]) continue;
            float excl = fm_maxf(FIT_BAND_EXCLUDE * st->cand[i].w0, 3.0f * g->bw);
            keep = fm_absf(scan_across(st, g, j) - st->cand_across[i]) > excl;
        }
        st->sub_c[j] = keep ? 1.0f : 0.0f;
        kept += keep ? 1u : 0u;
    }
    if (st->base_on_outline && (st->cand_n == 0u || (float)kept < FIT_OUTLINE_BASE_SHARE * (float)st->sub_n)) {
        // The base is seen only at the rim (a tight crop): a quadric over every point bends with the
        // feature, and one over the slivers the bands leave has its curvature from the feature's
        // tails; the outline's plane stays.
        for (uint32_t k = 0; k < 6u; k++) st->quad[k] = 0.0f;
        st->quad_sigma = st->noise_plane;
        return st->noise_plane;
    }
    // Started from the current base (the plane, then the first quadric) at its residual scale.
    float q[6], sigma = st->quad_sigma;
    for (uint32_t k = 0; k < 6u; k++) q[k] = st->quad[k];
    bool fitted = base_quadric_robust(st, q, &sigma);
    if (fitted) {
        st->quad_sigma = sigma;
        for (uint32_t k = 0; k < 6u; k++) st->quad[k] = q[k];
    } else if (st->cand_n > 0u) {
        // Too little base beside the bands (a tight crop): the first quadric took the feature's
        // points too and bends with it; the robust plane does not.
        for (uint32_t k = 0; k < 6u; k++) st->quad[k] = 0.0f;
        st->quad_sigma = st->noise_plane;
    }
    base_heights_above(st, st->quad);
    return fitted ? sigma : 0.0f;
}

// The profile across the direction of g at deg; the noise: the smaller of the local scatter within
// the profile's bins and the base quadric's inlier sigma (either may be inflated: the first by steep
// flanks in coarse bins, the second by an unmodelled base), never below 1e-5 extent nor the rounding
// noise of quantised heights (a bin of equal rounded heights has no scatter). Returns the
// profile's median.
static float profile_and_noise(fit_state *st, profile_geom *g, float deg, float base_sigma) {
    scan_set_angle(g, deg);
    (void)scan_profile_bin(st, g, 1u);
    float sig = scan_local_noise(st, g);
    if (base_sigma > 0.0f && (!(sig > 0.0f) || base_sigma < sig)) sig = base_sigma;
    st->noise_sigma = fm_maxf(fm_maxf(sig, 1e-5f * st->extent), st->z_quant * FIT_INV_SQRT12);
    return scan_profile_median(st, g->nb);
}

// The across offsets of the candidates in the profile frame of g (for the band exclusion).
static void note_across(fit_state *st, const profile_geom *g) {
    for (uint32_t i = 0; i < st->cand_n; i++) {
        const fit_candidate *c = &st->cand[i];
        float d[3];
        for (uint32_t k = 0; k < 3u; k++) d[k] = c->point[k] - st->centroid[k];
        float u = vec3_dot(d, st->plane_u), v = vec3_dot(d, st->plane_v);
        st->cand_across[i] = -g->sn * u + g->ct * v;
    }
}

// AUTO's steps, in order (fit_init_auto_step runs one per call). The chunked ones take a few trials or
// angles per call: FIT_INIT_STEP_POINTS point visits at most, about one evaluation's work.
enum init_step {
    INIT_QUANTUM,      // the z quantum; the robust plane's search starts
    INIT_PLANE_TRIALS, // FIT_LMEDS_TRIALS trial planes, a few per step
    INIT_PLANE_REFINE, // PCA of the best plane's inliers
    INIT_BASE_FIRST,   // the base quadric over every point
    INIT_COARSE,       // the angle scan over 0-180 deg with a subsample, a few angles per step
    INIT_FINE,         // around the coarse angle with every subset point
    INIT_CANDIDATES,   // profile, noise, first candidates
    INIT_BASE_AGAIN,   // the base quadric without the candidates' bands
    INIT_REFINE,       // the direction refined on its residuals
    INIT_STARTS,       // profile, noise, candidates again, owners, the feature, the runs
};

// Subset points a chunked step visits at most (a trial plane visits FIT_LMEDS_POINTS, an angle the
// subset at its stride): about the work of one evaluation of the default template.
#define FIT_INIT_STEP_POINTS 4096u

void fit_init_auto_start(fit_state *st) {
    fit_init_cursor *c = &st->init;
    c->step = INIT_QUANTUM;
    c->at = c->count = 0;
    c->base_sigma = 0.0f;
}

// Sets up the angle scan lo..hi in steps of d (best so far: none).
static void scan_setup(fit_init_cursor *c, float lo, float hi, float d, uint32_t stride) {
    c->lo = lo, c->d = d, c->stride = stride;
    c->at = 0;
    c->count = scan_angle_count(lo, hi, d);
    c->best = -1.0f;
}

// The next angles of the scan; true when it is complete.
static bool scan_chunk(fit_state *st, fit_init_cursor *c) {
    uint32_t per = st->sub_n / c->stride + 1u;
    uint32_t n = FIT_INIT_STEP_POINTS / per > 1u ? FIT_INIT_STEP_POINTS / per : 1u;
    uint32_t to = c->count - c->at > n ? c->at + n : c->count;
    c->best = scan_angles_part(st, &c->g, c->lo, c->d, c->at, to, c->stride, c->best, &c->deg);
    c->at = to;
    return c->at >= c->count;
}

// The coarse scan's bins and angles (find_direction's first half): a subsample of FIT_COARSE_POINTS.
static void coarse_setup(fit_state *st, fit_init_cursor *c) {
    float R = 0.0f;
    for (uint32_t j = 0; j < st->sub_n; j++)
        R = fm_maxf(R, st->sub_u[j] * st->sub_u[j] + st->sub_v[j] * st->sub_v[j]);
    R = fm_sqrtf(R) * 1.001f + 1e-6f * st->extent;
    uint32_t coarse_stride = (st->sub_n + FIT_COARSE_POINTS - 1u) / FIT_COARSE_POINTS;
    float nb_f = fm_minf(2.0f * R / st->spacing, (float)(st->sub_n / coarse_stride) / 8.0f);
    c->g.nb = (uint32_t)fm_clampf(nb_f, 16.0f, (float)FIT_PROFILE_BINS_MAX);
    c->g.c_lo = -R, c->g.bw = 2.0f * R / (float)c->g.nb;
    c->deg = 0.0f;
    scan_setup(c, 0.0f, 180.0f - FIT_COARSE_DEG, FIT_COARSE_DEG, coarse_stride);
}

// The fine scan's bins (finer, every subset point) around the coarse angle.
static void fine_setup(fit_state *st, fit_init_cursor *c) {
    float R = -c->g.c_lo;
    float nb_f = fm_minf(2.0f * R / (0.75f * st->spacing), (float)st->sub_n / 8.0f);
    c->g.nb = (uint32_t)fm_clampf(nb_f, 16.0f, (float)FIT_PROFILE_BINS_MAX);
    c->g.bw = 2.0f * R / (float)c->g.nb;
    scan_setup(c, c->deg - FIT_COARSE_DEG, c->deg + FIT_COARSE_DEG, FIT_FINE_DEG, 1u);
}

// The trial planes of one step: as many as FIT_INIT_STEP_POINTS point visits allow.
static bool plane_chunk(fit_state *st, fit_init_cursor *c) {
    uint32_t per = FIT_INIT_STEP_POINTS / (FIT_LMEDS_POINTS + 1u);
    uint32_t n = FIT_LMEDS_TRIALS - c->at < per ? FIT_LMEDS_TRIALS - c->at : per;
    base_lqs_trials(st, &c->lqs, n);
    c->at += n;
    return c->at >= FIT_LMEDS_TRIALS;
}

// The last step: candidates from the refined profile, their owners, the feature asked for, the runs.
static core_err starts(fit_state *st, fit_init_cursor *c) {
    float med = profile_and_noise(st, &c->g, c->deg, c->base_sigma);
    if (cand_collect(st, &c->g, med, st->noise_sigma) == 0u) {
        if (st->steps) st->result.no_ridge_why = "the scan shows a step (one side stands higher), not a ridge";
        return CORE_ERR_NO_RIDGE;
    }
    note_across(st, &c->g);
    cand_tag_owners(st, &c->g); // every candidate, the other polarity's too: they are not base either
    cand_room_to_neighbours(st);
    if (cand_select_feature(st, st->cfg.feature) == 0u) {
        st->result.no_ridge_why = st->cfg.feature == FIT_FEATURE_GROOVE ? "no groove stands out of the base surface"
                                                                         : "no ridge stands out of the base surface";
        return CORE_ERR_NO_RIDGE;
    }
    st->result.no_ridge_why = 0;
    start_runs(st);
    base_runs_cross_curvature(st);
    return CORE_OK;
}

int fit_init_auto_step(fit_state *st) {
    fit_init_cursor *c = &st->init;
    switch ((enum init_step)c->step) {
    case INIT_QUANTUM:
        st->z_quant = base_z_quantum(st);
        base_lqs_start(&c->lqs);
        c->at = 0;
        break;
    case INIT_PLANE_TRIALS:
        if (!plane_chunk(st, c)) return FIT_RUNNING;
        break;
    case INIT_PLANE_REFINE: {
        core_err e = base_plane_refine(st, &c->lqs);
        if (e != CORE_OK) return e;
        for (uint32_t k = 0; k < 6u; k++) st->quad[k] = 0.0f;
        st->quad_sigma = fm_maxf(st->noise_plane, 0.1f * st->spacing);
        break;
    }
    case INIT_BASE_FIRST: {
        // The base first (a curved base's sag may exceed the ridge), then the direction on its residuals.
        const profile_geom g0 = {1.0f, 0.0f, 0.0f, 1.0f, 16u};
        c->g = g0;
        st->cand_n = 0;
        c->base_sigma = fit_base(st, &c->g);
        coarse_setup(st, c);
        break;
    }
    case INIT_COARSE:
        if (!scan_chunk(st, c)) return FIT_RUNNING;
        if (c->best < 0.0f) return CORE_ERR_DEGENERATE;
        fine_setup(st, c);
        break;
    case INIT_FINE:
        if (!scan_chunk(st, c)) return FIT_RUNNING;
        break;
    case INIT_CANDIDATES: {
        float med = profile_and_noise(st, &c->g, c->deg, c->base_sigma);
        st->result.no_ridge_why = "nothing stands out of the base surface's noise";
        if (cand_collect(st, &c->g, med, st->noise_sigma) == 0u) return CORE_ERR_NO_RIDGE;
        break;
    }
    case INIT_BASE_AGAIN:
        // The base again without any candidate's band (other ridges must not bend it), the direction
        // refined on its residuals, and the candidates from that profile.
        note_across(st, &c->g);
        c->base_sigma = fit_base(st, &c->g);
        scan_setup(c, c->deg - 1.0f, c->deg + 1.0f, 0.25f, 1u);
        break;
    case INIT_REFINE:
        if (!scan_chunk(st, c)) return FIT_RUNNING;
        break;
    case INIT_STARTS:
    default: return starts(st, c);
    }
    c->step++;
    return FIT_RUNNING;
}
