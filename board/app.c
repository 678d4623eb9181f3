// The board application (see app.h): the stored state and its one entry point app_enter, the status
// and identity images, the dispatch of Modbus requests to the blocks' handlers, and the loop step.
// The Modbus callbacks validate a whole request before changing anything, so a refused request leaves
// points, params and result exactly as they were. The fit's storage (cloud, grid, fit state) is static.
#include <string.h>            // memcpy
#include "build_info.h"     // RIDGEFIT_VERSION, RIDGEFIT_COMMIT (generated under build/gen)
#include "hal/clock.h"      // clock_now_us
#include "hal/log.h"        // log_warn
#include "hal/modbus_srv.h" // MODBUS_SRV_ILLEGAL_ADDRESS
#include "board/app_priv.h" // app, app_enter

app_ctx app;
cloud app_cloud;

int app_init(const app_params *defaults, const app_io *io, uint64_t now_us, uint32_t boot_id) {
    memset(&app, 0, sizeof app);
    if (params_check(defaults, NULL) != 0)
        return -1;
    app.defaults = app.p = *defaults;
    params_encode(&app.p, app.params_img);
    app.io = *io;
    app.boot_id = boot_id;
    app.hb_next_us = now_us + 1000000u;
    app.state = STATE_IDLE;
    cloud_reset(&app_cloud);
    return 0;
}

void app_enter(enum board_state s) {
    if (s != app.state)
        log_debug("state %u -> %u", (unsigned)app.state, (unsigned)s);
    app.state = s;
}

bool app_fitting(void) { return app.state == STATE_FITTING && !app.latch_pending; }
bool app_busy(void) { return app.state == STATE_FITTING || app.state == STATE_SUSPENDED; }

void app_set_error(uint16_t code, uint16_t detail) {
    app.error_code = code;
    app.error_detail = detail;
}

int app_refuse(int exception, uint16_t code, uint16_t detail) {
    app_set_error(code, detail);
    app.exceptions++;
    return exception;
}

static uint16_t status_bits(void) {
    enum board_state s = app.state;
    uint16_t b = STATUS_BIT_PARAMS_OK;
    if (s == STATE_READY || s == STATE_DONE)
        b |= STATUS_BIT_READY;
    if (s == STATE_FITTING)
        b |= STATUS_BIT_BUSY;
    if (s == STATE_DONE)
        b |= STATUS_BIT_DONE;
    if (app.result_valid)
        b |= STATUS_BIT_RESULT_VALID;
    if (s == STATE_ERROR)
        b |= STATUS_BIT_ERROR;
    if (s == STATE_DONE && app.verdict == VERDICT_PASS)
        b |= STATUS_BIT_PASS;
    if (s == STATE_DONE && app.verdict == VERDICT_FAIL)
        b |= STATUS_BIT_FAIL;
    if (s == STATE_SUSPENDED)
        b |= STATUS_BIT_SUSPENDED;
    if (app.heartbeat & 1u)
        b |= STATUS_BIT_HEARTBEAT;
    return b;
}

static uint16_t gpio_in_bits(void) { return gpio_in_level(app.io.cycle_done) ? GPIO_IN_BIT_CYCLE_DONE : 0u; }

static uint16_t gpio_out_bits(void) {
    uint16_t b = status_bits(), o = 0;
    if (b & STATUS_BIT_READY)
        o |= GPIO_OUT_BIT_READY;
    if (b & STATUS_BIT_BUSY)
        o |= GPIO_OUT_BIT_BUSY;
    if (b & STATUS_BIT_PASS)
        o |= GPIO_OUT_BIT_PASS;
    if (b & STATUS_BIT_FAIL)
        o |= GPIO_OUT_BIT_FAIL;
    return o;
}

