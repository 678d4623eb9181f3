// hal/modbus_srv.h over TCP: our own listening socket (so "localhost", port 0 and the bound port are
// handled the same way everywhere) and one libmodbus TCP context that serves each client in turn
// through modbus_set_socket.
#include <arpa/inet.h>        // inet_pton, htons
#include <errno.h>            // errno
#include <fcntl.h>            // fcntl, FD_CLOEXEC
#include <netinet/in.h>       // sockaddr_in
#include <stdio.h>            // snprintf
#include <string.h>           // strcmp, strerror
#include <sys/socket.h>       // socket, bind, listen, getsockname
#include <unistd.h>           // close
#include <modbus.h>           // modbus_new_tcp, modbus_set_byte_timeout
#include "modbus_srv_priv.h"  // modbus_srv_init, MODBUS_SRV_BYTE_TIMEOUT_US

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
    if (listen(fd, MODBUS_SRV_CLIENTS_MAX) != 0)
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
