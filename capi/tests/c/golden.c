/* The C API against the reference model: the shared WOMD scenario's pairs, built through the
 * scenario API from the decoded tracks and map, predicted with the golden weights, compared
 * with the reference outputs at the Rust golden tests' tolerances.
 *
 * With --tensors, the raw-tensor entry point instead: the model inputs of a tensor file,
 * predicted as one batch, against the reference outputs for them.
 *
 * usage: golden WEIGHTS.safetensors CHECKPOINT.pth SCENARIO.txt
 *        golden --tensors WEIGHTS.safetensors TENSORS.txt */
#include "support.h"

#include <math.h>
#include <string.h>

/* The Rust golden tests' tolerances (tests/pipeline_golden.rs, tests/predictor.rs). */
#define TOL 1e-4      /* raw outputs */
#define TOL_PROB 1e-5 /* joint probabilities */

static double worst_raw = 0.0, worst_prob = 0.0, worst_position = 0.0;

/* max |a - b| (infinite when either is not finite). */
static double max_diff(const float *a, const float *b, size_t n) {
    double worst = 0.0;
    size_t i;
    for (i = 0; i < n; i++) {
        double d = fabs((double)a[i] - (double)b[i]);
        if (!(d <= worst)) {
            worst = isfinite(d) ? d : INFINITY;
        }
    }
    return worst;
}

/* Row `pair` of a golden array with `num_pairs` rows, which must have `len` elements. */
static const float *golden_row(const FloatArray *g, size_t num_pairs, size_t pair, size_t len) {
    if (g->len != num_pairs * len) {
        fprintf(stderr, "golden array of %zu floats, expected %zu x %zu\n", g->len, num_pairs,
                len);
        exit(2);
    }
    return g->data + pair * len;
}

/* The reference's mean position of one trajectory step in the global frame of `pose`. */
static void to_global(const JamPose *pose, const float *mean, double *x, double *y) {
    double c = cos(pose->heading), s = sin(pose->heading);
    *x = pose->x + c * mean[0] - s * mean[1];
    *y = pose->y + s * mean[0] + c * mean[1];
}

/* One trajectory (T points) against the reference's raw rows `g` (T x 4, scene frame). */
static void check_points(const char *what, const JamPose *pose, const JamPoint *points,
                         const float *g, size_t steps) {
    /* Means within TOL per component in the scene frame are within TOL * sqrt 2 in any
     * rotated frame; the global frame adds only double rounding. */
    const double position_tol = TOL * sqrt(2.0) + 1e-9;
    /* exp(clamp(raw, 0, 5)) with raw within TOL: within expm1(TOL) relative, plus f32. */
    const double sigma_rel = expm1(TOL) + 1e-6;
    /* A speed is a displacement over 0.1 s: two positions within TOL * sqrt 2 each. */
    const double speed_tol = 2.0 * TOL * sqrt(2.0) / 0.1 + 1e-5;
    size_t t;
    for (t = 0; t < steps; t++) {
        const float *row = g + 4 * t;
        double x, y, d, sx, sy;
        to_global(pose, row, &x, &y);
        d = hypot(points[t].x - x, points[t].y - y);
        if (!(d <= worst_position)) {
            worst_position = d;
        }
        CHECK(d <= position_tol, "%s step %zu: position %.9g, %.9g is %.3g m from %.9g, %.9g",
              what, t, points[t].x, points[t].y, d, x, y);
        sx = exp(fmin(fmax(row[2], 0.0), 5.0));
        sy = exp(fmin(fmax(row[3], 0.0), 5.0));
        CHECK(fabs(points[t].sigma_x - sx) <= sigma_rel * sx, "%s step %zu: sigma_x %g vs %g",
              what, t, points[t].sigma_x, sx);
        CHECK(fabs(points[t].sigma_y - sy) <= sigma_rel * sy, "%s step %zu: sigma_y %g vs %g",
              what, t, points[t].sigma_y, sy);
        if (t > 0) {
            double speed = hypot(row[0] - row[-4], row[1] - row[-3]) / 0.1;
            CHECK(fabs(points[t].speed - speed) <= speed_tol, "%s step %zu: speed %g vs %g",
                  what, t, points[t].speed, speed);
        }
    }
}

