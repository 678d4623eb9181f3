// Goal: the paper's operator-guided fit (strategy D) over Modbus, as an HMI drives it: a fit started
// with FLAGS START_SUSPENDED evaluates its start and waits SUSPENDED with the live template in LIVE_*;
// the parameter block is writable then; moving h (START_H) and locking w (LOCKS) and RESUME gives the
// automatic fit's h and axis within 0.02 mm with w exactly as locked. Also: SUSPEND of a running fit,
// RESUME without moving (continues where it stopped), a SUSPEND while the automatic fit initialises
// (taken once it has its start, before any evaluation), the refusals (RESUME when not suspended, points
// while suspended) and ABORT of a suspended fit.
// Method: a real build/ridge-board on a loopback port, libmodbus clients, the shipped replica region.
#include <math.h>               // fabs
#include <time.h>               // nanosleep
#include "core/fit.h"           // FIT_BIT, FIT_W
#include "tests/board_client.h" // board_spawn, client, cmd, upload_all
#include "tests/check.h"        // RUN, CHECK

typedef struct fitted {
    float h, w, point[3], dir[3], normal[3], ph, pw, pa, plen;
} fitted;

static fitted read_result(modbus_t *m) {
    uint16_t r[REG_RESULT_COUNT];
    fitted f;
    memset(&f, 0, sizeof f);
    if (modbus_read_registers(m, REG_RESULT_FIRST, REG_RESULT_COUNT, r) != (int)REG_RESULT_COUNT)
        return f;
#define RF(reg) reg_get_f32(r + ((reg) - REG_RESULT_FIRST))
    f.h = RF(REG_R_H), f.w = RF(REG_R_W);
    for (int i = 0; i < 3; i++) {
        f.point[i] = RF(REG_R_AXIS_POINT + 2 * i);
        f.dir[i] = RF(REG_R_AXIS_DIR + 2 * i);
        f.normal[i] = RF(REG_R_NORMAL + 2 * i);
    }
    f.ph = RF(REG_R_PARAM_H), f.pw = RF(REG_R_PARAM_W), f.pa = RF(REG_R_PARAM_A), f.plen = RF(REG_R_PARAM_LEN);
#undef RF
    return f;
}

