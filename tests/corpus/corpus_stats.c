// The corpus tables: outcomes per category, refusal and error reasons, accuracy per scanner, the
// plausibility of every "ok", fit times per point-count class, and the "Done when" gates.
#include <math.h>                // fabs, fmax, sqrt
#include <stdio.h>               // printf
#include <stdlib.h>              // qsort
#include <string.h>              // strcmp, strncpy
#include "tests/corpus/corpus.h" // corpus_stats_add

#define CATS_MAX 32
#define REASONS_MAX 48
#define CASES_MAX 16384 // a run over several seeds (--seeds) adds up
#define SUCCESS_GATE 0.98
#define PLAUSIBLE_M_NOISE 5.0
#define RULE "------------------------------------------------------------------------------------------------------------"
#define SAMPLING_M 0.38 // M of a noise-free perfect fit, per unit of grid spacing

typedef struct cat_row {
    const char *name;
    unsigned v[V_COUNT];
    unsigned pos, neg, neg_error, covered, covered_success;
} cat_row;

typedef struct reason_row {
    char text[120];
    unsigned n;
    int error; // 1: an error, 0: a refusal
} reason_row;

enum { SC_CMM, SC_LASER, SC_IDEAL, SC_COUNT };
static const char *const sc_name[SC_COUNT] = {"touch probe (cmm)", "laser", "ideal grid"};
enum { PC_3K, PC_30K, PC_300K, PC_BIG, PC_COUNT };
static const char *const pc_name[PC_COUNT] = {"< 3,000", "3,000-30,000", "30,000-300,000", ">= 300,000"};

static cat_row cats[CATS_MAX];
static unsigned ncats;
static reason_row reasons[REASONS_MAX];
static unsigned nreasons;
static double acc_dh[SC_COUNT][CASES_MAX], acc_dw[SC_COUNT][CASES_MAX];
static unsigned nacc[SC_COUNT];
static double times[2][PC_COUNT][CASES_MAX]; // [file?][class]
static unsigned ntimes[2][PC_COUNT];
static unsigned ok_total, ok_big_m, ok_big_sigma, ok_m_unknown;
static double max_small_ms, max_mid_ms, max_big_file_ms;
// Cases the time gates and the accuracy gates are over, whatever their outcome: a gate over none
// (a run of --only neg_, say) is not applicable, one over cases that all failed is missed.
static unsigned n_small, n_mid, n_big_file, npos_sc[SC_COUNT];

static cat_row *cat_of(const char *name) {
    for (unsigned k = 0; k < ncats; k++)
        if (!strcmp(cats[k].name, name)) return &cats[k];
    if (ncats == CATS_MAX) return &cats[CATS_MAX - 1];
    cats[ncats].name = name;
    return &cats[ncats++];
}

static void reason_add(const char *why, int error) {
    for (unsigned k = 0; k < nreasons; k++)
        if (reasons[k].error == error && !strncmp(reasons[k].text, why, sizeof reasons[k].text - 1)) {
            reasons[k].n++;
            return;
        }
    if (nreasons == REASONS_MAX) return;
    snprintf(reasons[nreasons].text, sizeof reasons[nreasons].text, "%.*s", (int)sizeof reasons[nreasons].text - 1, why);
    reasons[nreasons].error = error;
    reasons[nreasons++].n = 1;
}

// "M many times the noise": M of a perfect fit is not 0 but the mean distance from the template to
// the nearest scan point, which a grid of spacing s makes about 0.38 s (a square grid's mean distance
// to its nearest node) even without noise. So the noise M is compared with combines the noise sigma
// (the fit's estimate, or the truth's) and that sampling floor.
static void plausibility(const synth_corpus_case *c, const synth_truth *t, const corpus_fit *f) {
    ok_total++;
    double sigma = fmax(f->noise, t->noise_sigma);
    double s = f->spacing > 0.0 ? f->spacing : c->spec.scanner == SYNTH_SCANNER_LASER ? 0.0 : c->spec.grid_step;
    double noise = sqrt(sigma * sigma + (SAMPLING_M * s) * (SAMPLING_M * s));
    if (noise > 0.0) {
        if (f->M > PLAUSIBLE_M_NOISE * noise) ok_big_m++;
    } else {
        ok_m_unknown++;
    }
    if (f->h_sigma >= 0.5 * f->w || f->w_sigma >= 0.5 * f->w) ok_big_sigma++;
}

