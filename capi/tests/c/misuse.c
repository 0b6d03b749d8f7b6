/* Misuse of the C API: NULL pointers, unknown track ids, bad weights, too-short histories and
 * arrays, non-finite numbers, out-of-range indices; each returns its status with a message
 * that names the problem, writes no out-parameter, leaves the objects as they were and
 * crashes nothing. Also the version, the status names and the ordinary successful calls.
 *
 * With `quick`, for valgrind (where one prediction takes minutes), every misuse is still
 * checked but only one prediction succeeds.
 *
 * usage: misuse WEIGHTS.safetensors SCENE.json TMPDIR [quick] */
#include "support.h"

#include <math.h>
#include <string.h>

/* Only one successful prediction (see the usage). */
static int quick = 0;

/* Stand-ins for out-parameters, so that "not written" can be checked. */
static int sentinel_object;
#define SENTINEL ((void *)&sentinel_object)

static void write_file(const char *path, const char *text) {
    FILE *f = fopen(path, "wb");
    if (f == NULL) {
        fprintf(stderr, "cannot write %s\n", path);
        exit(2);
    }
    fputs(text, f);
    fclose(f);
}

static void check_version(void) {
    char expected[32];
    snprintf(expected, sizeof expected, "%d.%d.%d", JAM_VERSION_MAJOR, JAM_VERSION_MINOR,
             JAM_VERSION_PATCH);
    CHECK(strcmp(jam_version(), expected) == 0, "jam_version() %s, header %s", jam_version(),
          expected);
    CHECK(strcmp(jam_status_name(JAM_OK), "JAM_OK") == 0, "status name");
    CHECK(strcmp(jam_status_name(JAM_ERROR_INFERENCE), "JAM_ERROR_INFERENCE") == 0, "name");
    CHECK(strcmp(jam_status_name(-3), "JAM_ERROR_UNKNOWN") == 0, "unknown status");
    CHECK(JAM_OK == 0 && JAM_ERROR_NULL_ARGUMENT != JAM_ERROR_INVALID_INPUT, "codes");
}

