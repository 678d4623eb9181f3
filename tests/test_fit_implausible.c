// Goal: AUTO reports no "ok" whose M (the template-to-scan mean it reports) is over issue 9's
// plausibility limit, five times the noise combined with M's sampling floor (0.38 spacing): blocks in
// a row and a block's edge at the scan's edge are refused with a reason a user can act on, and a ridge
// between neighbours is measured with a template that lies on the data.
// Method: black box on the acceptance corpus's scans (sim/synth/synth_corpus.h, seeded: the same points
// everywhere) that came back "ok" with M over that limit: seed 28's neg_clutter/2 (h 22 w 13 along a
// chain of blocks, a third of its crest over the floor between them; its M without a flank passed as
// a wall in the scanner's shadow), seed 37's neg_clutter/3 (h 5.6 w 4.7 on a block's edge, its far
// side past the scan's edge, no base there; passed on its best 90 %), and seed 11's multi/1 (the right
// ridge, its flat wings over both neighbours' tops: M 0.640 at a limit of 0.631).
#include <string.h>                 // strstr
#include "tests/check.h"            // RUN, CHECK
#include "tests/fit_harness.h"      // fh_fit_corpus_case, fh_compare

// The limit fit_no_ridge.c judges M by, on the fit's own noise and spacing.
static double m_limit(const fit_result *r) {
    double s = 0.38 * r->spacing;
    return 5.0 * sqrt((double)r->noise_sigma * r->noise_sigma + s * s);
}

static void refused_with(const char *name, uint64_t seed, const char *why) {
    fit_result r;
    synth_truth t;
    int st = fh_fit_corpus_case(name, seed, &t, &r);
    printf("  seed %llu %s: %s\n", (unsigned long long)seed, name, r.no_ridge_why ? r.no_ridge_why : "(reported)");
    CHECK(st == CORE_ERR_NO_RIDGE);
    CHECK(r.no_ridge_why && strstr(r.no_ridge_why, why));
}

static void blocks_along_the_template_refused(void) {
    refused_with("neg_clutter/2", 28u, "under the template's crest lies at the base");
}

static void template_past_the_scan_edge_refused(void) {
    refused_with("neg_clutter/3", 37u, "on its side without base");
}

static void ridge_between_neighbours_plausible(void) {
    fit_result r;
    synth_truth t;
    CHECK(fh_fit_corpus_case("multi/1", 11u, &t, &r) == CORE_OK);
    fh_err e = fh_compare(&r, &t);
    printf("  multi/1: h %.4f / %.4f, w %.4f / %.4f, M %.4f (limit %.4f)\n", r.h, t.h, r.w, t.w, r.M, m_limit(&r));
    CHECK(fabs(e.dh) <= 0.01 * t.h && fabs(e.dw) <= 0.01 * t.w);
    CHECK(r.M <= 0.8 * m_limit(&r)); // 0.63 of it now (1.01 with the wings over the neighbours)
}

int main(void) {
    RUN(blocks_along_the_template_refused);
    RUN(template_past_the_scan_edge_refused);
    RUN(ridge_between_neighbours_plausible);
    CHECK_EXIT();
}
