// libFuzzer target over the board's request path: raw Modbus TCP byte streams and RTU frames go
// through the real transport (hal/modbus_srv_*: the whole-ADU peek, the MBAP length check, libmodbus's
// framing and replies) into the real handler (board/app*.c), with a fake clock that advances 1 ms per
// loop turn (and 50 us per reading) and app_step run every turn, so fits start, run in slices, suspend
// and end.
// Input: byte 0 chooses the transport (bit 0: RTU); then chunks, each [len][len bytes]: on TCP the
// chunks are written to the socket as they come (so ADUs split and merge); on RTU each chunk is one
// frame body, sent with its CRC appended (so frames reach the handler instead of dying on the CRC).
// Invariants, checked after every turn (abort() on a violation, so libFuzzer reports it):
//   - no crash, leak or undefined behaviour (ASan, UBSan);
//   - every exception is one the map lists (01, 02, 03, 06; never 04 DEVICE_FAILURE, an internal error),
//     and ERROR_CODE names the matching cause (01 BAD_FUNCTION, 02 BAD_ADDRESS, 06 BUSY, 03 a value error);
//   - reads (FC03/04) are answered as the map says: 03 for a quantity outside 1..125, 02 for an unmapped,
//     spanning or write-only range, data otherwise (TCP, checked against the ADUs written);
//   - the point buffer changes only by a batch answered OK (by its N) or by an answered command write
//     (CLEAR: to 0);
//   - REQUESTS and EXCEPTIONS grow by exactly the answers and the exception answers seen.
#include <stdio.h>               // fprintf
#include <stdlib.h>              // abort
#include <string.h>              // memcpy
#include <sys/socket.h>          // socketpair
#include <unistd.h>              // read, write
#include <fcntl.h>               // fcntl
#include <poll.h>                // poll
#include <modbus.h>              // modbus_new_tcp
#include "board/app.h"           // app_init, app_read
#include "board/params.h"        // params_default
#include "board/regmap.h"        // regmap_block_of
#include "hal/clock.h"           // clock_now_us (faked here)
#include "hal/log.h"             // log_setup
#include "hal/modbus_srv_priv.h" // modbus_srv_init, modbus_srv_tcp_serve

// Each reading advances the fake clock 50 us, so a fit slice "takes" 50 us per evaluation and the
// slice size adapts as on a board (and time budgets run out) without real time passing.
static uint64_t fake_now_us = 1000000u;
uint64_t clock_now_us(void) { return fake_now_us += 50u; }
uint64_t clock_cpu_us(void) { return fake_now_us; }
float clock_now_ms_f(void) { return (float)fake_now_us / 1000.0f; }
int clock_sleep_until_us(uint64_t t_us) {
    if (t_us > fake_now_us)
        fake_now_us = t_us;
    return 0;
}

#define FAIL(...)                                                                                  \
    do {                                                                                           \
        fprintf(stderr, "fuzz_board invariant: " __VA_ARGS__);                                     \
        fprintf(stderr, "\n");                                                                     \
        abort();                                                                                   \
    } while (0)

static const modbus_srv_handler handler = {app_read, app_write, app_rejected, NULL};

// What one turn's replies said, parsed from the peer's side of the socket.
typedef struct replies {
    unsigned answers, exceptions;
    int batch_n;        // N of a batch answered OK (-1 none)
    int command_ok;     // a write to the command block answered OK
    uint8_t exc[64];    // exception codes, in order
    uint16_t tid[64];   // TCP transaction ids of the answers, in order
    uint8_t fc[64];
} replies;

static uint16_t be16(const uint8_t *p) { return (uint16_t)(p[0] << 8 | p[1]); }

static void record(replies *r, uint16_t tid, const uint8_t *pdu, size_t n) {
    if (n < 1 || r->answers >= 64)
        return;
    unsigned i = r->answers++;
    r->tid[i] = tid;
    r->fc[i] = pdu[0] & 0x7F;
    r->exc[i] = 0;
    if (pdu[0] & 0x80) {
        r->exceptions++;
        r->exc[i] = n >= 2 ? pdu[1] : 0xFF;
        return;
    }
    if ((pdu[0] == 16 || pdu[0] == 6) && n >= 5) {
        uint16_t addr = be16(pdu + 1), q = be16(pdu + 3);
        if (pdu[0] == 16 && addr == REG_WINDOW_FIRST)
            r->batch_n = (q - 2) / 6;
        if (addr >= REG_CMD_FIRST && addr <= REG_CMD_LAST)
            r->command_ok = 1;
    }
}