static JamPredictor *check_loading(const char *weights, const char *tmp) {
    JamPredictor *p = SENTINEL, *real = NULL, *from_buffer = NULL;
    JamModelConfig config, unwritten;
    char path[4096];
    void *bytes;
    size_t len;
    static const char zip[] = "PK\003\004 not really a checkpoint";

    EXPECT_ERROR(jam_predictor_load(NULL, &p), JAM_ERROR_NULL_ARGUMENT, "`path`");
    EXPECT_ERROR(jam_predictor_load(weights, NULL), JAM_ERROR_NULL_ARGUMENT, "`out`");
    EXPECT_ERROR(jam_predictor_load("/nonexistent/weights.safetensors", &p), JAM_ERROR_IO,
                 "/nonexistent/weights.safetensors");
    snprintf(path, sizeof path, "%s/garbage.safetensors", tmp);
    write_file(path, "these are not weights");
    EXPECT_ERROR(jam_predictor_load(path, &p), JAM_ERROR_FORMAT, "garbage.safetensors");
    snprintf(path, sizeof path, "%s/garbage.pth", tmp);
    write_file(path, "nor is this a checkpoint");
    EXPECT_ERROR(jam_predictor_load(path, &p), JAM_ERROR_FORMAT, "garbage.pth");
    EXPECT_ERROR(jam_predictor_load_buffer(NULL, 10, &p), JAM_ERROR_NULL_ARGUMENT, "`data`");
    EXPECT_ERROR(jam_predictor_load_buffer("abc", 3, &p), JAM_ERROR_FORMAT, "<memory buffer>");
    EXPECT_ERROR(jam_predictor_load_buffer(NULL, 0, &p), JAM_ERROR_FORMAT, "<memory buffer>");
    EXPECT_ERROR(jam_predictor_load_buffer(zip, sizeof zip, &p), JAM_ERROR_FORMAT,
                 "<memory buffer>");
    CHECK(p == SENTINEL, "a failed load wrote its out-parameter");

    MUST(jam_predictor_load(weights, &real));
    CHECK(strcmp(jam_last_error(), "") == 0, "a success clears the last error");
    memset(&unwritten, 0x5a, sizeof unwritten);
    config = unwritten;
    EXPECT_ERROR(jam_predictor_config(NULL, &config), JAM_ERROR_NULL_ARGUMENT, "`predictor`");
    EXPECT_ERROR(jam_predictor_config(real, NULL), JAM_ERROR_NULL_ARGUMENT, "`out`");
    CHECK(memcmp(&config, &unwritten, sizeof config) == 0, "config written on failure");
    MUST(jam_predictor_config(real, &config));
    CHECK(config.joint_modes == 6 && config.marginal_modes == 64 && config.future_steps == 80 &&
              config.step_seconds == 0.1 && config.history_steps == JAM_HISTORY_STEPS &&
              config.encoder_layers == 6,
          "the shipped weights have the paper configuration");

    /* From memory: the same configuration. */
    bytes = read_file(weights, &len);
    CHECK(bytes != NULL, "reading %s", weights);
    if (bytes != NULL) {
        JamModelConfig c2;
        MUST(jam_predictor_load_buffer(bytes, len, &from_buffer));
        free(bytes);
        MUST(jam_predictor_config(from_buffer, &c2));
        CHECK(memcmp(&c2, &config, sizeof c2) == 0, "config from memory");
        MUST(jam_predictor_free(&from_buffer));
        CHECK(from_buffer == NULL, "free sets the handle to NULL");
    }
    /* A chosen precision: an unknown one is refused, f32 and int8 load (int8 stays f32 on a
       CPU without AVX-512 VNNI) with the same configuration. */
    EXPECT_ERROR(jam_predictor_load_precision(weights, 7, &p), JAM_ERROR_INVALID_INPUT,
                 "precision 7");
    EXPECT_ERROR(jam_predictor_load_precision(NULL, JAM_PRECISION_INT8, &p),
                 JAM_ERROR_NULL_ARGUMENT, "`path`");
    CHECK(p == SENTINEL, "a failed load wrote its out-parameter");
    {
        const int precisions[] = {JAM_PRECISION_F32, JAM_PRECISION_INT8, JAM_PRECISION_BF16};
        size_t i;
        for (i = 0; i < 3; i++) {
            JamModelConfig c3;
            MUST(jam_predictor_load_precision(weights, precisions[i], &from_buffer));
            MUST(jam_predictor_config(from_buffer, &c3));
            CHECK(memcmp(&c3, &config, sizeof c3) == 0, "config at precision %d", precisions[i]);
            MUST(jam_predictor_free(&from_buffer));
        }
    }
    /* Freeing NULL and a NULL handle is a no-op. */
    MUST(jam_predictor_free(NULL));
    MUST(jam_predictor_free(&from_buffer));
    return real;
}

