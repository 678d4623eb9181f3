// The transport-independent half of hal/modbus_srv.h: pre-parsing requests, answering through the
// caller's callbacks with libmodbus building the frames, and the select/service/drop loop.
// libmodbus 3.1.6 has no per-request callback, so a request is answered by pointing a one-off
// modbus_mapping_t window at exactly the registers the request names (filled by the read callback,
// or already validated and applied by the write callback) and letting modbus_reply frame it.
#include <errno.h>            // errno
#include <string.h>           // memset
#include <sys/socket.h>       // accept, setsockopt, SO_TIMESTAMPNS
#include <unistd.h>           // close
#include <modbus.h>           // modbus_receive, modbus_reply, modbus_reply_exception
#include "hal/log.h"             // log_debug
#include "hal/modbus_srv_priv.h" // modbus_srv_answer, modbus_srv_init

void modbus_srv_init(modbus_srv *s, const modbus_srv_handler *h, bool rtu) {
    memset(s, 0, sizeof *s);
    s->rtu = rtu;
    s->listen_fd = -1;
    for (unsigned i = 0; i < MODBUS_SRV_CLIENTS_MAX; i++)
        s->client_fd[i] = -1;
    s->handler = *h;
    s->idle_ms = MODBUS_SRV_IDLE_MS_DEFAULT;
    s->frame_ms = MODBUS_SRV_FRAME_MS_DEFAULT;
    s->clients_max = MODBUS_SRV_CLIENTS_DEFAULT;
}

static uint16_t be16(const uint8_t *p) { return (uint16_t)((p[0] << 8) | p[1]); }

static int answer_refused(modbus_srv *s, const uint8_t *q, int fc, uint16_t addr, int code);

static int answer_exception(modbus_srv *s, const uint8_t *q, int code) {
    s->stats.requests++;
    s->stats.exceptions++;
    return modbus_reply_exception((modbus_t *)s->mb, q, (unsigned)code) < 0 ? -1 : 1;
}

// A refusal decided here, not by the callbacks: tell the caller so its error registers show it.
static int answer_refused(modbus_srv *s, const uint8_t *q, int fc, uint16_t addr, int code) {
    if (s->handler.rejected)
        s->handler.rejected(s->handler.ctx, fc, addr, code);
    return answer_exception(s, q, code);
}

static int answer_window(modbus_srv *s, const uint8_t *q, int len, int fc, uint16_t addr, uint16_t n,
                         uint16_t *regs) {
    modbus_mapping_t win;
    memset(&win, 0, sizeof win);
    if (fc == 4) {
        win.start_input_registers = addr;
        win.nb_input_registers = n;
        win.tab_input_registers = regs;
    } else {
        win.start_registers = addr;
        win.nb_registers = n;
        win.tab_registers = regs;
    }
    s->stats.requests++;
    return modbus_reply((modbus_t *)s->mb, q, len, &win) < 0 ? -1 : 1;
}

