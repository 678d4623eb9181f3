// ridgefit: the host tool. Dispatches to one subcommand per file (sim/cli/cmd_*.c).
#include <stdio.h>               // fprintf
#include <string.h>              // strcmp
#include "sim/cli/cmd.h"         // cmd_fit, cmd_distance, cmd_info, cmd_synth, cmd_sweep, cmd_template, cmd_log
#include "sim/common/json_out.h" // cli_print_version

typedef struct subcommand {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} subcommand;

static const subcommand subcommands[] = {
    {"fit", cmd_fit, "fit the ridge template to a scan and report h, w, pose, M, H, D"},
    {"distance", cmd_distance, "H and M between a template point file and a scan, timed"},
    {"info", cmd_info, "load a scan as fit would and describe it"},
    {"synth", cmd_synth, "synthesise a probe or laser scan of a ridged part, with its truth"},
    {"sweep", cmd_sweep, "M and H along one or two parameters around a fit (CSV and SVG)"},
    {"template", cmd_template, "write the points of a fit's reported template (from its JSON)"},
    {"log", cmd_log, "export ridge-board's inspection log (text, CSV or JSON)"},
};

static void usage(FILE *f) {
    fprintf(f, "usage: ridgefit COMMAND [options]   (ridgefit COMMAND --help for its options; ridgefit --version)\n");
    for (size_t i = 0; i < sizeof subcommands / sizeof subcommands[0]; i++)
        fprintf(f, "  %-9s %s\n", subcommands[i].name, subcommands[i].summary);
}

int main(int argc, char **argv) {
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version")) {
        cli_print_version("ridgefit");
        return 0;
    }
    for (size_t i = 0; i < sizeof subcommands / sizeof subcommands[0]; i++)
        if (!strcmp(argv[1], subcommands[i].name)) return subcommands[i].run(argc - 1, argv + 1);
    fprintf(stderr, "ridgefit: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