static void fill_status(uint16_t *r) {
    memset(r, 0, REG_STATUS_COUNT * sizeof r[0]);
#define S(reg) (r + ((reg) - REG_STATUS_FIRST))
    *S(REG_STATE) = (uint16_t)app.state;
    *S(REG_STATUS_BITS) = status_bits();
    *S(REG_CMD_ACK_SEQ) = app.ack_seq;
    *S(REG_CMD_RESULT) = app.cmd_result;
    *S(REG_ERROR_CODE) = app.error_code;
    *S(REG_ERROR_DETAIL) = app.error_detail;
    reg_put_u32(S(REG_POINT_COUNT), app_cloud.n);
    *S(REG_BATCH_SEQ) = app.batch_seq;
    *S(REG_PROGRESS) = app.progress;
    reg_put_u32(S(REG_EVALS), app.evals);
    uint64_t el = app_busy() ? clock_now_us() - app.fit_t0_us : app.fit_elapsed_us;
    reg_put_u32(S(REG_ELAPSED_MS), (uint32_t)(el / 1000u));
    *S(REG_HEARTBEAT) = app.heartbeat;
    *S(REG_STATUS_RESULT_SEQ) = app.result_seq;
    *S(REG_GPIO_IN) = gpio_in_bits();
    *S(REG_GPIO_OUT) = gpio_out_bits();
    *S(REG_REQUESTS) = app.requests;
    *S(REG_EXCEPTIONS) = app.exceptions;
    memcpy(S(REG_LIVE_AXIS_POINT), app.live_img, sizeof app.live_img);
#undef S
}

static void put_ascii(uint16_t *r, unsigned regs, const char *text) {
    for (unsigned i = 0; text[i] && i < 2u * regs; i++)
        r[i / 2] |= (uint16_t)((uint8_t)text[i] << ((i % 2u) ? 0 : 8));
}

static void fill_identity(uint16_t *r) {
    memset(r, 0, REG_ID_COUNT * sizeof r[0]);
    r[REG_MAGIC] = REGMAP_MAGIC_HI;
    r[REG_MAGIC + 1] = REGMAP_MAGIC_LO;
    r[REG_MAP_VERSION] = REGMAP_VERSION;
    reg_put_f32(r + REG_FLOAT_ONE, 1.0f);
    r[REG_BATCH_POINTS] = BATCH_POINTS_MAX;
    reg_put_u32(r + REG_POINTS_MAX, CLOUD_POINTS_MAX);
    put_ascii(r + REG_MODEL, REG_MODEL_REGS, "ridgefit ridge-board");
    reg_put_u32(r + REG_BOOT_ID, app.boot_id);
    put_ascii(r + REG_FIRMWARE, REG_FIRMWARE_REGS, app_firmware());
}

const char *app_firmware(void) { return RIDGEFIT_VERSION " " RIDGEFIT_COMMIT; }

// The block holding [addr, addr + n), or NULL when the range is unmapped or spans two blocks.
static const reg_block *block_for(uint16_t addr, uint16_t n) {
    const reg_block *b = regmap_block_of(addr);
    if (!b || (uint32_t)addr + n - 1u > b->last)
        return NULL;
    return b;
}

int app_read(void *ctx, int fc, uint16_t addr, uint16_t n, uint16_t *out) {
    (void)ctx;
    (void)fc; // holding and input registers are the same image
    static uint16_t blk[MODBUS_SRV_READ_MAX > REG_RESULT_COUNT ? MODBUS_SRV_READ_MAX : REG_RESULT_COUNT];
    app.requests++;
    const reg_block *b = block_for(addr, n);
    if (!b || b->access == REG_WO)
        return app_refuse(MODBUS_SRV_ILLEGAL_ADDRESS, ERR_BAD_ADDRESS, addr);
    switch (b->first) {
    case REG_ID_FIRST: fill_identity(blk); break;
    case REG_CMD_FIRST: blk[0] = app.cmd_code; blk[1] = app.cmd_seq; break;
    case REG_STATUS_FIRST: fill_status(blk); break;
    case REG_PARAMS_FIRST: memcpy(blk, app.params_img, sizeof app.params_img); break;
    case REG_RESULT_FIRST: memcpy(blk, app.result_img, sizeof app.result_img); break;
    default: return app_refuse(MODBUS_SRV_DEVICE_FAILURE, ERR_INTERNAL, addr);
    }
    memcpy(out, blk + (addr - b->first), n * sizeof out[0]);
    return MODBUS_SRV_OK;
}

