// Shared by the board/app*.c files only: the application's one state struct and the functions each
// part offers the others. app.c dispatches requests and loop turns down to the parts (app_command ->
// app_upload, app_fit -> app_result -> verdict); the only calls back up into app.c are the state
// helpers below (app_enter, app_refuse, app_set_error, app_busy).
#ifndef BOARD_APP_PRIV_H
#define BOARD_APP_PRIV_H

#include <stdbool.h>        // bool
#include <stdint.h>         // uint16_t
#include "core/bins.h"    // bins
#include "core/cloud.h"   // cloud
#include "core/fit.h"     // fit_state, fit_result
#include "board/app.h"    // app_io
#include "board/params.h" // app_params
#include "board/regmap.h" // REG_*, enum board_state

#define FIT_POINTS_MIN 16u // fit_begin's own minimum: refused at START rather than as a fit error

typedef struct app_ctx {
    app_params defaults, p;
    uint16_t params_img[REG_PARAMS_COUNT];
    uint16_t result_img[REG_RESULT_COUNT];
    app_io io;
    enum board_state state;     // changed only by app_enter
    bool begin_pending;         // FITTING: fit_begin runs in the next loop turn, after the START is answered
    bool suspend_pending;       // FITTING: suspend as soon as the fit has a template (SUSPEND before begin or
                                // while it initialises)
    bool abort_requested;       // FITTING/SUSPENDED: ABORT was given; the fit's outcome is "aborted"
    bool start_moved;           // SUSPENDED: a START_* parameter was written since the fit suspended
    bool result_valid;          // the latched result is of the points held (cleared by CLEAR, batches, START)
    bool scan_ready;            // the points are finalised and gridded since the last change (once per upload)
    bool latch_pending;         // FITTING: the fit ended, its result waits to be durable (app_result_poll)
    uint16_t cmd_code, cmd_seq, ack_seq, cmd_result;
    uint16_t error_code, error_detail;
    uint16_t batch_seq, last_batch_len;
    uint16_t last_batch[REG_WINDOW_COUNT];
    uint16_t result_seq, verdict;
    uint32_t boot_id;
    uint64_t hb_next_us;
    uint16_t heartbeat;
    uint32_t evals;
    uint64_t fit_t0_us, fit_elapsed_us;
    uint16_t progress;
    uint16_t live_img[REG_STATUS_LAST - REG_LIVE_AXIS_POINT + 1u]; // LIVE_* registers
    uint32_t slices, slice_us_max, begin_us_max;
    uint32_t unit_us_max;       // the longest fit unit (one fit_step(1)) in wall time: how long a request may wait
    uint32_t slice_wait_us_max; // the longest slice's wall time minus its CPU time (waits for a CPU)
    uint32_t slice_cpu_us_max;  // the longest slice in CPU time (its wall time includes waits for a CPU)
    uint16_t requests, exceptions;
} app_ctx;

extern app_ctx app;
extern cloud app_cloud;
extern bins app_bins;
extern fit_state app_fit;

// app.c: the one place the state changes (and the GPIO outputs follow it at the end of the turn).
void app_enter(enum board_state s);
// Records why a request was refused in ERROR_CODE / ERROR_DETAIL and returns the exception to send.
int app_refuse(int exception, uint16_t code, uint16_t detail);
void app_set_error(uint16_t code, uint16_t detail);
bool app_busy(void); // FITTING or SUSPENDED: points, CLEAR, START and LOAD_DEFAULTS are refused

// app_upload.c: the point window and the buffer.
int app_upload_batch(uint16_t n, const uint16_t *v);
void app_upload_clear(void);
// Finalises (re-centres) and grids the points once per upload: a second START on the same points
// reuses them unchanged, so it computes the same bits. CORE_OK or the core's error.
core_err app_upload_prepare(void);

// app_command.c: the command and parameter blocks.
int app_command_write(uint16_t addr, uint16_t n, const uint16_t *v);
int app_params_write(uint16_t addr, uint16_t n, const uint16_t *v);
int app_start_fit(void); // START_FIT and the CYCLE_DONE edge

// app_fit.c: the fit in slices, suspend / resume and the live template.
void app_fit_begin(uint64_t now_us, uint32_t slice_us);
void app_fit_slice(uint32_t slice_us, const app_yield *y); // ends early when y says a request waits
int app_fit_suspend(void);
int app_fit_resume(void);
void app_fit_config(const app_params *p, uint32_t slice_us, fit_config *cfg); // the core's config of the parameters (slices of slice_us)

// app_result.c: the result latch (the one place a result becomes visible). With the log on disk the
// latch leaves latch_pending set and the result becomes visible in the app_result_poll (every loop
// turn) that finds it durable.
void app_result_latch(const fit_result *r, int core_status, uint64_t now_us);
void app_result_aborted_before_begin(uint64_t now_us);
void app_result_poll(void);

#endif
