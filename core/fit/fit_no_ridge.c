// Why a fitted template is not reported as a ridge (see fit_no_ridge.h). The thresholds are ratios of
// what the scan itself shows (noise, spacing, the feature's own size), so they hold in any unit.
#include "fit_no_ridge.h" // fit_no_ridge_reason, FIT_WIDE_MAX
#include "../fmath.h"     // fm_absf, fm_maxf, fm_clampf, fm_sqrtf

#define FIT_NOISE_K_FIT 4.0f     // a fitted |h| within this many noise sigmas is no ridge
#define FIT_SIGMA_K 3.0f         // nor one within this many of its own uncertainty
#define FIT_FOLLOW_MAX 0.3f      // nor one whose footprint rms residual exceeds this fraction of |h|
#define FIT_EXPLAIN_MAX 0.5f     // nor one that leaves more than this share of the footprint's variance about the base
#define FIT_EXPLAIN_SIGNAL_MAX 0.2f // nor, where that variance stands clear of the noise, more than this share
                                    // of its part beyond the noise
#define FIT_ZONE_POINTS_MIN 3u   // nor one missing a flank or a base side (points in each zone, at least)
#define FIT_ZONE_SHARE_MIN 0.15f // and at least this share of the same zone on the other side
#define FIT_FLANK_CLAIMED_MAX 0.5f // nor one a flank of which lies mostly in another candidate's band
#define FIT_CREST_LOW_MAX 0.15f  // nor one over whose crest more than this share of the scan lies at the base
#define FIT_LEVEL_K 3.0f         // base sides level: within this many noise sigmas (or FIT_LEVEL_H of |h|)
#define FIT_LEVEL_H 0.1f
#define FIT_STEP_H 0.5f          // base sides differing by this fraction of |h| (plus the noise): a step
#define FIT_TILT_MAX 0.14f       // base sides' level difference over their lever arm beyond tan 8 deg: the
                                 // template leans on its base (a wrong normal), whatever its height
#define FIT_SIGMA_W_MAX 0.5f     // an uncertainty of half the width or more: not measured
#define FIT_M_K 5.0f             // M beyond this many times the noise is template standing where the scan
#define FIT_M_SPACING 0.38f      // has no points; the noise there combines sigma with M's sampling floor,
                                 // the mean distance to the nearest node of a square grid (0.38 spacing)

// Base points on both sides of the template (each base zone FIT_ZONE_POINTS_MIN at least).
static bool base_both_sides(const fit_evidence *ev) {
    return ev->zone[0] >= FIT_ZONE_POINTS_MIN && ev->zone[2] >= FIT_ZONE_POINTS_MIN;
}

// Both sides of the base present and at one level: a ridge or groove whose flank the scanner could
// not see (occlusion), not a step (whose sides differ by its height) or the part's edge (one side).
static bool base_both_sides_level(const no_ridge_in *in) {
    const fit_evidence *ev = &in->ev;
    if (!base_both_sides(ev)) return false;
    float tol = fm_maxf(FIT_LEVEL_K * in->noise, FIT_LEVEL_H * fm_absf(in->h));
    return fm_absf(ev->base_level[0] - ev->base_level[1]) <= tol;
}

// The thinner flank's points are not in another candidate's band (within FIT_ZONE_SHARE_MIN of the
// fuller flank's column): the scanner did not see it (occlusion), rather than another band (the low
// side of a step, read as a groove) claiming them.
static bool thin_flank_unseen(const fit_evidence *ev) {
    uint32_t thin = ev->zone[1] < ev->zone[3] ? 0u : 1u;
    float most = (float)(ev->flank_column[0] > ev->flank_column[1] ? ev->flank_column[0] : ev->flank_column[1]);
    return (float)ev->flank_claimed[thin] < FIT_ZONE_SHARE_MIN * most;
}

// A flank over which another candidate's band holds most of the scan's points is that feature's (the
// low side of a step, read as a groove beside this "ridge"), however many points the footprint still
// counts there: the count left out of the band decided it alone, so a fit ending a little
// differently (a flank of 29 points against 180 where another ending had 26) passed. A ridge beside
// its neighbours, 1.5 w apart, shares a third of a flank's column at most in the corpus; a step's
// edge 84-96 %.
static bool flank_of_another_feature(const fit_evidence *ev) {
    for (uint32_t k = 0; k < 2u; k++)
        if (ev->flank_column[k] >= FIT_ZONE_POINTS_MIN &&
            (float)ev->flank_claimed[k] > FIT_FLANK_CLAIMED_MAX * (float)ev->flank_column[k])
            return true;
    return false;
}

