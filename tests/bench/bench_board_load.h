// The load generator of bench_board: ONE thread driving every connection with ppoll, as wrk does, so
// the figures are the board's and not the generator's (16 client threads on a 2-core machine mostly
// measure the OS scheduler waking them). Each reader is a real Modbus/TCP client connection: it sends
// an FC03 read of the status block every LOAD_PERIOD_NS (phases staggered over the period, as PLCs
// poll independently), reads the whole reply, checks it (transaction id, MBAP, function code, byte
// count) and times send() to the reply's last byte on CLOCK_MONOTONIC. One more connection is the
// controller: whenever a reply shows the fit over, it writes START_FIT (with the CMD_SEQ handshake),
// so fits keep running. The last client may instead be silent (connected, never a request) or send
// half frames (an MBAP header and 2 PDU bytes, then nothing; reconnecting each time the board drops it).
#ifndef TESTS_BENCH_BENCH_BOARD_LOAD_H
#define TESTS_BENCH_BENCH_BOARD_LOAD_H

#include <arpa/inet.h>   // inet_pton, htons
#include <netinet/in.h>  // sockaddr_in
#include <netinet/tcp.h> // TCP_NODELAY
#include <poll.h>        // ppoll (_GNU_SOURCE)
#include <stdbool.h>     // bool
#include <stdint.h>      // uint8_t
#include <stdio.h>       // snprintf
#include <string.h>      // memcpy
#include <sys/socket.h>  // socket, connect
#include <time.h>        // clock_gettime
#include <unistd.h>      // read, write
#include "board/regmap.h" // REG_STATUS_FIRST, STATE_FITTING, CMD_START_FIT

#define LOAD_CLIENTS 16
#define LOAD_PERIOD_NS 2000000LL     // each reader's poll period: 16 readers = 8,000 requests/s
#define LOAD_TIMEOUT_NS 1000000000LL // a reply later than this is an error
#define LOAD_SAMPLES_MAX 200000u     // answer times kept per phase (8,000/s for 10 s = 80,000)
#define LOAD_BUF 300                 // > the largest reply (9 + 2 x 44 bytes)

typedef enum load_role { LOAD_READER, LOAD_SILENT, LOAD_HALF_FRAMES, LOAD_CONTROLLER } load_role;

typedef struct load_conn {
    load_role role;
    int fd;
    uint16_t tid;       // transaction id of the request in flight
    bool outstanding;
    int64_t next_ns;    // reader: when the next request is due
    int64_t sent_ns;
    uint8_t buf[LOAD_BUF];
    size_t have;
} load_conn;

typedef struct load_result {
    unsigned answers, errors, fitting_n, starts, half_frames;
    double *ms;              // answer times (ms) of the answers that said FITTING; caller's, LOAD_SAMPLES_MAX
    char first_error[160];
} load_result;

typedef struct load_gen {
    load_conn c[LOAD_CLIENTS + 1]; // the last one is the controller
    int port;
    int64_t started_ns;      // the controller's last START was answered then: older replies are stale
    bool start_wanted;
    uint16_t ack_seq;        // CMD_ACK_SEQ as the reply that wanted the START said
    load_result *r;
} load_gen;

static inline int64_t load_now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static inline void load_error(load_gen *g, const char *what, int i) {
    g->r->errors++;
    if (!g->r->first_error[0])
        snprintf(g->r->first_error, sizeof g->r->first_error, "connection %d: %s", i, what);
}

// A blocking connect (loopback: immediate); reads follow ppoll's POLLIN, so none blocks. -1 on failure.
static inline int load_connect(int port) {
    int s = socket(AF_INET, SOCK_STREAM, 0);
    struct sockaddr_in a = {.sin_family = AF_INET, .sin_port = htons((uint16_t)port)};
    inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    int one = 1; // as libmodbus: each request leaves at once
    if (s < 0 || setsockopt(s, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one) != 0 ||
        connect(s, (struct sockaddr *)&a, sizeof a) != 0) {
        if (s >= 0)
            close(s);
        return -1;
    }
    return s;
}

