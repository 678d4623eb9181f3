// hal/modbus_srv.h over TCP: our own listening socket (so "localhost", port 0 and the bound port are
// handled the same way everywhere) and one libmodbus TCP context that serves each client in turn
// through modbus_set_socket.
#include <arpa/inet.h>        // inet_pton, htons
#include <errno.h>            // errno
#include <fcntl.h>            // fcntl, FD_CLOEXEC
#include <netinet/in.h>       // sockaddr_in
#include <stdio.h>            // snprintf
#include <string.h>           // strcmp, strerror
#include <sys/socket.h>       // socket, bind, listen, getsockname, recvmsg, CMSG_FIRSTHDR
#include <time.h>             // clock_gettime, CLOCK_REALTIME
#include <unistd.h>           // close
#include <modbus.h>           // modbus_new_tcp, modbus_set_byte_timeout
#include "hal/log.h"             // log_debug
#include "hal/modbus_srv_priv.h" // modbus_srv_init, MODBUS_SRV_BYTE_TIMEOUT_US

#define MBAP_HEADER 7u      // transaction id, protocol id, length, unit id
#define MBAP_LENGTH_MIN 2u  // unit id + function code
#define MBAP_LENGTH_MAX (MODBUS_SRV_FRAME_MAX - 6u)

static int fail_errno(int fd, const char *what, const char *host, uint16_t port, char *err, size_t n) {
    int e = errno;
    snprintf(err, n, "cannot %s %s:%u: %s", what, host, (unsigned)port, strerror(e));
    if (fd >= 0)
        close(fd);
    return -e;
}

int modbus_srv_open_tcp(modbus_srv *s, const char *host, uint16_t port, const modbus_srv_handler *h,
                        char *err, size_t err_size) {
    if (!s || !host || !h || !h->read || !h->write) {
        snprintf(err, err_size, "modbus tcp: missing argument");
        return -EINVAL;
    }
    modbus_srv_init(s, h, false);
    struct sockaddr_in addr;
    memset(&addr, 0, sizeof addr);
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    const char *ip = host;
    if (strcmp(host, "localhost") == 0)
        ip = "127.0.0.1";
    else if (strcmp(host, "*") == 0 || host[0] == '\0')
        ip = "0.0.0.0";
    if (inet_pton(AF_INET, ip, &addr.sin_addr) != 1) {
        snprintf(err, err_size, "modbus tcp: '%s' is not an IPv4 address (use e.g. 127.0.0.1 or 0.0.0.0)", host);
        return -EINVAL;
    }
    int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
        return fail_errno(-1, "create a socket for", host, port, err, err_size);
    int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one); // restart without TIME_WAIT delays
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0)
        return fail_errno(fd, "bind", host, port, err, err_size);
    if (listen(fd, MODBUS_SRV_CLIENTS_DEFAULT) != 0)
        return fail_errno(fd, "listen on", host, port, err, err_size);
    socklen_t alen = sizeof addr;
    if (getsockname(fd, (struct sockaddr *)&addr, &alen) != 0)
        return fail_errno(fd, "read the bound address of", host, port, err, err_size);
    // The context only frames requests and replies on sockets handed to it; it never connects.
    modbus_t *mb = modbus_new_tcp(ip, (int)ntohs(addr.sin_port));
    if (!mb) {
        close(fd);
        snprintf(err, err_size, "modbus tcp: cannot create the libmodbus context: %s", modbus_strerror(errno));
        return -ENOMEM;
    }
    modbus_set_byte_timeout(mb, 0, MODBUS_SRV_BYTE_TIMEOUT_US);
    modbus_set_error_recovery(mb, MODBUS_ERROR_RECOVERY_NONE);
    s->mb = mb;
    s->listen_fd = fd;
    s->port = ntohs(addr.sin_port);
    return 0;
}

// The PDU length libmodbus's framing reads for this function code (src/modbus.c, 3.1.6:
// compute_meta_length_after_function + compute_data_length_after_meta), or 0 when the bytes buffered
// do not reach the byte count it needs.
static unsigned libmodbus_pdu_length(const uint8_t *pdu, unsigned have) {
    switch (pdu[0]) {
    case 0: case 1: case 2: case 3: case 4: case 5: case 6: return 5u; // "function <= 6"
    case 15: case 16: return have >= 6u ? 6u + pdu[5] : 0u;
    case 22: return 7u;
    case 23: return have >= 10u ? 10u + pdu[9] : 0u;
    default: return 1u; // libmodbus reads the function code alone and the handler answers 01
    }
}

