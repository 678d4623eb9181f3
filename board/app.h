// The board application: the register map's behaviour (commands with sequence numbers, the point
// upload window, parameters, status, the latched result) and the fit, run in bounded slices from
// the single main loop so Modbus is answered within a few milliseconds while fitting.
// Single-threaded: every function runs on the main loop; nothing here blocks.
#ifndef BOARD_APP_H
#define BOARD_APP_H

#include <stdbool.h>        // bool
#include <stdint.h>         // uint16_t
#include "hal/gpio.h"     // gpio_in, gpio_out
#include "board/params.h" // app_params

typedef struct app_io {
    gpio_in cycle_done; // rising (debounced) edge starts a fit, like CMD START_FIT
    gpio_out ready, busy, pass, fail;
} app_io;

// Resets everything: no points, no result, parameters = *defaults (must pass params_check; the
// defaults are also what CMD_LOAD_DEFAULTS restores), io handles (idx -1 for unconnected lines), and
// the BOOT_ID this run reports (the caller picks a fresh, non-zero one per start).
// @retval 0   ready
// @retval -1  the defaults are invalid (a programming or config error; the caller reports it)
int app_init(const app_params *defaults, const app_io *io, uint64_t now_us, uint32_t boot_id);

// The FIRMWARE string of the identity block: "VERSION COMMIT" of this build.
const char *app_firmware(void);

// Modbus callbacks (see hal/modbus_srv.h): ctx is unused (pass NULL).
// read:  MODBUS_SRV_OK, or 02 (unmapped, the point window, spanning blocks).
// write: MODBUS_SRV_OK, 02 (unmapped, read-only, spanning, window not FC16 at its start), 03 (bad value,
//        unknown command, batch rules, buffer full, no points), 06 (busy: fitting).
// Every exception also sets ERROR_CODE / ERROR_DETAIL; nothing refused changes points, params or result.
int app_read(void *ctx, int fc, uint16_t addr, uint16_t n, uint16_t *out);
int app_write(void *ctx, int fc, uint16_t addr, uint16_t n, const uint16_t *values);
void app_rejected(void *ctx, int fc, uint16_t addr, int exception);

// Asked during a fit slice whether a request waits (true: the slice ends after the unit running, so
// the loop answers it); pending may be NULL (slices then end by time alone).
typedef struct app_yield {
    bool (*pending)(void *ctx);
    void *ctx;
} app_yield;

// One loop turn: heartbeat, the CYCLE_DONE input, outputs, and when fitting one slice of the fit: its
// units one after another until slice_us has passed or y says a request waits (y may be NULL).
void app_step(uint64_t now_us, uint32_t slice_us, const app_yield *y);

// True while a fit is pending or running, not suspended and not waiting for its result's log write
// (the loop then polls without waiting; else it waits in select, on the log writer's descriptor too).
bool app_fitting(void);

// Counters for tests and the request fuzzer, read without going through Modbus (which counts).
typedef struct app_counters {
    uint16_t state;       // enum board_state
    uint32_t points;      // POINT_COUNT
    uint16_t requests;    // REQUESTS
    uint16_t exceptions;  // EXCEPTIONS
    uint16_t result_seq;  // RESULT_SEQ
    uint16_t error_code;  // ERROR_CODE
} app_counters;
void app_snapshot(app_counters *out);

// Statistics of the fit slices, for the log at exit (times in us).
typedef struct app_slice_figures {
    uint32_t slices;
    uint32_t slice_us_max;     // longest slice in wall time (includes waits for a CPU on a loaded machine)
    uint32_t slice_cpu_us_max; // longest slice in CPU time
    uint32_t unit_us_max;      // longest single unit of the fit (wall): the least a request may wait
    uint32_t slice_wait_us_max; // longest wall-minus-CPU time of a slice: the board waiting for a CPU (other
                                // processes ran), which no slicing can shorten
    uint32_t begin_us_max;     // longest non-sliceable part (the grid build and fit_begin's set-up)
} app_slice_figures;
void app_slice_stats(app_slice_figures *out);

#endif
