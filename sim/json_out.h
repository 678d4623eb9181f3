// JSON output shared by the host tools (ridgefit's subcommands, ridge-sim, the synthesiser's truth
// sidecar): one string escaper, one `{"status": "error", ...}` object, one CLI failure printer, so
// every tool's error output has the same shape and escaping.
#ifndef SIM_JSON_OUT_H
#define SIM_JSON_OUT_H

#include <stdio.h> // FILE

// Writes s as a JSON string, quotes included: '"' and '\' backslash-escaped, bytes below 0x20 as
// \u00XX, every other byte as it is (UTF-8 passes through).
void json_out_str(FILE *f, const char *s);

// Writes {"status": "error", "error": MSG} and a newline (MSG escaped by json_out_str).
void json_out_error(FILE *f, const char *msg);

// 1 when "--json" stands anywhere in argv[1..argc), else 0: looked for before the other options, so
// an error in an option before it is printed as JSON too.
int cli_wants_json(int argc, char **argv);

// A subcommand's failure: with json, the error object on standard output; otherwise "WHO: MSG" on
// standard error. Returns status, so `return cli_fail(...)` ends the command with it.
int cli_fail(const char *who, int json, int status, const char *msg);

#endif
