/* Helpers shared by the C tests of the jam C API (compiled with each test program). */
#ifndef JAM_TEST_SUPPORT_H
#define JAM_TEST_SUPPORT_H

#include "jam.h"

#include <stdio.h>
#include <stdlib.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Failed checks so far; a test exits nonzero when it is not 0. */
extern int test_failures;

/* Failed checks printed at most; the rest are only counted. */
#define MAX_PRINTED_FAILURES 40

/* Records a failed check with a printf-style message and goes on. */
#define CHECK(cond, ...)                                                              \
    do {                                                                              \
        if (!(cond)) {                                                                \
            if (test_failures < MAX_PRINTED_FAILURES) {                               \
                fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond); \
                fprintf(stderr, __VA_ARGS__);                                         \
                fputc('\n', stderr);                                                  \
            }                                                                         \
            test_failures++;                                                          \
        }                                                                             \
    } while (0)

/* Runs a call that must succeed; stops the test when it does not. */
#define MUST(call)                                                                    \
    do {                                                                              \
        JamStatus must_status_ = (call);                                              \
        if (must_status_ != JAM_OK) {                                                 \
            fprintf(stderr, "%s:%d: %s failed: %s: %s\n", __FILE__, __LINE__, #call,  \
                    jam_status_name(must_status_), jam_last_error());                 \
            exit(2);                                                                  \
        }                                                                             \
    } while (0)

/* Checks that `call` returns `want` and that jam_last_error() contains `needle`. */
#define EXPECT_ERROR(call, want, needle) \
    expect_error_at(__FILE__, __LINE__, #call, (call), (want), (needle))
void expect_error_at(const char *file, int line, const char *text, JamStatus got,
                     JamStatus want, const char *needle);

/* Track ids of the demo scenario. */
#define DEMO_EGO 101        /* vehicle, eastbound towards the junction */
#define DEMO_CROSSING 202   /* vehicle, southbound towards the junction */
#define DEMO_PEDESTRIAN 303 /* pedestrian on the crosswalk, observed for the last 7 steps */
#define DEMO_PARKED 404     /* parked vehicle */
#define DEMO_CYCLIST 505    /* cyclist in the right lane */
#define DEMO_LOST 606       /* vehicle without a valid current state */

/* Adds the demo scenario: a junction with six lanes (one an interpolated turn), a road line,
 * a road edge, a crosswalk, a stop sign, two signals and six tracks, laid out in a local frame
 * and placed in a global frame rotated by 0.3 rad and shifted to (1200.5, -340.25). */
void add_demo_scenario(JamScenario *scenario);

/* Adds only the demo's tracks and traffic-signal states (what jam_scenario_clear_dynamic
 * removes). */
void add_demo_dynamic(JamScenario *scenario);

/* The demo's tracks' states: `out` receives JAM_HISTORY_STEPS states of track `id`. */
void demo_track_states(long long id, JamTrackState *out);

/* Tracks in the demo. */
#define DEMO_NUM_TRACKS 6

/* The demo as a tracker frame at step `t` (0..10, time 0.1 t s): the tracks valid then, in the
 * order add_demo_dynamic adds them; `*n` receives their number (at most DEMO_NUM_TRACKS). */
void demo_frame(int t, JamObject *objects, size_t *n);

/* The demo's two traffic-signal states (those add_demo_dynamic adds). */
#define DEMO_NUM_SIGNALS 2
void demo_signals(JamSignal *out);

/* 1 when two results hold the same numbers bit for bit, else 0 (and prints the first
 * difference, prefixed by `what`). */
int results_identical(const JamResult *a, const JamResult *b, const char *what);

/* The contents of a file, malloc'ed (free it); NULL on failure. */
void *read_file(const char *path, size_t *len);

/* A float array read from a scenario file. */
typedef struct FloatArray {
    size_t len;
    float *data;
} FloatArray;

/* What a scenario file holds besides the scenario: the pairs to predict and the reference
 * outputs for them, row i for pair i; or, in a tensor file, model inputs and the reference
 * outputs for them, row by row. */
typedef struct ScenarioFile {
    size_t num_pairs;
    JamTrackPair *pairs;
    FloatArray joint_interactions;    /* [pairs, 2, K, T, 4] */
    FloatArray joint_scores;          /* [pairs, 2, K] */
    FloatArray joint_probs;           /* [pairs, K] */
    FloatArray marginal_interactions; /* [pairs, 2, M, T, 4] */
    FloatArray marginal_scores;       /* [pairs, 2, M] */
    FloatArray ego_state;             /* model inputs, for tensor files: [rows, 11, 9] */
    FloatArray neighbors_state;       /* [rows, 33, 11, 9] */
    FloatArray map_lanes;             /* [rows, 2, 6, 100, 17] */
    FloatArray map_crosswalks;        /* [rows, 2, 4, 50, 3] */
} ScenarioFile;

/* Reads a scenario file written by the Rust side of the tests, adding its tracks and map to
 * `scenario` through the public add-functions. 0 on success. */
int read_scenario_file(const char *path, JamScenario *scenario, ScenarioFile *out);
void free_scenario_file(ScenarioFile *file);

/* ---- Session files: tracker frames and the Rust session's results (written by c_api.rs) */

/* One pair as the Rust Session gave it: float32 values as their bit patterns. */
typedef struct ExpectedPair {
    long long ids[2];
    int predicted;
    /* Predicted: the pose (float64 bits), the modes by rank, the four raw arrays. */
    unsigned long long pose[3];
    size_t num_modes;
    unsigned int *probability; /* [num_modes] */
    size_t *index;             /* [num_modes] */
    size_t raw_len[4];         /* marginal_interactions, marginal_scores, joint_interactions, */
    unsigned int *raw[4];      /* joint_scores */
    /* Fallbacks: the reason code and per agent num_steps points (x, y, heading, speed). */
    int fallback;
    size_t num_steps;
    unsigned int *points; /* [2][num_steps][4] */
} ExpectedPair;

typedef struct ExpectedSet {
    size_t len;
    ExpectedPair *pairs;
} ExpectedSet;

typedef struct SessionFrame {
    double time;
    size_t num_objects;
    JamObject *objects;
    size_t num_signals;
    JamSignal *signals;
} SessionFrame;

typedef struct SessionFile {
    size_t num_frames;
    SessionFrame *frames;
    size_t num_pairs;
    long long *pairs; /* [num_pairs][2] */
    long long ego;
    ExpectedSet expect_pairs;    /* predict(pairs) after the last frame */
    ExpectedSet expect_around;   /* predict_around(ego, defaults) */
    ExpectedSet expect_deadline; /* predict(pairs) with a zero deadline */
} SessionFile;

/* Reads a session file; 0 on success. */
int read_session_file(const char *path, SessionFile *out);
void free_session_file(SessionFile *file);

/* The number of differences (each reported with CHECK) between a session result and the
 * expected pairs: ids, predicted or not, pose, mode probabilities and indices, raw outputs;
 * fallback reasons and points. Bit for bit. */
int compare_session_result(const JamSessionResult *result, const ExpectedSet *expected,
                           const char *what);

#ifdef __cplusplus
}
#endif

#endif /* JAM_TEST_SUPPORT_H */
