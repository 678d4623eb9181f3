// Helpers for the tests that talk to a real ridge-board over Modbus TCP (libmodbus clients): spawn
// build/ridge-board (BUILD env) on 127.0.0.1 with an ephemeral port read from its own "listening on"
// line (no sleeps as synchronisation), commands with the CMD_SEQ handshake, and the shipped replica
// region uploaded in batches as ridge-sim does. Static functions: each test includes what it uses.
#ifndef TESTS_BOARD_CLIENT_H
#define TESTS_BOARD_CLIENT_H

#include <errno.h>        // errno
#include <stdbool.h>      // bool
#include <signal.h>       // kill
#include <sys/wait.h>     // waitpid
#include <stdio.h>        // fopen
#include <stdlib.h>       // getenv
#include <string.h>       // strstr
#include <time.h>         // clock_gettime
#include <unistd.h>       // fork, execv
#include <modbus.h>       // modbus_new_tcp
#include "board/regmap.h" // REG_*

#define BOARD_SCAN_MAX 4000

static pid_t board_pid;
static int board_port;
static const char *board_stderr_path; // the board's stderr goes here when set (else inherited)
static bool board_own_session;        // the board runs in a session (so a scheduler autogroup) of its own
static float scan_xyz[3 * BOARD_SCAN_MAX];
static uint32_t scan_n;

