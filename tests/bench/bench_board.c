// Benchmark of the board's Modbus service while it fits (issue 11's targets: 16 clients reading for
// 10 s while a fit runs, 0 errors, maximum answer 5 ms; a half-frame client adds at most 1 ms).
// A controller keeps fits running on the replica region (default template, tight tolerance, START
// again after each result) while 16 clients read the status block (44 registers) every 2 ms; then one
// of the 16 is replaced by a connected client that stays silent (the baseline) and by one that keeps
// sending half frames: the half frames' cost is the difference of those two phases.
//
// The load generator is ONE thread (tests/bench/bench_board_load.h: ppoll over real Modbus/TCP
// connections, send to the reply's last byte on CLOCK_MONOTONIC), so the times are the board's. The
// first design ran each client in its own thread with libmodbus (17 threads waking every 2 ms on 2
// cores, whose times include the scheduler waking them); its figure is still printed (last row, the
// same design and code as before) so the two can be compared. Board and generator each run in a
// session of their own at autogroup nice -10 (Linux groups a session's processes: a process's own nice
// weighs only inside its session, so the first design's "board nice -10" counted against its own
// client threads alone, never against other work on the machine); the service unit gives the board
// CPUWeight=1000 for the same reason. Each phase has a board of its own, whose exit log gives the
// board-side answer times (the kernel's receipt of a request to its reply sent: hal/modbus_srv.h, no
// client scheduling in it), its longest fit slice and unit, and /proc's account of the time it waited
// for a CPU and the times it was preempted: a board preempted by another process waits for the next
// scheduling point (a 4 ms tick here) and answers nobody meanwhile, which no slicing can shorten.
// Reported: answers, errors, and the answer times (mean, p99, p99.9, max) of the answers while
// FITTING. Exits non-zero on any error (a wrong or missing answer); times are reported, not asserted.
#define _GNU_SOURCE             // ppoll
#include <pthread.h>            // pthread_create
#include <signal.h>             // kill
#include <stdlib.h>             // qsort
#include <sys/prctl.h>          // prctl, PR_SET_TIMERSLACK
#include <sys/resource.h>       // setpriority
#include <sys/wait.h>           // waitpid
#include "tests/board_client.h" // board_spawn_args, client, cmd, upload_all
#include "tests/bench/bench_board_load.h" // load_run

#define PHASE_S 10.0
#define THREADS_POLL_US 2000L // the first design's readers: nanosleep between requests

typedef struct figures {
    unsigned answers, errors, n;
    double mean, p99, p999, max;
} figures;

// The board's own account of a phase, from its exit log and /proc.
typedef struct board_figs {
    double mean_us, p99_us, p999_us, max_us;
    double cpu_wait_ms;   // time the board waited for a CPU during the phase (schedstat)
    double gen_cpu_ms;    // CPU time the load generator used in the phase
    double preempted;     // times the board was preempted in the phase
    char slices[200];     // its line on fit slices
} board_figs;

// ---- The first design: one libmodbus client per thread (kept for the comparison row) ----

static volatile int threads_running;

typedef struct thread_reader {
    pthread_t th;
    load_result r;
} thread_reader;

static void *reader_thread(void *arg) {
    load_result *r = &((thread_reader *)arg)->r;
    modbus_t *m = client();
    if (!m) {
        r->errors++;
        return NULL;
    }
    uint16_t st[REG_STATUS_COUNT];
    while (threads_running) {
        double t0 = now_ms();
        int rc = modbus_read_registers(m, REG_STATUS_FIRST, REG_STATUS_COUNT, st);
        double dt = now_ms() - t0;
        if (rc != (int)REG_STATUS_COUNT) {
            r->errors++;
            continue;
        }
        r->answers++;
        if (st[0] == STATE_FITTING && r->fitting_n < LOAD_SAMPLES_MAX)
            r->ms[r->fitting_n++] = dt;
        struct timespec ts = {0, THREADS_POLL_US * 1000L};
        nanosleep(&ts, NULL);
    }
    client_free(m);
    return NULL;
}

