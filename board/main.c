// ridge-board: the on-machine daemon. One loop: select() over the Modbus server's descriptors, the GPIO
// event descriptor and the results' (broker, log writer), answer what is readable, then run one fit
// slice when fitting (the loop then does not wait): units of the fit for at most [fit] slice_us, ended
// as soon as a Modbus descriptor is readable (looked at every 100 us, so even a flood of requests
// leaves the fit 100 us per turn), so a request waits for one unit, not a slice. The only other thread is the inspection log's writer (board/log_writer.h): it does the
// fdatasync of a result, which the loop never waits for; every library call stays on the loop.
// Runs until SIGINT/SIGTERM, then drives every output safe and exits 0.
//   ridge-board [--config FILE] [--listen HOST:PORT | --rtu DEVICE[,BAUD]] [--gpio none|sim:PATH|chip:NAME]
//               [--unit ID] [--clients N] [--idle-s S] [--mqtt HOST:PORT] [--board-id ID]
//               [--log-dir DIR] [--print-registers] [--help]
#include <errno.h>             // EINTR
#include <signal.h>            // sigaction
#include <stdio.h>             // printf
#include <stdlib.h>            // strtoul
#include <string.h>            // strcmp
#include <sys/select.h>        // select
#include "hal/clock.h"        // clock_now_us
#include "hal/gpio.h"         // gpio_open
#include "hal/log.h"          // log_info
#include "hal/modbus_srv.h"   // modbus_srv_open_tcp
#include "board/app.h"        // app_init
#include "build_info.h"       // RIDGEFIT_VERSION, RIDGEFIT_COMMIT
#include "board/boot_id.h"    // boot_id
#include "board/conf.h"       // conf_load
#include "board/publisher.h"  // publisher_open
#include "board/regmap.h"     // regmap_print_markdown
#include "board/safe_state.h" // safe_state_install

#define IDLE_WAIT_US 5000u       // loop period when idle: heartbeat and debounce resolution
#define PARTIAL_WAIT_US 500u     // loop period while a TCP client's request is partial
#define PUBLISHER_CLOSE_MS 500u  // at exit: time the broker gets to acknowledge what is in flight

static volatile sig_atomic_t stop_requested;

static void on_stop(int sig) {
    (void)sig;
    stop_requested = 1;
}

static void print_usage(FILE *out) {
    fprintf(out,
            "usage: ridge-board [--config FILE] [--listen HOST:PORT | --rtu DEVICE[,BAUD]]\n"
            "                   [--gpio none|sim:PATH|chip:NAME] [--unit ID] [--clients N] [--idle-s S]\n"
            "                   [--mqtt HOST:PORT] [--board-id ID] [--log-dir DIR] [--print-registers] [--help] | --version\n"
            "  --config FILE   settings and default inspection parameters (inih); the shipped example is\n"
            "                  board/ridge-board.conf, installed as PREFIX/share/ridgefit/ridge-board.conf.\n"
            "                  Without it the built-in defaults hold: Modbus TCP on 0.0.0.0:502, RTU 19200 8N1\n"
            "                  unit 1, %u TCP clients, idle timeout 60 s, no GPIO, fit slice 1000 us, strategy\n"
            "                  auto, surface points, feature ridge, ORIGIN 0, and NO tolerances (H_NOM = W_NOM =\n"
            "                  0): every verdict is INDETERMINATE until nominals are configured or written.\n"
            "  --clients N     TCP clients served at once (1..%u); one more is closed at once\n"
            "  --idle-s S      drop a TCP client silent this long (0: never)\n"
            "  --mqtt HOST:PORT   publish every latched result (QoS 1) to ridgefit/<ID>/inspection; HOST numeric\n"
            "  --board-id ID   the <ID> of the topics (default: the host name)\n"
            "  --log-dir DIR   durable inspection log: each result fdatasync'ed before it counts as latched,\n"
            "                  delivered from there, so none is lost while the broker is down or across a crash\n"
            "  --print-registers  print the register table of board/REGISTERS.md and exit\n"
            "  --version       print the version and the git commit it was built from, and exit\n",
            (unsigned)MODBUS_SRV_CLIENTS_DEFAULT, (unsigned)MODBUS_SRV_CLIENTS_MAX);
}

