// PLACEHOLDER until its issue lands: refuses clearly rather than pretending.
#include <stdio.h> // fprintf
#include "cmd.h"   // cmd_synth

int cmd_synth(int argc, char **argv) {
    (void)argc;
    (void)argv;
    fprintf(stderr, "ridgefit synth: not built yet\n");
    return 2;
}
