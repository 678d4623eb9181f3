// Benchmark of the uncertainty's calibration on the large set: BENCH_CALIB_N seeded scans per scanner
// type (touch-probe grid, laser) and noise level (0.05 and 0.2 mm) of calib_harness.h's scene (cosine
// ridge h 2 w 3, random pose): 200 per scanner type, the first 50 at 0.05 mm being test_uncertainty's
// small set. Prints per set the mean error of h and w (mm and standard errors), the scatter over the
// reported sigma (1 when calibrated) and how often U95 covers the error (95 % when calibrated), the
// mean fit time, then the figures as gate lines (scatter / sigma within 0.8-1.25; mean error
// within 3 standard errors or 0.1 %) and a count of those met. Exits non-zero when a scan cannot be
// made or a fit fails; the figures are reported, not asserted (test_uncertainty asserts the small set).
// Last, the noise's own part of the mean error at 0.2 mm per scanner (calib_noise_run: each seed also
// fitted noise-free, so the template family's own misfit cancels), with the same mean-error figure.
// `bench_uncertainty [SEEDS]`: SEEDS per set instead of 100 (2..CALIB_N_MAX, the first SEEDS of the same
// seeds), for a quicker look while iterating or a tighter one (a standard error at 100 seeds is about
// 0.15 % of w at 0.2 mm: 256 seeds tell a 0.3 % bias from a 0.5 % one).
#include <stdlib.h>              // strtol
#include "tests/calib_harness.h" // calib_run, calib_print, calib_judge, calib_noise_run, calib_judge_noise

#define BENCH_CALIB_N 100

int main(int argc, char **argv) {
    static const double noise[2] = {0.05, 0.2};
    int status = 0, seeds = BENCH_CALIB_N;
    if (argc > 2) {
        fprintf(stderr, "usage: bench_uncertainty [SEEDS]\n");
        return 2;
    }
    if (argc == 2) {
        char *end = NULL;
        long v = strtol(argv[1], &end, 10);
        if (!end || *end != '\0' || v < 2 || v > CALIB_N_MAX) {
            fprintf(stderr, "bench_uncertainty: SEEDS must be an integer in 2..%d, not '%s'\n", CALIB_N_MAX, argv[1]);
            return 2;
        }
        seeds = (int)v;
    }
    printf("uncertainty calibration: cosine ridge h 2 w 3, random pose, %d seeds per set\n", seeds);
    int met = 0, gates = 0;
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 2; j++) {
            calib_stats o;
            synth_scanner sc = k ? SYNTH_SCANNER_LASER : SYNTH_SCANNER_CMM;
            const char *label = k ? "laser" : "probe";
            if (calib_run(sc, noise[j], k ? 0.3 : 0.5, seeds, &o) != 0 || o.failed) status = 1;
            calib_print(label, noise[j], &o);
            calib_verdict v = calib_judge(label, noise[j], &o, CALIB_H, CALIB_W);
            met += v.h_ratio_ok + v.w_ratio_ok + v.h_bias_ok + v.w_bias_ok, gates += 4;
        }
    for (int k = 0; k < 2; k++) {
        calib_noise_part o = {0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        int h_ok = 0, w_ok = 0;
        if (calib_noise_run(k ? SYNTH_SCANNER_LASER : SYNTH_SCANNER_CMM, 0.2, k ? 0.3 : 0.5, seeds, &o) != 0) {
            status = 1;
            continue;
        }
        calib_judge_noise(k ? "laser" : "probe", 0.2, &o, CALIB_H, CALIB_W, &h_ok, &w_ok);
        met += h_ok + w_ok, gates += 2;
    }
    printf("uncertainty calibration: %d of %d figures met\n", met, gates);
    return status;
}