static void *controller_thread(void *arg) {
    modbus_t *m = arg;
    while (threads_running) {
        if (reg(m, REG_STATE) != STATE_FITTING)
            cmd(m, CMD_START_FIT);
        struct timespec ts = {0, 200000L};
        nanosleep(&ts, NULL);
    }
    return NULL;
}

// 16 reader threads and the controller thread; every reader's FITTING times merged into all->ms.
static void threads_run(modbus_t *ctl, double seconds, load_result *all) {
    static thread_reader w[LOAD_CLIENTS];
    threads_running = 1;
    pthread_t ct;
    pthread_create(&ct, NULL, controller_thread, ctl);
    for (int i = 0; i < LOAD_CLIENTS; i++) {
        memset(&w[i], 0, sizeof w[i]);
        w[i].r.ms = malloc(LOAD_SAMPLES_MAX * sizeof(double));
        pthread_create(&w[i].th, NULL, reader_thread, &w[i]);
    }
    struct timespec ts = {(time_t)seconds, 0};
    nanosleep(&ts, NULL);
    threads_running = 0;
    pthread_join(ct, NULL);
    for (int i = 0; i < LOAD_CLIENTS; i++) {
        pthread_join(w[i].th, NULL);
        all->answers += w[i].r.answers;
        all->errors += w[i].r.errors;
        for (unsigned k = 0; k < w[i].r.fitting_n && all->fitting_n < LOAD_SAMPLES_MAX; k++)
            all->ms[all->fitting_n++] = w[i].r.ms[k];
        free(w[i].r.ms);
    }
}

// ---- One phase: a board of its own, the load, the board's figures ----

