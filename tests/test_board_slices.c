// Goal: the board's fit slices end early for a waiting request without changing the fit: a fit whose
// every slice is cut short by the yield (a request "waiting" all the time) latches the very result
// block, bit for bit, of one cut only by the slice time; and the answer-time histogram of
// hal/modbus_srv.h reports its quantiles as documented (upper bucket edges, the max for the last).
// Method: the board's application in this process (app_init, app_write for the upload and the START,
// app_step as the main loop calls it) on the shipped replica region; no sockets, no timing asserted.
#include "board/app.h"          // app_init, app_step, app_slice_stats
#include "board/params.h"       // params_default
#include "board/regmap.h"       // REG_*
#include "hal/clock.h"          // clock_now_us
#include "hal/log.h"            // log_setup
#include "hal/modbus_srv_priv.h" // modbus_srv_latency_add, modbus_srv_latency_us
#include "tests/board_client.h" // load_scan, scan_xyz, scan_n
#include "tests/check.h"        // RUN, CHECK

static unsigned pending_calls;

static bool always_pending(void *ctx) {
    (void)ctx;
    pending_calls++;
    return true;
}

static int write_regs(uint16_t addr, uint16_t n, const uint16_t *v) { return app_write(NULL, 16, addr, n, v); }

static int command(uint16_t code, uint16_t seq) {
    const uint16_t v[2] = {code, seq};
    return write_regs(REG_CMD_CODE, 2, v);
}

// CLEAR, the scan in batches of 20 points, START; 0 when every write was accepted.
static int upload_and_start(void) {
    int bad = command(CMD_CLEAR_POINTS, 1) != 0;
    uint16_t seq = 1;
    for (uint32_t f = 0; f < scan_n; f += 20, seq++) {
        uint16_t r[122];
        uint32_t cnt = scan_n - f < 20 ? scan_n - f : 20;
        r[0] = seq;
        r[1] = (uint16_t)cnt;
        for (uint32_t i = 0; i < cnt; i++)
            for (int k = 0; k < 3; k++)
                reg_put_f32(r + 2 + 6 * i + 2 * k, scan_xyz[3 * (f + i) + k]);
        bad |= write_regs(REG_WINDOW_FIRST, (uint16_t)(2 + 6 * cnt), r) != 0;
    }
    return bad | (command(CMD_START_FIT, 2) != 0);
}

// One fit from a fresh board with slices of slice_us and the yield y; its result block in img.
static void fit_once(uint32_t slice_us, const app_yield *y, uint16_t *img, app_slice_figures *f) {
    app_params d;
    params_default(&d);
    const app_io io = {{-1}, {-1}, {-1}, {-1}, {-1}};
    CHECK(app_init(&d, &io, clock_now_us(), 0x5eed5eedu) == 0);
    CHECK(upload_and_start() == 0);
    uint16_t state = STATE_FITTING;
    for (unsigned turn = 0; turn < 1000000u && state == STATE_FITTING; turn++) { // ends with the fit
        app_step(clock_now_us(), slice_us, y);
        CHECK(app_read(NULL, 3, REG_STATE, 1, &state) == 0);
    }
    CHECK(state == STATE_DONE);
    CHECK(app_read(NULL, 3, REG_RESULT_FIRST, REG_RESULT_COUNT, img) == 0);
    app_slice_stats(f);
}

static void yield_cuts_slices_not_the_fit(void) {
    load_scan();
    if (scan_n < 100)
        SKIP("sim/scans/replica_cmm_region.xyz missing");
    static uint16_t by_time[REG_RESULT_COUNT], by_yield[REG_RESULT_COUNT];
    app_slice_figures ft, fy;
    fit_once(1000u, NULL, by_time, &ft);
    const app_yield y = {always_pending, NULL};
    fit_once(1000u, &y, by_yield, &fy);
    CHECK(pending_calls > 0u); // the slices asked the bus
    CHECK(fy.slices >= pending_calls); // every "yes" ended a slice
    const unsigned elapsed = REG_R_ELAPSED_MS - REG_RESULT_FIRST; // the fit's wall time: the one difference
    by_time[elapsed] = by_yield[elapsed] = by_time[elapsed + 1] = by_yield[elapsed + 1] = 0;
    CHECK(memcmp(by_time, by_yield, sizeof by_time) == 0);
    float h = reg_get_f32(by_yield + (REG_R_H - REG_RESULT_FIRST));
    CHECK(h > 1.0f && h < 3.0f); // a real fit of the replica (h about 2.1 mm), not two empty blocks
}

static void latency_quantiles(void) {
    modbus_srv_latency l;
    memset(&l, 0, sizeof l);
    CHECK(modbus_srv_latency_us(&l, 0.99) == 0u);
    for (uint32_t i = 0; i < 990u; i++) // 990 answers of 10 us, 9 of 260 us, one of 20 ms
        modbus_srv_latency_add(&l, 10u);
    for (uint32_t i = 0; i < 9u; i++)
        modbus_srv_latency_add(&l, 260u);
    modbus_srv_latency_add(&l, 20000u);
    CHECK(l.n == 1000u && l.max_us == 20000u && l.sum_us == 990u * 10u + 9u * 260u + 20000u);
    CHECK(modbus_srv_latency_us(&l, 0.5) == MODBUS_SRV_LATENCY_BUCKET_US); // the first bucket's upper edge
    CHECK(modbus_srv_latency_us(&l, 0.99) == MODBUS_SRV_LATENCY_BUCKET_US); // the 990th answer
    CHECK(modbus_srv_latency_us(&l, 0.999) == 275u); // 260 us lies in 250..275
    CHECK(modbus_srv_latency_us(&l, 1.0) == 20000u); // beyond the buckets: the max itself
    modbus_srv_latency one;
    memset(&one, 0, sizeof one);
    modbus_srv_latency_add(&one, 7u);
    CHECK(modbus_srv_latency_us(&one, 0.99) == 7u); // never above the max
}

int main(void) {
    log_setup("test_board_slices", LOG_LVL_ERROR);
    RUN(yield_cuts_slices_not_the_fit);
    RUN(latency_quantiles);
    CHECK_EXIT();
}