// The shape of a ridge or groove: both flanks seen, or one thinned by occlusion with the base level
// on both sides; and some base beside it.
static const char *shape_reason(const no_ridge_in *in) {
    const fit_evidence *ev = &in->ev;
    uint32_t flank_most = ev->zone[1] > ev->zone[3] ? ev->zone[1] : ev->zone[3];
    bool flanks = true;
    for (uint32_t k = 1; k < 4u; k += 2u)
        if (ev->zone[k] < FIT_ZONE_POINTS_MIN || (float)ev->zone[k] < FIT_ZONE_SHARE_MIN * (float)flank_most)
            flanks = false;
    bool level = !flanks && flank_most >= FIT_ZONE_POINTS_MIN && base_both_sides_level(in);
    if (flank_of_another_feature(ev) || (level && !thin_flank_unseen(ev)))
        return "no ridge shape: one flank is missing where the scan has points of another feature (a step or an "
               "edge beside it; crop the scan to the feature, or give --start)";
    if (!flanks && !level)
        return "no ridge shape: one flank is missing and the base is not level on both sides (a step or an "
               "edge; scan across the whole feature)";
    // Neighbouring ridges may take the place of the base beside it (ridges 1.5 w apart leave none).
    if (ev->zone[0] + ev->zone[2] < FIT_ZONE_POINTS_MIN && ev->neighbours < FIT_ZONE_POINTS_MIN)
        return "no base beside the feature (scan a wider region around it)";
    // Base on both sides, one side far higher than the other: the edge of a step (whose residual
    // about any smooth base is a lobe on each side), not a ridge.
    bool both = ev->zone[0] >= FIT_ZONE_POINTS_MIN && ev->zone[2] >= FIT_ZONE_POINTS_MIN;
    float step_tol = FIT_STEP_H * fm_absf(in->h) + FIT_LEVEL_K * in->noise;
    if (both && fm_absf(ev->base_level[0] - ev->base_level[1]) > step_tol)
        return "the base is not level across the feature (one side stands higher: a step or an edge, not a ridge)";
    // The step rule scales with h, so a tall rib's template may lean well off its base and still pass
    // it; a base the template's own normal does not stand on is a wrong pose at any height.
    float arm = ev->base_across[1] - ev->base_across[0];
    if (both && arm > 0.0f &&
        fm_absf(ev->base_level[1] - ev->base_level[0]) > FIT_TILT_MAX * arm + FIT_LEVEL_K * in->noise)
        return "the template leans on the base (its two sides stand at different heights: a wrong normal; "
               "crop the scan to the feature and the base beside it, or give --start)";
    // The scan under the crest nearer the base than half the height over part of the template's length:
    // the template bridges features apart, not one ridge (seed 28's neg_clutter/2: a 22 mm template along
    // a chain of blocks, 41 of its crest's 121 footprint points, 34 %, on the floor between them; its M,
    // 0.96 of the limit without a flank, passed as a wall in the scanner's shadow). Corpus successes at
    // seeds 2026, 7, 11 reach 5.9 % (3 of 51: a laser's outliers), the noise cases (to a fifth of h)
    // 3.6 %; a hole under the crest (a turntable's blind centre) holds no points at all.
    if (ev->crest[0] >= FIT_ZONE_POINTS_MIN && (float)ev->crest[1] > FIT_CREST_LOW_MAX * (float)ev->crest[0])
        return "no ridge shape: the scan under the template's crest lies at the base over part of its length "
               "(features apart in a row, or a template off the feature; crop the scan to the feature, or give "
               "--start)";
    return 0;
}

// The feature must explain the footprint: its mean squared residual at most FIT_EXPLAIN_MAX of the
// base's alone (a ridge, even out of the template family, explains far more; a step, a corner, a blob
// or the base's own shape does not). That share counts the noise on both sides, so a step's edge with
// a template tilted and bent to join its two levels passed it (explaining 66 % of a 0.64 mm step's
// departure from that base); beyond the noise, a ridge in the family explains all but its noise and
// one out of it (a triangle, an asymmetric or flat-topped profile) all but a few %, where such an edge
// leaves 30 %.
static bool explains_feature(const no_ridge_in *in) {
    const fit_evidence *ev = &in->ev;
    if (!(ev->ms_feature >= 0.0f) || !(ev->ms_feature <= FIT_EXPLAIN_MAX * ev->ms_base)) return false;
    float noise2 = in->noise * in->noise;
    return !(ev->ms_base > 2.0f * noise2) ||
           ev->ms_feature - noise2 <= FIT_EXPLAIN_SIGNAL_MAX * (ev->ms_base - noise2);
}