void app_rejected(void *ctx, int fc, uint16_t addr, int exception) {
    (void)ctx;
    app.requests++;
    if (exception == MODBUS_SRV_ILLEGAL_FUNCTION)
        app_refuse(exception, ERR_BAD_FUNCTION, (uint16_t)fc);
    else if (exception == MODBUS_SRV_ILLEGAL_VALUE)
        app_refuse(exception, ERR_BAD_QUANTITY, addr);
    else
        app_refuse(exception, ERR_BAD_ADDRESS, addr);
}

int app_write(void *ctx, int fc, uint16_t addr, uint16_t n, const uint16_t *values) {
    (void)ctx;
    app.requests++;
    const reg_block *b = block_for(addr, n);
    if (!b || b->access == REG_RO)
        return app_refuse(MODBUS_SRV_ILLEGAL_ADDRESS, ERR_BAD_ADDRESS, addr);
    switch (b->first) {
    case REG_CMD_FIRST: return app_command_write(addr, n, values);
    case REG_PARAMS_FIRST: return app_params_write(addr, n, values);
    case REG_WINDOW_FIRST:
        if (fc != 16 || addr != REG_WINDOW_FIRST)
            return app_refuse(MODBUS_SRV_ILLEGAL_ADDRESS, ERR_BAD_ADDRESS, addr);
        if (app_busy())
            return app_refuse(MODBUS_SRV_DEVICE_BUSY, ERR_BUSY, addr);
        return app_upload_batch(n, values);
    default: return app_refuse(MODBUS_SRV_DEVICE_FAILURE, ERR_INTERNAL, addr);
    }
}

// Drives every output line from the state; a failed write is logged (at most once a second per
// line) and retried on the next turn, since the GPIO layer records a level only once it is written.
static void outputs_update(uint64_t now_us) {
    static uint64_t warned_us[4];
    uint16_t o = gpio_out_bits();
    const struct { gpio_out line; uint16_t bit; const char *name; } outs[4] = {
        {app.io.ready, GPIO_OUT_BIT_READY, "READY"}, {app.io.busy, GPIO_OUT_BIT_BUSY, "BUSY"},
        {app.io.pass, GPIO_OUT_BIT_PASS, "PASS"}, {app.io.fail, GPIO_OUT_BIT_FAIL, "FAIL"}};
    for (unsigned i = 0; i < 4u; i++) {
        if (gpio_out_write(outs[i].line, (o & outs[i].bit) != 0) == 0 || now_us - warned_us[i] < 1000000u)
            continue;
        warned_us[i] = now_us;
        log_warn("gpio: writing the %s output failed; retrying every loop turn", outs[i].name);
    }
}

static void cycle_done_edge(void) {
    if (gpio_in_take_rises(app.io.cycle_done) == 0)
        return;
    if (app_busy()) {
        app_set_error(ERR_BUSY, 0);
        log_warn("CYCLE_DONE while fitting: ignored");
    } else if (app_start_fit() != MODBUS_SRV_OK) {
        log_warn("CYCLE_DONE refused: error %u detail %u", app.error_code, app.error_detail);
    } else {
        log_info("CYCLE_DONE: fit started on %u points", app_cloud.n);
    }
}

void app_step(uint64_t now_us, uint32_t slice_us, const app_yield *y) {
    if (now_us >= app.hb_next_us) {
        app.heartbeat++;
        app.hb_next_us = now_us - app.hb_next_us > 1000000u ? now_us + 1000000u : app.hb_next_us + 1000000u;
    }
    cycle_done_edge();
    if (app.latch_pending)
        app_result_poll();
    else if (app.state == STATE_FITTING && app.begin_pending)
        app_fit_begin(now_us, slice_us);
    else if (app.state == STATE_FITTING)
        app_fit_slice(slice_us, y);
    outputs_update(now_us);
}

void app_snapshot(app_counters *out) {
    out->state = (uint16_t)app.state;
    out->points = app_cloud.n;
    out->requests = app.requests;
    out->exceptions = app.exceptions;
    out->result_seq = app.result_seq;
    out->error_code = app.error_code;
}

void app_slice_stats(app_slice_figures *out) {
    out->slices = app.slices;
    out->slice_us_max = app.slice_us_max;
    out->slice_cpu_us_max = app.slice_cpu_us_max;
    out->unit_us_max = app.unit_us_max;
    out->slice_wait_us_max = app.slice_wait_us_max;
    out->begin_us_max = app.begin_us_max;
}