static inline bool load_send(load_conn *c, const uint8_t *adu, size_t n) {
    c->sent_ns = load_now_ns();
    c->outstanding = true;
    c->have = 0;
    return write(c->fd, adu, n) == (ssize_t)n;
}

// FC03 of the whole status block, or (controller) FC16 CMD_CODE = START_FIT, CMD_SEQ = ack + 1.
static inline bool load_request(load_conn *c, uint16_t ack_seq) {
    c->tid++;
    uint8_t q[17] = {(uint8_t)(c->tid >> 8), (uint8_t)c->tid, 0, 0, 0, 6, 1, 3, REG_STATUS_FIRST >> 8,
                     REG_STATUS_FIRST & 0xFF, 0, REG_STATUS_COUNT};
    if (c->role != LOAD_CONTROLLER)
        return load_send(c, q, 12);
    uint16_t seq = (uint16_t)(ack_seq + 1u);
    const uint8_t w[] = {0, 11, 1, 16, REG_CMD_CODE >> 8, REG_CMD_CODE & 0xFF, 0, 2, 4, 0, CMD_START_FIT,
                         (uint8_t)(seq >> 8), (uint8_t)seq};
    memcpy(q + 4, w, sizeof w);
    return load_send(c, q, sizeof q);
}

// The half-frame client: connect and send 9 of a request's 12 bytes; the board drops it after its
// partial-request timeout (the read then ends) and it comes back.
static inline void load_half_frame(load_gen *g, load_conn *c) {
    static const uint8_t half[] = {0, 1, 0, 0, 0, 6, 1, 3, 0};
    if (c->fd >= 0)
        close(c->fd);
    c->fd = load_connect(g->port);
    if (c->fd >= 0 && write(c->fd, half, sizeof half) == (ssize_t)sizeof half)
        g->r->half_frames++;
}

// A whole reply in c->buf (its length from the MBAP): checks it and does what it says.
static inline void load_reply(load_gen *g, int i, int64_t t_ns) {
    load_conn *c = &g->c[i];
    const uint8_t *b = c->buf;
    uint16_t tid = (uint16_t)(b[0] << 8 | b[1]);
    c->outstanding = false;
    if (c->role == LOAD_CONTROLLER) {
        if (tid != c->tid || b[7] != 16)
            load_error(g, "START_FIT refused or garbled", i);
        g->r->starts++;
        g->started_ns = t_ns;
        g->start_wanted = false;
        return;
    }
    if (tid != c->tid || b[2] || b[3] || b[5] != 3 + 2 * REG_STATUS_COUNT || b[7] != 3 || b[8] != 2 * REG_STATUS_COUNT) {
        load_error(g, "reply does not answer the FC03 request", i);
        return;
    }
    g->r->answers++;
    uint16_t state = (uint16_t)(b[9] << 8 | b[10]);
    if (state == STATE_FITTING && g->r->fitting_n < LOAD_SAMPLES_MAX)
        g->r->ms[g->r->fitting_n++] = (double)(t_ns - c->sent_ns) / 1e6;
    if (state != STATE_FITTING && c->sent_ns > g->started_ns && !g->c[LOAD_CLIENTS].outstanding) {
        g->start_wanted = true;
        g->ack_seq = (uint16_t)(b[9 + 2 * (REG_CMD_ACK_SEQ - REG_STATE)] << 8 | b[10 + 2 * (REG_CMD_ACK_SEQ - REG_STATE)]);
    }
}

static inline void load_readable(load_gen *g, int i) {
    load_conn *c = &g->c[i];
    ssize_t n = read(c->fd, c->buf + c->have, sizeof c->buf - c->have);
    int64_t t = load_now_ns();
    if (c->role == LOAD_HALF_FRAMES) { // dropped by the board (0) or anything else: come back
        load_half_frame(g, c);
        return;
    }
    if (n <= 0 || !c->outstanding) { // the connection is lost for the phase: no reconnect storm
        load_error(g, n <= 0 ? "connection closed by the board" : "bytes nobody asked for", i);
        close(c->fd);
        c->fd = -1;
        c->outstanding = false;
        return;
    }
    c->have += (size_t)n;
    if (c->have >= 6 && c->have >= 6u + (size_t)(c->buf[4] << 8 | c->buf[5]))
        load_reply(g, i, t);
}

