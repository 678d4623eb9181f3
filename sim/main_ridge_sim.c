// PLACEHOLDER until the board issue lands.
#include <stdio.h> // fprintf

int main(void) {
    fprintf(stderr, "ridge-sim: not built yet\n");
    return 3;
}
