/* The session API (jam_session_*) from C.
 *
 *   session womd WEIGHTS MAP.tfrecord MAP.json SESSION.txt
 *     replays the frames of SESSION.txt (a WOMD scenario, written by c_api.rs) through a
 *     session on the scenario's map (from the .tfrecord, then from the ScenarioInput JSON) and
 *     compares every prediction with the Rust Session's, bit for bit: the pairs, the pairs
 *     around the ego, a zero deadline (only fallbacks), and the pairs again without it.
 *   session interaction WEIGHTS MAP.osm TRACKS.csv SESSION.txt FRAMES OTHER.json
 *     the INTERACTION test recording: a session on the Lanelet2 map (needing origin (0, 0)),
 *     fed the frames jam_tracks_read gives (which must equal SESSION.txt's, written by
 *     c_api.rs from the CSV's columns; FRAMES of them in all), predicts what the Rust Session
 *     predicts, bit for bit; the map's warnings; an origin refused for another format; misuse
 *     of the jam_tracks_* functions.
 *   session demo WEIGHTS
 *     the demo scenario of support.c: a session on its JamScenario's map, fed its tracks frame
 *     by frame, predicts what jam_predict predicts from the scenario, bit for bit; fallback
 *     reasons, a hand-worked constant-velocity fallback, and misuse (NULLs, bad frames and
 *     arguments: the status, the message, nothing written, the session unchanged).
 */
#include "support.h"

#include <math.h>
#include <string.h>

static void replay(JamSession *session, const SessionFile *file, const char *what) {
    size_t i;
    for (i = 0; i < file->num_frames; i++) {
        const SessionFrame *f = &file->frames[i];
        JamObserveReport report;
        MUST(jam_session_observe(session, f->time, f->objects, f->num_objects, f->signals,
                                 f->num_signals, &report));
        CHECK(report.step == (int64_t)i && report.missed_steps == 0,
              "%s: frame %zu filled step %lld (missed %lld)", what, i, (long long)report.step,
              (long long)report.missed_steps);
    }
}

static JamSessionResult *predict_pairs(JamSession *session, const SessionFile *file) {
    JamSessionResult *result = NULL;
    int64_t *ids = (int64_t *)calloc(2 * file->num_pairs + 1, sizeof(int64_t));
    size_t i;
    if (ids == NULL) {
        exit(2);
    }
    for (i = 0; i < 2 * file->num_pairs; i++) {
        ids[i] = file->pairs[i];
    }
    MUST(jam_session_predict(session, ids, file->num_pairs, &result));
    free(ids);
    return result;
}

static int womd(const char *weights, const char *tfrecord, const char *json, const char *path) {
    JamPredictor *predictor = NULL;
    JamSession *session = NULL;
    JamSessionResult *result = NULL;
    JamSessionResultInfo info;
    SessionFile file;
    if (read_session_file(path, &file) != 0) {
        fprintf(stderr, "cannot read %s\n", path);
        return 2;
    }
    CHECK(file.num_frames == 11 && file.num_pairs > 0 && file.expect_pairs.len == file.num_pairs,
          "the session file: %zu frames, %zu pairs", file.num_frames, file.num_pairs);
    MUST(jam_predictor_load(weights, &predictor));
    MUST(jam_session_new_from_map_file(predictor, tfrecord, NULL, &session));
    /* The session keeps the model: the predictor may go first. */
    MUST(jam_predictor_free(&predictor));
    replay(session, &file, "tfrecord map");

    result = predict_pairs(session, &file);
    compare_session_result(result, &file.expect_pairs, "pairs at step 10");
    MUST(jam_session_result_info(result, &info));
    CHECK(info.step == 10 && fabs(info.time - 1.0) < 1e-9 && info.num_predicted == info.num_pairs,
          "info: step %lld, time %g, %zu of %zu predicted", (long long)info.step, info.time,
          info.num_predicted, info.num_pairs);
    CHECK(info.total_ms > 0.0 && info.network_ms > 0.0 && info.scenes_ms > 0.0 &&
              info.network_ms + info.scenes_ms <= info.total_ms * 1.0001,
          "timing: scenes %g ms, network %g ms, total %g ms", info.scenes_ms, info.network_ms,
          info.total_ms);
    MUST(jam_session_result_free(&result));

    MUST(jam_session_predict_around(session, file.ego, NULL, &result));
    compare_session_result(result, &file.expect_around, "around the ego");
    MUST(jam_session_result_free(&result));

    MUST(jam_session_set_deadline_ms(session, 0.0));
    result = predict_pairs(session, &file);
    compare_session_result(result, &file.expect_deadline, "zero deadline");
    MUST(jam_session_result_info(result, &info));
    CHECK(info.num_predicted == 0, "zero deadline: %zu predicted", info.num_predicted);
    MUST(jam_session_result_free(&result));

    MUST(jam_session_set_deadline_ms(session, -1.0));
    result = predict_pairs(session, &file);
    compare_session_result(result, &file.expect_pairs, "pairs again, no deadline");
    MUST(jam_session_result_free(&result));
    MUST(jam_session_free(&session));

    /* The same map as ScenarioInput JSON. */
    MUST(jam_predictor_load(weights, &predictor));
    MUST(jam_session_new_from_map_file(predictor, json, NULL, &session));
    replay(session, &file, "json map");
    result = predict_pairs(session, &file);
    compare_session_result(result, &file.expect_pairs, "pairs at step 10, JSON map");
    MUST(jam_session_result_free(&result));
    MUST(jam_session_free(&session));
    MUST(jam_predictor_free(&predictor));
    free_session_file(&file);
    return 0;
}

