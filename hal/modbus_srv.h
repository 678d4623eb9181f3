// The board's Modbus server transport: TCP (one listening socket, several clients) or RTU (one serial
// line), served from the caller's single loop. The server never owns a register image: every request
// is pre-parsed here and handed to the caller's read/write callbacks, which answer with data or with a
// Modbus exception code, so bad requests are refused before anything is stored.
//
// Function codes served: 03 and 04 (read holding / input registers, both answered by `read`), 06 and
// 16 (write single / multiple registers, answered by `write`). Anything else gets exception 01, except
// codes 128..255 (the exception replies' own codes), which are ignored unanswered.
// Quantities outside 1..125 (reads) or 1..123 (FC16), or an FC16 byte count that is not 2 x quantity,
// get exception 03 without reaching the callbacks. On RTU, frames for other unit ids are ignored and a
// broadcast (unit 0) executes nothing and gets no reply. On TCP the unit id is not checked (a TCP
// server is addressed by its socket; gateways pass 0xFF or 1).
//
// Robustness (TCP): a request is read only once its whole ADU is in the socket buffer (the MBAP header
// is peeked and its length awaited), so a client that stalls mid-frame delays nobody; its partial ADU
// is dropped with the client after frame_ms. An ADU whose MBAP length disagrees with its PDU (as
// libmodbus frames that function code) is discarded without a reply, as the Modbus/TCP spec says; a
// length outside 2..254 or a protocol id other than 0 closes the connection (the stream cannot be
// re-framed). A client idle for longer than idle_ms is dropped. More than clients_max clients at once
// are accepted and closed at once, logged at most once a second. RTU frames are read by libmodbus with
// its byte timeout. The server never uses libmodbus's link recovery (it would reconnect a server socket).
#ifndef HAL_MODBUS_SRV_H
#define HAL_MODBUS_SRV_H

#include <stdbool.h>    // bool
#include <stddef.h>     // size_t
#include <stdint.h>     // uint16_t
#include <sys/select.h> // fd_set

#define MODBUS_SRV_CLIENTS_MAX 64     // client slots compiled in; clients_max (run time) uses up to this
#define MODBUS_SRV_CLIENTS_DEFAULT 16 // clients_max after open
#define MODBUS_SRV_IDLE_MS_DEFAULT 60000u
#define MODBUS_SRV_FRAME_MS_DEFAULT 1000u
#define MODBUS_SRV_FRAME_MAX 260 // MODBUS_TCP_MAX_ADU_LENGTH, the larger of the two transports
#define MODBUS_SRV_READ_MAX 125  // registers per read (MODBUS_MAX_READ_REGISTERS)
#define MODBUS_SRV_WRITE_MAX 123 // registers per FC16 write (MODBUS_MAX_WRITE_REGISTERS)

// Modbus exception codes the callbacks may return.
enum modbus_srv_exception {
    MODBUS_SRV_OK = 0,
    MODBUS_SRV_ILLEGAL_FUNCTION = 1,
    MODBUS_SRV_ILLEGAL_ADDRESS = 2,
    MODBUS_SRV_ILLEGAL_VALUE = 3,
    MODBUS_SRV_DEVICE_FAILURE = 4,
    MODBUS_SRV_DEVICE_BUSY = 6,
};

typedef struct modbus_srv_handler {
    // Fills out[0..n) with registers addr..addr+n-1 (fc 3 holding or 4 input).
    // Returns MODBUS_SRV_OK or an exception code; out is ignored when an exception is returned.
    int (*read)(void *ctx, int fc, uint16_t addr, uint16_t n, uint16_t *out);
    // Applies values[0..n) to addr..addr+n-1 (fc 6 with n = 1, or fc 16). Must validate everything
    // before changing anything: an exception must leave the caller's state as it was.
    // Returns MODBUS_SRV_OK or an exception code.
    int (*write)(void *ctx, int fc, uint16_t addr, uint16_t n, const uint16_t *values);
    // Optional (may be NULL): told about a request the transport refused itself (unsupported function
    // code: exception 01; bad quantity or byte count: 03), so the caller can set its error registers.
    void (*rejected)(void *ctx, int fc, uint16_t addr, int exception);
    void *ctx;
} modbus_srv_handler;

// Answer times on TCP: from the kernel's receipt of a request's last byte (SO_TIMESTAMPNS) to its reply
// handed to the kernel, in buckets of MODBUS_SRV_LATENCY_BUCKET_US (the last one holds everything
// beyond): what the board itself adds to an answer, the client's own scheduling not included.
#define MODBUS_SRV_LATENCY_BUCKET_US 25u
#define MODBUS_SRV_LATENCY_BUCKETS 400u // 10 ms at 25 us
typedef struct modbus_srv_latency {
    uint32_t n;       // answers timed (those whose request carried a receive timestamp)
    uint32_t max_us;  // the longest
    uint64_t sum_us;
    uint32_t bucket[MODBUS_SRV_LATENCY_BUCKETS];
} modbus_srv_latency;