int modbus_srv_answer(modbus_srv *s, const uint8_t *q, int len) {
    static uint16_t regs[MODBUS_MAX_READ_REGISTERS];
    modbus_t *mb = (modbus_t *)s->mb;
    int hl = modbus_get_header_length(mb);
    if (len < hl + 1)
        return -1;
    if (!s->rtu && (q[2] != 0 || q[3] != 0))
        return -1; // MBAP protocol id must be 0: this peer does not speak Modbus TCP
    if (s->rtu && q[0] == 0) {
        s->stats.ignored++; // broadcast: a reply is forbidden, and executing unseen writes is unsafe
        return 0;
    }
    int fc = q[hl];
    if (fc >= 0x80) {
        // Codes 128..255 are exception replies, never requests; libmodbus would answer one with
        // function code fc + 0x80 wrapped to a normal-looking code (found by tests/fuzz/fuzz_board.c).
        s->stats.ignored++;
        return 0;
    }
    if (fc != 3 && fc != 4 && fc != 6 && fc != 16)
        return answer_refused(s, q, fc, 0, MODBUS_SRV_ILLEGAL_FUNCTION);
    if (len < hl + 5)
        return -1;
    uint16_t addr = be16(q + hl + 1);
    uint16_t n = be16(q + hl + 3); // FC06: the value
    int rc;
    if (fc == 3 || fc == 4) {
        if (n < 1 || n > MODBUS_MAX_READ_REGISTERS)
            return answer_refused(s, q, fc, addr, MODBUS_SRV_ILLEGAL_VALUE);
        if ((uint32_t)addr + n > 65536u)
            return answer_refused(s, q, fc, addr, MODBUS_SRV_ILLEGAL_ADDRESS);
        rc = s->handler.read(s->handler.ctx, fc, addr, n, regs);
        if (rc != MODBUS_SRV_OK)
            return answer_exception(s, q, rc);
        return answer_window(s, q, len, fc, addr, n, regs);
    }
    if (fc == 6) {
        regs[0] = n;
        rc = s->handler.write(s->handler.ctx, fc, addr, 1, regs);
        if (rc != MODBUS_SRV_OK)
            return answer_exception(s, q, rc);
        return answer_window(s, q, len, fc, addr, 1, regs);
    }
    // FC16: quantity, byte count, values; libmodbus has read exactly byte-count bytes after them.
    if (len < hl + 6)
        return -1;
    int bytes = q[hl + 5];
    if (n < 1 || n > MODBUS_MAX_WRITE_REGISTERS || bytes != 2 * n)
        return answer_refused(s, q, fc, addr, MODBUS_SRV_ILLEGAL_VALUE);
    if (len < hl + 6 + bytes)
        return -1;
    if ((uint32_t)addr + n > 65536u)
        return answer_refused(s, q, fc, addr, MODBUS_SRV_ILLEGAL_ADDRESS);
    for (uint16_t i = 0; i < n; i++)
        regs[i] = be16(q + hl + 6 + 2 * i);
    rc = s->handler.write(s->handler.ctx, fc, addr, n, regs);
    if (rc != MODBUS_SRV_OK)
        return answer_exception(s, q, rc);
    return answer_window(s, q, len, fc, addr, n, regs);
}

int modbus_srv_fds(const modbus_srv *s, fd_set *set, int max_fd) {
    if (s->listen_fd >= 0) {
        FD_SET(s->listen_fd, set);
        if (s->listen_fd > max_fd)
            max_fd = s->listen_fd;
    }
    for (unsigned i = 0; i < MODBUS_SRV_CLIENTS_MAX; i++) {
        int fd = s->client_fd[i];
        if (fd < 0 || s->partial_since_us[i] != 0)
            continue;
        FD_SET(fd, set);
        if (fd > max_fd)
            max_fd = fd;
    }
    return max_fd;
}

void modbus_srv_client_drop(modbus_srv *s, unsigned i, const char *why) {
    log_info("modbus: client %u dropped (%s)", i, why);
    close(s->client_fd[i]);
    s->client_fd[i] = -1;
    s->partial_since_us[i] = 0;
    s->stats.dropped++;
}

static unsigned slots_in_use(const modbus_srv *s) {
    unsigned n = 0;
    for (unsigned i = 0; i < MODBUS_SRV_CLIENTS_MAX; i++)
        n += s->client_fd[i] >= 0;
    return n;
}

// A connection over clients_max is closed at once; the log says so at most once a second (with the
// count since), so a client retrying in a loop cannot flood it.
static void refuse_connection(modbus_srv *s, int fd, uint64_t now_us) {
    close(fd);
    s->stats.refused++;
    s->refused_unlogged++;
    if (s->refused_log_us != 0 && now_us - s->refused_log_us < 1000000u)
        return;
    log_warn("modbus: %u connection(s) refused: %u clients already connected (clients_max)", s->refused_unlogged,
             s->clients_max);
    s->refused_log_us = now_us ? now_us : 1u;
    s->refused_unlogged = 0;
}

static void tcp_accept(modbus_srv *s, uint64_t now_us) {
    int fd = accept(s->listen_fd, NULL, NULL);
    if (fd < 0)
        return; // the peer gave up between select and accept: nothing to do
    unsigned max = s->clients_max < MODBUS_SRV_CLIENTS_MAX ? s->clients_max : MODBUS_SRV_CLIENTS_MAX;
    if (slots_in_use(s) >= max) {
        refuse_connection(s, fd, now_us);
        return;
    }
    for (unsigned i = 0; i < MODBUS_SRV_CLIENTS_MAX; i++) {
        if (s->client_fd[i] >= 0)
            continue;
        int one = 1; // receive timestamps for stats.latency; without them answers go untimed
        (void)setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
        s->client_fd[i] = fd;
        s->client_seen_us[i] = now_us;
        s->partial_since_us[i] = 0;
        s->stats.accepted++;
        log_info("modbus: client %u connected", i);
        return;
    }
}

