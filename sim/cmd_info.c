// PLACEHOLDER until its issue lands: refuses clearly rather than pretending.
#include <stdio.h> // fprintf
#include "cmd.h"   // cmd_info

int cmd_info(int argc, char **argv) {
    (void)argc;
    (void)argv;
    fprintf(stderr, "ridgefit info: not built yet\n");
    return 2;
}