/* Softmax of the reference's `n` logits, in double. */
static void softmax(const float *logits, size_t n, double *out) {
    double max = -INFINITY, sum = 0.0;
    size_t i;
    for (i = 0; i < n; i++) {
        max = fmax(max, logits[i]);
    }
    for (i = 0; i < n; i++) {
        out[i] = exp(logits[i] - max);
        sum += out[i];
    }
    for (i = 0; i < n; i++) {
        out[i] /= sum;
    }
}

/* Every number of `r`, the prediction of row `pair` of `f` (of `n` rows), against the
 * reference. With pairs in the file, the result must carry their track ids and a pose. */
static void check_result(const JamResult *r, const ScenarioFile *f, size_t n, size_t pair,
                         const char *label) {
    static const JamPose identity = {0.0, 0.0, 0.0};
    const JamPose *pose;
    JamResultInfo info;
    JamRawOutputs raw;
    size_t agent, rank, K, M, T;
    const float *g_ji, *g_js, *g_jp, *g_mi, *g_ms;
    char what[160];
    int seen[64];
    double previous;

    MUST(jam_result_info(r, &info));
    MUST(jam_result_raw(r, &raw));
    K = info.num_modes;
    M = info.num_proposals;
    T = info.num_steps;
    CHECK(K == 6 && M == 64 && T == 80, "%s: K %zu, M %zu, T %zu", label, K, M, T);
    CHECK(raw.joint_modes == K && raw.marginal_modes == M && raw.future_steps == T,
          "%s: raw sizes", label);
    if (f->num_pairs > 0) {
        CHECK(info.has_pose && info.has_track_ids, "%s: pose and track ids", label);
        CHECK(info.track_ids[0] == f->pairs[pair].agent0 &&
                  info.track_ids[1] == f->pairs[pair].agent1,
              "%s: track ids %lld, %lld", label, (long long)info.track_ids[0],
              (long long)info.track_ids[1]);
    } else {
        CHECK(!info.has_pose && !info.has_track_ids, "%s: no pose, no track ids", label);
    }
    /* Without a pose the points are in the scene frame: the identity placement. */
    pose = info.has_pose ? &info.pose : &identity;
    if (K != 6 || M != 64 || T != 80) {
        return;
    }
    g_ji = golden_row(&f->joint_interactions, n, pair, 2 * K * T * 4);
    g_js = golden_row(&f->joint_scores, n, pair, 2 * K);
    g_jp = golden_row(&f->joint_probs, n, pair, K);
    g_mi = golden_row(&f->marginal_interactions, n, pair, 2 * M * T * 4);
    g_ms = golden_row(&f->marginal_scores, n, pair, 2 * M);

    /* The raw tensors. */
    {
        const struct {
            const char *name;
            const float *ours;
            size_t len;
            const float *golden;
            size_t golden_len;
        } cases[4] = {
            {"joint_interactions", raw.joint_interactions, raw.joint_interactions_len, g_ji,
             2 * K * T * 4},
            {"joint_scores", raw.joint_scores, raw.joint_scores_len, g_js, 2 * K},
            {"marginal_interactions", raw.marginal_interactions, raw.marginal_interactions_len,
             g_mi, 2 * M * T * 4},
            {"marginal_scores", raw.marginal_scores, raw.marginal_scores_len, g_ms, 2 * M},
        };
        size_t c;
        for (c = 0; c < 4; c++) {
            double d;
            CHECK(cases[c].len == cases[c].golden_len, "%s: %s has %zu floats", label,
                  cases[c].name, cases[c].len);
            if (cases[c].len != cases[c].golden_len) {
                continue;
            }
            d = max_diff(cases[c].ours, cases[c].golden, cases[c].len);
            worst_raw = fmax(worst_raw, d);
            CHECK(d <= TOL, "%s: %s differs by %g", label, cases[c].name, d);
        }
    }

    /* The joint modes: most probable first, each a distinct network mode with the reference's
     * probability, its trajectories the reference's means in the global frame. */
    memset(seen, 0, sizeof seen);
    previous = INFINITY;
    for (rank = 0; rank < K; rank++) {
        JamMode m;
        double d;
        MUST(jam_result_mode(r, rank, &m));
        CHECK(m.index < K && !seen[m.index], "%s: mode rank %zu has index %zu", label, rank,
              m.index);
        if (m.index >= K || seen[m.index]) {
            continue;
        }
        seen[m.index] = 1;
        CHECK(m.probability <= previous, "%s: mode rank %zu is more probable than rank %zu",
              label, rank, rank - 1);
        previous = m.probability;
        d = fabs(m.probability - g_jp[m.index]);
        worst_prob = fmax(worst_prob, d);
        CHECK(d <= TOL_PROB, "%s: mode %zu probability %g vs %g", label, m.index, m.probability,
              g_jp[m.index]);
        for (agent = 0; agent < 2; agent++) {
            snprintf(what, sizeof what, "%s mode %zu agent %zu", label, m.index, agent);
            check_points(what, pose, m.agents[agent], g_ji + ((agent * K + m.index) * T) * 4,
                         T);
        }
    }

    /* The marginal proposals likewise; their probabilities are the softmax of the reference's
     * logits (within the 1e-4 of the logits: 2e-4 relative). */
    for (agent = 0; agent < 2; agent++) {
        double p_ref[64], sum = 0.0;
        softmax(g_ms + agent * M, M, p_ref);
        memset(seen, 0, sizeof seen);
        previous = INFINITY;
        for (rank = 0; rank < M; rank++) {
            JamProposal p;
            MUST(jam_result_proposal(r, agent, rank, &p));
            CHECK(p.index < M && !seen[p.index], "%s: proposal rank %zu has index %zu", label,
                  rank, p.index);
            if (p.index >= M || seen[p.index]) {
                continue;
            }
            seen[p.index] = 1;
            CHECK(p.probability <= previous, "%s: proposal ranks %zu, %zu out of order", label,
                  rank - 1, rank);
            previous = p.probability;
            sum += p.probability;
            CHECK(fabs(p.probability - p_ref[p.index]) <= expm1(2 * TOL) * p_ref[p.index] + 1e-7,
                  "%s: agent %zu proposal %zu probability %g vs %g", label, agent, p.index,
                  p.probability, p_ref[p.index]);
            snprintf(what, sizeof what, "%s agent %zu proposal %zu", label, agent, p.index);
            check_points(what, pose, p.points, g_mi + ((agent * M + p.index) * T) * 4, T);
        }
        CHECK(fabs(sum - 1.0) <= 1e-5, "%s: agent %zu proposals sum to %g", label, agent, sum);
    }
}