static inline double now_ms(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

// Starts the board with extra arguments (NULL-terminated list after --listen 127.0.0.1:0).
static inline int board_spawn_args(const char *const *extra) {
    const char *b = getenv("BUILD") ? getenv("BUILD") : "build";
    char exe[512];
    snprintf(exe, sizeof exe, "%s/ridge-board", b);
    const char *argv[24] = {exe, "--listen", "127.0.0.1:0"};
    int argc = 3;
    for (int i = 0; extra && extra[i] && argc < 23; i++)
        argv[argc++] = extra[i];
    argv[argc] = NULL;
    int pfd[2];
    if (pipe(pfd) != 0)
        return -1;
    board_pid = fork();
    if (board_pid == 0) {
        if (board_own_session)
            setsid();
        dup2(pfd[1], 1);
        close(pfd[0]);
        if (board_stderr_path) {
            FILE *e = fopen(board_stderr_path, "w");
            if (e)
                dup2(fileno(e), 2);
        }
        execv(exe, (char *const *)argv);
        _exit(127);
    }
    close(pfd[1]);
    FILE *f = fdopen(pfd[0], "r");
    char line[256];
    board_port = 0;
    while (fgets(line, sizeof line, f)) { // the board's own line, no timing assumptions
        char *c = strrchr(line, ':');
        if (strstr(line, "listening on") && c) {
            board_port = atoi(c + 1);
            break;
        }
    }
    return board_port > 0 ? 0 : -1;
}

static inline int board_spawn(void) { return board_spawn_args(NULL); }

static inline modbus_t *client(void) {
    modbus_t *m = modbus_new_tcp("127.0.0.1", board_port);
    if (!m)
        return NULL;
    if (modbus_connect(m) != 0) {
        modbus_free(m);
        return NULL;
    }
    modbus_set_response_timeout(m, 2, 0);
    return m;
}

static inline void client_free(modbus_t *m) {
    if (!m)
        return;
    modbus_close(m);
    modbus_free(m);
}

static inline int exception_of(int rc) { return rc < 0 && errno > MODBUS_ENOBASE ? errno - MODBUS_ENOBASE : 0; }

static inline uint16_t reg(modbus_t *m, int addr) {
    uint16_t v = 0xFFFF;
    modbus_read_registers(m, addr, 1, &v);
    return v;
}

static inline float reg_f32(modbus_t *m, int addr) {
    uint16_t v[2] = {0xFFFF, 0xFFFF};
    modbus_read_registers(m, addr, 2, v);
    return reg_get_f32(v);
}

static inline uint32_t points_held(modbus_t *m) {
    uint16_t v[2] = {0, 0};
    modbus_read_registers(m, REG_POINT_COUNT, 2, v);
    return reg_get_u32(v);
}

static inline int cmd(modbus_t *m, uint16_t code) {
    uint16_t v[2] = {code, (uint16_t)(reg(m, REG_CMD_ACK_SEQ) + 1u)};
    return modbus_write_registers(m, REG_CMD_CODE, 2, v);
}

static inline int batch(modbus_t *m, uint16_t seq, uint32_t first, uint32_t cnt) {
    uint16_t r[122];
    r[0] = seq;
    r[1] = (uint16_t)cnt;
    for (uint32_t i = 0; i < cnt; i++)
        for (int k = 0; k < 3; k++)
            reg_put_f32(r + 2 + 6 * i + 2 * k, scan_xyz[3 * (first + i) + k]);
    return modbus_write_registers(m, REG_WINDOW_FIRST, (int)(2 + 6 * cnt), r);
}

static inline int upload_all(modbus_t *m) {
    if (cmd(m, CMD_CLEAR_POINTS) < 0)
        return -1;
    uint16_t seq = 1;
    for (uint32_t f = 0; f < scan_n; f += 20, seq++)
        if (batch(m, seq, f, scan_n - f < 20 ? scan_n - f : 20) < 0)
            return -1;
    return 0;
}

// The shipped replica region as float32, as ridge-sim sends it; scan_n < 100 when it is missing.
static inline void load_scan(void) {
    FILE *f = fopen("sim/scans/replica_cmm_region.xyz", "r");
    char line[256];
    scan_n = 0;
    while (f && fgets(line, sizeof line, f) && scan_n < BOARD_SCAN_MAX) {
        double x, y, z;
        if (line[0] != '#' && sscanf(line, "%lf %lf %lf", &x, &y, &z) == 3) {
            scan_xyz[3 * scan_n] = (float)x, scan_xyz[3 * scan_n + 1] = (float)y, scan_xyz[3 * scan_n + 2] = (float)z;
            scan_n++;
        }
    }
    if (f)
        fclose(f);
}

// H_NOM 2.1 +-0.1, W_NOM 2.7 +-0.1: the paper's object, which the replica scan passes.
static inline void set_paper_tolerances(modbus_t *m) {
    uint16_t v[12];
    const float t[6] = {2.1f, 2.7f, -0.1f, 0.1f, -0.1f, 0.1f};
    for (int i = 0; i < 6; i++)
        reg_put_f32(v + 2 * i, t[i]);
    modbus_write_registers(m, REG_P_H_NOM, 12, v);
}

// Polls until STATE is not FITTING (or timeout_ms passes); returns the state.
static inline uint16_t wait_not_fitting(modbus_t *m, double timeout_ms) {
    double t0 = now_ms();
    uint16_t s = reg(m, REG_STATE);
    while (s == STATE_FITTING && now_ms() - t0 < timeout_ms)
        s = reg(m, REG_STATE);
    return s;
}

// Loads the replica region and starts the board (extra: more ridge-board arguments, or NULL).
// 0: run the cases; 1: the scan is missing (a SKIP line printed); -1: the board did not start (FAIL).
static inline int board_test_begin(const char *name, const char *const *extra) {
    load_scan();
    if (scan_n < 100) {
        printf("SKIP %s: sim/scans/replica_cmm_region.xyz missing\n", name);
        return 1;
    }
    signal(SIGPIPE, SIG_IGN); // a board closing a connection is an error return, not a death
    if (board_spawn_args(extra) != 0) {
        printf("FAIL %s: ridge-board did not report a listening port\n", name);
        return -1;
    }
    return 0;
}

// SIGTERM to the board and its exit status; true when it exited 0 (outputs safe, clean stop).
static inline bool board_test_stop(void) {
    kill(board_pid, SIGTERM);
    int status = 0;
    waitpid(board_pid, &status, 0);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// STRATEGY auto, PROBE 2 (vertical), TIP_R 0.5: how the replica was probed.
static inline int set_vertical_probe(modbus_t *m) {
    uint16_t v[4] = {0, 2, 0, 0};
    reg_put_f32(v + 2, 0.5f);
    return modbus_write_registers(m, REG_P_STRATEGY, 4, v);
}

#endif
