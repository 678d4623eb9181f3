// Printers of the inspection report (see report.h).
#include "sim/common/report.h"         // report
#include <math.h>                      // isfinite, NAN
#include <string.h>                    // memset, strlen
#include "sim/common/json_out.h"       // json_out_str, json_out_f, json_out_d
#include "sim/common/template_build.h" // template_across

static void params_from_result(report_params *p, const fit_result *res, const double origin[3]) {
    const fit_params *q = &res->params;
    float across[3];
    template_across(q->axis_dir, q->normal, across);
    for (int k = 0; k < 3; k++) {
        p->frame_origin[k] = origin[k];
        p->axis_point[k] = origin[k] + (double)q->axis_point[k];
        p->axis_dir[k] = q->axis_dir[k];
        p->across[k] = across[k];
        p->normal[k] = q->normal[k];
    }
    p->h = q->h, p->w = q->w, p->a = q->a, p->len = q->len, p->s = q->s;
    for (int k = 0; k < 2; k++) p->c1[k] = q->c1[k], p->c3[k] = q->c3[k];
    p->k = q->k;
    p->m = res->m;
}

void report_from_result(report *r, const fit_result *res, const double origin[3], const char *probe, double tip_r,
                        int with_trace) {
    memset(r, 0, sizeof *r);
    r->strategy = fit_strategy_name(res->strategy);
    r->stop = fit_stop_name(res->stop);
    r->probe = probe;
    r->tip_r = tip_r;
    r->h = res->h, r->w = res->w, r->h_sigma = res->h_sigma, r->w_sigma = res->w_sigma;
    r->h_U95 = res->h_U95, r->w_U95 = res->w_U95;
    for (int k = 0; k < 3; k++) {
        r->axis_point[k] = origin[k] + (double)res->axis_point[k];
        r->axis_dir[k] = res->axis_dir[k];
        r->normal[k] = res->normal[k];
    }
    r->M = res->M, r->H = res->H, r->D = res->D, r->M_trim = res->M_trim, r->rms = res->rms;
    r->noise_sigma = res->noise_sigma, r->spacing = res->spacing;
    r->evaluations = res->evaluations;
    r->points_used = res->points_used;
    r->elapsed_ms = (double)res->elapsed_us / 1000.0;
    r->has_params = 1;
    params_from_result(&r->params, res, origin);
    if (with_trace) {
        r->trace_n = res->trace_n;
        for (uint32_t i = 0; i < res->trace_n; i++) r->trace[i] = res->trace[i];
    }
}

int report_pass(const report_tol *t, double value) {
    if (!t->set) return -1;
    double d = value - t->nom;
    return (d >= t->lo && d <= t->hi) ? 1 : 0;
}

static void note_bad(char *buf, size_t size, int *n, const char *key, const double *v, int count) {
    for (int i = 0; i < count; i++)
        if (!isfinite(v[i])) {
            size_t len = strlen(buf);
            if (len + strlen(key) + 3 < size) snprintf(buf + len, size - len, "%s%s", *n ? ", " : "", key);
            (*n)++;
            return;
        }
}

int report_nonfinite(const report *r, char *buf, size_t size) {
    int n = 0;
    buf[0] = '\0';
    const struct { const char *key; const double *v; int count; } vals[] = {
        {"h", &r->h, 1}, {"w", &r->w, 1}, {"axis_point", r->axis_point, 3}, {"axis_dir", r->axis_dir, 3},
        {"normal", r->normal, 3}, {"M", &r->M, 1}, {"H", &r->H, 1}, {"D", &r->D, 1}, {"M_trim", &r->M_trim, 1},
        {"rms", &r->rms, 1}, {"h_sigma", &r->h_sigma, 1}, {"w_sigma", &r->w_sigma, 1}, {"tip_r", &r->tip_r, 1},
        {"elapsed_ms", &r->elapsed_ms, 1},
    };
    for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++) note_bad(buf, size, &n, vals[i].key, vals[i].v, vals[i].count);
    if (r->has_params) {
        const report_params *p = &r->params;
        const double shape[] = {p->h, p->w, p->a, p->len, p->s, p->c1[0], p->c1[1], p->c3[0], p->c3[1], p->k};
        note_bad(buf, size, &n, "params.axis_point", p->axis_point, 3);
        note_bad(buf, size, &n, "params.across", p->across, 3);
        note_bad(buf, size, &n, "params (shape)", shape, (int)(sizeof shape / sizeof shape[0]));
    }
    return n;
}

