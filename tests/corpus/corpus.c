// `make corpus`: generates every case of the acceptance corpus (sim/synth/synth_corpus.h), fits it, judges
// it against its truth and prints the tables and gates (tests/corpus/README.md).
//   corpus [--seed S | --seeds A-B] [--only TEXT] [--ridgefit PATH] [--csv FILE] [--runs N] [--verbose] [--list]
// --seeds runs the chosen cases at every seed from A to B into one table: the negatives' refusal gate
// at one seed counts 37 scenes, too few to see a false-ok rate under 1 % (make corpus-negatives).
// Exits 0 when every case ran (missed gates are reported, not failed: the corpus measures the fit),
// 2 for bad options or when a case could not be generated.
#include <stdio.h>               // printf, fprintf
#include <stdlib.h>              // malloc, free, strtoull, strtol
#include <string.h>              // strcmp, strncmp, strlen, strstr
#include <unistd.h>              // rmdir
#include "tests/corpus/corpus.h" // corpus_fit_case

#define CORPUS_SEEDS_MAX 1000u

typedef struct run_opts {
    uint64_t seed, seed_last; // the seeds run, seed..seed_last
    const char *only, *ridgefit, *csv;
    int runs, verbose, list;
} run_opts;

// "A-B", A <= B, at most CORPUS_SEEDS_MAX seeds.
static int parse_seeds(const char *v, run_opts *o) {
    char *end;
    unsigned long long a = strtoull(v, &end, 10), b;
    if (end == v || *end != '-') return -1;
    const char *rest = end + 1;
    b = strtoull(rest, &end, 10);
    if (end == rest || *end || b < a || b - a >= CORPUS_SEEDS_MAX) return -1;
    o->seed = a, o->seed_last = b;
    return 0;
}

static int parse(int argc, char **argv, run_opts *o) {
    *o = (run_opts){.seed = SYNTH_CORPUS_SEED, .seed_last = SYNTH_CORPUS_SEED, .ridgefit = "build/ridgefit", .runs = CORPUS_RUNS_DEFAULT};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--verbose")) o->verbose = 1;
        else if (!strcmp(a, "--list")) o->list = 1;
        else if (v && !strcmp(a, "--seed")) o->seed = o->seed_last = strtoull(argv[++i], NULL, 10);
        else if (v && !strcmp(a, "--seeds")) {
            if (parse_seeds(argv[++i], o)) {
                fprintf(stderr, "corpus: --seeds takes A-B (A <= B, at most %u seeds), not '%s'\n", CORPUS_SEEDS_MAX, argv[i]);
                return -1;
            }
        }
        else if (v && !strcmp(a, "--only")) o->only = argv[++i];
        else if (v && !strcmp(a, "--ridgefit")) o->ridgefit = argv[++i];
        else if (v && !strcmp(a, "--csv")) o->csv = argv[++i];
        else if (v && !strcmp(a, "--runs")) {
            char *end;
            long r = strtol(argv[++i], &end, 10);
            if (*end || r < 1 || r > CORPUS_RUNS_MAX) {
                fprintf(stderr, "corpus: --runs takes 1 to %d fits per memory case, not '%s'\n", CORPUS_RUNS_MAX, argv[i]);
                return -1;
            }
            o->runs = (int)r;
        } else {
            fprintf(stderr, "usage: corpus [--seed S | --seeds A-B] [--only TEXT] [--ridgefit PATH] [--csv FILE] [--runs N] [--verbose] [--list]\n");
            return -1;
        }
    }
    return 0;
}

static const char *verdict_name(corpus_verdict v) {
    static const char *const n[V_COUNT] = {"success", "wrong", "inexact", "false_ok", "refused", "neg_refused", "error"};
    return (unsigned)v < V_COUNT ? n[v] : "?";
}

static void csv_row(FILE *f, const char *label, const synth_corpus_case *c, const synth_truth *t, size_t n, double cov,
                    const corpus_fit *r, corpus_verdict v, const corpus_check *k) {
    fprintf(f, "%s,%s,%zu,%.3f,%s,%.6g,%.6g,%.6g,%.6g,%.4g,%.3f,%.3f,%.6g,%.6g,%.6g,%.3f,\"%s\"\n", label,
            synth_scanner_name(c->spec.scanner), n, cov, verdict_name(v), t->h, t->w, r->h, r->w, k->axis_dist,
            k->dir_deg, k->normal_deg, r->M, r->h_sigma, r->w_sigma, r->fit_ms, r->why);
}