/* Every add-function's misuse, on a scenario that must come out as if nothing had happened. */
static void check_scenario_misuse(JamScenario *s) {
    JamTrackState states[12];
    JamMapPoint points[3] = {{1.0, 2.0, 0.0}, {2.0, 2.0, 0.0}, {3.0, 2.0, 0.0}};
    JamBoundary bad_boundary = {0, 2, 100, 12};
    JamLane lane;
    JamScenario *unwritten = SENTINEL;

    EXPECT_ERROR(jam_scenario_new(NULL), JAM_ERROR_NULL_ARGUMENT, "`out`");
    CHECK(unwritten == SENTINEL, "untouched");
    demo_track_states(DEMO_EGO, states);
    states[11] = states[10];
    EXPECT_ERROR(jam_scenario_add_track(NULL, 1, JAM_OBJECT_VEHICLE, states, 11, 10),
                 JAM_ERROR_NULL_ARGUMENT, "`scenario`");
    EXPECT_ERROR(jam_scenario_add_track(s, 1, JAM_OBJECT_VEHICLE, NULL, 11, 10),
                 JAM_ERROR_NULL_ARGUMENT, "`states`");
    /* Too-short histories: 6 steps up to the current one, or a current index past the end. */
    EXPECT_ERROR(jam_scenario_add_track(s, 1, JAM_OBJECT_VEHICLE, states, 6, 5),
                 JAM_ERROR_INVALID_INPUT, "11");
    EXPECT_ERROR(jam_scenario_add_track(s, 1, JAM_OBJECT_VEHICLE, states, 11, 11),
                 JAM_ERROR_INVALID_INPUT, "outside its 11 states");
    EXPECT_ERROR(jam_scenario_add_track(s, 1, 9, states, 11, 10), JAM_ERROR_INVALID_INPUT,
                 "object_type 9");
    /* A track id that exists. */
    demo_track_states(DEMO_EGO, states);
    EXPECT_ERROR(jam_scenario_add_track(s, DEMO_EGO, JAM_OBJECT_VEHICLE, states, 11, 10),
                 JAM_ERROR_INVALID_INPUT, "already added");

    memset(&lane, 0, sizeof lane);
    lane.id = 77;
    lane.lane_type = JAM_LANE_SURFACE_STREET;
    lane.polyline = points;
    lane.polyline_len = 3;
    EXPECT_ERROR(jam_scenario_add_lane(s, NULL), JAM_ERROR_NULL_ARGUMENT, "`lane`");
    lane.polyline = NULL;
    EXPECT_ERROR(jam_scenario_add_lane(s, &lane), JAM_ERROR_NULL_ARGUMENT, "`lane.polyline`");
    lane.polyline = points;
    lane.exit_lanes_len = 4;
    EXPECT_ERROR(jam_scenario_add_lane(s, &lane), JAM_ERROR_NULL_ARGUMENT, "`lane.exit_lanes`");
    lane.exit_lanes_len = 0;
    lane.speed_limit_mps = -1.0;
    EXPECT_ERROR(jam_scenario_add_lane(s, &lane), JAM_ERROR_INVALID_INPUT, "negative");
    lane.speed_limit_mps = 10.0;
    lane.lane_type = 7;
    EXPECT_ERROR(jam_scenario_add_lane(s, &lane), JAM_ERROR_INVALID_INPUT, "lane_type 7");
    lane.lane_type = JAM_LANE_FREEWAY;
    lane.left_boundaries = &bad_boundary;
    lane.left_boundaries_len = 1;
    EXPECT_ERROR(jam_scenario_add_lane(s, &lane), JAM_ERROR_INVALID_INPUT, "boundary_type 12");
    lane.left_boundaries_len = 0;

    EXPECT_ERROR(jam_scenario_add_road_line(s, 5, 9, points, 3), JAM_ERROR_INVALID_INPUT,
                 "line_type 9");
    EXPECT_ERROR(jam_scenario_add_road_line(s, 5, 1, NULL, 3), JAM_ERROR_NULL_ARGUMENT,
                 "`points`");
    EXPECT_ERROR(jam_scenario_add_road_edge(s, 5, 3, points, 3), JAM_ERROR_INVALID_INPUT,
                 "edge_type 3");
    EXPECT_ERROR(jam_scenario_add_crosswalk(NULL, 6, points, 3), JAM_ERROR_NULL_ARGUMENT,
                 "`scenario`");
    EXPECT_ERROR(jam_scenario_add_stop_sign(s, 8, points[0], NULL, 1), JAM_ERROR_NULL_ARGUMENT,
                 "`lanes`");
    EXPECT_ERROR(jam_scenario_add_traffic_signal(s, 1, 9, points[0]), JAM_ERROR_INVALID_INPUT,
                 "state 9");
    EXPECT_ERROR(jam_scenario_set_id(s, NULL), JAM_ERROR_NULL_ARGUMENT, "`id`");
    EXPECT_ERROR(jam_scenario_clear_dynamic(NULL), JAM_ERROR_NULL_ARGUMENT, "`scenario`");
}

/* The library's one rule for non-finite numbers in a scenario, as from Rust and Python: not an
 * error; a state with one is treated as invalid, a map feature or signal with one is left out,
 * and jam_scenario_warnings lists each place (the Rust library's ScenarioInput::warnings). */
