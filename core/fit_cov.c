// The uncertainty of the measured h and w, as GUM propagates it (JCGM 100, 5.1 and annex G).
//
// The reported template is the optimum of the footprint's least squares (AUTO's and D's
// last stage, fit_lm.c). Linearised about it, the free parameters p have the covariance
// V = s^2 (J^T J)^-1 (J the residuals' Jacobian, from the same normal equations the fit solves), s^2 =
// sum r^2 / (N_eff - np) the residual variance. Correlations matter: h moves with the base height TZ and
// the roll, w with the fullness s; the earlier 1-D curvature estimate (others held) was a lower bound.
// The measured (h, w) is ridge_measure of the profile, a function of the profile parameters (h, w, s)
// alone, so its variance is g^T V_hws g with g the measure's gradient (central differences) and V_hws
// the marginal block: the inverse of the Schur complement that is left after the other parameters are
// eliminated. A direction the data do not fix (pitch against an antisymmetric bend, translation along
// a straight ridge) is dropped at its pivot: it is unidentifiable, so fixing it changes neither the
// fit nor the other parameters' variance.
//
// The residuals are the fit's own (fit_cost.c's ls_residual: the height over the profile weighted by
// the slope, with the noise's shape eps estimated again at the optimum; the orthogonal distance when
// the noise is isotropic), and so is their Jacobian. Their variance is still not the same everywhere
// (eps is floored and estimated; a profile the family misfits), so V is the sandwich
// (J^T J)^-1 (sum r_i^2 J_i J_i^T) (J^T J)^-1 (White's heteroscedasticity-consistent form, each point's
// own squared residual standing for its variance), times N / (N - np); s^2 still gives the degrees of
// freedom.
//
// Neighbouring points are not always independent (a laser stripe's points share one camera frame, a
// smoothed height map its kernel): the lag-1 correlation rho of the signed residuals along the scan
// order (fit_footprint_residual_stats) gives the effective count N_eff = N (1 - rho) / (1 + rho) of an
// AR(1) series, which scales V and the degrees of freedom (N - np) by N_eff / N; rho <= 0, within chance
// of 0, or too few pairs: N_eff = N. The coverage factor is Student's t at 95 % for those degrees of
// freedom (GUM G.3); below one it is t(0.975; 1).
#include "fit_cov.h"      // fit_uncertainty_of, fit_student_t95
#include "fit_internal.h" // fit_footprint_normal_eq, fit_footprint_noise_rows, fit_footprint_residual_stats, fit_shape_of, FIT_DERIV_MASK
#include "fmath.h"        // fm_absf, fm_maxf, fm_sqrtf
#include "ridge.h"        // ridge_measure

// A pivot below this fraction of its parameter's own J^T J diagonal: the parameter is (numerically) a
// combination of the others. Float sums over a few thousand residuals keep ~1e-5 relative accuracy.
#define COV_PIVOT_MIN 1e-4f
// Neighbour pairs needed before their correlation is trusted, and the smallest N_eff / N it may give.
#define COV_PAIRS_MIN 16u
#define COV_NEFF_MIN 0.02f
#define COV_RHO_SE2 4.0f
// Relative step of the measure's central differences in h and w, and the fullness step.
#define COV_DREL 1e-3f
#define COV_DS 0.01f

// t(0.975; nu) for nu = 1..10 (the integer part of the degrees of freedom).
static const float T95_TABLE[10] = {12.7062f, 4.3027f, 3.1824f, 2.7764f, 2.5706f,
                                    2.4469f, 2.3646f, 2.3060f, 2.2622f, 2.2281f};

float fit_student_t95(float dof) {
    if (!(dof >= 10.0f)) {
        uint32_t i = dof >= 1.0f ? (uint32_t)dof : 1u; // dof < 10 here: i in 1..9
        return T95_TABLE[i - 1u];
    }
    // Cornish-Fisher expansion of t in powers of 1/nu about z = 1.959964 (the normal quantile).
    const float z = 1.959964f, z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2;
    float u = 1.0f / dof;
    float g1 = (z3 + z) / 4.0f, g2 = (5.0f * z5 + 16.0f * z3 + 3.0f * z) / 96.0f;
    float g3 = (3.0f * z7 + 19.0f * z5 + 17.0f * z3 - 15.0f * z) / 384.0f;
    return z + u * (g1 + u * (g2 + u * g3));
}