// Generates, fits and judges case c; returns -1 when it cannot be generated. A run over several seeds
// names each case NAME@SEED in its rows.
static int run_case(const synth_corpus_case *c, uint64_t seed, const run_opts *o, const char *tmp, FILE *csv) {
    char err[256], label[96];
    if (o->seed_last != o->seed) snprintf(label, sizeof label, "%s@%llu", c->name, (unsigned long long)seed);
    else snprintf(label, sizeof label, "%s", c->name);
    size_t cap = synth_points_max(&c->spec), n = 0;
    double *x = malloc(cap * sizeof *x), *y = malloc(cap * sizeof *y), *z = malloc(cap * sizeof *z);
    synth_truth t;
    int rc = x && y && z ? synth_generate(&c->spec, x, y, z, NULL, cap, &n, &t, err, sizeof err) : -1;
    if (rc == 0) {
        double cov = c->negative ? 0.0 : synth_corpus_covered_len(&t, x, y, z, n);
        corpus_fit r;
        corpus_check k;
        corpus_fit_case(c, &t, x, y, z, n, o->runs, o->ridgefit, tmp, &r);
        corpus_verdict v = corpus_judge(c, &t, &r, &k);
        corpus_stats_add(c, &t, n, cov, &r, v, &k);
        if (csv) csv_row(csv, label, c, &t, n, cov, &r, v, &k);
        if (o->verbose)
            printf("%-16s %-6s %8zu pts cov %6.1f  %-11s h %8.4g/%-8.4g w %8.4g/%-8.4g axis %.3g dir %.2f %s\n", label,
                   synth_scanner_name(c->spec.scanner), n, cov / (t.w > 0 ? t.w : 1), verdict_name(v), r.h, t.h, r.w,
                   t.w, k.axis_dist, k.dir_deg, r.why);
    } else {
        fprintf(stderr, "corpus: %s: %s\n", label, x && y && z ? err : "out of memory");
    }
    free(x);
    free(y);
    free(z);
    return rc;
}

// --only TEXT picks every case whose name contains TEXT; "coverage/2=" picks coverage/2 alone, not /20-/29
// as well, so that one case's instructions can be counted.
static int name_matches(const char *name, const char *only)
{
    size_t n = strlen(only);
    if (n && only[n - 1] == '=') return strlen(name) == n - 1 && !strncmp(name, only, n - 1);
    return strstr(name, only) != NULL;
}

int main(int argc, char **argv) {
    run_opts o;
    if (parse(argc, argv, &o)) return 2;
    char tmp[] = "/tmp/ridgefit-corpus-XXXXXX";
    if (!o.list && !mkdtemp(tmp)) {
        perror("corpus: mkdtemp");
        return 2;
    }
    FILE *csv = o.csv ? fopen(o.csv, "w") : NULL;
    if (csv)
        fprintf(csv, "case,scanner,points,covered_mm,verdict,h_true,w_true,h,w,axis_dist,dir_deg,normal_deg,M,"
                     "h_sigma,w_sigma,ms,why\n");
    size_t total = synth_corpus_count(), ran = 0;
    int bad = 0;
    for (uint64_t k = 0; k <= o.seed_last - o.seed; k++)
        for (size_t i = 0; i < total; i++) {
            synth_corpus_case c;
            uint64_t seed = o.seed + k;
            synth_corpus_get(i, seed, &c);
            if (o.only && !name_matches(c.name, o.only)) continue;
            if (o.list) {
                printf("%-16s %-6s points <= %zu%s%s\n", c.name, synth_scanner_name(c.spec.scanner),
                       synth_points_max(&c.spec), c.negative ? " negative" : "",
                       c.io == SYNTH_CORPUS_FILE_M ? " (file in m)" : "");
                continue;
            }
            if (run_case(&c, seed, &o, tmp, csv)) bad = 1;
            ran++;
        }
    if (csv) fclose(csv);
    if (o.list) return 0;
    rmdir(tmp);
    if (o.seed_last != o.seed)
        printf("corpus: %zu cases (seeds %llu-%llu; the corpus has %zu per seed)\n\n", ran, (unsigned long long)o.seed,
               (unsigned long long)o.seed_last, total);
    else
        printf("corpus: %zu cases (seed %llu) of %zu\n\n", ran, (unsigned long long)o.seed, total);
    int failed = corpus_stats_print();
    printf("\n%d gate(s) missed\n", failed);
    return bad ? 2 : 0;
}
