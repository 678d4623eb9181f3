// PLACEHOLDER until the board issue lands.
#include <stdio.h> // fprintf

int main(void) {
    fprintf(stderr, "ridge-board: not built yet\n");
    return 3;
}