// A pivot below COV_PIVOT_MIN of its parameter's original diagonal diag0 (or no diagonal at all): the
// parameter is unidentifiable and dropped (fixed), in every elimination here.
static bool pivot_dropped(float piv, float diag0) { return !(diag0 > 0.0f) || !(piv > COV_PIVOT_MIN * diag0); }

// In-place elimination of the first nn of the q x q symmetric matrix M (row-major), leaving the Schur
// complement in the trailing block. A pivot below COV_PIVOT_MIN of diag0 drops its parameter.
static void eliminate(float *M, const float *diag0, uint32_t q, uint32_t nn) {
    for (uint32_t k = 0; k < nn; k++) {
        float piv = M[k * q + k];
        if (pivot_dropped(piv, diag0[k])) continue; // unidentifiable: fixed
        for (uint32_t r = k + 1u; r < q; r++) {
            float f = M[r * q + k] / piv;
            for (uint32_t c = k + 1u; c < q; c++) M[r * q + c] -= f * M[k * q + c];
        }
    }
}

// Inverse of the trailing ns x ns block of M (at offset o, stride q) into V (ns x ns), by Gauss-Jordan
// with the same dropping (a dropped parameter gets zero variance). ns <= 3.
static void invert_block(const float *M, uint32_t q, uint32_t o, uint32_t ns, const float *diag0, float V[9]) {
    float W[3][6];
    for (uint32_t r = 0; r < ns; r++)
        for (uint32_t c = 0; c < 2u * ns; c++) W[r][c] = c < ns ? M[(o + r) * q + o + c] : (c - ns == r ? 1.0f : 0.0f);
    bool dead[3] = {false, false, false};
    for (uint32_t k = 0; k < ns; k++) {
        float piv = W[k][k];
        if (pivot_dropped(piv, diag0[o + k])) {
            dead[k] = true;
            continue;
        }
        for (uint32_t c = 0; c < 2u * ns; c++) W[k][c] /= piv;
        for (uint32_t r = 0; r < ns; r++) {
            if (r == k) continue;
            float f = W[r][k];
            for (uint32_t c = 0; c < 2u * ns; c++) W[r][c] -= f * W[k][c];
        }
    }
    for (uint32_t r = 0; r < ns; r++)
        for (uint32_t c = 0; c < ns; c++) V[r * ns + c] = (dead[r] || dead[c]) ? 0.0f : W[r][ns + c];
}

// Solves A x = e (q x q, row-major) by elimination with eliminate's dropping: a dropped parameter gets 0.
static void solve_dropping(const float *A, const float *diag0, uint32_t q, const float *e, float *x) {
    float M[FIT_PARAMS_MAX * FIT_PARAMS_MAX], r[FIT_PARAMS_MAX];
    bool dead[FIT_PARAMS_MAX];
    for (uint32_t k = 0; k < q * q; k++) M[k] = A[k];
    for (uint32_t k = 0; k < q; k++) r[k] = e[k];
    for (uint32_t k = 0; k < q; k++) {
        float piv = M[k * q + k];
        dead[k] = pivot_dropped(piv, diag0[k]);
        if (dead[k]) continue;
        for (uint32_t rr = k + 1u; rr < q; rr++) {
            float f = M[rr * q + k] / piv;
            for (uint32_t c = k + 1u; c < q; c++) M[rr * q + c] -= f * M[k * q + c];
            r[rr] -= f * r[k];
        }
    }
    for (uint32_t i = q; i-- > 0u;) {
        x[i] = 0.0f;
        if (dead[i]) continue;
        float t = r[i];
        for (uint32_t c = i + 1u; c < q; c++) t -= M[i * q + c] * x[c];
        x[i] = t / M[i * q + i];
    }
}