// Reads every reply byte the server sent this turn and splits it into answers.
static void drain(int peer, int rtu, replies *r) {
    uint8_t buf[4096];
    ssize_t n = read(peer, buf, sizeof buf);
    size_t at = 0, len = n > 0 ? (size_t)n : 0;
    while (at < len) {
        if (rtu) { // one answer per turn on RTU: [unit][pdu...][crc 2]
            if (len - at >= 4)
                record(r, 0, buf + at + 1, len - at - 3);
            return;
        }
        if (len - at < 7)
            FAIL("truncated TCP reply");
        size_t l = be16(buf + at + 4);
        if (l < 2 || at + 6 + l > len)
            FAIL("TCP reply with a bad MBAP length %zu", l);
        record(r, be16(buf + at), buf + at + 7, l - 1);
        at += 6 + l;
    }
}

static uint16_t crc16(const uint8_t *p, size_t n) {
    uint16_t c = 0xFFFF;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int b = 0; b < 8; b++)
            c = (c & 1) ? (uint16_t)((c >> 1) ^ 0xA001) : (uint16_t)(c >> 1);
    }
    return c;
}

// The exception a read must get by the map alone (0: data), for the read oracle.
static int read_expected(uint16_t addr, uint16_t q) {
    if (q < 1 || q > 125)
        return 3;
    if ((uint32_t)addr + q > 65536u)
        return 2;
    const reg_block *b = regmap_block_of(addr);
    if (!b || (uint32_t)addr + q - 1u > b->last || b->access == REG_WO)
        return 2;
    return 0;
}

// TCP: the whole ADUs written so far that the server has not answered yet, for the read oracle.
typedef struct pending {
    uint8_t stream[8192];
    size_t len, parsed;
} pending;

static void check_reads(pending *pd, const replies *r) {
    for (unsigned i = 0; i < r->answers; i++) {
        // Find the next whole ADU in the stream; skip ones the server discarded (MBAP length disagreeing).
        while (pd->parsed + 7 <= pd->len) {
            const uint8_t *a = pd->stream + pd->parsed;
            size_t l = be16(a + 4);
            if (pd->parsed + 6 + l > pd->len)
                return;
            pd->parsed += 6 + l;
            if (be16(a) != r->tid[i] || (a[7] & 0x7F) != r->fc[i])
                continue;
            if ((a[7] == 3 || a[7] == 4) && l == 6) {
                int want = read_expected(be16(a + 8), be16(a + 10));
                if (want != r->exc[i])
                    FAIL("read at %u x %u answered %u, the map says %d", be16(a + 8), be16(a + 10), r->exc[i], want);
            }
            break;
        }
    }
}

static void check_turn(const app_counters *before, const replies *r) {
    app_counters now;
    app_snapshot(&now);
    for (unsigned i = 0; i < r->answers; i++) {
        uint8_t e = r->exc[i];
        if (e != 0 && e != 1 && e != 2 && e != 3 && e != 6)
            FAIL("exception %u is not in the map", e);
    }
    if (r->exceptions && r->answers == 1) { // ERROR_CODE is the last refusal's: check when unambiguous
        uint8_t e = r->exc[0];
        uint16_t c = now.error_code;
        int ok = (e == 1 && c == ERR_BAD_FUNCTION) || (e == 2 && c == ERR_BAD_ADDRESS) || (e == 6 && c == ERR_BUSY) ||
                 (e == 3 && c != ERR_NONE && c != ERR_BAD_FUNCTION && c != ERR_BAD_ADDRESS && c != ERR_BUSY &&
                  c != ERR_INTERNAL);
        if (!ok)
            FAIL("exception %u with ERROR_CODE %u", e, c);
    }
    if (now.points != before->points) {
        int by_batch = r->batch_n > 0 && now.points == before->points + (uint32_t)r->batch_n;
        int by_clear = r->command_ok && now.points == 0;
        if (!by_batch && !by_clear)
            FAIL("points %u -> %u without a batch or CLEAR answered", before->points, now.points);
    }
    if ((uint16_t)(now.requests - before->requests) != (uint16_t)r->answers)
        FAIL("REQUESTS +%u for %u answers", (uint16_t)(now.requests - before->requests), r->answers);
    if ((uint16_t)(now.exceptions - before->exceptions) != (uint16_t)r->exceptions)
        FAIL("EXCEPTIONS +%u for %u exception answers", (uint16_t)(now.exceptions - before->exceptions), r->exceptions);
}

