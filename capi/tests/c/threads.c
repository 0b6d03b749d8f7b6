/* One predictor and one scenario shared by many threads through const pointers: every
 * concurrent prediction equals the sequential one bit for bit, and each thread's last error is
 * its own.
 *
 * usage: threads WEIGHTS THREADS ITERATIONS */
#include "support.h"

#include <pthread.h>
#include <string.h>

#define PAIRS 3
static const JamTrackPair pairs[PAIRS] = {
    {DEMO_EGO, DEMO_CROSSING}, {DEMO_PEDESTRIAN, DEMO_EGO}, {DEMO_CYCLIST, DEMO_PARKED}};

typedef struct Shared {
    const JamPredictor *predictor;
    const JamScenario *scenario;
    JamResult *single[PAIRS]; /* sequential jam_predict of each pair */
    JamResult *batch[PAIRS];  /* sequential jam_predict_batch of all pairs */
    int iterations;
} Shared;

typedef struct Worker {
    const Shared *shared;
    int id;
    int failures;
    pthread_t thread;
} Worker;

/* 1 when the last error of this thread is not empty right after a successful call. */
static int success_left_an_error(int id) {
    if (strcmp(jam_last_error(), "") != 0) {
        fprintf(stderr, "thread %d: a success left \"%s\"\n", id, jam_last_error());
        return 1;
    }
    return 0;
}

static void *work(void *arg) {
    Worker *w = arg;
    const Shared *sh = w->shared;
    int it;
    for (it = 0; it < sh->iterations; it++) {
        size_t i = (size_t)(w->id + it) % PAIRS, k;
        JamResult *r = NULL, *batch[PAIRS] = {NULL, NULL, NULL};
        char needle[64];
        JamStatus status;

        status = jam_predict(sh->predictor, sh->scenario, pairs[i].agent0, pairs[i].agent1, &r);
        if (status != JAM_OK) {
            fprintf(stderr, "thread %d: %s: %s\n", w->id, jam_status_name(status),
                    jam_last_error());
            w->failures++;
        } else {
            w->failures += !results_identical(r, sh->single[i], "concurrent single");
            jam_result_free(&r);
            w->failures += success_left_an_error(w->id);
        }

        /* This thread's error, while the others succeed or fail with their own. */
        status = jam_predict(sh->predictor, sh->scenario, 1000 + w->id, DEMO_EGO, &r);
        snprintf(needle, sizeof needle, "no track with id %d", 1000 + w->id);
        if (status != JAM_ERROR_INVALID_INPUT || strstr(jam_last_error(), needle) == NULL ||
            r != NULL) {
            fprintf(stderr, "thread %d: last error \"%s\"\n", w->id, jam_last_error());
            w->failures++;
        }

        if (it % 2 == 0) {
            status = jam_predict_batch(sh->predictor, sh->scenario, pairs, PAIRS, batch);
            if (status != JAM_OK) {
                fprintf(stderr, "thread %d batch: %s\n", w->id, jam_last_error());
                w->failures++;
            } else {
                w->failures += success_left_an_error(w->id);
                for (k = 0; k < PAIRS; k++) {
                    w->failures += !results_identical(batch[k], sh->batch[k], "concurrent batch");
                    jam_result_free(&batch[k]);
                }
            }
        }
    }
    return NULL;
}

int main(int argc, char **argv) {
    JamPredictor *predictor = NULL;
    JamScenario *scenario = NULL;
    Shared shared;
    Worker *workers;
    int threads, t, failures = 0;
    size_t i;

    if (argc != 4) {
        fprintf(stderr, "usage: %s WEIGHTS THREADS ITERATIONS\n", argv[0]);
        return 2;
    }
    threads = atoi(argv[2]);
    memset(&shared, 0, sizeof shared);
    shared.iterations = atoi(argv[3]);
    MUST(jam_predictor_load(argv[1], &predictor));
    MUST(jam_scenario_new(&scenario));
    add_demo_scenario(scenario);
    shared.predictor = predictor;
    shared.scenario = scenario;

    /* Sequential reference results, computed before any thread starts. */
    for (i = 0; i < PAIRS; i++) {
        MUST(jam_predict(predictor, scenario, pairs[i].agent0, pairs[i].agent1,
                         &shared.single[i]));
    }
    MUST(jam_predict_batch(predictor, scenario, pairs, PAIRS, shared.batch));

    workers = calloc((size_t)threads, sizeof *workers);
    for (t = 0; t < threads; t++) {
        workers[t].shared = &shared;
        workers[t].id = t;
        if (pthread_create(&workers[t].thread, NULL, work, &workers[t]) != 0) {
            fprintf(stderr, "pthread_create failed\n");
            return 2;
        }
    }
    for (t = 0; t < threads; t++) {
        pthread_join(workers[t].thread, NULL);
        failures += workers[t].failures;
    }
    free(workers);

    /* The sequential results still hold after the threads are done. */
    for (i = 0; i < PAIRS; i++) {
        JamResult *r = NULL;
        MUST(jam_predict(predictor, scenario, pairs[i].agent0, pairs[i].agent1, &r));
        failures += !results_identical(r, shared.single[i], "after the threads");
        MUST(jam_result_free(&r));
        MUST(jam_result_free(&shared.single[i]));
        MUST(jam_result_free(&shared.batch[i]));
    }
    MUST(jam_scenario_free(&scenario));
    MUST(jam_predictor_free(&predictor));
    if (failures != 0) {
        fprintf(stderr, "%d failures\n", failures);
        return 1;
    }
    printf("threads: %d threads x %d iterations, every result bit-identical to the sequential "
           "one\n",
           threads, shared.iterations);
    return 0;
}