bool fit_as_tall_as_scan(float h, float zspan, float spacing) { return fm_absf(h) > 1.5f * zspan + spacing; }

const char *fit_no_ridge_reason(const no_ridge_in *in) {
    if (!in->measured) return "the fitted profile has no measurable crest";
    if (!explains_feature(in)) return "the fitted feature explains too little of the surface under it";
    const char *shape = shape_reason(in);
    if (shape) return shape;
    // A "ridge" as wide as the scan, or taller than the scan's height span, is the base itself.
    if (in->w > FIT_WIDE_MAX * in->extent || fit_as_tall_as_scan(in->h, in->zspan, in->spacing))
        return "the feature is as wide or as tall as the scan itself (crop the scan to the feature's region)";
    // A ridge is sampled across by a few points; narrower than two spacings is a spike or a gap.
    if (in->w < 2.0f * in->spacing) return "the feature is narrower than two point spacings (scan it more densely)";
    // Nor is a template the scan under it does not follow: surface residuals comparable to h.
    if (in->rms_fp > FIT_FOLLOW_MAX * fm_absf(in->h)) return "the surface under the template does not follow it";
    // Template surface far from every scan point: it stands where nothing was measured. Over the best
    // 90 % of its points (M_trim): an occluded wall leaves a strip of the template without points, a
    // turntable's blind centre a hole under it (test_uncertainty's laser scans: M_trim up to 0.96 of
    // the limit, M 1.6; noise-free, judged without a flank as below, M_trim 1.00), and is accepted; a
    // template across clutter or off the data is not.
    // With both sides of the base present at one level, a wall in the scanner's shadow is the likely
    // cause of an empty strip, up to a whole flank: M is judged without that flank's share.
    // With the base unseen on one side (and no neighbour there), nothing holds the template's extent on
    // that side to the data, and the tenth M_trim leaves out may be its overhang past the scan's edge:
    // M is judged over all its points. Seed 37's neg_clutter/3, a block's edge at the scan's edge read
    // as h 5.6 w 4.7 on a 0.92 mm grid, its far side 3.4 mm past the last points, base points 3 and 0:
    // M_trim 0.88 of the limit, M 1.10. Corpus successes with a base side empty (coverage/3, /12, /18,
    // /24 at seeds 2026, 7, 11) reach M 0.51 of it.
    const fit_evidence *ev = &in->ev;
    bool one_sided = !base_both_sides(ev) && ev->neighbours < FIT_ZONE_POINTS_MIN;
    float sampling = FIT_M_SPACING * in->spacing;
    float m_lim = FIT_M_K * fm_sqrtf(in->noise * in->noise + sampling * sampling);
    float m_judged = base_both_sides_level(in) ? in->M_occluded : one_sided ? in->M : in->M_trim;
    if (in->automatic && !(m_judged <= m_lim))
        return one_sided ? "the template stands where the scan has no points, on its side without base (past the "
                           "scan's edge or a step's; scan a wider region around the feature, or give --start)"
                         : "the template stands where the scan has no points (its mean distance to the scan is many "
                           "times the noise and spacing; crop the scan to the feature or give --start)";
    if (in->feature == FIT_FEATURE_RIDGE && !(in->h > 0.0f)) return "the fitted feature is a groove (use --feature groove or any)";
    if (in->feature == FIT_FEATURE_GROOVE && !(in->h < 0.0f)) return "the fitted feature is a ridge (use --feature ridge or any)";
    // An undetermined sigma (flat objective in h at the optimum) alone does not make it no ridge.
    if (fm_absf(in->h) <= FIT_NOISE_K_FIT * in->noise) return "the fitted height is within the noise";
    // Said apart from the noise: a real scan's rib may stand far out of its noise yet be fitted so
    // loosely (a flank or the crest unseen) that h is not known to a third of itself.
    if (in->h_determined && fm_absf(in->h) <= FIT_SIGMA_K * in->h_sigma)
        return "the fitted height is within its own uncertainty (the scan does not fix the crest: scan the "
               "whole feature, or give --start)";
    if (!in->automatic) return 0;
    if (in->h_determined && !(in->h_sigma < FIT_SIGMA_W_MAX * in->w))
        return "the fit does not determine the height (its uncertainty is half the width or more)";
    if (!(in->w_sigma < FIT_SIGMA_W_MAX * in->w))
        return "the fit does not determine the width (its uncertainty is half the width or more)";
    return 0;
}