static int usage(void) {
    print_usage(stderr);
    return 2;
}

static int split_host_port(const char *s, char *host, size_t host_size, uint16_t *port) {
    const char *colon = strrchr(s, ':');
    if (!colon || (size_t)(colon - s) >= host_size)
        return -1;
    char *end;
    unsigned long p = strtoul(colon + 1, &end, 10);
    if (end == colon + 1 || *end || p > 65535u)
        return -1;
    memcpy(host, s, (size_t)(colon - s));
    host[colon - s] = '\0';
    *port = (uint16_t)p;
    return 0;
}

static int gpio_setup(const board_conf *c, app_io *io) {
    char err[256];
    io->cycle_done.idx = io->ready.idx = io->busy.idx = io->pass.idx = io->fail.idx = -1;
    if (gpio_open(c->gpio, err, sizeof err) != 0) {
        log_error("%s", err);
        return -1;
    }
    if (c->cycle_done.used &&
        gpio_in_request(&io->cycle_done, "CYCLE_DONE", c->cycle_done.offset, c->cycle_done.active_low,
                        c->debounce_us, err, sizeof err) != 0) {
        log_error("%s", err);
        return -1;
    }
    const struct { const conf_line *l; gpio_out *o; const char *name; } outs[] = {
        {&c->ready, &io->ready, "READY"}, {&c->busy, &io->busy, "BUSY"},
        {&c->pass, &io->pass, "PASS"}, {&c->fail, &io->fail, "FAIL"}};
    for (unsigned i = 0; i < sizeof outs / sizeof outs[0]; i++) {
        if (!outs[i].l->used)
            continue;
        if (gpio_out_request(outs[i].o, outs[i].name, outs[i].l->offset, outs[i].l->active_low, false, err,
                             sizeof err) != 0) {
            log_error("%s", err);
            return -1;
        }
    }
    return 0;
}

static int modbus_setup(const board_conf *c, modbus_srv *srv) {
    static const modbus_srv_handler h = {app_read, app_write, app_rejected, NULL};
    char err[256];
    int rc;
    if (c->rtu[0]) {
        rc = modbus_srv_open_rtu(srv, c->rtu, c->baud, (uint8_t)c->unit, &h, err, sizeof err);
        if (rc == 0) {
            printf("ridge-board: serving Modbus RTU on %s at %u baud, unit %u\n", c->rtu, c->baud, c->unit);
        }
    } else {
        char host[64];
        uint16_t port;
        if (split_host_port(c->listen, host, sizeof host, &port) != 0) {
            log_error("bad listen address '%s' (want HOST:PORT, e.g. 127.0.0.1:1502)", c->listen);
            return -1;
        }
        rc = modbus_srv_open_tcp(srv, host, port, &h, err, sizeof err);
        if (rc == 0) {
            srv->idle_ms = c->idle_s * 1000u;
            srv->frame_ms = c->frame_ms;
            srv->clients_max = c->clients;
            printf("ridge-board: listening on %s:%u\n", host, srv->port);
        }
    }
    if (rc != 0) {
        log_error("%s", err);
        return -1;
    }
    fflush(stdout);
    return 0;
}

// "N" within lo..hi into *v; -1 for anything else.
static int parse_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *v) {
    char *end;
    unsigned long u = strtoul(s, &end, 10);
    if (end == s || *end || s[0] == '-' || u < lo || u > hi)
        return -1;
    *v = (uint32_t)u;
    return 0;
}

