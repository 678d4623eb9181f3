// Goal: the noise estimates read a multi-layer scan's noise right (issue 10 item 4: calibrated
// uncertainty). The noise's shape (fit_cost.c's ls_eps: isotropic or along the base normal) and the
// residuals' lag-1 correlation (fit_cov.c's effective point count) both take half the squared
// difference of neighbouring points' residuals. Pairing each point with its successor in the bins'
// cell order paired points of one grid layer, so of similar heights: on a grid of several z-layers
// that under-read vertical noise (0.052 for a true variance of 0.125), read it as partly isotropic and
// as correlated, and so biased h and inflated the sigmas.
// Method: white box on core/fit_pairs.c over a noisy plane binned into several layers (the in-plane
// partner's difference reads the noise's variance; the list successor's, on the same grid, does not),
// and on a fitted cosine ridge under heavy vertical noise on a multi-layer grid: the noise shape at the
// optimum is near its floor (the noise is vertical) and the base residuals show no correlation.
#include <stdlib.h>                 // srand, rand
#include "tests/check.h"            // RUN, CHECK
#include "tests/fit_harness.h"      // fh_fit_corpus_case, fh_state
#include "core/fit_internal.h"      // fit_footprint_noise_shape, fit_footprint_residual_stats
#include "core/fit_pairs.h"         // fit_pair_partner

#define PLANE_SIDE 60u
#define PLANE_N (PLANE_SIDE * PLANE_SIDE)

static float px[PLANE_N], py[PLANE_N], pz[PLANE_N];
static uint32_t cell_start[4097], cursor[4096], list[PLANE_N];

// Uniform noise of variance var (sum of 4 uniforms: near normal, bounded).
static float noise(double sd) {
    double u = 0.0;
    for (int k = 0; k < 4; k++) u += (double)rand() / RAND_MAX - 0.5;
    return (float)(u * sd * 1.7320508); // 4 uniforms on [-0.5, 0.5]: variance 1/3
}

// A plane tilted by 0.1 along x on a 0.25 mm grid, vertical noise sd 0.35 mm, in cubic cells of
// 0.5 mm: about 2 points per layer's cell, and several layers.
static void plane_pairs(void) {
    srand(11);
    const double sd = 0.35;
    for (uint32_t i = 0; i < PLANE_N; i++) {
        float x = 0.25f * (float)(i % PLANE_SIDE), y = 0.25f * (float)(i / PLANE_SIDE);
        px[i] = x, py[i] = y, pz[i] = 0.1f * x + noise(sd);
    }
    bins b;
    CHECK(bins_build(&b, px, py, pz, PLANE_N, cell_start, cursor, 4096u, 0.5f) == CORE_OK);
    printf("  grid %u x %u x %u cells\n", b.nx, b.ny, b.nz);
    CHECK(b.nz >= 4u);
    for (uint32_t i = 0; i < PLANE_N; i++) list[i] = i;
    const float nrm[3] = {-0.0995037f, 0.0f, 0.9950372f}; // the plane's normal
    double s_pair = 0.0, s_next = 0.0;
    uint32_t n_pair = 0, n_next = 0;
    for (uint32_t j = 0; j < PLANE_N; j++) {
        uint32_t q = fit_pair_partner(&b, list, PLANE_N, 1u, j, nrm, 0.5f * 0.5f, 2.0f);
        if (q != UINT32_MAX) {
            double e = (double)pz[q] - (double)pz[j] - 0.1 * ((double)px[q] - (double)px[j]);
            s_pair += 0.5 * e * e, n_pair++;
        }
        float dx = j ? px[j] - px[j - 1u] : 1.0f, dy = j ? py[j] - py[j - 1u] : 1.0f;
        if (j && dx * dx + dy * dy <= 0.5f * 0.5f) {
            double e = (double)pz[j] - (double)pz[j - 1u] - 0.1 * (double)dx;
            s_next += 0.5 * e * e, n_next++;
        }
    }
    double v_pair = s_pair / n_pair, v_next = n_next ? s_next / n_next : 0.0;
    printf("  half mean squared difference: in-plane partner %.4f (%u pairs), list successor %.4f (%u); "
           "true %.4f\n", v_pair, n_pair, v_next, n_next, sd * sd);
    CHECK(n_pair > PLANE_N * 9u / 10u);
    CHECK(fabs(v_pair / (sd * sd) - 1.0) < 0.1);
    CHECK(v_next < 0.8 * sd * sd); // the scene tells the two orders apart
}

// The corpus's heavy-noise cases (tests/corpus/README.md's noise category: a ridge under vertical noise
// up to 17 % of h, a random pose), those whose grid holds several layers: at the fit the noise reads as
// vertical (eps near its floor FIT_LS_EPS_MIN, 0.02) and independent (no lag-1 correlation).
static void corpus_noise(void) {
    int draws = 0;
    double eps_sum = 0.0, rho_max = 0.0;
    for (int i = 20; i < 30; i++) {
        char name[32];
        snprintf(name, sizeof name, "noise/%d", i);
        synth_truth t;
        fit_result r;
        if (fh_fit_corpus_case(name, 11u, &t, &r) != CORE_OK) continue;
        fit_state *st = &fh_state;
        if (st->scan->nz < 3u) continue;
        float v[FIT_PARAMS_MAX];
        for (unsigned p = 0; p < FIT_PARAMS_MAX; p++) v[p] = p <= FIT_RZ ? 0.0f : st->best_intr[p];
        st->stage_sub = st->sub_n;
        CHECK(fit_footprint_noise_shape(st, v) == CORE_OK);
        fit_residual_stats rs;
        CHECK(fit_footprint_residual_stats(st, v, &rs) == CORE_OK);
        printf("  %s: %u layers, h %.4f (true %.4f), eps %.3f, rho %.3f over %u pairs\n", name, st->scan->nz, r.h,
               t.h, (double)st->ls_eps, (double)rs.rho, rs.pairs);
        eps_sum += st->ls_eps, draws++;
        if (fabs(rs.rho) > rho_max) rho_max = fabs(rs.rho);
    }
    CHECK(draws >= 3);
    printf("  %d multi-layer fits: mean eps %.3f, largest |rho| %.3f\n", draws, eps_sum / draws, rho_max);
    CHECK(eps_sum / draws < 0.15);
    CHECK(rho_max < 0.2);
}

int main(void) {
    RUN(plane_pairs);
    RUN(corpus_noise);
    CHECK_EXIT();
}