static int setup(modbus_srv *s, int rtu, int fds[2]) {
    if (socketpair(AF_UNIX, SOCK_STREAM, 0, fds) != 0)
        return -1;
    fcntl(fds[1], F_SETFL, O_NONBLOCK);
    modbus_srv_init(s, &handler, rtu != 0);
    modbus_t *mb = rtu ? modbus_new_rtu("/dev/null", 19200, 'N', 8, 1) : modbus_new_tcp("127.0.0.1", 1502);
    if (!mb)
        return -1;
    if (rtu)
        modbus_set_slave(mb, 1);
    modbus_set_byte_timeout(mb, 0, 1000); // RTU: a partial frame costs 1 ms of fuzzing, not 60
    modbus_set_error_recovery(mb, MODBUS_ERROR_RECOVERY_NONE);
    modbus_set_socket(mb, fds[0]);
    s->mb = mb;
    s->client_fd[0] = fds[0];
    s->client_seen_us[0] = fake_now_us;
    return 0;
}

static void turn(modbus_srv *s, int peer, int rtu, pending *pd) {
    for (int k = 0; k < 4; k++) { // a chunk may hold several ADUs: a few passes
        app_counters before;
        app_snapshot(&before);
        replies r = {.batch_n = -1};
        fd_set set;
        FD_ZERO(&set);
        struct pollfd p = {.fd = s->client_fd[0], .events = POLLIN};
        if (s->client_fd[0] >= 0 && poll(&p, 1, 0) == 1) // as select would: never block in libmodbus
            FD_SET(s->client_fd[0], &set);
        modbus_srv_service(s, &set, fake_now_us);
        drain(peer, rtu, &r);
        check_turn(&before, &r);
        if (!rtu)
            check_reads(pd, &r);
        fake_now_us += 1000u;
        app_step(fake_now_us, 1000u, NULL);
        if (r.answers == 0)
            break;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static int once;
    if (!once) {
        log_setup("fuzz_board", LOG_LVL_ERROR);
        once = 1;
    }
    if (size < 1)
        return 0;
    app_params defaults;
    params_default(&defaults);
    app_io io = {{-1}, {-1}, {-1}, {-1}, {-1}};
    if (app_init(&defaults, &io, fake_now_us, 0x12345678u) != 0)
        abort();
    int rtu = data[0] & 1, fds[2];
    modbus_srv s;
    static pending pd;
    pd.len = pd.parsed = 0;
    if (setup(&s, rtu, fds) != 0)
        return 0;
    for (size_t at = 1; at < size && s.client_fd[0] >= 0;) {
        size_t n = data[at++];
        if (n > size - at)
            n = size - at;
        uint8_t frame[300];
        size_t fn = n;
        memcpy(frame, data + at, n);
        at += n;
        if (rtu && n > 0 && n + 2 <= sizeof frame) {
            uint16_t c = crc16(frame, n);
            frame[fn++] = (uint8_t)(c & 0xFF);
            frame[fn++] = (uint8_t)(c >> 8);
        }
        if (fn == 0 || write(fds[1], frame, fn) != (ssize_t)fn)
            break;
        if (!rtu && pd.len + fn <= sizeof pd.stream) {
            memcpy(pd.stream + pd.len, frame, fn);
            pd.len += fn;
        }
        turn(&s, fds[1], rtu, &pd);
    }
    for (int k = 0; k < 50 && app_fitting(); k++) { // let a started fit run on (slices, end, latch)
        fake_now_us += 1000u;
        app_step(fake_now_us, 1000u, NULL);
    }
    if (s.client_fd[0] >= 0)
        close(s.client_fd[0]);
    s.client_fd[0] = -1;
    close(fds[1]);
    modbus_free((modbus_t *)s.mb);
    return 0;
}