static int tcp_partial(modbus_srv *s, unsigned i, uint64_t now_us) {
    if (s->partial_since_us[i] == 0) {
        s->partial_since_us[i] = now_us ? now_us : 1u;
        return 0;
    }
    if (now_us - s->partial_since_us[i] > (uint64_t)s->frame_ms * 1000u)
        modbus_srv_client_drop(s, i, "half frame");
    return 0;
}

// Peeks at what client fd has buffered, and when the kernel received it (SO_TIMESTAMPNS, CLOCK_REALTIME,
// of the last segment peeked; *rx_ns 0 when the socket gave no timestamp).
static ssize_t peek_stamped(int fd, uint8_t *q, size_t size, int64_t *rx_ns) {
    struct iovec iov = {.iov_base = q, .iov_len = size};
    union {
        char buf[CMSG_SPACE(sizeof(struct timespec))];
        struct cmsghdr align;
    } ctl;
    struct msghdr msg = {.msg_iov = &iov, .msg_iovlen = 1, .msg_control = ctl.buf, .msg_controllen = sizeof ctl.buf};
    ssize_t got = recvmsg(fd, &msg, MSG_PEEK | MSG_DONTWAIT);
    *rx_ns = 0;
    for (struct cmsghdr *c = got > 0 ? CMSG_FIRSTHDR(&msg) : NULL; c; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
            struct timespec ts;
            memcpy(&ts, CMSG_DATA(c), sizeof ts);
            *rx_ns = (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
        }
    }
    return got;
}

// The answer to a request the kernel received at rx_ns has been sent: count its time.
static void answer_timed(modbus_srv *s, int64_t rx_ns) {
    struct timespec now;
    if (rx_ns == 0 || clock_gettime(CLOCK_REALTIME, &now) != 0)
        return;
    int64_t ns = (int64_t)now.tv_sec * 1000000000 + now.tv_nsec - rx_ns;
    if (ns >= 0) // the wall clock stepped back in between otherwise: no figure
        modbus_srv_latency_add(&s->stats.latency, (uint32_t)(ns / 1000 > UINT32_MAX ? UINT32_MAX : ns / 1000));
}

int modbus_srv_tcp_serve(modbus_srv *s, unsigned i, uint64_t now_us) {
    uint8_t q[MODBUS_SRV_FRAME_MAX];
    int fd = s->client_fd[i];
    int64_t rx_ns;
    ssize_t got = peek_stamped(fd, q, sizeof q, &rx_ns);
    if (got == 0) {
        modbus_srv_client_drop(s, i, "closed by peer");
        return 0;
    }
    if (got < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)
            return 0;
        modbus_srv_client_drop(s, i, strerror(errno));
        return 0;
    }
    if ((size_t)got < MBAP_HEADER)
        return tcp_partial(s, i, now_us);
    unsigned length = (unsigned)(q[4] << 8 | q[5]); // bytes after the length field: unit id + PDU
    if (q[2] != 0 || q[3] != 0 || length < MBAP_LENGTH_MIN || length > MBAP_LENGTH_MAX) {
        modbus_srv_client_drop(s, i, "not a Modbus TCP frame (protocol id or MBAP length)");
        return 0;
    }
    unsigned adu = 6u + length;
    if ((unsigned)got < adu)
        return tcp_partial(s, i, now_us);
    s->partial_since_us[i] = 0;
    s->client_seen_us[i] = now_us;
    if (libmodbus_pdu_length(q + MBAP_HEADER, length - 1u) != length - 1u) {
        (void)recv(fd, q, adu, MSG_DONTWAIT); // buffered whole: consumes exactly this ADU
        s->stats.discarded++;
        log_debug("modbus: client %u: ADU discarded, MBAP length %u disagrees with its PDU", i, length);
        return 0;
    }
    modbus_t *mb = (modbus_t *)s->mb;
    modbus_set_socket(mb, fd);
    int len = modbus_receive(mb, q); // every byte is buffered: libmodbus frames it without waiting
    if (len < 0) {
        modbus_srv_client_drop(s, i, modbus_strerror(errno));
        return 0;
    }
    int rc = modbus_srv_answer(s, q, len);
    if (rc < 0)
        modbus_srv_client_drop(s, i, "malformed frame or send failed");
    else if (rc > 0)
        answer_timed(s, rx_ns);
    return rc > 0 ? 1 : 0;
}