static void print_worst(void) {
    printf("worst |diff|: raw outputs %.3g (tol %g), joint probabilities %.3g (tol %g), "
           "positions %.3g m (tol %.3g)\n",
           worst_raw, TOL, worst_prob, TOL_PROB, worst_position, TOL * sqrt(2.0));
}

/* The raw-tensor entry point: every row of a tensor file, as one batch. */
static int run_tensors(const char *weights, const char *path) {
    JamPredictor *predictor = NULL;
    JamScenario *unused = NULL;
    ScenarioFile file;
    JamTensorInputs in;
    JamResult **results;
    size_t rows, i;
    char label[64];

    MUST(jam_predictor_load(weights, &predictor));
    MUST(jam_scenario_new(&unused));
    if (read_scenario_file(path, unused, &file) != 0) {
        return 2;
    }
    rows = file.ego_state.len / (11 * 9);
    printf("%zu tensor rows\n", rows);
    memset(&in, 0, sizeof in);
    in.batch = rows;
    in.ego_state = file.ego_state.data;
    in.ego_state_len = file.ego_state.len;
    in.neighbors_state = file.neighbors_state.data;
    in.neighbors_state_len = file.neighbors_state.len;
    in.map_lanes = file.map_lanes.data;
    in.map_lanes_len = file.map_lanes.len;
    in.map_crosswalks = file.map_crosswalks.data;
    in.map_crosswalks_len = file.map_crosswalks.len;
    results = calloc(rows, sizeof *results);
    MUST(jam_predict_tensors(predictor, &in, results));
    for (i = 0; i < rows; i++) {
        snprintf(label, sizeof label, "tensor row %zu", i);
        check_result(results[i], &file, rows, i, label);
        MUST(jam_result_free(&results[i]));
    }
    print_worst();
    free(results);
    free_scenario_file(&file);
    MUST(jam_scenario_free(&unused));
    MUST(jam_predictor_free(&predictor));
    if (test_failures != 0) {
        fprintf(stderr, "%d checks failed\n", test_failures);
        return 1;
    }
    printf("golden tensors: all checks passed\n");
    return 0;
}

