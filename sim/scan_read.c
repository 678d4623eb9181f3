// scan_read / scan_read_mem: opens the input, picks the reader (explicit format, else extension,
// else the first bytes), and holds the plumbing every reader shares: first-error-wins messages with
// the position, number parsing, and the point emitter (scale, decimation, sink).
#include <ctype.h>       // tolower, isalpha
#include <errno.h>       // errno
#include <fcntl.h>       // open, O_RDONLY
#include <math.h>        // isfinite
#include <stdarg.h>      // va_list
#include <stdio.h>       // vsnprintf
#include <stdlib.h>      // malloc, strtod
#include <string.h>      // strerror, strrchr
#include <sys/stat.h>    // fstat, S_ISDIR
#include <unistd.h>      // close
#include "scan_reader.h" // scan_ctx, scan_src

int scan_fail_at(scan_ctx *c, const char *unit, uint64_t pos, const char *fmt, ...) {
    char cause[384], where[48] = "";
    if (c->info->error[0]) return -1; // the first error wins
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cause, sizeof cause, fmt, ap);
    va_end(ap);
    if (unit) snprintf(where, sizeof where, "%s %llu: ", unit, (unsigned long long)pos);
    snprintf(c->info->error, sizeof c->info->error, "%s: %s%s", c->src->name, where, cause);
    return -1;
}

int scan_emit(scan_ctx *c, double x, double y, double z) {
    const char *why = NULL;
    c->accepted++;
    if (c->decimate > 1 && (c->accepted - 1) % c->decimate != 0) {
        c->info->decimated++;
        return 0;
    }
    x *= c->scale;
    y *= c->scale;
    z *= c->scale;
    if (!isfinite(x) || !isfinite(y) || !isfinite(z))
        return scan_fail(c, "point %llu: coordinate overflows after scaling by %g",
                         (unsigned long long)(c->info->points + 1), c->scale);
    if (c->sink && c->sink(c->sink_ctx, x, y, z, &why) != 0) {
        char where[48];
        snprintf(where, sizeof where, "point %llu", (unsigned long long)(c->info->points + 1));
        return scan_fail(c, "%s: %s", where, why ? why : "refused by the consumer");
    }
    c->info->points++;
    return 0;
}

int scan_parse_double(const char **p, double *v) {
    const char *s = *p;
    char *end;
    while (*s == ' ' || *s == '\t') s++;
    // strtod also takes "nan", "inf" and hex; only a leading digit, sign or point is a number here,
    // except the NaN/Inf words which are reported as such.
    if (!(isdigit((unsigned char)*s) || *s == '-' || *s == '+' || *s == '.' || tolower((unsigned char)*s) == 'n' ||
          tolower((unsigned char)*s) == 'i'))
        return 1;
    *v = strtod(s, &end);
    if (end == s) return 1;
    *p = end;
    return isfinite(*v) ? 0 : 2;
}

int scan_parse_u64(const char *tok, uint64_t *v) {
    uint64_t r = 0;
    if (!tok || !*tok) return -1;
    for (const char *s = tok; *s; s++) {
        if (*s < '0' || *s > '9') return -1;
        unsigned d = (unsigned)(*s - '0');
        if (r > (UINT64_MAX - d) / 10u) return -1;
        r = r * 10u + d;
    }
    *v = r;
    return 0;
}

static int ends_with_ci(const char *name, const char *ext) {
    size_t n = strlen(name), e = strlen(ext);
    if (n < e) return 0;
    for (size_t i = 0; i < e; i++)
        if (tolower((unsigned char)name[n - e + i]) != ext[i]) return 0;
    return 1;
}

static scan_format format_from_name(const char *name) {
    static const struct { const char *ext; scan_format f; } exts[] = {
        {".xyz", SCAN_FMT_XYZ}, {".asc", SCAN_FMT_XYZ}, {".txt", SCAN_FMT_XYZ}, {".pts", SCAN_FMT_XYZ},
        {".csv", SCAN_FMT_CSV}, {".ply", SCAN_FMT_PLY}, {".pcd", SCAN_FMT_PCD},
    };
    for (size_t i = 0; i < sizeof exts / sizeof exts[0]; i++)
        if (ends_with_ci(name, exts[i].ext)) return exts[i].f;
    return SCAN_FMT_AUTO;
}

static int starts_with(const unsigned char *p, size_t n, const char *lit) {
    size_t k = strlen(lit);
    return n >= k && memcmp(p, lit, k) == 0;
}

// From the first bytes: PLY magic, a PCD header keyword, a header row with letters (CSV), else XYZ.
static scan_format format_from_bytes(const unsigned char *p, size_t n) {
    if (starts_with(p, n, "ply\n") || starts_with(p, n, "ply\r\n")) return SCAN_FMT_PLY;
    size_t i = 0;
    while (i < n) { // look at the first line that is not a '#' comment
        size_t j = i;
        while (j < n && p[j] != '\n') j++;
        if (starts_with(p + i, j - i, "# .PCD") || starts_with(p + i, j - i, "VERSION") ||
            starts_with(p + i, j - i, "FIELDS"))
            return SCAN_FMT_PCD;
        size_t k = i;
        while (k < j && (p[k] == ' ' || p[k] == '\t' || p[k] == '\r')) k++;
        if (k < j && p[k] != '#') {
            for (size_t m = k; m < j; m++)
                if (p[m] == 'x' || p[m] == 'X') {
                    // a letter x before any digit: a header row, unless it is a hex or exponent number
                    return SCAN_FMT_CSV;
                } else if (isdigit(p[m])) {
                    break;
                }
            return SCAN_FMT_XYZ;
        }
        i = j + 1;
    }
    return SCAN_FMT_XYZ;
}

