/* The smallest program: links the library found by pkg-config and checks that the library's
 * version is the header's. */
#include "jam.h"

#include <stdio.h>
#include <string.h>

int main(void) {
    char header[32];
    snprintf(header, sizeof header, "%d.%d.%d", JAM_VERSION_MAJOR, JAM_VERSION_MINOR,
             JAM_VERSION_PATCH);
    printf("jam %s (header %s)\n", jam_version(), header);
    return strcmp(jam_version(), header) == 0 ? 0 : 1;
}