static void timing(size_t points, const corpus_fit *f) {
    int pc = points < 3000 ? PC_3K : points < 30000 ? PC_30K : points < 300000 ? PC_300K : PC_BIG;
    int file = f->via_file != 0;
    if (ntimes[file][pc] < CASES_MAX) times[file][pc][ntimes[file][pc]++] = f->fit_ms;
    if (!file && points >= 1000 && points <= 3000 && f->fit_ms > max_small_ms) max_small_ms = f->fit_ms;
    if (!file && points >= 10000 && points <= 30000 && f->fit_ms > max_mid_ms) max_mid_ms = f->fit_ms;
    if (file && points >= 500000 && f->fit_ms > max_big_file_ms) max_big_file_ms = f->fit_ms;
}

static int scanner_class(const synth_corpus_case *c) {
    return c->spec.scanner == SYNTH_SCANNER_CMM ? SC_CMM : c->spec.scanner == SYNTH_SCANNER_LASER ? SC_LASER : SC_IDEAL;
}

void corpus_stats_add(const synth_corpus_case *c, const synth_truth *t, size_t points, double covered_len,
                      const corpus_fit *f, corpus_verdict v, const corpus_check *k) {
    cat_row *row = cat_of(c->category);
    row->v[v]++;
    int covered = !c->negative && covered_len >= 2.0 * t->w;
    if (!c->negative) row->pos++;
    else row->neg++;
    if (c->negative && v == V_ERROR) row->neg_error++;
    if (covered) row->covered++;
    if (covered && v == V_SUCCESS) row->covered_success++;
    if (!f->via_file && points >= 1000 && points <= 3000) n_small++;
    if (!f->via_file && points >= 10000 && points <= 30000) n_mid++;
    if (f->via_file && points >= 500000) n_big_file++;
    if (!c->negative) npos_sc[scanner_class(c)]++;
    if (f->status != CORPUS_OK) reason_add(f->why, f->status == CORPUS_ERROR);
    if (f->status == CORPUS_OK) plausibility(c, t, f);
    if (f->status != CORPUS_ERROR) timing(points, f);
    if (v == V_SUCCESS) {
        int sc = scanner_class(c);
        if (nacc[sc] < CASES_MAX) {
            acc_dh[sc][nacc[sc]] = fabs(k->dh);
            acc_dw[sc][nacc[sc]++] = fabs(k->dw);
        }
    }
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double corpus_median(double *v, unsigned n) {
    if (!n) return 0.0;
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2u ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static double max_of(const double *v, unsigned n) {
    double m = 0.0;
    for (unsigned i = 0; i < n; i++) m = fmax(m, v[i]);
    return m;
}

static void print_categories(cat_row *tot) {
    printf("%-12s %5s %5s %5s | %7s %5s %7s %7s %5s | %4s %7s %8s %5s | %s\n", "category", "cases", "pos", "cover",
           "success", "wrong", "inexact", "refused", "error", "neg", "refused", "false_ok", "error",
           "success where covered >= 2 w");
    for (unsigned k = 0; k <= ncats; k++) {
        cat_row *r = k < ncats ? &cats[k] : tot;
        if (k == ncats) printf("%.105s\n", RULE);
        unsigned n = 0;
        for (int v = 0; v < V_COUNT; v++) n += r->v[v];
        printf("%-12s %5u %5u %5u | %7u %5u %7u %7u %5u | %4u %7u %8u %5u | ", k < ncats ? r->name : "total", n,
               r->pos, r->covered, r->v[V_SUCCESS], r->v[V_WRONG], r->v[V_INEXACT], r->v[V_REFUSED],
               r->v[V_ERROR] - r->neg_error, r->neg, r->v[V_NEG_REFUSED], r->v[V_FALSE_OK], r->neg_error);
        if (r->covered) printf("%u/%u = %.1f %%\n", r->covered_success, r->covered, 100.0 * r->covered_success / r->covered);
        else printf("-\n");
        if (k < ncats) {
            for (int v = 0; v < V_COUNT; v++) tot->v[v] += r->v[v];
            tot->pos += r->pos;
            tot->neg += r->neg;
            tot->neg_error += r->neg_error;
            tot->covered += r->covered;
            tot->covered_success += r->covered_success;
        }
    }
}

static void print_reasons(void) {
    for (int error = 0; error < 2; error++) {
        printf("\n%s reasons:\n", error ? "error" : "refusal (\"no ridge found\")");
        for (unsigned k = 0; k < nreasons; k++)
            if (reasons[k].error == error) printf("  %4u  %s\n", reasons[k].n, reasons[k].text);
    }
}

static int gate(const char *what, int pass) {
    printf("GATE %-70s %s\n", what, pass ? "PASS" : "FAIL");
    return !pass;
}

// A gate over cases none of which ran: said so, not counted.
static int gate_over(unsigned cases, const char *what, int pass) {
    if (cases) return gate(what, pass);
    printf("GATE %-70s n/a (no such case ran)\n", what);
    return 0;
}

int corpus_stats_print(void) {
    cat_row tot = {0};
    char line[200];
    print_categories(&tot);
    print_reasons();
    printf("\naccuracy over successes (mm):\n  %-20s %5s %12s %12s\n", "scanner", "n", "median |dh|", "median |dw|");
    double mdh[SC_COUNT], mdw[SC_COUNT];
    for (int s = 0; s < SC_COUNT; s++) {
        mdh[s] = corpus_median(acc_dh[s], nacc[s]);
        mdw[s] = corpus_median(acc_dw[s], nacc[s]);
        printf("  %-20s %5u %12.4f %12.4f\n", sc_name[s], nacc[s], mdh[s], mdw[s]);
    }
    printf("\nplausibility of the %u ok results: M > %.0f x noise (sigma and 0.38 x spacing combined): %u (noise unknown: %u); "
           "h_sigma or w_sigma >= w/2: %u\n", ok_total, PLAUSIBLE_M_NOISE, ok_big_m, ok_m_unknown, ok_big_sigma);
    printf("\nfit times (ms; memory: the fit alone, file: `ridgefit fit` read + fit):\n  %-16s %-6s %5s %9s %9s\n",
           "points", "path", "n", "median", "max");
    for (int file = 0; file < 2; file++)
        for (int pc = 0; pc < PC_COUNT; pc++)
            if (ntimes[file][pc])
                printf("  %-16s %-6s %5u %9.1f %9.1f\n", pc_name[pc], file ? "file" : "memory", ntimes[file][pc],
                       corpus_median(times[file][pc], ntimes[file][pc]), max_of(times[file][pc], ntimes[file][pc]));
    int failed = 0;
    double sr = tot.covered ? (double)tot.covered_success / tot.covered : 0.0;
    printf("\n");
    snprintf(line, sizeof line, "success where covered >= 2 w: %u/%u = %.1f %% (>= 98 %%)", tot.covered_success,
             tot.covered, 100.0 * sr);
    failed += gate_over(tot.covered, line, sr >= SUCCESS_GATE);
    snprintf(line, sizeof line, "negatives refused: %u/%u (100 %%; %u ok, %u errors)", tot.v[V_NEG_REFUSED], tot.neg,
             tot.v[V_FALSE_OK], tot.neg_error);
    failed += gate_over(tot.neg, line, tot.v[V_NEG_REFUSED] == tot.neg);
    snprintf(line, sizeof line, "ok with M > 5 noise or a sigma >= w/2: %u + %u (0)", ok_big_m, ok_big_sigma);
    failed += gate(line, ok_big_m + ok_big_sigma == 0);
    snprintf(line, sizeof line, "touch-probe median |dh| %.4f <= 0.02, |dw| %.4f <= 0.05 mm", mdh[SC_CMM], mdw[SC_CMM]);
    failed += gate_over(npos_sc[SC_CMM], line, nacc[SC_CMM] && mdh[SC_CMM] <= 0.02 && mdw[SC_CMM] <= 0.05);
    snprintf(line, sizeof line, "laser median |dh| %.4f <= 0.05, |dw| %.4f <= 0.10 mm", mdh[SC_LASER], mdw[SC_LASER]);
    failed += gate_over(npos_sc[SC_LASER], line, nacc[SC_LASER] && mdh[SC_LASER] <= 0.05 && mdw[SC_LASER] <= 0.10);
    snprintf(line, sizeof line, "fit of 1,000-3,000 points, slowest %.1f ms (< 20 ms)", max_small_ms);
    failed += gate_over(n_small, line, max_small_ms < 20.0);
    snprintf(line, sizeof line, "fit of 10,000-30,000 points, slowest %.1f ms (< 200 ms)", max_mid_ms);
    failed += gate_over(n_mid, line, max_mid_ms < 200.0);
    snprintf(line, sizeof line, "file of >= 500,000 points read + fitted, slowest %.0f ms (< 2,000 ms)", max_big_file_ms);
    failed += gate_over(n_big_file, line, max_big_file_ms > 0.0 && max_big_file_ms < 2000.0);
    return failed;
}
