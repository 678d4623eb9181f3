// The fit in bounded slices from the main loop, the operator-guided suspend / move / resume of
// strategy D, and the LIVE_* image of the template as it stands.
#include <math.h>              // sqrtf
#include <string.h>            // memcpy
#include "hal/clock.h"      // clock_now_us
#include "hal/log.h"        // log_info
#include "hal/modbus_srv.h" // MODBUS_SRV_ILLEGAL_VALUE
#include "board/app_priv.h" // app, app_fit, app_result_latch

fit_state app_fit;
static fit_result app_fres;

static uint64_t fit_clock(void *ctx) {
    (void)ctx;
    return clock_now_us();
}

static void start_params_of(const app_params *p, fit_params *s) {
    memset(s, 0, sizeof *s);
    memcpy(s->axis_point, p->axis_point, sizeof p->axis_point);
    memcpy(s->axis_dir, p->axis_dir, sizeof p->axis_dir);
    memcpy(s->normal, p->normal, sizeof p->normal);
    s->h = p->s_h;
    s->w = p->s_w;
    s->a = p->s_a;
    s->len = p->s_len;
}

void app_fit_config(const app_params *p, uint32_t slice_us, fit_config *cfg) {
    fit_config_default(cfg);
    cfg->strategy = (fit_strategy)p->strategy;
    cfg->feature = (fit_feature)p->feature;
    cfg->probe = (ridge_probe)p->probe;
    cfg->tip_r = p->tip_r;
    cfg->m = p->m;
    memcpy(cfg->origin, app_cloud.origin, sizeof cfg->origin);
    if (p->flags & PARAM_FLAG_START) {
        cfg->has_start = true;
        start_params_of(p, &cfg->start);
    }
    if (p->flags & PARAM_FLAG_START_POINT) {
        cfg->has_start_point = true;
        memcpy(cfg->start_point, p->start_point, sizeof p->start_point);
    }
    if (p->flags & PARAM_FLAG_H_BOUNDS) {
        cfg->has_h_bounds = true;
        cfg->h_lo = p->h_lo;
        cfg->h_hi = p->h_hi;
    }
    if (p->flags & PARAM_FLAG_W_BOUNDS) {
        cfg->has_w_bounds = true;
        cfg->w_lo = p->w_lo;
        cfg->w_hi = p->w_hi;
    }
    cfg->lock_mask = p->locks;
    cfg->evals_max = p->evals_max;
    cfg->time_us_max = (uint64_t)p->time_ms * 1000u;
    cfg->tol = p->tol;
    cfg->now_us = fit_clock;
    cfg->slice_us_max = slice_us; // a slice ends in time whatever its evaluations cost
}

static void put3(uint16_t *r, const float v[3]) {
    for (int i = 0; i < 3; i++)
        reg_put_f32(r + 2 * i, v[i]);
}

// LIVE_* from the fit's current params; M as given (the stage's M while fitting, or measured).
static void live_update(float M) {
    fit_params cur;
    if (fit_get_params(&app_fit, &cur) != CORE_OK)
        return;
#define L(reg) (app.live_img + ((reg) - REG_LIVE_AXIS_POINT))
    put3(L(REG_LIVE_AXIS_POINT), cur.axis_point);
    put3(L(REG_LIVE_AXIS_DIR), cur.axis_dir);
    put3(L(REG_LIVE_NORMAL), cur.normal);
    reg_put_f32(L(REG_LIVE_H), cur.h);
    reg_put_f32(L(REG_LIVE_W), cur.w);
    reg_put_f32(L(REG_LIVE_M), M);
#undef L
}

// Enters SUSPENDED with the live template and its M over the full template measured once.
static void enter_suspended(void) {
    fit_params cur;
    float M = 0.0f, H = 0.0f;
    uint32_t m = app.p.m ? app.p.m : TEMPLATE_POINTS_DEFAULT;
    if (fit_get_params(&app_fit, &cur) != CORE_OK || fit_measure_params(&app_fit, &cur, m, &M, &H) != CORE_OK)
        M = 0.0f; // a start the template cannot be sampled at: LIVE_M 0, the fit itself will say more
    live_update(M);
    app.start_moved = false;
    app_enter(STATE_SUSPENDED);
}

// A SUSPEND (or START_SUSPENDED) waiting for the fit's initialisation to end: takes effect as soon
// as the fit has a template, before its first evaluation (fit_step ends a slice when the
// initialisation is done). Nothing to do while the core still refuses (initialising).
// Returns true when it suspended the fit.
static bool suspend_if_pending(void) {
    if (!app.suspend_pending || fit_suspend(&app_fit) != CORE_OK)
        return false;
    app.suspend_pending = false;
    enter_suspended();
    return true;
}

void app_fit_begin(uint64_t now_us, uint32_t slice_us) {
    app.begin_pending = false;
    fit_config cfg;
    core_err e = app_upload_prepare();
    if (e == CORE_OK) {
        app_fit_config(&app.p, slice_us, &cfg);
        e = fit_begin(&app_fit, &cfg, &app_bins);
    }
    uint32_t us = (uint32_t)(clock_now_us() - now_us);
    if (us > app.begin_us_max)
        app.begin_us_max = us;
    if (e != CORE_OK) {
        fit_result *r = NULL;
        if (e == CORE_ERR_NO_RIDGE && fit_get_result(&app_fit, &app_fres) == CORE_ERR_NO_RIDGE)
            r = &app_fres; // the diagnostics and stop = no_ridge
        app_result_latch(r, e, clock_now_us());
        return;
    }
    (void)suspend_if_pending(); // refused while the fit initialises: the slices retry (app_fit_slice)
}