static int rtu_serve(modbus_srv *s, unsigned i, uint64_t now_us) {
    uint8_t q[MODBUS_SRV_FRAME_MAX];
    modbus_t *mb = (modbus_t *)s->mb;
    modbus_set_socket(mb, s->client_fd[i]);
    int len = modbus_receive(mb, q);
    if (len == 0) {
        s->stats.ignored++; // a frame for another unit
        return 0;
    }
    if (len < 0) {
        log_debug("modbus: rtu frame discarded: %s", modbus_strerror(errno));
        modbus_flush(mb);
        return 0;
    }
    s->client_seen_us[i] = now_us;
    return modbus_srv_answer(s, q, len) > 0 ? 1 : 0;
}

int modbus_srv_service(modbus_srv *s, const fd_set *readable, uint64_t now_us) {
    int answered = 0;
    for (unsigned i = 0; i < MODBUS_SRV_CLIENTS_MAX; i++) {
        if (s->client_fd[i] < 0)
            continue;
        if (s->rtu) {
            if (FD_ISSET(s->client_fd[i], readable))
                answered += rtu_serve(s, i, now_us);
        } else if (s->partial_since_us[i] != 0 || FD_ISSET(s->client_fd[i], readable)) {
            answered += modbus_srv_tcp_serve(s, i, now_us);
        } else if (s->idle_ms && now_us - s->client_seen_us[i] > (uint64_t)s->idle_ms * 1000u) {
            modbus_srv_client_drop(s, i, "idle");
        }
    }
    if (s->listen_fd >= 0 && FD_ISSET(s->listen_fd, readable))
        tcp_accept(s, now_us);
    return answered;
}

int modbus_srv_poll(modbus_srv *s, uint32_t timeout_us, uint64_t now_us) {
    fd_set set;
    FD_ZERO(&set);
    int max_fd = modbus_srv_fds(s, &set, -1);
    if (modbus_srv_waiting(s) && timeout_us > 1000u)
        timeout_us = 1000u; // a partial ADU is peeked, not selected on
    struct timeval tv = {.tv_sec = (time_t)(timeout_us / 1000000u), .tv_usec = (suseconds_t)(timeout_us % 1000000u)};
    int rc = select(max_fd + 1, &set, NULL, NULL, &tv);
    if (rc < 0)
        return -errno;
    if (rc == 0)
        FD_ZERO(&set);
    return modbus_srv_service(s, &set, now_us);
}

bool modbus_srv_readable(const modbus_srv *s) {
    fd_set set;
    FD_ZERO(&set);
    int max_fd = modbus_srv_fds(s, &set, -1);
    struct timeval now = {0, 0}; // a look, never a wait
    return max_fd >= 0 && select(max_fd + 1, &set, NULL, NULL, &now) > 0;
}

bool modbus_srv_waiting(const modbus_srv *s) {
    for (unsigned i = 0; i < MODBUS_SRV_CLIENTS_MAX; i++)
        if (s->client_fd[i] >= 0 && s->partial_since_us[i] != 0)
            return true;
    return false;
}

unsigned modbus_srv_clients(const modbus_srv *s) { return slots_in_use(s); }

void modbus_srv_close(modbus_srv *s) {
    if (!s || !s->mb)
        return; // zeroed, or already closed: the open functions release everything on failure
    for (unsigned i = 0; i < MODBUS_SRV_CLIENTS_MAX; i++) {
        if (s->client_fd[i] >= 0 && !s->rtu)
            close(s->client_fd[i]);
        s->client_fd[i] = -1;
    }
    if (s->listen_fd >= 0)
        close(s->listen_fd);
    s->listen_fd = -1;
    if (s->mb) {
        if (s->rtu)
            modbus_close((modbus_t *)s->mb);
        modbus_free((modbus_t *)s->mb);
    }
    s->mb = NULL;
}