// The variances of the measured h and w (*vh, *vw) when the residuals' variance is not the same on
// every point: the sandwich (J^T J)^-1 (sum r_i^2 J_i J_i^T) (J^T J)^-1 (heteroscedasticity-consistent,
// White's), times N / (N - np) for the parameters' degrees of freedom. WHY: with the plain orthogonal
// residuals a height map's vertical noise reached a flank's by cos^2 of its slope, the base's whole;
// one variance for all (the base's: most points) overstated the flank-borne w's sigma (probe scatter /
// sigma 0.80; 0.98 with the sandwich). The weighted residuals even that out only as far as eps is
// right (floored, estimated), and a misfit profile's residuals differ by place anyway. *ok false (vh, vw untouched) when there are too few residuals.
static core_err residual_sandwich(fit_state *st, const float v[FIT_PARAMS_MAX], const float *A0, const float *diag0,
                                  uint32_t np, const uint8_t idx[FIT_PARAMS_MAX], uint32_t ns, const float gh[3],
                                  const float gw[3], float *vh, float *vw, bool *ok) {
    float e[FIT_PARAMS_MAX], u[2 * FIT_PARAMS_MAX], acc[4];
    *ok = false;
    for (uint32_t m = 0; m < 2u; m++) {
        for (uint32_t k = 0; k < np; k++) e[k] = 0.0f;
        for (uint32_t k = 0; k < ns; k++) e[np - ns + k] = m ? gw[k] : gh[k];
        solve_dropping(A0, diag0, np, e, u + m * np);
    }
    core_err err = fit_footprint_noise_rows(st, v, np, idx, u, acc);
    if (err != CORE_OK) return err;
    if (!(acc[2] > 0.0f) || !(acc[3] > (float)np)) return CORE_OK;
    float dof = acc[3] / (acc[3] - (float)np);
    *vh = dof * acc[0], *vw = dof * acc[1], *ok = true;
    return CORE_OK;
}

// Gradient of the measured (h, w) with respect to the profile parameters par[0..ns-1] (H, W, S) at v.
static bool measure_gradient(const fit_state *st, const float v[FIT_PARAMS_MAX], const uint8_t *par, uint32_t ns,
                             float gh[3], float gw[3]) {
    for (uint32_t k = 0; k < ns; k++) {
        uint32_t p = par[k];
        float d = p == FIT_S ? COV_DS : COV_DREL * fm_absf(v[p]);
        float lo = v[p] - d, hi = v[p] + d;
        if (p == FIT_S) lo = fm_maxf(lo, RIDGE_S_MIN), hi = fm_minf(hi, RIDGE_S_MAX); // fullness lives in [S_MIN, S_MAX]
        float vv[FIT_PARAMS_MAX], hp, wp, hmn, wmn;
        for (uint32_t i = 0; i < FIT_PARAMS_MAX; i++) vv[i] = v[i];
        ridge_shape s;
        vv[p] = hi;
        fit_shape_of(st, vv, &s);
        if (!(hi > lo) || ridge_measure(&s, &hp, &wp) != CORE_OK) return false;
        vv[p] = lo;
        fit_shape_of(st, vv, &s);
        if (ridge_measure(&s, &hmn, &wmn) != CORE_OK) return false;
        gh[k] = (hp - hmn) / (hi - lo), gw[k] = (wp - wmn) / (hi - lo);
    }
    return true;
}

static void undetermined(float hm, float wm, fit_uncertainty *out) {
    out->determined = false;
    out->h_sigma = fm_absf(hm), out->w_sigma = fm_absf(wm);
    out->h_U95 = 2.0f * out->h_sigma, out->w_U95 = 2.0f * out->w_sigma;
    out->dof = 0.0f, out->k = 2.0f, out->n_eff_ratio = 1.0f;
}

// The parameters the last stage moved (with derivatives, minus the locks; fullness pinned at a bound
// of [RIDGE_S_MIN, RIDGE_S_MAX] is a constraint, not a free parameter), nuisances first, then H, W, S. Returns the count;
// *ns of them are profile parameters.
static uint32_t free_params(const fit_state *st, const float v[FIT_PARAMS_MAX], uint8_t idx[FIT_PARAMS_MAX], uint32_t *ns) {
    uint32_t mask = st->stages_n ? st->stages[st->stages_n - 1u].free_mask : FIT_MASK_PAPER;
    mask &= ~st->cfg.lock_mask & FIT_DERIV_MASK;
    if (!(v[FIT_S] > RIDGE_S_MIN && v[FIT_S] < RIDGE_S_MAX)) mask &= ~FIT_BIT(FIT_S);
    uint32_t n = 0;
    for (uint32_t p = 0; p < FIT_PARAM_COUNT; p++)
        if ((mask & FIT_BIT(p)) && p != FIT_H && p != FIT_W && p != FIT_S) idx[n++] = (uint8_t)p;
    uint32_t nn = n;
    static const uint8_t shape[3] = {FIT_H, FIT_W, FIT_S};
    for (uint32_t k = 0; k < 3u; k++)
        if (mask & FIT_BIT(shape[k])) idx[n++] = shape[k];
    *ns = n - nn;
    return n;
}