typedef struct modbus_srv_stats {
    uint32_t requests;    // frames answered (with data or an exception)
    uint32_t exceptions;  // of which answered with an exception
    uint32_t accepted;    // TCP connections accepted
    uint32_t dropped;     // TCP clients dropped (closed by peer, half frame, idle, protocol error)
    uint32_t refused;     // TCP connections closed at once because clients_max were connected
    uint32_t discarded;   // TCP ADUs dropped unanswered: MBAP length disagreeing with the PDU
    uint32_t ignored;     // RTU frames for other units or broadcasts
    modbus_srv_latency latency; // TCP answer times
} modbus_srv_stats;

typedef struct modbus_srv {
    void *mb;                                 // the libmodbus context (modbus_t *), owned
    bool rtu;
    int listen_fd;                            // TCP only, -1 otherwise
    int client_fd[MODBUS_SRV_CLIENTS_MAX];    // TCP clients, -1 for a free slot; RTU uses slot 0
    uint64_t client_seen_us[MODBUS_SRV_CLIENTS_MAX];
    uint64_t partial_since_us[MODBUS_SRV_CLIENTS_MAX]; // TCP: a partial ADU waits since then (0: none)
    uint16_t port;                            // TCP: the bound port (the real one when 0 was asked)
    uint8_t unit;                             // RTU unit id served
    uint32_t idle_ms;                         // drop TCP clients silent this long (0: never)
    uint32_t frame_ms;                        // drop a TCP client whose ADU stays partial this long
    unsigned clients_max;                     // TCP clients served at once, 1..MODBUS_SRV_CLIENTS_MAX
    uint64_t refused_log_us;                  // when the last "connection refused" line was logged
    uint32_t refused_unlogged;                // refusals since then
    modbus_srv_handler handler;
    modbus_srv_stats stats;
} modbus_srv;

// Listens on host:port for Modbus TCP. host is a dotted IPv4 address, "localhost" or "0.0.0.0"/"*"
// (every interface); port 0 picks a free port, reported in s->port.
// @retval 0        listening
// @retval -EINVAL  NULL argument or a host that is not an IPv4 address
// @retval -errno   socket/bind/listen failed (e.g. -EADDRINUSE); err says which call and why
// @retval -ENOMEM  libmodbus could not allocate its context
int modbus_srv_open_tcp(modbus_srv *s, const char *host, uint16_t port, const modbus_srv_handler *h,
                        char *err, size_t err_size);

// Serves Modbus RTU as unit `unit` (1..247) on a serial device at baud, 8N1.
// @retval 0        the device is open
// @retval -EINVAL  NULL argument, unit outside 1..247, or a baud rate libmodbus refuses
// @retval -errno   the device could not be opened (e.g. -ENOENT); err names it
int modbus_srv_open_rtu(modbus_srv *s, const char *device, uint32_t baud, uint8_t unit,
                        const modbus_srv_handler *h, char *err, size_t err_size);

// Adds the server's descriptors to set; returns the highest descriptor in set (max_fd if none higher).
// A TCP client with a partial ADU is left out (its bytes are already readable: it is peeked on every
// modbus_srv_service call instead), so a caller that waits must wake at least every few milliseconds
// while modbus_srv_waiting() says so.
int modbus_srv_fds(const modbus_srv *s, fd_set *set, int max_fd);

// Serves every descriptor of the server that is readable in `readable` (accepts, requests, drops),
// and drops idle clients as of now_us. Each readable client costs at most one request.
// @retval >= 0  requests answered
int modbus_srv_service(modbus_srv *s, const fd_set *readable, uint64_t now_us);

// Convenience for loops with nothing else to wait on: select over the server's descriptors for at
// most timeout_us, then service them.
// @retval >= 0     requests answered
// @retval -errno   select failed (-EINTR when a signal arrived: just call again)
int modbus_srv_poll(modbus_srv *s, uint32_t timeout_us, uint64_t now_us);

// True when a descriptor modbus_srv_fds would add is readable now (a request, a connection or a
// close waits): one poll() without waiting, so a long computation can yield to the bus as soon as a
// client needs it. False on a poll error (the next loop turn's select reports it).
bool modbus_srv_readable(const modbus_srv *s);

// The answer time (us) of rank q x n (rounded) among the n timed answers, q in 0..1: the upper edge
// of its bucket, never above max_us (and max_us for q = 1 or in the open last bucket); 0 when none
// was timed.
uint32_t modbus_srv_latency_us(const modbus_srv_latency *l, double q);

// True when a TCP client has a partial ADU pending (see modbus_srv_fds).
bool modbus_srv_waiting(const modbus_srv *s);

// Number of TCP clients connected now (1 for an open RTU line).
unsigned modbus_srv_clients(const modbus_srv *s);

// Closes every descriptor and frees the libmodbus context. Safe on a zeroed or closed server.
void modbus_srv_close(modbus_srv *s);

#endif