// Sends what is due; returns the time of the next thing due (ns).
static inline int64_t load_due(load_gen *g, int64_t now) {
    int64_t next = now + LOAD_PERIOD_NS;
    for (int i = 0; i < LOAD_CLIENTS; i++) {
        load_conn *c = &g->c[i];
        if (c->role != LOAD_READER || c->fd < 0)
            continue;
        if (c->outstanding && now - c->sent_ns > LOAD_TIMEOUT_NS) {
            load_error(g, "no reply within 1 s", i);
            c->outstanding = false;
        }
        if (!c->outstanding && now >= c->next_ns) {
            if (!load_request(c, 0))
                load_error(g, "send failed", i);
            c->next_ns += LOAD_PERIOD_NS;
            if (c->next_ns <= now) // fell behind (a late reply): skip whole periods, keeping its own phase,
                c->next_ns += ((now - c->next_ns) / LOAD_PERIOD_NS + 1) * LOAD_PERIOD_NS; // so no bursts form
        }
        if (!c->outstanding && c->next_ns < next)
            next = c->next_ns;
    }
    load_conn *ctl = &g->c[LOAD_CLIENTS];
    if (g->start_wanted && !ctl->outstanding && !load_request(ctl, g->ack_seq))
        load_error(g, "START_FIT send failed", LOAD_CLIENTS);
    return next;
}

static inline void load_setup(load_gen *g, int port, load_role last, load_result *r) {
    memset(g, 0, sizeof *g);
    g->port = port;
    g->r = r;
    g->start_wanted = true; // the first START: nothing has been read yet
    int64_t t0 = load_now_ns();
    for (int i = 0; i <= LOAD_CLIENTS; i++) {
        load_conn *c = &g->c[i];
        c->role = i == LOAD_CLIENTS ? LOAD_CONTROLLER : i == LOAD_CLIENTS - 1 ? last : LOAD_READER;
        c->fd = -1;
        c->next_ns = t0 + LOAD_PERIOD_NS * i / LOAD_CLIENTS; // staggered over the period
        if (c->role == LOAD_HALF_FRAMES)
            load_half_frame(g, c);
        else
            c->fd = load_connect(port);
        if (c->fd < 0)
            load_error(g, "connect failed", i);
    }
}

// Runs the load for `seconds` against the board on 127.0.0.1:port; the last client plays `last`.
static inline void load_run(int port, load_role last, double seconds, load_result *r) {
    static load_gen g;
    load_setup(&g, port, last, r);
    int64_t end = load_now_ns() + (int64_t)(seconds * 1e9);
    struct pollfd p[LOAD_CLIENTS + 1];
    int idx[LOAD_CLIENTS + 1];
    for (int64_t now = load_now_ns(); now < end; now = load_now_ns()) {
        int64_t next = load_due(&g, now);
        nfds_t n = 0;
        for (int i = 0; i <= LOAD_CLIENTS; i++)
            if (g.c[i].fd >= 0) {
                p[n] = (struct pollfd){.fd = g.c[i].fd, .events = POLLIN};
                idx[n++] = i;
            }
        int64_t wait = next - load_now_ns();
        struct timespec ts = {0, wait > 0 ? (long)wait : 0};
        if (ppoll(p, n, &ts, NULL) <= 0)
            continue;
        for (nfds_t k = 0; k < n; k++)
            if (p[k].revents)
                load_readable(&g, idx[k]);
    }
    for (int i = 0; i <= LOAD_CLIENTS; i++)
        if (g.c[i].fd >= 0)
            close(g.c[i].fd);
}

#endif
