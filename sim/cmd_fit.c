// PLACEHOLDER until its issue lands: refuses clearly rather than pretending.
#include <stdio.h> // fprintf
#include "cmd.h"   // cmd_fit

int cmd_fit(int argc, char **argv) {
    (void)argc;
    (void)argv;
    fprintf(stderr, "ridgefit fit: not built yet\n");
    return 2;
}