static int read_src(scan_src *s, const scan_read_opts *opts, scan_sink sink, void *ctx, scan_read_info *info) {
    scan_ctx c = {0};
    scan_format f = opts ? opts->format : SCAN_FMT_AUTO;
    c.src = s;
    c.scale = opts && opts->scale != 0.0 ? opts->scale : 1.0;
    c.decimate = opts && opts->decimate > 1 ? opts->decimate : 1;
    c.sink = sink;
    c.sink_ctx = ctx;
    c.info = info;
    if (!isfinite(c.scale) || c.scale <= 0.0) return scan_fail(&c, "scale %g is not a positive finite number", c.scale);
    const unsigned char *head;
    size_t head_n = scan_src_peek(s, &head, 4096);
    if (head_n == 0) {
        if (s->io_errno) return scan_fail(&c, "read error: %s", strerror(s->io_errno));
        return scan_fail_byte(&c, 0, "empty file");
    }
    if (head_n >= 3 && head[0] == 0xEF && head[1] == 0xBB && head[2] == 0xBF) { // UTF-8 byte order mark
        scan_src_skip(s, 3);
        head_n = scan_src_peek(s, &head, 4096);
        if (head_n == 0) return scan_fail_byte(&c, 3, "no data after the byte order mark");
    }
    if (f == SCAN_FMT_AUTO) {
        f = format_from_name(s->name);
        scan_format sniffed = format_from_bytes(head, head_n);
        // .txt/.asc/.xyz exports with a header row ("//X,Y,Z", "x y z") read as CSV
        if (f == SCAN_FMT_AUTO || (f == SCAN_FMT_XYZ && sniffed == SCAN_FMT_CSV)) f = sniffed;
    }
    switch (f) {
    case SCAN_FMT_XYZ: return scan_read_xyz(&c);
    case SCAN_FMT_CSV: return scan_read_csv(&c);
    case SCAN_FMT_PLY:
    case SCAN_FMT_PLY_ASCII:
    case SCAN_FMT_PLY_BE: return scan_read_ply(&c);
    case SCAN_FMT_PCD: return scan_read_pcd(&c);
    case SCAN_FMT_AUTO: break;
    }
    return scan_fail(&c, "unknown format");
}

static void src_free(scan_src *s) {
    if (!s) return;
    free(s->chunk);
    free(s->text);
    free(s);
}

// A source with its line buffer, and its read chunk when it reads a file (for_file).
static scan_src *src_new(const char *name, int for_file, scan_read_info *info) {
    scan_src *s = calloc(1, sizeof *s);
    memset(info, 0, sizeof *info);
    if (s) s->text = malloc(SCAN_LINE_MAX + 2);
    if (s && for_file) s->chunk = malloc(SCAN_CHUNK_BYTES);
    if (!s || !s->text || (for_file && !s->chunk)) {
        snprintf(info->error, sizeof info->error, "%s: out of memory for the read buffers", name);
        src_free(s);
        return NULL;
    }
    s->name = name;
    s->fd = -1;
    s->size = UINT64_MAX;
    return s;
}

int scan_read(const char *path, const scan_read_opts *opts, scan_sink sink, void *ctx, scan_read_info *info) {
    struct stat st;
    if (!info) return -1;
    if (!path) {
        memset(info, 0, sizeof *info);
        snprintf(info->error, sizeof info->error, "(no file): no path given");
        return -1;
    }
    scan_src *s = src_new(path, 1, info);
    if (!s) return -1;
    s->fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (s->fd < 0) {
        snprintf(info->error, sizeof info->error, "%s: cannot open: %s", path, strerror(errno));
        src_free(s);
        return -1;
    }
    int r = -1;
    if (fstat(s->fd, &st) != 0) {
        snprintf(info->error, sizeof info->error, "%s: cannot stat: %s", path, strerror(errno));
    } else if (S_ISDIR(st.st_mode)) {
        snprintf(info->error, sizeof info->error, "%s: is a directory, not a scan file", path);
    } else if (!S_ISREG(st.st_mode)) {
        snprintf(info->error, sizeof info->error, "%s: not a regular file", path);
    } else {
        // Regular files never block; clearing O_NONBLOCK only matters for odd file systems.
        fcntl(s->fd, F_SETFL, fcntl(s->fd, F_GETFL) & ~O_NONBLOCK);
        s->size = (uint64_t)st.st_size;
        r = read_src(s, opts, sink, ctx, info);
    }
    close(s->fd);
    src_free(s);
    return r;
}

int scan_read_mem(const char *name, const unsigned char *data, size_t size, const scan_read_opts *opts,
                  scan_sink sink, void *ctx, scan_read_info *info) {
    if (!info) return -1;
    if (!name) name = "(memory)";
    scan_src *s = src_new(name, 0, info);
    if (!s) return -1;
    s->mem = data;
    s->mem_size = data ? size : 0;
    s->size = s->mem_size;
    int r = read_src(s, opts, sink, ctx, info);
    src_free(s);
    return r;
}
