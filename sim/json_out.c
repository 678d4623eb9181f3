// JSON output shared by the host tools (see json_out.h).
#include <string.h>   // strcmp
#include "json_out.h" // json_out_str

void json_out_str(FILE *f, const char *s) {
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\') fprintf(f, "\\%c", *p);
        else if (*p < 0x20) fprintf(f, "\\u%04x", *p);
        else fputc(*p, f);
    }
    fputc('"', f);
}

void json_out_error(FILE *f, const char *msg) {
    fprintf(f, "{\"status\": \"error\", \"error\": ");
    json_out_str(f, msg);
    fprintf(f, "}\n");
}

int cli_wants_json(int argc, char **argv) {
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--json")) return 1;
    return 0;
}

int cli_fail(const char *who, int json, int status, const char *msg) {
    if (json) json_out_error(stdout, msg);
    else fprintf(stderr, "%s: %s\n", who, msg);
    return status;
}