static void check_non_finite_rule(void) {
    JamScenario *s = NULL;
    JamTrackState states[11];
    JamMapPoint points[3] = {{1.0, 2.0, 0.0}, {2.0, 2.0, 0.0}, {3.0, 2.0, 0.0}};
    JamMapPoint bad_point = {INFINITY, 0.0, 0.0};
    int64_t ids[1] = {77};
    JamLane lane;
    char *warnings = SENTINEL;

    MUST(jam_scenario_new(&s));
    EXPECT_ERROR(jam_scenario_warnings(NULL, &warnings), JAM_ERROR_NULL_ARGUMENT, "`scenario`");
    EXPECT_ERROR(jam_scenario_warnings(s, NULL), JAM_ERROR_NULL_ARGUMENT, "`out`");
    CHECK(warnings == SENTINEL, "untouched");
    MUST(jam_scenario_warnings(s, &warnings));
    CHECK(warnings != NULL && strcmp(warnings, "") == 0, "a clean scenario has no warnings");
    MUST(jam_string_free(&warnings));
    CHECK(warnings == NULL, "jam_string_free sets the pointer to NULL");
    MUST(jam_string_free(&warnings));
    MUST(jam_string_free(NULL));

    demo_track_states(DEMO_EGO, states);
    states[7].heading = NAN;
    states[3].y = INFINITY;
    MUST(jam_scenario_add_track(s, 1, JAM_OBJECT_VEHICLE, states, 11, 10));
    demo_track_states(DEMO_EGO, states);
    states[2].vx = 1e300; /* finite as a double, infinite as the model's float */
    MUST(jam_scenario_add_track(s, 2, JAM_OBJECT_VEHICLE, states, 11, 10));
    memset(&lane, 0, sizeof lane);
    lane.id = 77;
    lane.lane_type = JAM_LANE_SURFACE_STREET;
    lane.polyline = points;
    lane.polyline_len = 3;
    lane.speed_limit_mps = NAN;
    MUST(jam_scenario_add_lane(s, &lane));
    MUST(jam_scenario_add_road_edge(s, 5, 1, &bad_point, 1));
    MUST(jam_scenario_add_crosswalk(s, 6, &bad_point, 1));
    MUST(jam_scenario_add_stop_sign(s, 8, bad_point, ids, 1));
    MUST(jam_scenario_add_traffic_signal(s, 77, JAM_SIGNAL_GO, bad_point));
    MUST(jam_scenario_warnings(s, &warnings));
    CHECK(strstr(warnings, "track id 1 (index 0): 2 of 11 states have a non-finite value (the "
                           "first at step 3)") != NULL, "%s", warnings);
    CHECK(strstr(warnings, "track id 2 (index 1): 1 of 11 states") != NULL, "%s", warnings);
    CHECK(strstr(warnings, "lane 77 has a non-finite number") != NULL, "%s", warnings);
    CHECK(strstr(warnings, "road edge 5 has a non-finite number") != NULL, "%s", warnings);
    CHECK(strstr(warnings, "crosswalk 6 has a non-finite number") != NULL, "%s", warnings);
    CHECK(strstr(warnings, "stop sign 8 has a non-finite number") != NULL, "%s", warnings);
    CHECK(strstr(warnings, "the signal state of lane 77 at step 10 has a non-finite") != NULL,
          "%s", warnings);
    MUST(jam_string_free(&warnings));
    MUST(jam_scenario_free(&s));
}

/* A result's basic promises: K modes sorted by probability summing to 1, T finite points per
 * agent, and the global points the scene-frame means placed by the pose (worked out from the
 * definition of the frames, not from jam's code). */