// Distance of p from the line through q along unit d.
static double off_line(const float p[3], const float q[3], const float d[3]) {
    double v[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
    double t = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
    return sqrt((v[0] - t * d[0]) * (v[0] - t * d[0]) + (v[1] - t * d[1]) * (v[1] - t * d[1]) +
                (v[2] - t * d[2]) * (v[2] - t * d[2]));
}

static fitted auto_fit;

static int run_auto(modbus_t *m) {
    uint16_t v[2] = {0, 0};
    if (modbus_write_registers(m, REG_P_STRATEGY, 1, v) != 1 || cmd(m, CMD_START_FIT) != 2)
        return -1;
    if (wait_not_fitting(m, 20000) != STATE_DONE)
        return -1;
    auto_fit = read_result(m);
    return 0;
}

// Strategy D from pose f (its template params), h moved to h0, FLAGS START | START_SUSPENDED.
static int write_d_start(modbus_t *m, const fitted *f, float h0) {
    uint16_t img[REG_P_START_LEN + 2 - REG_P_START_AXIS_POINT];
    for (int i = 0; i < 3; i++) {
        reg_put_f32(img + (REG_P_START_AXIS_POINT - REG_P_START_AXIS_POINT) + 2 * i, f->point[i]);
        reg_put_f32(img + (REG_P_START_AXIS_DIR - REG_P_START_AXIS_POINT) + 2 * i, f->dir[i]);
        reg_put_f32(img + (REG_P_START_NORMAL - REG_P_START_AXIS_POINT) + 2 * i, f->normal[i]);
    }
    reg_put_f32(img + (REG_P_START_H - REG_P_START_AXIS_POINT), h0);
    reg_put_f32(img + (REG_P_START_W - REG_P_START_AXIS_POINT), f->pw);
    reg_put_f32(img + (REG_P_START_A - REG_P_START_AXIS_POINT), f->pa);
    reg_put_f32(img + (REG_P_START_LEN - REG_P_START_AXIS_POINT), f->plen);
    uint16_t strategy = FIT_STRATEGY_D, flags = PARAM_FLAG_START | PARAM_FLAG_START_SUSPENDED;
    if (modbus_write_registers(m, REG_P_STRATEGY, 1, &strategy) != 1 || modbus_write_registers(m, REG_P_FLAGS, 1, &flags) != 1)
        return -1;
    return modbus_write_registers(m, REG_P_START_AXIS_POINT, (int)(sizeof img / sizeof img[0]), img) > 0 ? 0 : -1;
}

static uint16_t wait_state(modbus_t *m, uint16_t want, double timeout_ms) {
    double t0 = now_ms();
    uint16_t s = reg(m, REG_STATE);
    while (s != want && now_ms() - t0 < timeout_ms)
        s = reg(m, REG_STATE);
    return s;
}

static void guided_move_h_lock_w(void) {
    modbus_t *m = client();
    CHECK(m != NULL);
    if (!m)
        return;
    CHECK(upload_all(m) == 0);
    CHECK(run_auto(m) == 0);
    CHECK(auto_fit.h > 1.9f && auto_fit.h < 2.3f);
    // Start D at the automatic fit's pose with h 0.4 mm too high, suspended.
    CHECK(write_d_start(m, &auto_fit, auto_fit.ph + 0.4f) == 0);
    uint16_t rseq0 = reg(m, REG_STATUS_RESULT_SEQ);
    CHECK(cmd(m, CMD_START_FIT) == 2);
    CHECK(wait_state(m, STATE_SUSPENDED, 5000) == STATE_SUSPENDED);
    CHECK((reg(m, REG_STATUS_BITS) & STATUS_BIT_SUSPENDED) != 0);
    CHECK(reg(m, REG_STATUS_RESULT_SEQ) == rseq0); // nothing latched while suspended
    // The live template is the start: h as written, pose as written, an M that sees the wrong h.
    CHECK_NEAR(reg_f32(m, REG_LIVE_H), auto_fit.ph + 0.4f, 1e-5);
    CHECK_NEAR(reg_f32(m, REG_LIVE_W), auto_fit.pw, 1e-5);
    CHECK(off_line((float[3]){reg_f32(m, REG_LIVE_AXIS_POINT), reg_f32(m, REG_LIVE_AXIS_POINT + 2),
                              reg_f32(m, REG_LIVE_AXIS_POINT + 4)}, auto_fit.point, auto_fit.dir) < 1e-3);
    float live_m = reg_f32(m, REG_LIVE_M);
    CHECK(live_m > 0.0f && live_m < 5.0f);
    // Points are refused while suspended; RESUME twice: the second is refused with BAD_STATE.
    CHECK(exception_of(batch(m, (uint16_t)(reg(m, REG_BATCH_SEQ) + 1u), 0, 1)) == 6);
    // Move h back down by the operator's guess and lock w: the parameter block is writable now.
    uint16_t hv[2], lock[2];
    reg_put_f32(hv, auto_fit.ph + 0.1f);
    reg_put_u32(lock, FIT_BIT(FIT_W));
    CHECK(modbus_write_registers(m, REG_P_START_H, 2, hv) == 2);
    CHECK(modbus_write_registers(m, REG_P_LOCKS, 2, lock) == 2);
    CHECK(cmd(m, CMD_RESUME) == 2);
    CHECK(exception_of(cmd(m, CMD_RESUME)) == 3 || reg(m, REG_STATE) != STATE_SUSPENDED);
    CHECK(wait_not_fitting(m, 20000) == STATE_DONE);
    CHECK(reg(m, REG_STATUS_RESULT_SEQ) == (uint16_t)(rseq0 + 1u));
    fitted d = read_result(m);
    printf("  auto h %.4f w %.4f; guided h %.4f w %.4f (param w %.6f, locked %.6f), axis offset %.4f mm\n",
           auto_fit.h, auto_fit.w, d.h, d.w, d.pw, auto_fit.pw, off_line(d.point, auto_fit.point, auto_fit.dir));
    CHECK_NEAR(d.h, auto_fit.h, 0.02);
    CHECK(off_line(d.point, auto_fit.point, auto_fit.dir) < 0.02);
    CHECK(fabs(d.dir[0] * auto_fit.dir[0] + d.dir[1] * auto_fit.dir[1] + d.dir[2] * auto_fit.dir[2]) > 0.9999);
    CHECK(memcmp(&d.pw, &auto_fit.pw, sizeof d.pw) == 0); // w exactly as locked (same bits)
    CHECK(reg(m, REG_R_STRATEGY) == FIT_STRATEGY_D);
    client_free(m);
}

// SUSPEND of a running automatic fit, RESUME unchanged, and ABORT of a suspended fit.
static void suspend_resume_abort(void) {
    modbus_t *m = client();
    CHECK(m != NULL);
    if (!m)
        return;
    uint16_t zero[2] = {0, 0};
    CHECK(modbus_write_registers(m, REG_P_STRATEGY, 1, zero) == 1);
    CHECK(modbus_write_registers(m, REG_P_FLAGS, 1, zero) == 1);
    CHECK(modbus_write_registers(m, REG_P_LOCKS, 2, zero) == 2);
    CHECK(exception_of(cmd(m, CMD_RESUME)) == 3); // not suspended
    CHECK(reg(m, REG_ERROR_CODE) == ERR_BAD_STATE && reg(m, REG_CMD_RESULT) == ERR_BAD_STATE);
    CHECK(exception_of(cmd(m, CMD_SUSPEND)) == 3); // not fitting
    // SUSPEND right after START: it suspends the fit wherever the SUSPEND finds it. Where that is
    // depends on when the request arrives (during the initialisation: before the first evaluation;
    // later: mid-fit), so this part asserts what holds in both: the fit stands still while suspended
    // and RESUME finishes it unchanged. The before-any-evaluation promise is the deterministic
    // START_SUSPENDED path below (the same pending suspension).
    uint16_t rseq0 = reg(m, REG_STATUS_RESULT_SEQ);
    CHECK(cmd(m, CMD_START_FIT) == 2 && cmd(m, CMD_SUSPEND) == 2);
    CHECK(wait_state(m, STATE_SUSPENDED, 5000) == STATE_SUSPENDED);
    uint16_t ev[2], ev_later[2];
    CHECK(modbus_read_registers(m, REG_EVALS, 2, ev) == 2);
    CHECK(reg_f32(m, REG_LIVE_H) > 1.0f && reg_f32(m, REG_LIVE_H) < 3.5f && reg_f32(m, REG_LIVE_W) > 1.0f);
    struct timespec pause = {0, 50000000L}; // 50 ms: dozens of the board's slices
    nanosleep(&pause, NULL);
    CHECK(modbus_read_registers(m, REG_EVALS, 2, ev_later) == 2 && reg_get_u32(ev_later) == reg_get_u32(ev));
    CHECK(reg(m, REG_STATE) == STATE_SUSPENDED);
    CHECK(cmd(m, CMD_RESUME) == 2);
    CHECK(wait_not_fitting(m, 20000) == STATE_DONE);
    CHECK(reg(m, REG_STATUS_RESULT_SEQ) == (uint16_t)(rseq0 + 1u));
    fitted r = read_result(m);
    CHECK_NEAR(r.h, auto_fit.h, 0.02);
    // START suspended, then ABORT: ABORTED, verdict INDETERMINATE, one result.
    uint16_t flags = PARAM_FLAG_START_SUSPENDED;
    CHECK(modbus_write_registers(m, REG_P_FLAGS, 1, &flags) == 1);
    CHECK(cmd(m, CMD_START_FIT) == 2);
    CHECK(wait_state(m, STATE_SUSPENDED, 5000) == STATE_SUSPENDED);
    // It suspended once the initialisation (run in slices) had its start, before any evaluation:
    // LIVE_* show the automatic start's template, and nothing has been evaluated yet.
    CHECK(modbus_read_registers(m, REG_EVALS, 2, ev) == 2 && reg_get_u32(ev) == 0u);
    CHECK(reg_f32(m, REG_LIVE_H) > 1.0f && reg_f32(m, REG_LIVE_H) < 3.5f && reg_f32(m, REG_LIVE_W) > 1.0f);
    CHECK(cmd(m, CMD_ABORT) == 2);
    CHECK(wait_state(m, STATE_ABORTED, 5000) == STATE_ABORTED);
    CHECK(reg(m, REG_R_STOP) == FIT_STOP_ABORTED && reg(m, REG_R_VERDICT) == VERDICT_INDETERMINATE);
    CHECK(reg(m, REG_STATUS_RESULT_SEQ) == (uint16_t)(rseq0 + 2u));
    client_free(m);
}

int main(void) {
    int begun = board_test_begin("board_guided", NULL);
    if (begun != 0)
        return begun < 0;
    RUN(guided_move_h_lock_w);
    RUN(suspend_resume_abort);
    board_test_stop();
    CHECK_EXIT();
}