int main(int argc, char **argv) {
    JamPredictor *predictor = NULL, *from_buffer = NULL, *from_checkpoint = NULL;
    JamPredictor *checkpoint_buffer = NULL;
    JamScenario *scenario = NULL;
    JamResult **singles, **batch;
    ScenarioFile file;
    JamModelConfig config;
    void *bytes;
    size_t len, i;
    char label[64];

    if (argc == 4 && strcmp(argv[1], "--tensors") == 0) {
        return run_tensors(argv[2], argv[3]);
    }
    if (argc != 4) {
        fprintf(stderr, "usage: %s WEIGHTS.safetensors CHECKPOINT.pth SCENARIO.txt\n", argv[0]);
        return 2;
    }
    MUST(jam_predictor_load(argv[1], &predictor));
    MUST(jam_predictor_config(predictor, &config));
    CHECK(config.joint_modes == 6 && config.marginal_modes == 64 && config.future_steps == 80 &&
              config.history_steps == 11 && config.encoder_layers == 6 &&
              config.step_seconds == 0.1,
          "the paper configuration");

    MUST(jam_scenario_new(&scenario));
    if (read_scenario_file(argv[3], scenario, &file) != 0) {
        return 2;
    }
    printf("%zu pairs\n", file.num_pairs);
    CHECK(file.num_pairs == 8, "the golden scenario has 8 pairs, the file %zu", file.num_pairs);
    singles = calloc(file.num_pairs, sizeof *singles);
    batch = calloc(file.num_pairs, sizeof *batch);

    /* Each pair alone, then all as one batch (the reference's batch of 8). */
    for (i = 0; i < file.num_pairs; i++) {
        MUST(jam_predict(predictor, scenario, file.pairs[i].agent0, file.pairs[i].agent1,
                         &singles[i]));
        snprintf(label, sizeof label, "pair %zu", i);
        check_result(singles[i], &file, file.num_pairs, i, label);
    }
    MUST(jam_predict_batch(predictor, scenario, file.pairs, file.num_pairs, batch));
    for (i = 0; i < file.num_pairs; i++) {
        snprintf(label, sizeof label, "batch pair %zu", i);
        check_result(batch[i], &file, file.num_pairs, i, label);
    }

    /* The same weights from memory and from the reference checkpoint compute the same bits. */
    bytes = read_file(argv[1], &len);
    CHECK(bytes != NULL, "reading %s", argv[1]);
    if (bytes != NULL) {
        JamResult *r = NULL;
        MUST(jam_predictor_load_buffer(bytes, len, &from_buffer));
        free(bytes);
        MUST(jam_predict(from_buffer, scenario, file.pairs[0].agent0, file.pairs[0].agent1, &r));
        CHECK(results_identical(r, singles[0], "buffer"), "weights from memory");
        MUST(jam_result_free(&r));
    }
    MUST(jam_predictor_load(argv[2], &from_checkpoint));
    {
        JamResult *r = NULL;
        MUST(jam_predict(from_checkpoint, scenario, file.pairs[1].agent0, file.pairs[1].agent1,
                         &r));
        CHECK(results_identical(r, singles[1], "checkpoint"), "weights from the checkpoint");
        MUST(jam_result_free(&r));
    }
    /* The checkpoint's bytes from memory compute the same bits as its path. */
    bytes = read_file(argv[2], &len);
    CHECK(bytes != NULL, "reading %s", argv[2]);
    if (bytes != NULL) {
        JamResult *r = NULL;
        MUST(jam_predictor_load_buffer(bytes, len, &checkpoint_buffer));
        free(bytes);
        MUST(jam_predict(checkpoint_buffer, scenario, file.pairs[1].agent0, file.pairs[1].agent1,
                         &r));
        CHECK(results_identical(r, singles[1], "checkpoint buffer"),
              "checkpoint weights from memory");
        MUST(jam_result_free(&r));
    }

    print_worst();

    for (i = 0; i < file.num_pairs; i++) {
        MUST(jam_result_free(&singles[i]));
        MUST(jam_result_free(&batch[i]));
    }
    free(singles);
    free(batch);
    free_scenario_file(&file);
    MUST(jam_scenario_free(&scenario));
    MUST(jam_predictor_free(&checkpoint_buffer));
    MUST(jam_predictor_free(&from_checkpoint));
    MUST(jam_predictor_free(&from_buffer));
    MUST(jam_predictor_free(&predictor));
    if (test_failures != 0) {
        fprintf(stderr, "%d checks failed\n", test_failures);
        return 1;
    }
    printf("golden: all checks passed\n");
    return 0;
}
