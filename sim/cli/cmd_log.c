// ridgefit log DIR [--csv | --json] [--since SEQ]: exports the board's inspection log (board/
// inspection_log.h, read-only, so a running board is not disturbed) oldest first. Text: one line per
// result; --csv: a header and one row per result; --json: one object with the log's figures and
// "records", each record the very object the board publishes (board/result_json.h) plus "seq" and
// "delivered". --since SEQ keeps the records after SEQ (give the last seq exported to get only the new
// ones). Torn or damaged records are skipped and counted ("dropped"). Exit status 0, 1 when the log
// cannot be read, 2 for bad options.
#include <inttypes.h>             // PRIu64
#include <math.h>                 // isfinite
#include <stdio.h>                // printf
#include <stdlib.h>               // strtoull
#include <string.h>               // strcmp
#include "board/inspection_log.h" // inspection_log_open
#include "board/result_json.h"    // result_json, result_view_of
#include "sim/cli/cmd.h"          // cmd_log
#include "sim/common/json_out.h"  // cli_fail, cli_print_version, json_out_str

typedef enum { OUT_TEXT, OUT_CSV, OUT_JSON } out_kind;

static void usage(FILE *f) {
    fprintf(f, "usage: ridgefit log DIR [--csv | --json] [--since SEQ]\n"
               "  exports the inspection log ridge-board keeps in DIR (--log-dir), oldest first; --since SEQ\n"
               "  keeps only the records after log sequence SEQ.\n");
}

static void csv_num(double v) {
    if (isfinite(v))
        printf(",%.9g", v);
    else
        printf(",");
}

static void csv_row(const inspection_rec *r, bool delivered) {
    result_view v;
    result_view_of(r, &v);
    char t[40];
    result_time_iso(r->time_us, t, sizeof t);
    printf("%" PRIu64 ",%d,%s,%u,%u,%s,%s,%s,%s,%s", r->seq, delivered ? 1 : 0, r->board_id, r->boot_id,
           r->result_seq, t, v.ran ? "ok" : "error", v.verdict, v.strategy, v.stop);
    const double s[] = {v.h, v.w, v.h_sigma, v.w_sigma, v.axis_point[0], v.axis_point[1], v.axis_point[2],
                        v.axis_dir[0], v.axis_dir[1], v.axis_dir[2], v.normal[0], v.normal[1], v.normal[2],
                        v.M, v.H, v.D, v.M_trim, v.rms};
    for (size_t i = 0; i < sizeof s / sizeof s[0]; i++)
        csv_num(v.ran ? s[i] : (double)NAN);
    printf(",%u", v.evaluations);
    csv_num(v.elapsed_ms);
    printf(",%u,%s", v.points_used, v.probe);
    csv_num(v.tip_r);
    printf(",%d,%d,%d\n", v.ran && v.h_pass, v.ran && v.w_pass, v.ran && v.h_pass && v.w_pass);
}

static void text_row(const inspection_rec *r, bool delivered) {
    result_view v;
    result_view_of(r, &v);
    char t[40];
    result_time_iso(r->time_us, t, sizeof t);
    printf("%8" PRIu64 "  %s  %s  boot %08x  result %5u  %-13s  h %9.4f  w %9.4f  M %8.5f  %s\n", r->seq, t,
           r->board_id, r->boot_id, r->result_seq, v.verdict, v.ran ? v.h : (double)NAN, v.ran ? v.w : (double)NAN,
           v.ran ? v.M : (double)NAN, delivered ? "delivered" : "pending");
}

static int json_row(const inspection_rec *r, bool delivered, bool first) {
    char buf[RESULT_JSON_MAX];
    if (result_json(r, buf, sizeof buf) < 0)
        return -1;
    printf("%s{\"seq\": %" PRIu64 ", \"delivered\": %s, %s", first ? "" : ", ", r->seq, delivered ? "true" : "false",
           buf + 1);
    return 0;
}

