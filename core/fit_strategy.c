// The strategies as data (the paper's section 6.1), and the names used in reports.
// A-C start naive (fit_init_naive) with the paper's plain M; D starts from the operator's params;
// AUTO starts from the candidate fit_init_auto_step chose and uses the footprint guard. Stage budgets are generous
// upper bounds (each stage normally ends by convergence); time fractions apply when the caller gives
// the fit a time budget, so a stuck stage hands over to the next, as the paper's timeouts did.
#include "fit_internal.h" // fit_stage, fit_strategy_stages

#define STAGE(mask, tf, sf, scale, evals, tfrac) {(mask), (tf), (sf), (scale), 1.0f, (evals), (tfrac), false, 1.0f}
// AUTO's coarse stages: tolerances FIT_COARSE_TOL times the fit's (the last stage refines everything).
#define FIT_COARSE_TOL 8.0f
#define STAGE_C(mask, tf, sf, scale, g, evals, tfrac) \
    {(mask), (tf), (sf), (scale), (g), (evals), (tfrac), false, FIT_COARSE_TOL}
// A refinement stage on the footprint's orthogonal least squares alone (template_fraction unused).
#define STAGE_S(mask, sf, scale, evals, tfrac) {(mask), 1.0f, (sf), (scale), 1.0f, (evals), (tfrac), true, 1.0f}
#define M_POS (FIT_MASK_TRANS)
#define M_ROT (FIT_MASK_ROT)
#define M_BEND (FIT_BIT(FIT_C1Z) | FIT_BIT(FIT_C3Z))
// Profile fullness: free only where h and w are (a bead's or a trapezoid's fuller shape).
#define M_FULL FIT_BIT(FIT_S)
// The base's curvature across the ridge (FIT_K: a cylinder or saddle under it) is freed by no stage:
// AUTO holds it at the base quadric's (core/fit/init_base.c), fitted to the whole region's base with
// every feature's band left out. Freed in the last two stages it traded itself against h, w and the
// fullness on noisy flat scans (acceptance corpus: noise 28/30 -> 25/30, touch-probe median |dh|
// 0.0050 -> 0.0068 mm) for no gain on the curved ones (bases 37/37 either way).

// A: two stages, all 8 parameters, reduced points first.
static const fit_stage stages_a[] = {
    STAGE(FIT_MASK_PAPER, 0.1f, 0.0f, 1.0f, 6000u, 0.5f),
    STAGE(FIT_MASK_PAPER, 1.0f, 0.0f, 0.5f, 6000u, 0.5f),
};
// B: position, orientation, h and w, then two fine stages with everything.
static const fit_stage stages_b[] = {
    STAGE(M_POS, 0.1f, 0.0f, 1.0f, 2000u, 0.15f),
    STAGE(M_ROT, 0.1f, 0.0f, 1.0f, 2000u, 0.15f),
    STAGE(FIT_MASK_HW, 0.2f, 0.0f, 1.0f, 2000u, 0.15f),
    STAGE(FIT_MASK_PAPER, 0.5f, 0.0f, 0.5f, 3000u, 0.25f),
    STAGE(FIT_MASK_PAPER, 1.0f, 0.0f, 0.25f, 3000u, 0.3f),
};
// C: translation and orientation twice, then all; template points 1% -> 10% -> 100%.
static const fit_stage stages_c[] = {
    STAGE(M_POS | M_ROT, 0.01f, 0.0f, 1.0f, 3000u, 0.2f),
    STAGE(M_POS | M_ROT, 0.1f, 0.0f, 0.5f, 3000u, 0.3f),
    STAGE(FIT_MASK_PAPER, 1.0f, 0.0f, 0.5f, 6000u, 0.5f),
};
// D: the operator has placed the template; the minimiser fine-tunes (locks honoured), last on the
// footprint's least squares.
static const fit_stage stages_d[] = {
    STAGE(FIT_MASK_PAPER, 0.25f, 0.25f, 0.5f, 3000u, 0.4f),
    STAGE_S(FIT_MASK_PAPER, 1.0f, 0.25f, 3000u, 0.6f),
};
// AUTO: in-plane offset and yaw first (the trap of the paper), then height and tilt, then h and w,
// with the profile's fullness, then everything (with the bend that follows a curved base) on M plus a heavier footprint term, and
// last the refinement of everything on the footprint's orthogonal least squares alone: M (a
// point-to-point distance) has a floor of about 0.4 spacing and bumps at sub-spacing scale that bias
// w; the point-to-surface residuals have neither (the Gaussian associated feature of CMM software).
static const fit_stage stages_auto[] = {
    STAGE_C(FIT_BIT(FIT_TY) | FIT_BIT(FIT_RZ) | FIT_BIT(FIT_TZ), 0.05f, 0.25f, 1.0f, 1.0f, 400u, 0.1f),
    STAGE_C(FIT_BIT(FIT_TZ) | FIT_BIT(FIT_RX) | FIT_BIT(FIT_RY) | FIT_BIT(FIT_TY), 0.05f, 0.25f, 1.0f, 1.0f, 400u, 0.1f),
    STAGE_C(FIT_MASK_HW | FIT_BIT(FIT_TZ) | M_FULL, 0.05f, 0.25f, 1.0f, 1.0f, 400u, 0.1f),
    STAGE_C(FIT_MASK_PAPER | M_BEND, 0.1f, 0.5f, 0.5f, 4.0f, 1500u, 0.3f),
    STAGE_S(FIT_MASK_PAPER | M_BEND | M_FULL, 1.0f, 0.25f, 1500u, 0.4f),
};

