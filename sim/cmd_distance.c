// PLACEHOLDER until its issue lands: refuses clearly rather than pretending.
#include <stdio.h> // fprintf
#include "cmd.h"   // cmd_distance

int cmd_distance(int argc, char **argv) {
    (void)argc;
    (void)argv;
    fprintf(stderr, "ridgefit distance: not built yet\n");
    return 2;
}
