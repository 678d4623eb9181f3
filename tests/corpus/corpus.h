// The acceptance-corpus runner (`make corpus`): fits every case of sim/synth/synth_corpus.h through the
// path `ridgefit fit` takes and tabulates the outcomes per category (see tests/corpus/README.md for
// what counts as success).
#ifndef TESTS_CORPUS_H
#define TESTS_CORPUS_H

// Fits per memory case by default (--runs N, 1 to CORPUS_RUNS_MAX); its time is their median
// (corpus_fit.c). --runs 1 for instruction counts under callgrind.
#define CORPUS_RUNS_DEFAULT 3
#define CORPUS_RUNS_MAX 9

#include <stddef.h>                 // size_t
#include "sim/synth/synth.h"        // synth_truth
#include "sim/synth/synth_corpus.h" // synth_corpus_case

typedef enum corpus_status {
    CORPUS_OK = 0,       // the fit reported a ridge
    CORPUS_REFUSED,      // "no ridge found": the fit's honest refusal
    CORPUS_ERROR,        // any other failure (degenerate input, capacity, unreadable file, crash)
} corpus_status;

typedef struct corpus_fit {
    corpus_status status;
    char why[200];               // refusal or error reason (normalised: no file names, no figures)
    double h, w, axis_point[3], axis_dir[3], normal[3];
    double M, h_sigma, w_sigma;
    double noise;                // the fit's noise estimate (memory path), else -1
    double spacing;              // the fit's point spacing estimate (memory path), else -1
    double fit_ms;               // the fit (memory: the median of its runs) or the whole `ridgefit fit` run (file: read + fit)
    int via_file;
} corpus_fit;

// Fits the n points of case c (scanner frame, mm) as `ridgefit fit` would: in memory through the
// same options and core calls, runs times (1 to CORPUS_RUNS_MAX), or (c->io a file, or more points than
// the core holds) once, by writing the points to a file in tmpdir (in metres for SYNTH_CORPUS_FILE_M)
// and running `ridgefit --json`.
void corpus_fit_case(const synth_corpus_case *c, const synth_truth *t, const double *x, const double *y,
                     const double *z, size_t n, int runs, const char *ridgefit, const char *tmpdir, corpus_fit *out);

// The verdict on one case (see README.md): the result classes of the table. V_WRONG: an ok whose axis,
// direction or normal is off (another ridge, or none); V_INEXACT: the right place but h or w off.
typedef enum corpus_verdict {
    V_SUCCESS = 0, V_WRONG, V_INEXACT, V_FALSE_OK, V_REFUSED, V_NEG_REFUSED, V_ERROR, V_COUNT
} corpus_verdict;

typedef struct corpus_check {
    double axis_dist, dir_deg, normal_deg, dh, dw;  // fitted - true
    int axis_ok, dir_ok, normal_ok, h_ok, w_ok;
} corpus_check;

corpus_verdict corpus_judge(const synth_corpus_case *c, const synth_truth *t, const corpus_fit *f, corpus_check *k);

// Accumulates one case and prints the tables at the end.
// The median of v[0..n-1] (sorts v; 0 when n is 0).
double corpus_median(double *v, unsigned n);

void corpus_stats_add(const synth_corpus_case *c, const synth_truth *t, size_t points, double covered_len,
                      const corpus_fit *f, corpus_verdict v, const corpus_check *k);
// Prints the tables; returns the number of gates failed.
int corpus_stats_print(void);

#endif