static void check_result_shape(const JamResult *r, int global) {
    JamResultInfo info;
    JamRawOutputs raw;
    double sum = 0.0, previous = INFINITY;
    size_t k, t, a;
    MUST(jam_result_info(r, &info));
    MUST(jam_result_raw(r, &raw));
    CHECK(info.num_modes == 6 && info.num_steps == 80 && info.num_proposals == 64, "sizes");
    CHECK(info.has_pose == global, "has_pose %d, expected %d", info.has_pose, global);
    for (k = 0; k < info.num_modes; k++) {
        JamMode m;
        MUST(jam_result_mode(r, k, &m));
        CHECK(m.probability <= previous, "modes sorted");
        previous = m.probability;
        sum += m.probability;
        for (a = 0; a < 2; a++) {
            for (t = 0; t < info.num_steps; t++) {
                const JamPoint *p = &m.agents[a][t];
                const float *mean =
                    raw.joint_interactions + ((a * info.num_modes + m.index) * info.num_steps + t) * 4;
                double x = mean[0], y = mean[1];
                if (info.has_pose) {
                    double c = cos(info.pose.heading), s = sin(info.pose.heading);
                    x = info.pose.x + c * mean[0] - s * mean[1];
                    y = info.pose.y + s * mean[0] + c * mean[1];
                }
                CHECK(fabs(p->x - x) <= 1e-9 * (1.0 + fabs(x)) &&
                          fabs(p->y - y) <= 1e-9 * (1.0 + fabs(y)),
                      "mode %zu agent %zu step %zu: (%.9g, %.9g) vs (%.9g, %.9g)", k, a, t, p->x,
                      p->y, x, y);
                CHECK(isfinite(p->heading) && p->speed >= 0.0f && p->sigma_x >= 1.0f &&
                          p->sigma_y >= 1.0f,
                      "point values");
            }
        }
    }
    CHECK(fabs(sum - 1.0) <= 1e-5, "probabilities sum to %g", sum);
}

static void check_prediction_misuse(const JamPredictor *p, const JamScenario *s) {
    JamResult *r = SENTINEL, *unwritten[3] = {SENTINEL, SENTINEL, SENTINEL};
    JamTrackPair pairs[3] = {{DEMO_EGO, DEMO_CROSSING}, {DEMO_PEDESTRIAN, DEMO_EGO},
                             {DEMO_EGO, 999}};
    JamScenario *empty = NULL;

    EXPECT_ERROR(jam_predict(NULL, s, DEMO_EGO, DEMO_CROSSING, &r), JAM_ERROR_NULL_ARGUMENT,
                 "`predictor`");
    EXPECT_ERROR(jam_predict(p, NULL, DEMO_EGO, DEMO_CROSSING, &r), JAM_ERROR_NULL_ARGUMENT,
                 "`scenario`");
    EXPECT_ERROR(jam_predict(p, s, DEMO_EGO, DEMO_CROSSING, NULL), JAM_ERROR_NULL_ARGUMENT,
                 "`out`");
    EXPECT_ERROR(jam_predict(p, s, DEMO_EGO, 999, &r), JAM_ERROR_INVALID_INPUT,
                 "no track with id 999");
    EXPECT_ERROR(jam_predict(p, s, 12345, DEMO_EGO, &r), JAM_ERROR_INVALID_INPUT,
                 "no track with id 12345");
    EXPECT_ERROR(jam_predict(p, s, DEMO_EGO, DEMO_EGO, &r), JAM_ERROR_INVALID_INPUT,
                 "two different tracks");
    EXPECT_ERROR(jam_predict(p, s, DEMO_LOST, DEMO_EGO, &r), JAM_ERROR_INVALID_INPUT,
                 "no valid state at the current step");
    MUST(jam_scenario_new(&empty));
    EXPECT_ERROR(jam_predict(p, empty, 1, 2, &r), JAM_ERROR_INVALID_INPUT, "no track with id 1");
    MUST(jam_scenario_free(&empty));
    CHECK(r == SENTINEL, "a failed prediction wrote its out-parameter");

    EXPECT_ERROR(jam_predict_batch(p, s, NULL, 2, unwritten), JAM_ERROR_NULL_ARGUMENT,
                 "`pairs`");
    EXPECT_ERROR(jam_predict_batch(p, s, pairs, 0, unwritten), JAM_ERROR_INVALID_INPUT,
                 "no track pairs");
    EXPECT_ERROR(jam_predict_batch(p, s, pairs, 2, NULL), JAM_ERROR_NULL_ARGUMENT, "`out`");
    /* One bad pair fails the batch, names the pair, and writes no result. */
    EXPECT_ERROR(jam_predict_batch(p, s, pairs, 3, unwritten), JAM_ERROR_INVALID_INPUT,
                 "pair 2 (track ids 101, 999)");
    CHECK(unwritten[0] == SENTINEL && unwritten[1] == SENTINEL && unwritten[2] == SENTINEL,
          "a failed batch wrote results");
}