core_err fit_uncertainty_of(fit_state *st, const float v[FIT_PARAMS_MAX], float hm, float wm, fit_uncertainty *out) {
    undetermined(hm, wm, out);
    uint8_t idx[FIT_PARAMS_MAX];
    uint32_t ns, np = free_params(st, v, idx, &ns);
    if (ns == 0u) return CORE_OK; // h and w locked: nothing the data decide (their sigma is the caller's)
    float A[FIT_PARAMS_MAX * FIT_PARAMS_MAX], b[FIT_PARAMS_MAX];
    uint32_t sub = st->stage_sub;
    st->stage_sub = st->sub_n; // every footprint point (the normal equations' stride is sub_n / stage_sub)
    // The weighted residuals the fit minimised (fit_cost.c), their noise's shape taken at the optimum.
    core_err e = fit_footprint_noise_shape(st, v);
    if (e == CORE_OK) e = fit_footprint_normal_eq(st, v, np, idx, A, b);
    st->stage_sub = sub;
    if (e != CORE_OK) return e;
    fit_residual_stats rs;
    e = fit_footprint_residual_stats(st, v, &rs);
    if (e != CORE_OK) return e;
    float ratio = 1.0f;
    // Only a correlation the pairs show beyond chance (two standard errors, 1 / sqrt(pairs), of an
    // independent series' estimate): else the estimate's own scatter would make every sigma noisy.
    bool dependent = rs.pairs >= COV_PAIRS_MIN && rs.rho * rs.rho * (float)rs.pairs > COV_RHO_SE2;
    if (dependent && rs.rho > 0.0f) ratio = fm_maxf((1.0f - rs.rho) / (1.0f + rs.rho), COV_NEFF_MIN);
    // Undetermined only when s^2 itself does not exist (no residual beyond the parameters, or none off
    // the template). The correlation lowers how far s^2 is trusted, so it scales the degrees of freedom
    // (and k), never the residual count: taking N_eff - np instead made every clean scan undetermined,
    // since its residuals are the template's smooth misfit (rho near 1, N_eff = 2 % of N, below np on
    // a few hundred footprint points), and a sigma of |w| refused a fit good to 0.1 % of w.
    if (rs.n <= np || !(rs.ss > 0.0f)) return CORE_OK;
    float dof = ratio * ((float)rs.n - (float)np);
    float s2 = rs.ss / ((float)rs.n - (float)np); // the residual variance; correlation enters through V below
    float diag0[FIT_PARAMS_MAX], A0[FIT_PARAMS_MAX * FIT_PARAMS_MAX];
    for (uint32_t k = 0; k < np; k++) diag0[k] = A[k * np + k];
    for (uint32_t k = 0; k < np * np; k++) A0[k] = A[k];
    eliminate(A, diag0, np, np - ns);
    float V[9], gh[3], gw[3];
    invert_block(A, np, np - ns, ns, diag0, V);
    if (!measure_gradient(st, v, idx + (np - ns), ns, gh, gw)) return CORE_OK;
    float vh = 0.0f, vw = 0.0f;
    for (uint32_t r = 0; r < ns; r++)
        for (uint32_t c = 0; c < ns; c++) vh += gh[r] * V[r * ns + c] * gh[c], vw += gw[r] * V[r * ns + c] * gw[c];
    float sh = vh, sw = vw;
    bool sandwich;
    st->stage_sub = st->sub_n;
    e = residual_sandwich(st, v, A0, diag0, np, idx, ns, gh, gw, &sh, &sw, &sandwich);
    st->stage_sub = sub;
    if (e != CORE_OK) return e;
    // Each of h and w on its own: a locked h leaves w's uncertainty defined (and the other way round).
    float scale = s2 / ratio, k = fit_student_t95(dof);
    out->dof = dof, out->k = k, out->n_eff_ratio = ratio;
    out->determined = vh > 0.0f;
    if (sandwich) vh = sh, vw = sw, scale = 1.0f / ratio; // the sandwich carries the residuals' own variance
    if (vh > 0.0f) out->h_sigma = fm_sqrtf(scale * vh), out->h_U95 = k * out->h_sigma;
    if (vw > 0.0f) out->w_sigma = fm_sqrtf(scale * vw), out->w_U95 = k * out->w_sigma;
    return CORE_OK;
}