// The fit's units run one fit_step(1) at a time (the result is the same in any slices), so the board
// decides where a slice ends: at slice_us, or as soon as a request waits. The bus is looked at
// every YIELD_CHECK_US at most: a poll() per unit would cost more than the shortest units.
#define YIELD_CHECK_US 100u

static bool request_waits(const app_yield *y, uint64_t now_us, uint64_t *checked_us) {
    if (!y || !y->pending || now_us - *checked_us < YIELD_CHECK_US)
        return false;
    *checked_us = now_us;
    return y->pending(y->ctx);
}

// Runs units until the slice's time is up, a request waits, the fit leaves FIT_RUNNING, or a SUSPEND
// waits for the initialisation's end (suspend_if_pending runs after each such unit, before an evaluation).
static int run_units(uint32_t slice_us, const app_yield *y) {
    uint64_t t0 = clock_now_us(), checked = t0, t = t0;
    int rc;
    do {
        uint64_t u0 = t;
        rc = fit_step(&app_fit, 1u);
        t = clock_now_us();
        if (t - u0 > app.unit_us_max)
            app.unit_us_max = (uint32_t)(t - u0);
    } while (rc == FIT_RUNNING && !app.suspend_pending && t - t0 < slice_us && !request_waits(y, t, &checked));
    return rc;
}

void app_fit_slice(uint32_t slice_us, const app_yield *y) {
    uint64_t t0 = clock_now_us(), c0 = clock_cpu_us();
    int rc = run_units(slice_us, y);
    uint64_t t1 = clock_now_us(), cpu = clock_cpu_us() - c0;
    if (cpu > app.slice_cpu_us_max)
        app.slice_cpu_us_max = (uint32_t)cpu;
    app.slices++;
    if (t1 - t0 > app.slice_us_max)
        app.slice_us_max = (uint32_t)(t1 - t0);
    if (t1 - t0 > cpu && t1 - t0 - cpu > app.slice_wait_us_max)
        app.slice_wait_us_max = (uint32_t)(t1 - t0 - cpu);
    if (rc == FIT_RUNNING && suspend_if_pending())
        return; // LIVE_* hold the start and its M (enter_suspended)
    if (rc == FIT_RUNNING || rc == FIT_SUSPENDED) {
        // PROGRESS from the fit's public report; 1000 is written only when the result latches.
        fit_progress_info info;
        if (fit_get_progress(&app_fit, &info) == CORE_OK) {
            app.evals = info.evaluations;
            app.progress = info.permille > 999u ? 999u : info.permille;
            live_update(info.M);
        }
        return;
    }
    if (rc == CORE_OK || rc == CORE_ERR_NO_RIDGE) {
        core_err e = fit_get_result(&app_fit, &app_fres);
        app_result_latch(&app_fres, e == CORE_OK ? CORE_OK : (int)e, t1);
        return;
    }
    app_result_latch(NULL, rc, t1);
}

int app_fit_suspend(void) {
    if (app.state != STATE_FITTING || app.latch_pending) // ended, its result being logged: nothing to suspend
        return app_refuse(MODBUS_SRV_ILLEGAL_VALUE, ERR_BAD_STATE, (uint16_t)app.state);
    fit_params cur;
    if (app.begin_pending || fit_get_params(&app_fit, &cur) == CORE_ERR_STATE) {
        // Before fit_begin or while the fit initialises (no template yet): once it has one.
        app.suspend_pending = true;
        return MODBUS_SRV_OK;
    }
    if (fit_suspend(&app_fit) != CORE_OK) // the fit is finishing in this very turn: nothing to suspend
        return app_refuse(MODBUS_SRV_ILLEGAL_VALUE, ERR_BAD_STATE, (uint16_t)app.state);
    enter_suspended();
    return MODBUS_SRV_OK;
}

// Unit copies of the START_* axis and normal (params_check guarantees them non-zero).
static void start_normalised(fit_params *s) {
    start_params_of(&app.p, s);
    float *v[2] = {s->axis_dir, s->normal};
    for (int k = 0; k < 2; k++) {
        float n = sqrtf(v[k][0] * v[k][0] + v[k][1] * v[k][1] + v[k][2] * v[k][2]);
        for (int i = 0; i < 3; i++)
            v[k][i] /= n;
    }
}

int app_fit_resume(void) {
    if (app.state != STATE_SUSPENDED)
        return app_refuse(MODBUS_SRV_ILLEGAL_VALUE, ERR_BAD_STATE, (uint16_t)app.state);
    if (app.start_moved) {
        fit_params s;
        start_normalised(&s);
        core_err e = fit_set_params(&app_fit, &s);
        if (e != CORE_OK) // e.g. axis parallel to the normal: stay suspended, say which field
            return app_refuse(MODBUS_SRV_ILLEGAL_VALUE, ERR_BAD_PARAM, REG_P_START_AXIS_DIR);
    }
    if (fit_set_locks(&app_fit, app.p.locks) != CORE_OK || fit_resume(&app_fit) != CORE_OK)
        return app_refuse(MODBUS_SRV_DEVICE_FAILURE, ERR_INTERNAL, REG_CMD_CODE);
    log_info("fit resumed (%s start, locks 0x%X)", app.start_moved ? "moved" : "unchanged", app.p.locks);
    app.start_moved = false;
    app_enter(STATE_FITTING);
    return MODBUS_SRV_OK;
}