static void print_params(FILE *f, const report_params *p) {
    fprintf(f, ", \"params\": {\"frame_origin\": ");
    json_out_d3(f, p->frame_origin);
    json_out_key_dv(f, "axis_point", p->axis_point, 3);
    json_out_key_fv(f, "axis_dir", p->axis_dir, 3);
    json_out_key_fv(f, "across", p->across, 3);
    json_out_key_fv(f, "normal", p->normal, 3);
    const struct { const char *key; double v; } shape[] = {{"h", p->h}, {"w", p->w}, {"a", p->a}, {"len", p->len}, {"s", p->s}};
    for (size_t i = 0; i < sizeof shape / sizeof shape[0]; i++) json_out_key_f(f, shape[i].key, shape[i].v);
    json_out_key_fv(f, "c1", p->c1, 2);
    json_out_key_fv(f, "c3", p->c3, 2);
    json_out_key_f(f, "k", p->k);
    fprintf(f, ", \"m\": %u}", p->m);
}

static void print_trace(FILE *f, const report *r) {
    fprintf(f, ", \"trace\": [");
    for (uint32_t i = 0; i < r->trace_n; i++) {
        const fit_trace_row *t = &r->trace[i];
        fprintf(f, "%s{\"t_ms\": ", i ? ", " : "");
        json_out_d(f, (double)t->t_us / 1000.0);
        json_out_key_f(f, "M", (double)t->M);
        json_out_key_f(f, "cost", (double)t->cost);
        fprintf(f, ", \"evaluations\": %u, \"run\": %u, \"stage\": %u, \"m\": %u}", t->evals, t->run, t->stage, t->m);
    }
    fprintf(f, "]");
}

// The contract's keys and the additions every report has, in the contract's order.
static void print_measures(FILE *f, const report *r) {
    json_out_key_str(f, "strategy", r->strategy ? r->strategy : "?");
    if (r->feature) json_out_key_str(f, "feature", r->feature);
    json_out_key_f(f, "h", r->h);
    json_out_key_f(f, "w", r->w);
    json_out_key_dv(f, "axis_point", r->axis_point, 3);
    json_out_key_fv(f, "axis_dir", r->axis_dir, 3);
    json_out_key_fv(f, "normal", r->normal, 3);
    json_out_key_f(f, "M", r->M);
    json_out_key_f(f, "H", r->H);
    json_out_key_f(f, "D", r->D);
    fprintf(f, ", \"evaluations\": %u", r->evaluations);
    json_out_key_d(f, "elapsed_ms", r->elapsed_ms);
    fprintf(f, ", \"points_used\": %u", r->points_used);
    json_out_key_f(f, "M_trim", r->M_trim);
    json_out_key_f(f, "rms", r->rms);
    // What M is to be read against: a plausible fit's M is a few times the noise and the sampling floor.
    if (r->noise_sigma > 0.0) json_out_key_f(f, "noise_sigma", r->noise_sigma);
    if (r->spacing > 0.0) json_out_key_f(f, "spacing", r->spacing);
    json_out_key_str(f, "stop_reason", r->stop ? r->stop : "?");
    json_out_key_f(f, "h_sigma", r->h_sigma);
    json_out_key_f(f, "w_sigma", r->w_sigma);
    if (r->h_U95 > 0.0 || r->w_U95 > 0.0) { // a fit's (ridge-sim's board registers carry no U95)
        json_out_key_f(f, "h_U95", r->h_U95);
        json_out_key_f(f, "w_U95", r->w_U95);
    }
    json_out_key_str(f, "probe", r->probe ? r->probe : "surface");
    json_out_key_d(f, "tip_r", r->tip_r);
}

