// PCD reader: INTERIM until the full reader lands in this file (refuses clearly).
#include "scan_reader.h" // scan_read_pcd

int scan_read_pcd(scan_ctx *c) { return scan_fail(c, "PCD reader not built yet"); }
