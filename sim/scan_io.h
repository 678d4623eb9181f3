// Reading and writing scan files on the host: XYZ/ASC text, CSV with a header, PLY (ascii, binary
// little and big endian) and PCD (ascii, binary, binary_compressed). Readers stream points into a sink
// so no unbounded buffer is ever held; every error names the file, the line or byte offset, and the cause.
#ifndef SIM_SCAN_IO_H
#define SIM_SCAN_IO_H

#include <stddef.h>      // size_t
#include <stdint.h>      // uint64_t
#include "../core/cloud.h" // cloud

typedef enum scan_format {
    SCAN_FMT_AUTO = 0, // from the extension, then from the first bytes
    SCAN_FMT_XYZ,
    SCAN_FMT_CSV,
    SCAN_FMT_PLY,      // reading: any PLY encoding; writing: binary little endian
    SCAN_FMT_PLY_ASCII,
    SCAN_FMT_PLY_BE,
    SCAN_FMT_PCD,
} scan_format;

typedef struct scan_read_opts {
    scan_format format;
    double scale;      // multiply coordinates by this (1 for mm files, 1000 for files in metres)
    uint64_t decimate; // keep every k-th point (1 or 0: all); an explicit, reported user choice
} scan_read_opts;

typedef struct scan_read_info {
    uint64_t points;    // points delivered to the sink
    uint64_t skipped;   // NaN/unusable points the format allows and the reader dropped
    uint64_t decimated; // points left out by the decimate option
    char format[32];    // e.g. "pcd binary_compressed", "ply binary_little_endian"
    char error[512];    // "FILE: line N: cause" or "FILE: byte N: cause" when the read failed
} scan_read_info;

// Receives one point (already scaled); returns 0 to continue, non-zero to stop with that error
// (the reader then reports `sink_error` with the current position).
typedef int (*scan_sink)(void *ctx, double x, double y, double z, const char **sink_error);

// Reads path and streams its points into sink. Returns 0, or -1 with info->error set.
int scan_read(const char *path, const scan_read_opts *opts, scan_sink sink, void *ctx, scan_read_info *info);

// The same from a memory buffer (fuzzers, tests); name is used in messages.
int scan_read_mem(const char *name, const unsigned char *data, size_t size, const scan_read_opts *opts,
                  scan_sink sink, void *ctx, scan_read_info *info);

// Reads path into c (reset first, finalized after): a file over capacity is an error naming the capacity.
int scan_load_cloud(const char *path, const scan_read_opts *opts, cloud *c, scan_read_info *info);

// Writes n points. format: SCAN_FMT_XYZ, SCAN_FMT_PLY (binary LE), SCAN_FMT_PLY_ASCII, SCAN_FMT_PLY_BE.
// Returns 0, or -1 with a message in err.
int scan_write(const char *path, scan_format format, const float *x, const float *y, const float *z,
               size_t n, char *err, size_t err_size);

#endif
