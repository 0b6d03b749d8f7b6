/* The shared bad inputs (tests/data/error_cases.json, passed by tests/c_api.rs as arguments):
 * each call fails with the status of the case's error kind, by the one kind -> status table.
 * Usage: error_kinds WEIGHTS (GROUP PATH STATUS_NAME)...  with GROUP `weights` or `pairs`. */
#include <stdio.h>
#include <string.h>

#include "jam.h"

int main(int argc, char **argv) {
    JamPredictor *predictor = NULL;
    int failures = 0, i;
    if (argc < 2 || (argc - 2) % 3 != 0) {
        fprintf(stderr, "usage: %s WEIGHTS (GROUP PATH STATUS_NAME)...\n", argv[0]);
        return 2;
    }
    if (jam_predictor_load(argv[1], &predictor) != JAM_OK) {
        fprintf(stderr, "loading %s: %s\n", argv[1], jam_last_error());
        return 2;
    }
    for (i = 2; i + 2 < argc; i += 3) {
        const char *group = argv[i], *path = argv[i + 1], *want = argv[i + 2];
        JamStatus status;
        if (strcmp(group, "weights") == 0) {
            JamPredictor *p = NULL;
            status = jam_predictor_load(path, &p);
            jam_predictor_free(&p);
        } else {
            JamResult *r = NULL;
            status = jam_predict_scene_file(predictor, path, &r);
            jam_result_free(&r);
        }
        if (strcmp(jam_status_name(status), want) != 0) {
            fprintf(stderr, "%s %s: %s (%s), expected %s\n", group, path, jam_status_name(status),
                    jam_last_error(), want);
            failures++;
        }
    }
    jam_predictor_free(&predictor);
    if (failures) {
        return 1;
    }
    printf("error kinds: %d cases agree\n", (argc - 2) / 3);
    return 0;
}