static int cmp_d(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static figures summarise(load_result *r) {
    figures f = {r->answers, r->errors, r->fitting_n, 0, 0, 0, 0};
    size_t n = r->fitting_n;
    if (n == 0)
        return f;
    qsort(r->ms, n, sizeof r->ms[0], cmp_d);
    double sum = 0;
    for (size_t k = 0; k < n; k++)
        sum += r->ms[k];
    f.mean = sum / (double)n;
    f.p99 = r->ms[(size_t)(0.99 * (double)(n - 1))];
    f.p999 = r->ms[(size_t)(0.999 * (double)(n - 1))];
    f.max = r->ms[n - 1];
    return f;
}

// The board's time spent waiting for a CPU so far (ns; /proc/PID/schedstat's second field), and the
// times it was preempted (/proc/PID/status, nonvoluntary_ctxt_switches); 0 when unreadable.
static double cpu_wait_ns(pid_t pid, double *preempted) {
    char path[64], line[128];
    snprintf(path, sizeof path, "/proc/%d/schedstat", (int)pid);
    FILE *f = fopen(path, "r");
    double run = 0, wait = 0;
    if (f && fscanf(f, "%lf %lf", &run, &wait) != 2)
        wait = 0;
    if (f)
        fclose(f);
    snprintf(path, sizeof path, "/proc/%d/status", (int)pid);
    f = fopen(path, "r");
    *preempted = 0;
    while (f && fgets(line, sizeof line, f))
        if (sscanf(line, "nonvoluntary_ctxt_switches: %lf", preempted) == 1)
            break;
    if (f)
        fclose(f);
    return wait;
}

// Stops the board and reads its exit log (err_path) into b.
static void board_stop(const char *err_path, board_figs *b) {
    kill(board_pid, SIGTERM);
    int status = 0;
    waitpid(board_pid, &status, 0);
    FILE *e = fopen(err_path, "r");
    char line[512];
    while (e && fgets(line, sizeof line, e)) {
        const char *at = strstr(line, "answer times:");
        if (at && sscanf(strstr(at, "mean"), "mean %lf us, p99 %lf us, p99.9 %lf us, max %lf us", &b->mean_us,
                         &b->p99_us, &b->p999_us, &b->max_us) != 4)
            b->max_us = -1;
        at = strstr(line, "fit slices");
        if (at && strstr(line, "stopped"))
            snprintf(b->slices, sizeof b->slices, "%s", strstr(line, "stopped"));
    }
    if (e)
        fclose(e);
    unlink(err_path);
}

// Sets the scheduler autogroup of pid's session to nice `nice` (Linux with autogroup, the default:
// that weighs against other sessions, which a process's own nice never does). True when done.
static bool autogroup_nice(const char *pid, int nice) {
    char path[64];
    snprintf(path, sizeof path, "/proc/%s/autogroup", pid);
    FILE *f = fopen(path, "w");
    bool ok = f && fprintf(f, "%d", nice) > 0;
    if (f && fclose(f) != 0)
        ok = false;
    return ok;
}

// A fresh board with the scan and a tolerance that keeps each fit running long; NULL on failure.
// own_group: in a session of its own at autogroup nice -10, as a service with a CPU weight above the
// rest's; else as the first design ran it (the bench's session, the process alone at nice -10).
static modbus_t *board_start(const char *err_path, bool own_group) {
    const char *const extra[] = {"--clients", "18", NULL}; // 16 clients, the controller, the set-up connection
    board_stderr_path = err_path;
    board_own_session = own_group;
    if (board_spawn_args(extra) != 0)
        return NULL;
    char pid[16];
    snprintf(pid, sizeof pid, "%d", (int)board_pid);
    if (setpriority(PRIO_PROCESS, (id_t)board_pid, -10) != 0 || (own_group && !autogroup_nice(pid, -10)))
        printf("bench_board: nice -10 refused for the board (not root?): figures at nice 0\n");
    modbus_t *ctl = client();
    if (!ctl || upload_all(ctl) != 0)
        return NULL;
    uint16_t tight[2];
    reg_put_f32(tight, 1e-6f);
    modbus_write_registers(ctl, REG_P_TOL, 2, tight);
    return ctl;
}

// One phase; threads: the first design's load, else the single-threaded generator with `last`.
static int phase(bool threads, load_role last, figures *f, board_figs *b, char *first_error, size_t n) {
    static double ms[LOAD_SAMPLES_MAX];
    char err_path[128];
    snprintf(err_path, sizeof err_path, "/tmp/bench_board.%d.err", (int)getpid());
    memset(b, 0, sizeof *b);
    modbus_t *ctl = board_start(err_path, !threads);
    if (!ctl)
        return -1;
    load_result r = {0};
    r.ms = ms;
    double p0, p1, w0 = cpu_wait_ns(board_pid, &p0);
    struct rusage u0, u1;
    getrusage(RUSAGE_SELF, &u0);
    if (threads)
        threads_run(ctl, PHASE_S, &r);
    else
        load_run(board_port, last, PHASE_S, &r);
    b->cpu_wait_ms = (cpu_wait_ns(board_pid, &p1) - w0) / 1e6;
    b->preempted = p1 - p0;
    getrusage(RUSAGE_SELF, &u1);
    b->gen_cpu_ms = (double)(u1.ru_utime.tv_sec - u0.ru_utime.tv_sec + u1.ru_stime.tv_sec - u0.ru_stime.tv_sec) * 1e3 +
                    (double)(u1.ru_utime.tv_usec - u0.ru_utime.tv_usec + u1.ru_stime.tv_usec - u0.ru_stime.tv_usec) / 1e3;
    client_free(ctl);
    board_stop(err_path, b);
    *f = summarise(&r);
    if (r.first_error[0] && !first_error[0])
        snprintf(first_error, n, "%s", r.first_error);
    return 0;
}

static void row(const char *name, const figures *f, const board_figs *b) {
    printf("%-30s %8u %6u %8u %7.3f %7.3f %7.3f %7.3f | %7.3f %7.3f %7.3f %7.3f %8.1f %7.0f %8.1f\n", name,
           f->answers, f->errors, f->n, f->mean, f->p99, f->p999, f->max, b->mean_us / 1e3, b->p99_us / 1e3,
           b->p999_us / 1e3, b->max_us / 1e3, b->cpu_wait_ms, b->preempted, b->gen_cpu_ms);
}

static void report_targets(const figures f[4]) {
    unsigned errors = f[0].errors + f[1].errors + f[2].errors + f[3].errors;
    double max = f[0].max > f[1].max ? f[0].max : f[1].max;
    max = f[2].max > max ? f[2].max : max;
    printf("targets (single-threaded generator): 0 errors (%s), max <= 5 ms (%s: %.3f ms); half frames add %.3f ms "
           "mean, %.3f ms p99, %.3f ms max to the others (<= 1 ms: %s)\n",
           errors == 0 ? "met" : "NOT met", max <= 5.0 ? "met" : "not met here", max, f[2].mean - f[1].mean,
           f[2].p99 - f[1].p99, f[2].max - f[1].max,
           f[2].mean - f[1].mean <= 1.0 && f[2].p99 - f[1].p99 <= 1.0 ? "met" : "not met here");
}

static void print_load(const char *when) {
    FILE *la = fopen("/proc/loadavg", "r");
    char load[64] = "?";
    if (la && fgets(load, sizeof load, la))
        load[strcspn(load, "\n")] = '\0';
    if (la)
        fclose(la);
    printf("machine load average %s: %s\n", when, load);
}

int main(void) {
    load_scan();
    if (scan_n < 100) {
        printf("bench_board: sim/scans/replica_cmm_region.xyz missing\n");
        return 1;
    }
    signal(SIGPIPE, SIG_IGN);
    prctl(PR_SET_TIMERSLACK, 1UL); // the generator's sends on time (its ppoll timeouts to the us)
    print_load("before");
    static const char *const names[4] = {"16 readers", "15 readers + silent client", "15 readers + half frames",
                                         "16 reader threads (1st design)"};
    figures f[4];
    board_figs b[4];
    char first_error[200] = "";
    int niced = setpriority(PRIO_PROCESS, 0, -10) == 0 && autogroup_nice("self", -10); // the generator's
    const load_role last[3] = {LOAD_READER, LOAD_SILENT, LOAD_HALF_FRAMES};
    for (int i = 0; i < 3; i++)
        if (phase(false, last[i], &f[i], &b[i], first_error, sizeof first_error) != 0)
            return 1;
    setpriority(PRIO_PROCESS, 0, 0); // the first design's threads ran at nice 0, in a session at nice 0
    autogroup_nice("self", 0);
    if (phase(true, LOAD_READER, &f[3], &b[3], first_error, sizeof first_error) != 0)
        return 1;
    printf("board under load: %d Modbus/TCP clients reading the status block every %lld us for %.0f s while fits run; "
           "generator: one thread, ppoll, nice %s; board nice -10\n",
           LOAD_CLIENTS, LOAD_PERIOD_NS / 1000, PHASE_S, niced ? "-10" : "0 (setpriority refused)");
    printf("%-30s %8s %6s %8s %7s %7s %7s %7s | %-31s %8s\n", "", "", "", "", "client", "(send to", "reply)", "",
           "board (request received to reply sent)", "board");
    printf("%-30s %8s %6s %8s %7s %7s %7s %7s | %7s %7s %7s %7s %8s %7s %8s\n", "phase", "answers", "errors",
           "fitting", "mean", "p99", "p99.9", "max", "mean", "p99", "p99.9", "max", "cpuwait", "preempt", "gen_cpu");
    for (int i = 0; i < 4; i++)
        row(names[i], &f[i], &b[i]);
    printf("(times in ms; client figures over the answers while FITTING, board figures over all its answers; cpuwait: "
           "the board's time waiting for a CPU in the phase (ms), preempt: the times another task took its CPU, gen_cpu: "
           "the generator's CPU time (ms); the last row is the first design: 17 client threads at nice 0, the board in "
           "their session)\n");
    report_targets(f);
    if (first_error[0])
        printf("first error: %s\n", first_error);
    for (int i = 0; i < 4; i++)
        printf("board (%s): %s", names[i], b[i].slices[0] ? b[i].slices : "no slice figures\n");
    print_load("after");
    unsigned errors = f[0].errors + f[1].errors + f[2].errors + f[3].errors;
    return errors == 0 && f[0].n > 0 && f[1].n > 0 && f[2].n > 0 ? 0 : 1;
}