static void check_results(const JamPredictor *p, const JamScenario *s, const JamScenario *clean) {
    JamResult *r = NULL, *same = NULL, *batch[2] = {NULL, NULL};
    JamTrackPair pairs[2] = {{DEMO_EGO, DEMO_CROSSING}, {DEMO_PEDESTRIAN, DEMO_EGO}};
    JamResultInfo info;
    JamMode mode;
    JamProposal proposal;
    JamRawOutputs raw;

    MUST(jam_predict(p, s, DEMO_EGO, DEMO_CROSSING, &r));
    check_result_shape(r, 1);
    MUST(jam_result_info(r, &info));
    CHECK(info.has_track_ids && info.track_ids[0] == DEMO_EGO && info.track_ids[1] == DEMO_CROSSING,
          "track ids");
    /* The scene frame is agent 0 at the current step. */
    {
        JamTrackState states[JAM_HISTORY_STEPS];
        demo_track_states(DEMO_EGO, states);
        CHECK(fabs(info.pose.x - states[10].x) < 1e-3 && fabs(info.pose.y - states[10].y) < 1e-3 &&
                  fabs(info.pose.heading - states[10].heading) < 1e-6,
              "pose (%.6f, %.6f, %.6f)", info.pose.x, info.pose.y, info.pose.heading);
    }
    /* Every failed add above left the scenario as a clean one. */
    if (!quick) {
        MUST(jam_predict(p, clean, DEMO_EGO, DEMO_CROSSING, &same));
        CHECK(results_identical(r, same, "misused vs clean scenario"),
              "failed adds changed the scenario");
        MUST(jam_result_free(&same));
    }

    memset(&mode, 0x5a, sizeof mode);
    EXPECT_ERROR(jam_result_mode(r, 6, &mode), JAM_ERROR_INVALID_INPUT, "mode rank 6");
    EXPECT_ERROR(jam_result_mode(NULL, 0, &mode), JAM_ERROR_NULL_ARGUMENT, "`result`");
    EXPECT_ERROR(jam_result_mode(r, 0, NULL), JAM_ERROR_NULL_ARGUMENT, "`out`");
    EXPECT_ERROR(jam_result_proposal(r, 2, 0, &proposal), JAM_ERROR_INVALID_INPUT,
                 "agent 2 is not 0 or 1");
    EXPECT_ERROR(jam_result_proposal(r, 1, 64, &proposal), JAM_ERROR_INVALID_INPUT,
                 "proposal rank 64");
    EXPECT_ERROR(jam_result_info(r, NULL), JAM_ERROR_NULL_ARGUMENT, "`out`");
    EXPECT_ERROR(jam_result_raw(NULL, &raw), JAM_ERROR_NULL_ARGUMENT, "`result`");
    MUST(jam_result_proposal(r, 1, 63, &proposal));
    CHECK(proposal.index < 64 && proposal.probability >= 0.0f, "proposal");

    /* A batch: each result is that pair's. */
    if (!quick) {
        MUST(jam_predict_batch(p, s, pairs, 2, batch));
        check_result_shape(batch[0], 1);
        check_result_shape(batch[1], 1);
        MUST(jam_result_info(batch[1], &info));
        CHECK(info.track_ids[0] == DEMO_PEDESTRIAN && info.track_ids[1] == DEMO_EGO,
              "batch ids");
        /* The comparison the other tests rely on tells different results apart. */
        CHECK(!results_identical(batch[0], batch[1], "two different pairs (expected)"),
              "results_identical found two different pairs identical");
        MUST(jam_result_free(&batch[0]));
        MUST(jam_result_free(&batch[1]));
    }

    MUST(jam_result_free(&r));
    CHECK(r == NULL, "free sets the handle to NULL");
    MUST(jam_result_free(&r));
    MUST(jam_result_free(NULL));
}