#define COUNT(a) ((uint32_t)(sizeof(a) / sizeof((a)[0])))
_Static_assert(sizeof(stages_b) / sizeof(stages_b[0]) <= FIT_STAGES_MAX, "stage table over FIT_STAGES_MAX");
_Static_assert(sizeof(stages_auto) / sizeof(stages_auto[0]) <= FIT_STAGES_MAX, "stage table over FIT_STAGES_MAX");

const fit_stage *fit_strategy_stages(fit_strategy s, uint32_t *n) {
    switch (s) {
    case FIT_STRATEGY_A: *n = COUNT(stages_a); return stages_a;
    case FIT_STRATEGY_B: *n = COUNT(stages_b); return stages_b;
    case FIT_STRATEGY_C: *n = COUNT(stages_c); return stages_c;
    case FIT_STRATEGY_D: *n = COUNT(stages_d); return stages_d;
    case FIT_STRATEGY_AUTO:
    case FIT_STRATEGY_COUNT:
    default: *n = COUNT(stages_auto); return stages_auto;
    }
}

const char *fit_strategy_name(fit_strategy s) {
    switch (s) {
    case FIT_STRATEGY_AUTO: return "auto";
    case FIT_STRATEGY_A: return "A";
    case FIT_STRATEGY_B: return "B";
    case FIT_STRATEGY_C: return "C";
    case FIT_STRATEGY_D: return "D";
    case FIT_STRATEGY_COUNT:
    default: return "?";
    }
}

const char *fit_feature_name(fit_feature f) {
    switch (f) {
    case FIT_FEATURE_RIDGE: return "ridge";
    case FIT_FEATURE_GROOVE: return "groove";
    case FIT_FEATURE_ANY: return "any";
    case FIT_FEATURE_COUNT:
    default: return "?";
    }
}

const char *fit_stop_name(fit_stop s) {
    switch (s) {
    case FIT_STOP_NONE: return "running";
    case FIT_STOP_CONVERGED: return "converged";
    case FIT_STOP_EVALS: return "max_evals";
    case FIT_STOP_TIMEOUT: return "timeout";
    case FIT_STOP_ABORTED: return "aborted";
    case FIT_STOP_NO_RIDGE: return "no_ridge";
    default: return "?";
    }
}