// --mqtt, --board-id, --log-dir (where results go besides the registers): true when a is one of them,
// copied into c; *rc = 2 when the value does not fit.
static bool results_option(board_conf *c, const char *a, const char *v, int *rc) {
    const struct { const char *name; char *dst; size_t size; } opts[] = {
        {"--mqtt", c->mqtt, sizeof c->mqtt}, {"--board-id", c->board_id, sizeof c->board_id},
        {"--log-dir", c->log_dir, sizeof c->log_dir}};
    for (unsigned i = 0; i < sizeof opts / sizeof opts[0]; i++) {
        if (strcmp(a, opts[i].name) != 0)
            continue;
        *rc = 0;
        if (strlen(v) >= opts[i].size) {
            log_error("%s %s: longer than %zu characters", a, v, opts[i].size - 1);
            *rc = 2;
        } else {
            snprintf(opts[i].dst, opts[i].size, "%s", v);
        }
        return true;
    }
    return false;
}

static int parse_args(int argc, char **argv, board_conf *c, bool *print_regs) {
    char err[512];
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            print_usage(stdout);
            exit(0);
        }
    }
    int rc = 0;
    for (int i = 1; i < argc; i++) { // --config first, so the other options override the file
        if (strcmp(argv[i], "--config") == 0) {
            if (i + 1 >= argc)
                return usage();
            if (conf_load(c, argv[i + 1], err, sizeof err) != 0) {
                log_error("%s", err);
                return 2;
            }
        }
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--print-registers") == 0) {
            *print_regs = true;
            continue;
        }
        if (!v)
            return usage();
        i++;
        if (strcmp(a, "--config") == 0) {
        } else if (strcmp(a, "--listen") == 0) {
            snprintf(c->listen, sizeof c->listen, "%s", v);
            c->rtu[0] = '\0';
        } else if (strcmp(a, "--rtu") == 0) {
            snprintf(c->rtu, sizeof c->rtu, "%s", v);
            char *comma = strchr(c->rtu, ',');
            if (comma) {
                *comma = '\0';
                char *end;
                unsigned long b = strtoul(comma + 1, &end, 10);
                if (end == comma + 1 || *end || b == 0 || b > 4000000u) {
                    log_error("bad baud rate in --rtu %s", v);
                    return 2;
                }
                c->baud = (uint32_t)b;
            }
        } else if (results_option(c, a, v, &rc)) {
            if (rc != 0)
                return rc;
        } else if (strcmp(a, "--gpio") == 0) {
            snprintf(c->gpio, sizeof c->gpio, "%s", v);
        } else if (strcmp(a, "--unit") == 0) {
            if (parse_u32(v, 1, 247, &c->unit) != 0) {
                log_error("--unit must be 1..247");
                return 2;
            }
        } else if (strcmp(a, "--clients") == 0) {
            if (parse_u32(v, 1, MODBUS_SRV_CLIENTS_MAX, &c->clients) != 0) {
                log_error("--clients must be 1..%u", (unsigned)MODBUS_SRV_CLIENTS_MAX);
                return 2;
            }
        } else if (strcmp(a, "--idle-s") == 0) {
            if (parse_u32(v, 0, 86400u, &c->idle_s) != 0) {
                log_error("--idle-s must be 0..86400");
                return 2;
            }
        } else {
            log_error("unknown option %s", a);
            return usage();
        }
    }
    return 0;
}

static bool request_pending(void *srv) { return modbus_srv_readable(srv); }

static void run_loop(modbus_srv *srv, uint32_t slice_us) {
    const app_yield yield = {request_pending, srv}; // a fit slice ends early for a waiting request
    for (;;) { // ends only on a stop signal
        if (stop_requested)
            return;
        fd_set set, wset;
        FD_ZERO(&set);
        FD_ZERO(&wset);
        int max_fd = publisher_fds(&set, &wset, modbus_srv_fds(srv, &set, -1));
        int gfd = gpio_event_fd();
        if (gfd >= 0) {
            FD_SET(gfd, &set);
            if (gfd > max_fd)
                max_fd = gfd;
        }
        // A partial TCP request is peeked each turn rather than selected on: wake for it soon.
        uint32_t wait_us = app_fitting() ? 0u : modbus_srv_waiting(srv) ? PARTIAL_WAIT_US : IDLE_WAIT_US;
        struct timeval tv = {.tv_sec = 0, .tv_usec = (suseconds_t)wait_us};
        int rc = select(max_fd + 1, &set, &wset, NULL, &tv);
        if (rc < 0) {
            if (errno == EINTR)
                continue;
            log_error("select: %s", strerror(errno));
            safe_state_fatal("main loop select failed");
        }
        if (rc == 0) {
            FD_ZERO(&set);
            FD_ZERO(&wset);
        }
        uint64_t now = clock_now_us();
        modbus_srv_service(srv, &set, now);
        publisher_service(&set, &wset, clock_now_us());
        if (gpio_service(now) != 0)
            log_warn("gpio: reading input events failed");
        app_step(clock_now_us(), slice_us, &yield);
    }
}