/* A hand-made tensor batch: agent 0 driving along +x, agent 1 crossing ahead, no map. */
static void fill_tensors(float *ego, float *neighbors) {
    int t;
    for (t = 0; t < 11; t++) {
        float *e = ego + t * 9, *n = neighbors + t * 9;
        e[0] = -8.0f + 0.8f * (float)t;
        e[3] = 8.0f;
        e[5] = 4.8f;
        e[6] = 2.0f;
        e[7] = 1.6f;
        e[8] = 1.0f;
        n[0] = 16.0f;
        n[1] = 29.0f - 0.7f * (float)t;
        n[2] = -1.5707963f;
        n[4] = -7.0f;
        n[5] = 4.6f;
        n[6] = 1.9f;
        n[7] = 1.5f;
        n[8] = 1.0f;
    }
}

static void check_tensors(const JamPredictor *p) {
    enum { EGO = 11 * 9, NB = 33 * 11 * 9, LANES = 2 * 6 * 100 * 17, CW = 2 * 4 * 50 * 3 };
    float *ego = calloc(2 * EGO, sizeof(float)), *nb = calloc(2 * NB, sizeof(float));
    float *lanes = calloc(2 * LANES, sizeof(float)), *cw = calloc(2 * CW, sizeof(float));
    JamPose poses[2] = {{500.0, -200.0, 0.5}, {-30.0, 40.0, -2.0}};
    JamTensorInputs in;
    JamResult *out[2] = {SENTINEL, SENTINEL};

    fill_tensors(ego, nb);
    fill_tensors(ego + EGO, nb + NB);
    memset(&in, 0, sizeof in);
    in.batch = 2;
    in.ego_state = ego;
    in.ego_state_len = 2 * EGO;
    in.neighbors_state = nb;
    in.neighbors_state_len = 2 * NB;
    in.map_lanes = lanes;
    in.map_lanes_len = 2 * LANES;
    in.map_crosswalks = cw;
    in.map_crosswalks_len = 2 * CW;

    EXPECT_ERROR(jam_predict_tensors(p, NULL, out), JAM_ERROR_NULL_ARGUMENT, "`inputs`");
    EXPECT_ERROR(jam_predict_tensors(p, &in, NULL), JAM_ERROR_NULL_ARGUMENT, "`out`");
    in.ego_state_len = 2 * EGO - 1; /* too short */
    EXPECT_ERROR(jam_predict_tensors(p, &in, out), JAM_ERROR_INVALID_INPUT,
                 "`ego_state` holds 197 floats");
    in.ego_state_len = 2 * EGO;
    in.map_lanes = NULL;
    EXPECT_ERROR(jam_predict_tensors(p, &in, out), JAM_ERROR_NULL_ARGUMENT, "`map_lanes`");
    in.map_lanes = lanes;
    lanes[LANES + 17 * 3] = NAN; /* row 1, lane point 3, x */
    EXPECT_ERROR(jam_predict_tensors(p, &in, out), JAM_ERROR_INVALID_INPUT, "row 1: map_lanes");
    lanes[LANES + 17 * 3] = 0.0f;
    nb[8] = 7.0f; /* agent 1's type */
    EXPECT_ERROR(jam_predict_tensors(p, &in, out), JAM_ERROR_INVALID_INPUT, "type");
    nb[8] = 1.0f;
    in.batch = 0;
    EXPECT_ERROR(jam_predict_tensors(p, &in, out), JAM_ERROR_INVALID_INPUT, "batch = 0");
    in.batch = 2;
    CHECK(out[0] == SENTINEL && out[1] == SENTINEL, "failed tensor predictions wrote results");

    /* Without poses: scene frame; with poses: global frame. Row 0 and 1 are the same input. */
    if (quick) {
        free(ego);
        free(nb);
        free(lanes);
        free(cw);
        return;
    }
    MUST(jam_predict_tensors(p, &in, out));
    check_result_shape(out[0], 0);
    CHECK(results_identical(out[0], out[1], "tensor rows"), "equal rows, equal results");
    MUST(jam_result_free(&out[0]));
    MUST(jam_result_free(&out[1]));
    in.poses = poses;
    MUST(jam_predict_tensors(p, &in, out));
    check_result_shape(out[0], 1);
    check_result_shape(out[1], 1);
    MUST(jam_result_free(&out[0]));
    MUST(jam_result_free(&out[1]));
    free(ego);
    free(nb);
    free(lanes);
    free(cw);
}

