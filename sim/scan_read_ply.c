// PLY reader: INTERIM until the full reader lands in this file (refuses clearly).
#include "scan_reader.h" // scan_read_ply

int scan_read_ply(scan_ctx *c) { return scan_fail(c, "PLY reader not built yet"); }