/* 1 when two objects hold the same numbers bit for bit. */
static int same_object(const JamObject *a, const JamObject *b) {
    return a->id == b->id && a->object_type == b->object_type &&
           memcmp(&a->x, &b->x, sizeof(double)) == 0 && memcmp(&a->y, &b->y, sizeof(double)) == 0 &&
           memcmp(&a->z, &b->z, sizeof(double)) == 0 &&
           memcmp(&a->heading, &b->heading, sizeof(double)) == 0 &&
           memcmp(&a->vx, &b->vx, sizeof(double)) == 0 &&
           memcmp(&a->vy, &b->vy, sizeof(double)) == 0 &&
           memcmp(&a->length, &b->length, sizeof(double)) == 0 &&
           memcmp(&a->width, &b->width, sizeof(double)) == 0 &&
           memcmp(&a->height, &b->height, sizeof(double)) == 0;
}

static int interaction(const char *weights, const char *osm, const char *csv, const char *path,
                       size_t want_frames, const char *other_json) {
    JamPredictor *predictor = NULL;
    JamSession *session = NULL;
    JamSessionResult *result = NULL;
    JamTracks *tracks = NULL;
    JamTracksFrameInfo info;
    JamObject objects[8];
    char *warnings = NULL;
    const char *paths[2];
    const char *missing = "no-such-dir/vehicle_tracks_000.csv";
    size_t count = 0, k, i;
    SessionFile file;
    if (read_session_file(path, &file) != 0) {
        fprintf(stderr, "cannot read %s\n", path);
        return 2;
    }
    CHECK(file.num_frames == 41 && file.num_pairs == 1 && file.expect_pairs.len == 1,
          "the session file: %zu frames, %zu pairs", file.num_frames, file.num_pairs);
    MUST(jam_predictor_load(weights, &predictor));

    /* The map is in lat/lon: without its origin it is refused, with one it loads. */
    EXPECT_ERROR(jam_session_new_from_map_file(predictor, osm, NULL, &session),
                 JAM_ERROR_INVALID_INPUT, "origin");
    CHECK(session == NULL, "a refused map wrote the session");
    EXPECT_ERROR(jam_session_new_from_map_file_origin(predictor, other_json, 0.0, 0.0, NULL,
                                                      &session),
                 JAM_ERROR_INVALID_INPUT, "Lanelet2");
    EXPECT_ERROR(jam_session_new_from_map_file_origin(predictor, osm, NAN, 0.0, NULL, &session),
                 JAM_ERROR_INVALID_INPUT, "origin");
    EXPECT_ERROR(jam_session_new_from_map_file_origin(NULL, osm, 0.0, 0.0, NULL, &session),
                 JAM_ERROR_NULL_ARGUMENT, "predictor");
    CHECK(session == NULL, "a refused map wrote the session");
    MUST(jam_session_new_from_map_file_origin(predictor, osm, 0.0, 0.0, NULL, &session));
    MUST(jam_predictor_free(&predictor));
    MUST(jam_session_map_warnings(session, &warnings));
    CHECK(warnings != NULL, "no warnings string");
    MUST(jam_string_free(&warnings));
    CHECK(warnings == NULL, "jam_string_free left the pointer");
    EXPECT_ERROR(jam_session_map_warnings(session, NULL), JAM_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(jam_session_map_warnings(NULL, &warnings), JAM_ERROR_NULL_ARGUMENT, "session");

    /* The tracks, against the file's frames (the CSV's rows). */
    paths[0] = csv;
    MUST(jam_tracks_read(paths, 1, &tracks));
    MUST(jam_tracks_frame_count(tracks, &count));
    CHECK(count == want_frames, "%zu frames, expected %zu", count, want_frames);
    for (k = 0; k < file.num_frames && k < count; k++) {
        const SessionFrame *f = &file.frames[k];
        JamObserveReport report;
        MUST(jam_tracks_frame_info(tracks, k, &info));
        CHECK(memcmp(&info.time, &f->time, sizeof(double)) == 0, "frame %zu: time %.17g, expected %.17g",
              k, info.time, f->time);
        CHECK(info.objects_len == f->num_objects && info.objects_len <= 8,
              "frame %zu: %zu objects, expected %zu", k, info.objects_len, f->num_objects);
        if (info.objects_len != f->num_objects || info.objects_len > 8) {
            continue;
        }
        MUST(jam_tracks_frame_objects(tracks, k, objects, info.objects_len));
        for (i = 0; i < info.objects_len; i++) {
            CHECK(same_object(&objects[i], &f->objects[i]), "frame %zu object %zu (id %lld)", k, i,
                  (long long)objects[i].id);
        }
        MUST(jam_session_observe(session, info.time, objects, info.objects_len, NULL, 0, &report));
        CHECK(report.step == (int64_t)k, "frame %zu filled step %lld", k, (long long)report.step);
    }
    result = predict_pairs(session, &file);
    compare_session_result(result, &file.expect_pairs, "pair (1, 2) at frame 40");
    MUST(jam_session_result_free(&result));
    MUST(jam_session_predict_around(session, file.ego, NULL, &result));
    compare_session_result(result, &file.expect_around, "around car 1");
    MUST(jam_session_result_free(&result));
    MUST(jam_session_set_deadline_ms(session, 0.0));
    result = predict_pairs(session, &file);
    compare_session_result(result, &file.expect_deadline, "zero deadline");
    MUST(jam_session_result_free(&result));
    MUST(jam_session_free(&session));

    /* Misuse of the tracks functions: the status, the message, nothing written. */
    MUST(jam_tracks_frame_info(tracks, 0, &info));
    EXPECT_ERROR(jam_tracks_frame_info(tracks, count, &info), JAM_ERROR_INVALID_INPUT, "frames");
    EXPECT_ERROR(jam_tracks_frame_info(NULL, 0, &info), JAM_ERROR_NULL_ARGUMENT, "tracks");
    EXPECT_ERROR(jam_tracks_frame_info(tracks, 0, NULL), JAM_ERROR_NULL_ARGUMENT, "out");
    EXPECT_ERROR(jam_tracks_frame_count(tracks, NULL), JAM_ERROR_NULL_ARGUMENT, "out");
    objects[0].id = -77;
    EXPECT_ERROR(jam_tracks_frame_objects(tracks, 0, objects, info.objects_len + 1),
                 JAM_ERROR_INVALID_INPUT, "objects_len");
    CHECK(objects[0].id == -77, "a refused copy wrote the objects");
    EXPECT_ERROR(jam_tracks_frame_objects(tracks, 0, NULL, info.objects_len),
                 JAM_ERROR_NULL_ARGUMENT, "objects");
    EXPECT_ERROR(jam_tracks_frame_objects(tracks, count, objects, 0), JAM_ERROR_INVALID_INPUT,
                 "frames");
    MUST(jam_tracks_free(&tracks));
    CHECK(tracks == NULL, "jam_tracks_free left the pointer");
    MUST(jam_tracks_free(&tracks));
    MUST(jam_tracks_free(NULL));
    EXPECT_ERROR(jam_tracks_read(NULL, 1, &tracks), JAM_ERROR_NULL_ARGUMENT, "paths");
    EXPECT_ERROR(jam_tracks_read(paths, 0, &tracks), JAM_ERROR_INVALID_INPUT, "no track file");
    EXPECT_ERROR(jam_tracks_read(paths, 1, NULL), JAM_ERROR_NULL_ARGUMENT, "out");
    paths[1] = NULL;
    EXPECT_ERROR(jam_tracks_read(paths, 2, &tracks), JAM_ERROR_NULL_ARGUMENT, "paths[1]");
    paths[1] = missing;
    EXPECT_ERROR(jam_tracks_read(paths, 2, &tracks), JAM_ERROR_IO, "no-such-dir");
    paths[0] = osm;
    EXPECT_ERROR(jam_tracks_read(paths, 1, &tracks), JAM_ERROR_FORMAT, "track_id");
    CHECK(tracks == NULL, "a refused read wrote the tracks");
    free_session_file(&file);
    return 0;
}

/* Feeds the demo's frames 0..last (the signals with the last one). */
static void feed_demo(JamSession *session, int last) {
    int t;
    for (t = 0; t <= last; t++) {
        JamObject objects[DEMO_NUM_TRACKS];
        JamSignal signals[DEMO_NUM_SIGNALS];
        JamObserveReport report;
        size_t n;
        demo_frame(t, objects, &n);
        demo_signals(signals);
        MUST(jam_session_observe(session, 0.1 * t, objects, n, signals,
                                 t == 10 ? DEMO_NUM_SIGNALS : 0, &report));
        CHECK(report.step == t, "demo frame %d filled step %lld", t, (long long)report.step);
    }
}

static JamSessionPair pair_of(const JamSessionResult *result, size_t i) {
    JamSessionPair p;
    MUST(jam_session_result_pair(result, i, &p));
    return p;
}

static void expect_session_unchanged(JamSession *session, JamScenario *scenario,
                                     const JamPredictor *predictor, const char *what);

static int demo(const char *weights) {
    JamPredictor *predictor = NULL;
    JamScenario *scenario = NULL;
    JamSession *session = NULL, *untouched = NULL;
    JamSessionResult *result = NULL, *sentinel = (JamSessionResult *)&test_failures;
    JamSessionOptions options = jam_session_options_default();
    JamAroundPolicy policy = jam_around_policy_default();
    JamObserveReport report;
    JamSessionPair p;
    JamObject objects[DEMO_NUM_TRACKS];
    JamTrackState states[JAM_HISTORY_STEPS];
    int64_t pairs[4];
    size_t n, k;
    MUST(jam_predictor_load(weights, &predictor));
    MUST(jam_scenario_new(&scenario));
    add_demo_scenario(scenario);

    CHECK(options.deadline_ms < 0.0 && options.max_batch == 8 && options.min_history_steps == 2,
          "default options");
    CHECK(policy.k == 4 && policy.max_distance == 60.0 && policy.horizon == 8.0,
          "default policy");

    /* Creating: NULLs, bad options, bad files; nothing written. */
    session = (JamSession *)&test_failures;
    EXPECT_ERROR(jam_session_new(NULL, scenario, NULL, &session), JAM_ERROR_NULL_ARGUMENT,
                 "predictor");
    EXPECT_ERROR(jam_session_new(predictor, NULL, NULL, &session), JAM_ERROR_NULL_ARGUMENT,
                 "map_source");
    EXPECT_ERROR(jam_session_new(predictor, scenario, NULL, NULL), JAM_ERROR_NULL_ARGUMENT,
                 "out");
    options.max_batch = 0;
    EXPECT_ERROR(jam_session_new(predictor, scenario, &options, &session),
                 JAM_ERROR_INVALID_INPUT, "max_batch");
    options = jam_session_options_default();
    options.min_history_steps = 12;
    EXPECT_ERROR(jam_session_new(predictor, scenario, &options, &session),
                 JAM_ERROR_INVALID_INPUT, "min_history_steps");
    options = jam_session_options_default();
    options.deadline_ms = NAN;
    EXPECT_ERROR(jam_session_new(predictor, scenario, &options, &session),
                 JAM_ERROR_INVALID_INPUT, "deadline_ms");
    options = jam_session_options_default();
    EXPECT_ERROR(jam_session_new_from_map_file(predictor, NULL, NULL, &session),
                 JAM_ERROR_NULL_ARGUMENT, "path");
    EXPECT_ERROR(jam_session_new_from_map_file(predictor, "/nonexistent/map.json", NULL, &session),
                 JAM_ERROR_IO, "/nonexistent/map.json");
    EXPECT_ERROR(jam_session_new_from_map_file(predictor, "map.txt", NULL, &session),
                 JAM_ERROR_INVALID_INPUT, "a map file is");
    CHECK(session == (JamSession *)&test_failures, "out written on failure");
    session = NULL;

    MUST(jam_session_new(predictor, scenario, NULL, &session));
    MUST(jam_session_new(predictor, scenario, NULL, &untouched));

    /* Before any frame. */
    pairs[0] = DEMO_EGO;
    pairs[1] = DEMO_CROSSING;
    result = sentinel;
    EXPECT_ERROR(jam_session_predict(session, pairs, 1, &result), JAM_ERROR_INVALID_INPUT,
                 "before any frame");
    EXPECT_ERROR(jam_session_predict_around(session, DEMO_EGO, NULL, &result),
                 JAM_ERROR_INVALID_INPUT, "before any frame");
    CHECK(result == sentinel, "out written on failure");
    result = NULL;

    /* Observing: NULLs and bad frames, each refused with the session unchanged (checked at
     * the end: the predictions are still those of the scenario). The report stays unwritten. */
    feed_demo(session, 4);
    memset(&report, 0x5a, sizeof report);
    demo_frame(5, objects, &n);
    EXPECT_ERROR(jam_session_observe(NULL, 0.5, objects, n, NULL, 0, &report),
                 JAM_ERROR_NULL_ARGUMENT, "session");
    EXPECT_ERROR(jam_session_observe(session, 0.5, NULL, n, NULL, 0, &report),
                 JAM_ERROR_NULL_ARGUMENT, "objects");
    EXPECT_ERROR(jam_session_observe(session, 0.5, objects, n, NULL, 1, &report),
                 JAM_ERROR_NULL_ARGUMENT, "signals");
    EXPECT_ERROR(jam_session_observe(session, NAN, objects, n, NULL, 0, &report),
                 JAM_ERROR_INVALID_INPUT, "not finite");
    EXPECT_ERROR(jam_session_observe(session, 0.4, objects, n, NULL, 0, &report),
                 JAM_ERROR_INVALID_INPUT, "not after");
    EXPECT_ERROR(jam_session_observe(session, 0.45, objects, n, NULL, 0, &report),
                 JAM_ERROR_INVALID_INPUT, "off the 10 Hz grid");
    objects[1].id = objects[0].id;
    EXPECT_ERROR(jam_session_observe(session, 0.5, objects, n, NULL, 0, &report),
                 JAM_ERROR_INVALID_INPUT, "appears twice");
    demo_frame(5, objects, &n);
    objects[2].object_type = 7;
    EXPECT_ERROR(jam_session_observe(session, 0.5, objects, n, NULL, 0, &report),
                 JAM_ERROR_INVALID_INPUT, "type");
    demo_frame(5, objects, &n);
    objects[0].y = NAN;
    EXPECT_ERROR(jam_session_observe(session, 0.5, objects, n, NULL, 0, &report),
                 JAM_ERROR_INVALID_INPUT, "y");
    demo_frame(5, objects, &n);
    objects[3].heading = 1e39; /* finite as a double, not as the model's float32 */
    EXPECT_ERROR(jam_session_observe(session, 0.5, objects, n, NULL, 0, &report),
                 JAM_ERROR_INVALID_INPUT, "heading");
    demo_frame(5, objects, &n);
    {
        JamSignal bad[DEMO_NUM_SIGNALS];
        demo_signals(bad);
        bad[1].state = 9;
        EXPECT_ERROR(jam_session_observe(session, 0.5, objects, n, bad, DEMO_NUM_SIGNALS, &report),
                     JAM_ERROR_INVALID_INPUT, "state");
        demo_signals(bad);
        bad[0].stop_point.x = INFINITY;
        EXPECT_ERROR(jam_session_observe(session, 0.5, objects, n, bad, DEMO_NUM_SIGNALS, &report),
                     JAM_ERROR_INVALID_INPUT, "stop point");
    }
    for (k = 0; k < sizeof report; k++) {
        CHECK(((unsigned char *)&report)[k] == 0x5a, "report written on failure (byte %zu)", k);
    }
    /* The next good frame is step 5, right after step 4: the refused ones left no trace. */
    MUST(jam_session_observe(session, 0.5, objects, n, NULL, 0, &report));
    CHECK(report.step == 5 && report.missed_steps == 0 && report.agents == DEMO_NUM_TRACKS &&
              report.dropped == 0,
          "after refused frames: step %lld, missed %lld, %zu agents", (long long)report.step,
          (long long)report.missed_steps, report.agents);
    /* A NULL report is fine. */
    demo_frame(6, objects, &n);
    MUST(jam_session_observe(session, 0.6, objects, n, NULL, 0, NULL));
    {
        int t;
        for (t = 7; t <= 10; t++) {
            JamSignal signals[DEMO_NUM_SIGNALS];
            demo_frame(t, objects, &n);
            demo_signals(signals);
            MUST(jam_session_observe(session, 0.1 * t, objects, n, signals,
                                     t == 10 ? DEMO_NUM_SIGNALS : 0, &report));
        }
    }
    CHECK(report.step == 10 && report.agents == DEMO_NUM_TRACKS, "step 10: %zu agents",
          report.agents);

    /* Predicting: NULLs, unknown ids, a pair of one agent, bad policies, bad deadlines. */
    result = sentinel;
    EXPECT_ERROR(jam_session_predict(NULL, pairs, 1, &result), JAM_ERROR_NULL_ARGUMENT,
                 "session");
    EXPECT_ERROR(jam_session_predict(session, NULL, 1, &result), JAM_ERROR_NULL_ARGUMENT,
                 "pairs");
    EXPECT_ERROR(jam_session_predict(session, pairs, 1, NULL), JAM_ERROR_NULL_ARGUMENT, "out");
    pairs[1] = 999;
    EXPECT_ERROR(jam_session_predict(session, pairs, 1, &result), JAM_ERROR_INVALID_INPUT,
                 "track id 999 is not held");
    pairs[1] = DEMO_EGO;
    EXPECT_ERROR(jam_session_predict(session, pairs, 1, &result), JAM_ERROR_INVALID_INPUT,
                 "itself");
    pairs[1] = DEMO_CROSSING;
    EXPECT_ERROR(jam_session_predict_around(session, 999, NULL, &result),
                 JAM_ERROR_INVALID_INPUT, "not observed");
    EXPECT_ERROR(jam_session_predict_around(session, DEMO_LOST, NULL, &result),
                 JAM_ERROR_INVALID_INPUT, "not observed");
    policy.horizon = NAN;
    EXPECT_ERROR(jam_session_predict_around(session, DEMO_EGO, &policy, &result),
                 JAM_ERROR_INVALID_INPUT, "horizon");
    policy = jam_around_policy_default();
    policy.max_distance = -1.0;
    EXPECT_ERROR(jam_session_predict_around(session, DEMO_EGO, &policy, &result),
                 JAM_ERROR_INVALID_INPUT, "max_distance");
    policy = jam_around_policy_default();
    CHECK(result == sentinel, "out written on failure");
    result = NULL;
    EXPECT_ERROR(jam_session_set_deadline_ms(NULL, 1.0), JAM_ERROR_NULL_ARGUMENT, "session");
    EXPECT_ERROR(jam_session_set_deadline_ms(session, NAN), JAM_ERROR_INVALID_INPUT,
                 "deadline_ms");
    EXPECT_ERROR(jam_session_set_deadline_ms(session, INFINITY), JAM_ERROR_INVALID_INPUT,
                 "deadline_ms");
    EXPECT_ERROR(jam_session_warm_up(NULL, NULL), JAM_ERROR_NULL_ARGUMENT, "session");

    /* Everything refused left the session as a session fed only good frames. */
    expect_session_unchanged(session, scenario, predictor, "after misuse");
    feed_demo(untouched, 10);
    expect_session_unchanged(untouched, scenario, predictor, "clean session");

    /* Fallback reasons: DEMO_LOST is held but not observed now; with 11 required steps the
     * pedestrian (observed at 7) falls back, and the ego (observed at all 11) does not. */
    pairs[0] = DEMO_EGO;
    pairs[1] = DEMO_LOST;
    pairs[2] = DEMO_EGO;
    pairs[3] = DEMO_CROSSING;
    MUST(jam_session_predict(session, pairs, 2, &result));
    p = pair_of(result, 0);
    CHECK(!p.predicted && p.fallback == JAM_FALLBACK_NO_CURRENT_STATE &&
              p.fallback_track_id == DEMO_LOST && p.result == NULL &&
              strstr(p.reason, "not observed now") != NULL && p.num_steps == 80,
          "lost agent: fallback %d (%s), track %lld", (int)p.fallback, p.reason,
          (long long)p.fallback_track_id);
    /* Its fallback starts from its last observation (step 5), 0.5 s before now. */
    demo_track_states(DEMO_LOST, states);
    for (k = 0; k < p.num_steps; k++) {
        double t = 0.5 + 0.1 * (double)(k + 1);
        float vx = (float)states[5].vx, vy = (float)states[5].vy;
        float x = (float)(states[5].x + (double)vx * t), y = (float)(states[5].y + (double)vy * t);
        CHECK((float)p.fallback_agents[1][k].x == x && (float)p.fallback_agents[1][k].y == y &&
                  p.fallback_agents[1][k].heading == (float)states[5].heading &&
                  fabs(p.fallback_agents[1][k].speed - 6.0) < 1e-5,
              "lost agent's fallback point %zu: (%.9g, %.9g), expected (%.9g, %.9g)", k,
              p.fallback_agents[1][k].x, p.fallback_agents[1][k].y, (double)x, (double)y);
    }
    p = pair_of(result, 1);
    CHECK(p.predicted && p.result != NULL, "ego and crossing predicted");
    {
        JamSessionPair q;
        q.predicted = 1;
        EXPECT_ERROR(jam_session_result_pair(result, 2, &q), JAM_ERROR_INVALID_INPUT,
                     "pair index 2");
        EXPECT_ERROR(jam_session_result_pair(NULL, 0, &q), JAM_ERROR_NULL_ARGUMENT, "result");
        EXPECT_ERROR(jam_session_result_pair(result, 0, NULL), JAM_ERROR_NULL_ARGUMENT, "out");
        CHECK(q.predicted == 1, "out written on failure");
    }
    MUST(jam_session_result_free(&result));
    CHECK(result == NULL, "free sets NULL");
    MUST(jam_session_result_free(&result));
    MUST(jam_session_result_free(NULL));

    options.min_history_steps = JAM_HISTORY_STEPS;
    MUST(jam_session_free(&untouched));
    MUST(jam_session_new(predictor, scenario, &options, &untouched));
    feed_demo(untouched, 10);
    pairs[0] = DEMO_PEDESTRIAN;
    pairs[1] = DEMO_EGO;
    MUST(jam_session_predict(untouched, pairs, 1, &result));
    p = pair_of(result, 0);
    CHECK(!p.predicted && p.fallback == JAM_FALLBACK_SHORT_HISTORY &&
              p.fallback_track_id == DEMO_PEDESTRIAN && p.observed_steps == 7,
          "pedestrian: fallback %d (%s), track %lld, %zu steps", (int)p.fallback, p.reason,
          (long long)p.fallback_track_id, p.observed_steps);
    MUST(jam_session_result_free(&result));

    /* A zero deadline: only fallbacks; the ego's is its constant velocity, by hand. */
    MUST(jam_session_set_deadline_ms(session, 0.0));
    MUST(jam_session_predict_around(session, DEMO_EGO, NULL, &result));
    {
        JamSessionResultInfo info;
        MUST(jam_session_result_info(result, &info));
        CHECK(info.num_pairs == 4 && info.num_predicted == 0,
              "zero deadline around the ego: %zu pairs, %zu predicted", info.num_pairs,
              info.num_predicted);
        for (k = 0; k < info.num_pairs; k++) {
            p = pair_of(result, k);
            CHECK(!p.predicted && p.fallback == JAM_FALLBACK_DEADLINE &&
                      p.track_ids[0] == DEMO_EGO && strstr(p.reason, "deadline") != NULL,
                  "zero deadline, pair %zu: fallback %d (%s)", k, (int)p.fallback, p.reason);
        }
    }
    p = pair_of(result, 0);
    demo_track_states(DEMO_EGO, states);
    for (k = 0; k < p.num_steps; k++) {
        double t = 0.0 + 0.1 * (double)(k + 1);
        float vx = (float)states[10].vx, vy = (float)states[10].vy;
        float x = (float)(states[10].x + (double)vx * t);
        float y = (float)(states[10].y + (double)vy * t);
        CHECK((float)p.fallback_agents[0][k].x == x && (float)p.fallback_agents[0][k].y == y &&
                  fabs(p.fallback_agents[0][k].speed - 8.0) < 1e-5 &&
                  p.fallback_agents[0][k].sigma_x == 0.0f,
              "ego's fallback point %zu", k);
    }
    MUST(jam_session_result_free(&result));
    /* Removing the deadline brings the network back; a warm-up measures. */
    MUST(jam_session_set_deadline_ms(session, -5.0));
    {
        double ms = -1.0;
        MUST(jam_session_warm_up(session, &ms));
        CHECK(ms > 0.0, "warm-up took %g ms", ms);
    }
    expect_session_unchanged(session, scenario, predictor, "after the deadline was removed");

    MUST(jam_session_free(&session));
    CHECK(session == NULL, "free sets NULL");
    MUST(jam_session_free(&session));
    MUST(jam_session_free(NULL));
    MUST(jam_session_free(&untouched));
    MUST(jam_scenario_free(&scenario));
    MUST(jam_predictor_free(&predictor));
    return 0;
}

/* The session's predictions of (ego, crossing) and (crossing, ego) are jam_predict_batch's
 * on the scenario (the same batch), bit for bit. */
static void expect_session_unchanged(JamSession *session, JamScenario *scenario,
                                     const JamPredictor *predictor, const char *what) {
    int64_t pairs[4] = {DEMO_EGO, DEMO_CROSSING, DEMO_CROSSING, DEMO_EGO};
    JamTrackPair batch[2];
    JamResult *expected[2] = {NULL, NULL};
    JamSessionResult *result = NULL;
    size_t i;
    for (i = 0; i < 2; i++) {
        batch[i].agent0 = pairs[2 * i];
        batch[i].agent1 = pairs[2 * i + 1];
    }
    MUST(jam_session_predict(session, pairs, 2, &result));
    MUST(jam_predict_batch(predictor, scenario, batch, 2, expected));
    for (i = 0; i < 2; i++) {
        JamSessionPair p = pair_of(result, i);
        CHECK(p.predicted && results_identical(p.result, expected[i], what),
              "%s: pair %zu differs from jam_predict_batch", what, i);
        MUST(jam_result_free(&expected[i]));
    }
    MUST(jam_session_result_free(&result));
}

int main(int argc, char **argv) {
    int status;
    if (argc == 6 && strcmp(argv[1], "womd") == 0) {
        status = womd(argv[2], argv[3], argv[4], argv[5]);
    } else if (argc == 8 && strcmp(argv[1], "interaction") == 0) {
        status = interaction(argv[2], argv[3], argv[4], argv[5], (size_t)atol(argv[6]), argv[7]);
    } else if (argc == 3 && strcmp(argv[1], "demo") == 0) {
        status = demo(argv[2]);
    } else {
        fprintf(stderr,
                "usage: session womd WEIGHTS MAP.tfrecord MAP.json SESSION.txt | interaction "
                "WEIGHTS MAP.osm TRACKS.csv SESSION.txt FRAMES OTHER.json | demo WEIGHTS\n");
        return 2;
    }
    if (status != 0) {
        return status;
    }
    if (test_failures != 0) {
        fprintf(stderr, "session: %d checks failed\n", test_failures);
        return 1;
    }
    printf("session: all checks passed\n");
    return 0;
}