// What the board itself added to its TCP answers over the run (request received to reply sent).
static void log_answer_times(const modbus_srv_latency *l) {
    if (l->n == 0u)
        return;
    log_info("answer times: %u answers, request received to reply sent: mean %.0f us, p99 %u us, p99.9 %u us, "
             "max %u us",
             l->n, (double)l->sum_us / (double)l->n, modbus_srv_latency_us(l, 0.99),
             modbus_srv_latency_us(l, 0.999), l->max_us);
}

// The fatal-signal handlers (outputs safe), the stop signals, and SIGPIPE ignored (a client vanishing
// mid-reply is an error return, not a death). 0, or -1 after logging what failed.
static int signals_setup(void) {
    int rc = safe_state_install();
    if (rc != 0) {
        log_error("cannot install the safe-state signal handlers: %s", strerror(-rc));
        return -1;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    struct sigaction ign = sa;
    ign.sa_handler = SIG_IGN;
    if (sigaction(SIGINT, &sa, NULL) != 0 || sigaction(SIGTERM, &sa, NULL) != 0 ||
        sigaction(SIGPIPE, &ign, NULL) != 0) {
        log_error("sigaction: %s", strerror(errno));
        return -1;
    }
    return 0;
}

int main(int argc, char **argv) {
    board_conf c;
    bool print_regs = false;
    log_setup("ridge-board", LOG_LVL_INFO);
    conf_default(&c);
    if (argc == 2 && strcmp(argv[1], "--version") == 0)
        return printf("ridge-board %s (commit %s)\n", RIDGEFIT_VERSION, RIDGEFIT_COMMIT) < 0;
    int rc = parse_args(argc, argv, &c, &print_regs);
    if (rc != 0)
        return rc;
    if (print_regs) {
        regmap_print_markdown(stdout);
        return 0;
    }
    if (signals_setup() != 0)
        return 3;

    app_io io;
    if (gpio_setup(&c, &io) != 0) {
        gpio_close();
        return 3;
    }
    uint32_t boot = boot_id();
    log_info("boot id 0x%08X, firmware %s", boot, app_firmware());
    if (app_init(&c.defaults, &io, clock_now_us(), boot) != 0) {
        log_error("the default inspection parameters are invalid");
        gpio_close();
        return 3;
    }
    char err[512];
    const publisher_conf pc = {c.mqtt, c.board_id, c.log_dir, c.log_capacity};
    if (publisher_open(&pc, err, sizeof err) != 0) {
        log_error("%s", err);
        gpio_close();
        return 3;
    }
    modbus_srv srv;
    if (modbus_setup(&c, &srv) != 0) {
        publisher_close(0);
        gpio_close();
        return 3;
    }
    run_loop(&srv, c.slice_us);

    gpio_close(); // outputs inactive first
    modbus_srv_close(&srv);
    publisher_close(PUBLISHER_CLOSE_MS);
    app_slice_figures f;
    app_slice_stats(&f);
    log_info("stopped: outputs safe; %u fit slices, longest %u us (CPU %u us), longest unit %u us, longest fit start "
             "%u us, longest wait for a CPU in a slice %u us",
             f.slices, f.slice_us_max, f.slice_cpu_us_max, f.unit_us_max, f.begin_us_max, f.slice_wait_us_max);
    log_answer_times(&srv.stats.latency);
    return 0;
}