static void print_head(out_kind k, const char *dir, const inspection_log *l) {
    if (k == OUT_CSV) {
        printf("seq,delivered,board_id,boot_id,result_seq,time,status,verdict,strategy,stop_reason,h,w,h_sigma,"
               "w_sigma,axis_point_x,axis_point_y,axis_point_z,axis_dir_x,axis_dir_y,axis_dir_z,normal_x,normal_y,"
               "normal_z,M,H,D,M_trim,rms,evaluations,elapsed_ms,points_used,probe,tip_r,h_pass,w_pass,pass\n");
    } else if (k == OUT_JSON) {
        printf("{\"status\": \"ok\", \"log\": ");
        json_out_str(stdout, dir);
        printf(", \"capacity\": %u, \"first_seq\": %" PRIu64 ", \"last_seq\": %" PRIu64 ", \"delivered_seq\": %" PRIu64
               ", \"dropped\": %u, \"records\": [", l->capacity, l->first_seq, l->next_seq - 1u, l->delivered,
               l->dropped);
    } else {
        printf("inspection log %s: room for %u results, seq %" PRIu64 " to %" PRIu64 ", delivered up to %" PRIu64
               ", %u dropped as torn or damaged\n", dir, l->capacity, l->first_seq, l->next_seq - 1u, l->delivered,
               l->dropped);
    }
}

static int parse_args(int argc, char **argv, const char **dir, out_kind *k, uint64_t *since, int json) {
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 1;
        } else if (!strcmp(a, "--version")) {
            cli_print_version("ridgefit");
            return 1;
        } else if (!strcmp(a, "--csv")) {
            *k = OUT_CSV;
        } else if (!strcmp(a, "--json")) {
            *k = OUT_JSON;
        } else if (!strcmp(a, "--since")) {
            char *end;
            const char *v = i + 1 < argc ? argv[++i] : "";
            *since = strtoull(v, &end, 10);
            if (*v < '0' || *v > '9' || *end)
                return cli_fail("ridgefit log", json, 2, "--since needs a log sequence number (0, 1, ...)");
        } else if (a[0] == '-' || *dir) {
            char msg[300];
            snprintf(msg, sizeof msg, "unexpected argument '%s' (ridgefit log --help)", a);
            return cli_fail("ridgefit log", json, 2, msg);
        } else {
            *dir = a;
        }
    }
    if (!*dir)
        return cli_fail("ridgefit log", json, 2, "no log directory given (ridgefit log DIR)");
    return 0;
}

int cmd_log(int argc, char **argv) {
    const char *dir = NULL;
    out_kind kind = OUT_TEXT;
    uint64_t since = 0;
    int json = cli_wants_json(argc, argv);
    int rc = parse_args(argc, argv, &dir, &kind, &since, json);
    if (rc != 0)
        return rc == 1 ? 0 : rc;
    static inspection_log l;
    char err[600];
    if (inspection_log_open(&l, dir, 0, true, err, sizeof err) != 0)
        return cli_fail("ridgefit log", json, 1, err);
    if (l.dropped)
        fprintf(stderr, "ridgefit log: %u torn or damaged record(s) skipped (CRC)\n", l.dropped);
    print_head(kind, dir, &l);
    bool first = true;
    for (uint64_t s = since + 1u > l.first_seq ? since + 1u : l.first_seq; s < l.next_seq; s++) {
        inspection_rec r;
        int e = inspection_log_read(&l, s, &r);
        if (e < 0) {
            inspection_log_close(&l);
            snprintf(err, sizeof err, "reading record %" PRIu64 " of %s failed", s, dir);
            return cli_fail("ridgefit log", json, 1, err);
        }
        if (e == 1)
            continue; // dropped when the board opened it, or skipped above
        bool delivered = s <= l.delivered;
        if (kind == OUT_CSV)
            csv_row(&r, delivered);
        else if (kind == OUT_JSON)
            (void)json_row(&r, delivered, first);
        else
            text_row(&r, delivered);
        first = false;
    }
    if (kind == OUT_JSON)
        printf("]}\n");
    inspection_log_close(&l);
    return 0;
}