void report_print_json(FILE *f, const report *r) {
    char bad[256];
    int nbad = report_nonfinite(r, bad, sizeof bad);
    fprintf(f, "{\"status\": \"%s\"", nbad ? "error" : "ok");
    if (nbad) {
        char msg[320];
        snprintf(msg, sizeof msg, "the fit gave no finite number for %s (printed as null)", bad);
        json_out_key_str(f, "error", msg);
    }
    fprintf(f, ", \"template\": \"ridge\"");
    print_measures(f, r);
    int ph = report_pass(&r->h_tol, r->h), pw = report_pass(&r->w_tol, r->w);
    if (ph >= 0) fprintf(f, ", \"h_pass\": %s", ph ? "true" : "false");
    if (pw >= 0) fprintf(f, ", \"w_pass\": %s", pw ? "true" : "false");
    if (ph >= 0 || pw >= 0) fprintf(f, ", \"pass\": %s", (ph != 0 && pw != 0) ? "true" : "false");
    if (r->verdict) json_out_key_str(f, "verdict", r->verdict);
    if (r->has_load) {
        fprintf(f, ", \"points_read\": %llu, \"decimated\": %llu, \"cropped\": %llu",
                (unsigned long long)r->points_read, (unsigned long long)r->decimated, (unsigned long long)r->cropped);
        json_out_key_d(f, "voxel", r->voxel);
    }
    if (r->has_params) print_params(f, &r->params);
    json_out_version(f);
    if (r->trace_n) print_trace(f, r);
    fprintf(f, "}\n");
}

// "  h PASS (nominal 2.1 +- 0.1)", or "... -0.05/+0.1)" for an asymmetric band.
static void print_tol(FILE *f, const char *name, int pass, const report_tol *t) {
    fprintf(f, "  %s %s (nominal %.17g ", name, pass ? "PASS" : "FAIL", t->nom);
    if (t->lo == -t->hi) fprintf(f, "+- %.17g)\n", t->hi);
    else fprintf(f, "%+.17g/%+.17g)\n", t->lo, t->hi);
}

void report_print_text(FILE *f, const report *r) {
    fprintf(f, "ridge fit (%s strategy, %s)\n", r->strategy ? r->strategy : "?", r->stop ? r->stop : "?");
    fprintf(f, "  h          %.9g mm  +- %.9g", r->h, r->h_sigma);
    if (r->h_U95 > 0.0) fprintf(f, "  (U95 %.9g)", r->h_U95);
    fprintf(f, "\n  w (FWHM)   %.9g mm  +- %.9g", r->w, r->w_sigma);
    if (r->w_U95 > 0.0) fprintf(f, "  (U95 %.9g)", r->w_U95);
    fputc('\n', f);
    fprintf(f, "  axis point %.17g %.17g %.17g mm\n", r->axis_point[0], r->axis_point[1], r->axis_point[2]);
    fprintf(f, "  axis dir   %.9g %.9g %.9g\n", r->axis_dir[0], r->axis_dir[1], r->axis_dir[2]);
    fprintf(f, "  normal     %.9g %.9g %.9g\n", r->normal[0], r->normal[1], r->normal[2]);
    fprintf(f, "  M %.9g  H %.9g  D %.9g  M_trim %.9g  rms %.9g mm\n", r->M, r->H, r->D, r->M_trim, r->rms);
    fprintf(f, "  probe %s, tip radius %.17g mm\n", r->probe ? r->probe : "surface", r->tip_r);
    fprintf(f, "  %u evaluations in %.3f ms, %u scan points under the template\n", r->evaluations, r->elapsed_ms,
            r->points_used);
    if (r->has_load && (r->decimated || r->cropped))
        fprintf(f, "  %llu points read, %llu outside --roi, %llu left out by the reduction (voxel %.9g mm)\n",
                (unsigned long long)r->points_read, (unsigned long long)r->cropped, (unsigned long long)r->decimated,
                r->voxel);
    int ph = report_pass(&r->h_tol, r->h), pw = report_pass(&r->w_tol, r->w);
    if (ph >= 0) print_tol(f, "h", ph, &r->h_tol);
    if (pw >= 0) print_tol(f, "w", pw, &r->w_tol);
    if (r->verdict) fprintf(f, "  verdict: %s\n", r->verdict);
    for (uint32_t i = 0; i < r->trace_n; i++)
        fprintf(f, "  trace %3u: t %8.3f ms  M %.9g  cost %.9g  evals %u  run %u stage %u m %u\n", i,
                (double)r->trace[i].t_us / 1000.0, (double)r->trace[i].M, (double)r->trace[i].cost, r->trace[i].evals,
                r->trace[i].run, r->trace[i].stage, r->trace[i].m);
}
