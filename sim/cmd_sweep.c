// PLACEHOLDER until its issue lands: refuses clearly rather than pretending.
#include <stdio.h> // fprintf
#include "cmd.h"   // cmd_sweep

int cmd_sweep(int argc, char **argv) {
    (void)argc;
    (void)argv;
    fprintf(stderr, "ridgefit sweep: not built yet\n");
    return 2;
}