static void check_scene_file(const JamPredictor *p, const char *scene, const char *tmp) {
    JamResult *r = SENTINEL;
    JamResultInfo info;
    char path[4096];
    EXPECT_ERROR(jam_predict_scene_file(p, NULL, &r), JAM_ERROR_NULL_ARGUMENT, "`path`");
    EXPECT_ERROR(jam_predict_scene_file(p, "/nonexistent/scene.json", &r),
                 JAM_ERROR_IO, "/nonexistent/scene.json");
    snprintf(path, sizeof path, "%s/bad_scene.json", tmp);
    write_file(path, "{\"ego_state\": [[1, 2]]}");
    EXPECT_ERROR(jam_predict_scene_file(p, path, &r), JAM_ERROR_FORMAT, "bad_scene.json");
    CHECK(r == SENTINEL, "untouched");
    if (quick) {
        return;
    }
    MUST(jam_predict_scene_file(p, scene, &r));
    check_result_shape(r, 1);
    MUST(jam_result_info(r, &info));
    /* examples/intersection.json: pose (1204.5, -338.25, 1.2), track ids 101 and 202. */
    CHECK(info.pose.x == 1204.5 && info.pose.y == -338.25 && info.pose.heading == 1.2, "pose");
    CHECK(info.has_track_ids && info.track_ids[0] == 101 && info.track_ids[1] == 202, "ids");
    MUST(jam_result_free(&r));
}

int main(int argc, char **argv) {
    JamPredictor *predictor;
    JamScenario *misused = NULL, *clean = NULL;
    if (argc == 5 && strcmp(argv[4], "quick") == 0) {
        quick = 1;
    } else if (argc != 4) {
        fprintf(stderr, "usage: %s WEIGHTS SCENE.json TMPDIR [quick]\n", argv[0]);
        return 2;
    }
    check_version();
    predictor = check_loading(argv[1], argv[3]);
    MUST(jam_scenario_new(&misused));
    MUST(jam_scenario_new(&clean));
    add_demo_scenario(misused);
    add_demo_scenario(clean);
    check_scenario_misuse(misused);
    check_non_finite_rule();
    check_prediction_misuse(predictor, misused);
    check_results(predictor, misused, clean);
    check_tensors(predictor);
    check_scene_file(predictor, argv[2], argv[3]);

    /* clear_dynamic keeps the map: the same tracks and signals added again predict the same. */
    {
        JamResult *before = NULL, *after = NULL;
        if (!quick) {
            MUST(jam_predict(predictor, clean, DEMO_EGO, DEMO_CROSSING, &before));
        }
        MUST(jam_scenario_clear_dynamic(clean));
        EXPECT_ERROR(jam_predict(predictor, clean, DEMO_EGO, DEMO_CROSSING, &after),
                     JAM_ERROR_INVALID_INPUT, "no track with id 101");
        add_demo_dynamic(clean);
        if (!quick) {
            MUST(jam_predict(predictor, clean, DEMO_EGO, DEMO_CROSSING, &after));
            CHECK(results_identical(before, after, "after clear_dynamic"), "the map was kept");
            MUST(jam_result_free(&before));
            MUST(jam_result_free(&after));
        }
        MUST(jam_scenario_free(&clean));
        CHECK(clean == NULL, "free sets the handle to NULL");
        MUST(jam_scenario_free(&clean));
        MUST(jam_scenario_free(NULL));
    }

    MUST(jam_scenario_free(&misused));
    MUST(jam_predictor_free(&predictor));
    if (test_failures != 0) {
        fprintf(stderr, "%d checks failed\n", test_failures);
        return 1;
    }
    printf("misuse: all checks passed\n");
    return 0;
}
