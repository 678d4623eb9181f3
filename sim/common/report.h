// The host-side inspection report: what `ridgefit fit` and `ridge-sim` print, from one struct.
// `ridgefit fit` fills it from a fit_result; ridge-sim fills the same fields from the board's Modbus
// registers (and sets verdict). JSON carries exactly the contract's keys (status, template, strategy,
// h, w, axis_point, axis_dir, normal, M, H, D, evaluations, elapsed_ms, points_used) plus additions
// (M_trim, rms, noise_sigma and spacing when known, stop_reason, h_sigma, w_sigma, h_U95, w_U95 when known, probe, tip_r, pass/fail when tolerances are given,
// verdict when set, version and commit, points_read/decimated/cropped/voxel when the scan was loaded
// here, params when the whole template is known, trace when asked).
//
// Precision: every number is printed with round-trip precision for its type (json_out.h): values the
// core computes in float with 9 significant digits, positions (double: origin + stored float) with 17,
// in JSON and in the text report alike. A value with no finite number is null, and the status is
// "error" with an error naming it (report_nonfinite).
#ifndef SIM_REPORT_H
#define SIM_REPORT_H

#include <stddef.h>   // size_t
#include <stdint.h>   // uint32_t, uint64_t
#include <stdio.h>    // FILE
#include "core/fit.h" // fit_result, fit_params, fit_trace_row

typedef struct report_tol {
    int set;             // 0: no tolerance given for this measure
    double nom, lo, hi;  // pass when nom + lo <= value <= nom + hi (lo <= 0 <= hi)
} report_tol;

// Every parameter of the reported template, enough to rebuild it exactly (sim/common/template_build.h):
// the template's local points put through the pose {R = [axis_dir across normal], t}, where
// t = axis_point - frame_origin in float is the pose the fit's single-precision arithmetic used, and
// frame_origin is the scan-frame point the stored coordinates are relative to.
typedef struct report_params {
    double frame_origin[3];              // double
    double axis_point[3];                // double: frame_origin + the fit's float translation
    double axis_dir[3], across[3], normal[3]; // float values
    double h, w, a, len, s;              // the ridge_shape parameters (not the measured h, w)
    double c1[2], c3[2];                 // trajectory ends' (across, normal) offsets
    double k;                            // the base's curvature across the ridge (1/mm; README "Contract extensions")
    uint32_t m;                          // template points
} report_params;

typedef struct report {
    const char *strategy;   // "auto", "A", ...
    const char *feature;    // "ridge", "groove", "any" (the --feature inspected), or NULL: not printed
    const char *stop;       // "converged", "max_evals", ...
    const char *probe;      // "surface", "centres", "vertical"
    const char *verdict;    // "pass" / "fail" / "indeterminate", or NULL (ridgefit fit leaves it NULL)
    double tip_r;
    double h, w, h_sigma, w_sigma;
    double h_U95, w_U95;    // expanded uncertainties (95 %, the fit's); 0 or NAN: not known (ridge-sim)
    double axis_point[3], axis_dir[3], normal[3];
    double M, H, D, M_trim, rms;
    double noise_sigma, spacing; // the fit's estimates of the scan's noise and point spacing (0: not known)
    uint32_t evaluations, points_used;
    double elapsed_ms;
    report_tol h_tol, w_tol;
    double M_max, H_max;    // upper limits of M and H (0: none), for the characteristic table
    // The status of each characteristic (h, w, M, H) as a judge decided it ("PASS", "FAIL",
    // "INDETERMINATE": the board with its guard band); NULL: from the value and its tolerance.
    const char *status[4];
    int has_load;           // the scan was loaded by this process: the counts below are known
    uint64_t points_read, decimated, cropped;
    double voxel;           // the reduction's cell edge (mm), 0 for none
    int has_params;         // params below are known (ridgefit fit)
    report_params params;
    uint32_t trace_n;                  // 0: no trace printed
    fit_trace_row trace[FIT_TRACE_MAX];
} report;

// Fills r from a fit result whose positions are relative to origin (the scan frame's double origin:
// reported positions = origin + result positions, added in double); trace copied only when with_trace.
void report_from_result(report *r, const fit_result *res, const double origin[3], const char *probe, double tip_r,
                        int with_trace);
// 1 pass, 0 fail, -1 no tolerance set.
int report_pass(const report_tol *t, double value);
// The keys whose value is not a finite number, comma-separated into buf ("" when all are finite).
// Returns how many.
int report_nonfinite(const report *r, char *buf, size_t size);
// The contract's JSON object, one line, newline-terminated; status "error" with the non-finite keys named.
void report_print_json(FILE *f, const report *r);
// A readable multi-line report.
void report_print_text(FILE *f, const report *r);

#endif
