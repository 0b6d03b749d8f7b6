/* Helpers shared by the C tests of the jam C API. */
#include "support.h"

#include <math.h>
#include <string.h>

int test_failures = 0;

void expect_error_at(const char *file, int line, const char *text, JamStatus got,
                     JamStatus want, const char *needle) {
    const char *message = jam_last_error();
    int print = test_failures < MAX_PRINTED_FAILURES;
    if (got != want) {
        if (print) {
            fprintf(stderr, "%s:%d: %s returned %s, expected %s (message: %s)\n", file, line,
                    text, jam_status_name(got), jam_status_name(want), message);
        }
        test_failures++;
    } else if (strstr(message, needle) == NULL) {
        if (print) {
            fprintf(stderr, "%s:%d: %s: message \"%s\" does not mention \"%s\"\n", file, line,
                    text, message, needle);
        }
        test_failures++;
    }
}

/* ---- The demo scenario ---------------------------------------------------------------- */

#define DEMO_ROTATION 0.3
#define DEMO_X0 1200.5
#define DEMO_Y0 (-340.25)

static JamMapPoint global_point(double x, double y) {
    JamMapPoint p;
    p.x = DEMO_X0 + cos(DEMO_ROTATION) * x - sin(DEMO_ROTATION) * y;
    p.y = DEMO_Y0 + sin(DEMO_ROTATION) * x + cos(DEMO_ROTATION) * y;
    p.z = 0.0;
    return p;
}

/* A straight polyline from (x0, y0) to (x1, y1), `n` points, global frame. */
static void line(JamMapPoint *out, size_t n, double x0, double y0, double x1, double y1) {
    size_t i;
    for (i = 0; i < n; i++) {
        double t = (double)i / (double)(n - 1);
        out[i] = global_point(x0 + t * (x1 - x0), y0 + t * (y1 - y0));
    }
}

/* One state of a track moving at constant velocity (local frame) at step `t`. */
static JamTrackState state(double x, double y, double heading, double vx, double vy, double t,
                           double length, double width, double height) {
    JamTrackState s;
    JamMapPoint p = global_point(x + vx * 0.1 * t, y + vy * 0.1 * t);
    s.x = p.x;
    s.y = p.y;
    s.z = 0.5;
    s.heading = heading + DEMO_ROTATION;
    s.vx = cos(DEMO_ROTATION) * vx - sin(DEMO_ROTATION) * vy;
    s.vy = sin(DEMO_ROTATION) * vx + cos(DEMO_ROTATION) * vy;
    s.length = length;
    s.width = width;
    s.height = height;
    s.valid = 1;
    return s;
}

void demo_track_states(long long id, JamTrackState *out) {
    int t;
    for (t = 0; t < JAM_HISTORY_STEPS; t++) {
        JamTrackState s;
        memset(&s, 0, sizeof s);
        switch (id) {
        case DEMO_EGO:
            s = state(-8.0, 0.0, 0.0, 8.0, 0.0, t - 10, 4.8, 2.0, 1.6);
            break;
        case DEMO_CROSSING:
            s = state(16.0, 22.0, -1.5707963, 0.0, -7.0, t - 10, 4.6, 1.9, 1.5);
            break;
        case DEMO_PEDESTRIAN:
            s = state(8.0, -7.5, 1.5707963, 0.0, 1.3, t - 10, 0.6, 0.6, 1.7);
            /* Appeared 0.7 s ago: the first 4 steps are unobserved (and hold garbage). */
            if (t < 4) {
                s.x = NAN;
                s.valid = 0;
            }
            break;
        case DEMO_PARKED:
            s = state(26.0, -9.0, 0.0, 0.0, 0.0, 0, 4.4, 1.8, 1.5);
            break;
        case DEMO_CYCLIST:
            s = state(-20.0, -3.5, 0.0, 5.0, 0.0, t - 10, 1.8, 0.7, 1.6);
            break;
        default: /* DEMO_LOST: seen until 0.5 s ago */
            s = state(40.0, 3.6, 3.1415927, -6.0, 0.0, t - 10, 4.5, 1.9, 1.5);
            s.valid = t <= 5;
            break;
        }
        out[t] = s;
    }
}

void add_demo_dynamic(JamScenario *scenario) {
    static const long long ids[] = {DEMO_EGO,    DEMO_CROSSING, DEMO_PEDESTRIAN,
                                    DEMO_PARKED, DEMO_CYCLIST,  DEMO_LOST};
    static const int types[] = {JAM_OBJECT_VEHICLE, JAM_OBJECT_VEHICLE, JAM_OBJECT_PEDESTRIAN,
                                JAM_OBJECT_VEHICLE, JAM_OBJECT_CYCLIST, JAM_OBJECT_VEHICLE};
    size_t i;
    for (i = 0; i < sizeof ids / sizeof ids[0]; i++) {
        JamTrackState states[JAM_HISTORY_STEPS];
        demo_track_states(ids[i], states);
        MUST(jam_scenario_add_track(scenario, ids[i], types[i], states, JAM_HISTORY_STEPS,
                                    JAM_HISTORY_STEPS - 1));
    }
    MUST(jam_scenario_add_traffic_signal(scenario, 1, JAM_SIGNAL_GO, global_point(0.0, 0.0)));
    MUST(jam_scenario_add_traffic_signal(scenario, 3, JAM_SIGNAL_STOP, global_point(16.0, 0.0)));
}

void demo_frame(int t, JamObject *objects, size_t *n) {
    static const long long ids[DEMO_NUM_TRACKS] = {DEMO_EGO,    DEMO_CROSSING, DEMO_PEDESTRIAN,
                                                   DEMO_PARKED, DEMO_CYCLIST,  DEMO_LOST};
    static const int types[DEMO_NUM_TRACKS] = {JAM_OBJECT_VEHICLE,    JAM_OBJECT_VEHICLE,
                                               JAM_OBJECT_PEDESTRIAN, JAM_OBJECT_VEHICLE,
                                               JAM_OBJECT_CYCLIST,    JAM_OBJECT_VEHICLE};
    size_t i;
    *n = 0;
    for (i = 0; i < DEMO_NUM_TRACKS; i++) {
        JamTrackState states[JAM_HISTORY_STEPS];
        JamTrackState s;
        JamObject *o;
        demo_track_states(ids[i], states);
        s = states[t];
        if (!s.valid) {
            continue;
        }
        o = &objects[(*n)++];
        o->id = ids[i];
        o->object_type = types[i];
        o->x = s.x;
        o->y = s.y;
        o->z = s.z;
        o->heading = s.heading;
        o->vx = s.vx;
        o->vy = s.vy;
        o->length = s.length;
        o->width = s.width;
        o->height = s.height;
    }
}

void demo_signals(JamSignal *out) {
    out[0].lane_id = 1;
    out[0].state = JAM_SIGNAL_GO;
    out[0].stop_point = global_point(0.0, 0.0);
    out[1].lane_id = 3;
    out[1].state = JAM_SIGNAL_STOP;
    out[1].stop_point = global_point(16.0, 0.0);
}

void add_demo_scenario(JamScenario *scenario) {
    JamMapPoint l1[121], l2[121], l3[121], l4[121], l5[51], l7[241], yellow[121], edge[121];
    JamMapPoint crosswalk[4];
    int64_t exits1[2] = {2, 5}, entries2[1] = {1}, exits3[1] = {4}, entries4[2] = {3, 5};
    int64_t entries5[1] = {1}, exits5[1] = {4}, stop_lanes[1] = {7};
    JamBoundary yellow_left = {0, 120, 100, JAM_ROAD_LINE_SOLID_DOUBLE_YELLOW};
    JamBoundary edge_right = {0, 240, 200, 0};
    JamLaneNeighbor right_of_1 = {7, 0, 120, 0, 120};
    JamLaneNeighbor left_of_7 = {1, 0, 120, 0, 120};
    JamLane lane;
    size_t i;

    MUST(jam_scenario_set_id(scenario, "demo-junction"));
    add_demo_dynamic(scenario);

    line(l1, 121, -60.0, 0.0, 0.0, 0.0);
    line(l2, 121, 0.0, 0.0, 60.0, 0.0);
    line(l3, 121, 16.0, 60.0, 16.0, 0.0);
    line(l4, 121, 16.0, 0.0, 16.0, -60.0);
    line(l7, 241, -60.0, -3.5, 60.0, -3.5);
    for (i = 0; i < 51; i++) { /* right turn: quarter circle about (0, -16), radius 16 */
        double a = 1.5707963267948966 * (double)i / 50.0;
        l5[i] = global_point(16.0 * sin(a), -16.0 + 16.0 * cos(a));
    }
    line(yellow, 121, -60.0, 1.8, 60.0, 1.8);
    line(edge, 121, -60.0, -5.3, 60.0, -5.3);

    memset(&lane, 0, sizeof lane);
    lane.lane_type = JAM_LANE_SURFACE_STREET;
    lane.speed_limit_mps = 13.4;
    lane.polyline_len = 121;

    lane.id = 1;
    lane.polyline = l1;
    lane.exit_lanes = exits1;
    lane.exit_lanes_len = 2;
    lane.left_boundaries = &yellow_left;
    lane.left_boundaries_len = 1;
    lane.right_neighbors = &right_of_1;
    lane.right_neighbors_len = 1;
    MUST(jam_scenario_add_lane(scenario, &lane));

    lane.id = 2;
    lane.polyline = l2;
    lane.exit_lanes = NULL;
    lane.exit_lanes_len = 0;
    lane.entry_lanes = entries2;
    lane.entry_lanes_len = 1;
    lane.right_neighbors = NULL;
    lane.right_neighbors_len = 0;
    MUST(jam_scenario_add_lane(scenario, &lane));

    lane.id = 3;
    lane.polyline = l3;
    lane.entry_lanes = NULL;
    lane.entry_lanes_len = 0;
    lane.exit_lanes = exits3;
    lane.exit_lanes_len = 1;
    lane.left_boundaries = NULL;
    lane.left_boundaries_len = 0;
    MUST(jam_scenario_add_lane(scenario, &lane));

    lane.id = 4;
    lane.polyline = l4;
    lane.exit_lanes = NULL;
    lane.exit_lanes_len = 0;
    lane.entry_lanes = entries4;
    lane.entry_lanes_len = 2;
    MUST(jam_scenario_add_lane(scenario, &lane));

    lane.id = 5;
    lane.polyline = l5;
    lane.polyline_len = 51;
    lane.interpolating = 1;
    lane.speed_limit_mps = 6.7;
    lane.entry_lanes = entries5;
    lane.entry_lanes_len = 1;
    lane.exit_lanes = exits5;
    lane.exit_lanes_len = 1;
    MUST(jam_scenario_add_lane(scenario, &lane));

    lane.id = 7;
    lane.polyline = l7;
    lane.polyline_len = 241;
    lane.interpolating = 0;
    lane.speed_limit_mps = 13.4;
    lane.entry_lanes = NULL;
    lane.entry_lanes_len = 0;
    lane.exit_lanes = NULL;
    lane.exit_lanes_len = 0;
    lane.right_boundaries = &edge_right;
    lane.right_boundaries_len = 1;
    lane.left_neighbors = &left_of_7;
    lane.left_neighbors_len = 1;
    MUST(jam_scenario_add_lane(scenario, &lane));

    MUST(jam_scenario_add_road_line(scenario, 100, JAM_ROAD_LINE_SOLID_DOUBLE_YELLOW, yellow,
                                    121));
    MUST(jam_scenario_add_road_edge(scenario, 200, JAM_ROAD_EDGE_BOUNDARY, edge, 121));
    crosswalk[0] = global_point(6.0, -6.0);
    crosswalk[1] = global_point(10.0, -6.0);
    crosswalk[2] = global_point(10.0, 6.0);
    crosswalk[3] = global_point(6.0, 6.0);
    MUST(jam_scenario_add_crosswalk(scenario, 300, crosswalk, 4));
    MUST(jam_scenario_add_stop_sign(scenario, 400, global_point(-1.0, -5.0), stop_lanes, 1));
}

/* ---- Comparing results ------------------------------------------------------------------ */

static int same_points(const JamPoint *a, const JamPoint *b, size_t n) {
    /* JamPoint is two doubles and four floats: no padding, so memcmp compares the bits. */
    return memcmp(a, b, n * sizeof *a) == 0;
}

static int same_floats(const float *a, size_t na, const float *b, size_t nb) {
    return na == nb && memcmp(a, b, na * sizeof *a) == 0;
}

int results_identical(const JamResult *a, const JamResult *b, const char *what) {
    JamResultInfo ia, ib;
    JamRawOutputs ra, rb;
    size_t k, agent;
    MUST(jam_result_info(a, &ia));
    MUST(jam_result_info(b, &ib));
    if (ia.num_modes != ib.num_modes || ia.num_proposals != ib.num_proposals ||
        ia.num_steps != ib.num_steps || ia.has_pose != ib.has_pose ||
        ia.has_track_ids != ib.has_track_ids || ia.track_ids[0] != ib.track_ids[0] ||
        ia.track_ids[1] != ib.track_ids[1] ||
        memcmp(&ia.pose, &ib.pose, sizeof ia.pose) != 0) {
        fprintf(stderr, "%s: the results' infos differ\n", what);
        return 0;
    }
    for (k = 0; k < ia.num_modes; k++) {
        JamMode ma, mb;
        MUST(jam_result_mode(a, k, &ma));
        MUST(jam_result_mode(b, k, &mb));
        if (memcmp(&ma.probability, &mb.probability, sizeof(float)) != 0 || ma.index != mb.index ||
            !same_points(ma.agents[0], mb.agents[0], ia.num_steps) ||
            !same_points(ma.agents[1], mb.agents[1], ia.num_steps)) {
            fprintf(stderr, "%s: mode %zu differs\n", what, k);
            return 0;
        }
    }
    for (agent = 0; agent < 2; agent++) {
        for (k = 0; k < ia.num_proposals; k++) {
            JamProposal pa, pb;
            MUST(jam_result_proposal(a, agent, k, &pa));
            MUST(jam_result_proposal(b, agent, k, &pb));
            if (memcmp(&pa.probability, &pb.probability, sizeof(float)) != 0 ||
                pa.index != pb.index || !same_points(pa.points, pb.points, ia.num_steps)) {
                fprintf(stderr, "%s: proposal %zu of agent %zu differs\n", what, k, agent);
                return 0;
            }
        }
    }
    MUST(jam_result_raw(a, &ra));
    MUST(jam_result_raw(b, &rb));
    if (!same_floats(ra.marginal_interactions, ra.marginal_interactions_len,
                     rb.marginal_interactions, rb.marginal_interactions_len) ||
        !same_floats(ra.marginal_scores, ra.marginal_scores_len, rb.marginal_scores,
                     rb.marginal_scores_len) ||
        !same_floats(ra.joint_interactions, ra.joint_interactions_len, rb.joint_interactions,
                     rb.joint_interactions_len) ||
        !same_floats(ra.joint_scores, ra.joint_scores_len, rb.joint_scores,
                     rb.joint_scores_len)) {
        fprintf(stderr, "%s: the raw outputs differ\n", what);
        return 0;
    }
    return 1;
}

void *read_file(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    char *data = NULL;
    size_t cap = 0, n = 0;
    if (f == NULL) {
        return NULL;
    }
    for (;;) {
        size_t got;
        if (n == cap) {
            char *grown;
            cap = cap ? cap * 2 : 1 << 20;
            grown = realloc(data, cap);
            if (grown == NULL) {
                free(data);
                fclose(f);
                return NULL;
            }
            data = grown;
        }
        got = fread(data + n, 1, cap - n, f);
        n += got;
        if (got == 0) {
            break;
        }
    }
    fclose(f);
    *len = n;
    return data;
}

/* ---- Reading a scenario file -------------------------------------------------------------
 *
 * Whitespace-separated records, each opened by a keyword; counts come before their items:
 *   track ID TYPE N CURRENT          then N states: x y z heading vx vy length width height valid
 *   lane ID TYPE SPEED_MPS INTERP NP NENTRY NEXIT NLB NRB NLN NRN
 *        then NP points (x y z), NENTRY ids, NEXIT ids, NLB + NRB boundaries
 *        (start end feature type), NLN + NRN neighbours (feature ss se ns ne)
 *   road_line ID TYPE NP points      road_edge ID TYPE NP points      crosswalk ID NP points
 *   stop_sign ID x y z NL ids        signal LANE STATE x y z          pair A B
 *   golden NAME N values             input NAME N values              end
 * Positions and speed limits are doubles; every other real number is a float (as WOMD stores
 * them), written in the shortest form that reads back to the same value. */

static int read_points(FILE *f, size_t n, JamMapPoint **out) {
    size_t i;
    *out = calloc(n ? n : 1, sizeof **out);
    if (*out == NULL) {
        return -1;
    }
    for (i = 0; i < n; i++) {
        if (fscanf(f, "%lf %lf %lf", &(*out)[i].x, &(*out)[i].y, &(*out)[i].z) != 3) {
            return -1;
        }
    }
    return 0;
}

static int read_ids(FILE *f, size_t n, int64_t **out) {
    size_t i;
    *out = calloc(n ? n : 1, sizeof **out);
    if (*out == NULL) {
        return -1;
    }
    for (i = 0; i < n; i++) {
        long long v;
        if (fscanf(f, "%lld", &v) != 1) {
            return -1;
        }
        (*out)[i] = v;
    }
    return 0;
}

static int read_boundaries(FILE *f, size_t n, JamBoundary **out) {
    size_t i;
    *out = calloc(n ? n : 1, sizeof **out);
    if (*out == NULL) {
        return -1;
    }
    for (i = 0; i < n; i++) {
        long long start, end, feature;
        int type;
        if (fscanf(f, "%lld %lld %lld %d", &start, &end, &feature, &type) != 4) {
            return -1;
        }
        (*out)[i].lane_start_index = start;
        (*out)[i].lane_end_index = end;
        (*out)[i].feature_id = feature;
        (*out)[i].boundary_type = type;
    }
    return 0;
}

static int read_neighbors(FILE *f, size_t n, JamLaneNeighbor **out) {
    size_t i;
    *out = calloc(n ? n : 1, sizeof **out);
    if (*out == NULL) {
        return -1;
    }
    for (i = 0; i < n; i++) {
        long long v[5];
        if (fscanf(f, "%lld %lld %lld %lld %lld", &v[0], &v[1], &v[2], &v[3], &v[4]) != 5) {
            return -1;
        }
        (*out)[i].feature_id = v[0];
        (*out)[i].self_start_index = v[1];
        (*out)[i].self_end_index = v[2];
        (*out)[i].neighbor_start_index = v[3];
        (*out)[i].neighbor_end_index = v[4];
    }
    return 0;
}

static int read_track(FILE *f, JamScenario *scenario) {
    long long id;
    int type;
    size_t n, current, i;
    JamTrackState *states;
    int rc = -1;
    if (fscanf(f, "%lld %d %zu %zu", &id, &type, &n, &current) != 4) {
        return -1;
    }
    states = calloc(n ? n : 1, sizeof *states);
    if (states == NULL) {
        return -1;
    }
    for (i = 0; i < n; i++) {
        float heading, vx, vy, length, width, height;
        int valid;
        JamTrackState *s = &states[i];
        if (fscanf(f, "%lf %lf %lf %f %f %f %f %f %f %d", &s->x, &s->y, &s->z, &heading, &vx, &vy,
                   &length, &width, &height, &valid) != 10) {
            goto done;
        }
        s->heading = heading;
        s->vx = vx;
        s->vy = vy;
        s->length = length;
        s->width = width;
        s->height = height;
        s->valid = (uint8_t)valid;
    }
    MUST(jam_scenario_add_track(scenario, id, type, states, n, current));
    rc = 0;
done:
    free(states);
    return rc;
}

static int read_lane(FILE *f, JamScenario *scenario) {
    JamLane lane;
    long long id;
    int type, interpolating;
    double speed;
    size_t n[7];
    JamMapPoint *polyline = NULL;
    int64_t *entry = NULL, *exit_ = NULL;
    JamBoundary *left_b = NULL, *right_b = NULL;
    JamLaneNeighbor *left_n = NULL, *right_n = NULL;
    int rc = -1;
    memset(&lane, 0, sizeof lane);
    if (fscanf(f, "%lld %d %lf %d %zu %zu %zu %zu %zu %zu %zu", &id, &type, &speed, &interpolating,
               &n[0], &n[1], &n[2], &n[3], &n[4], &n[5], &n[6]) != 11) {
        return -1;
    }
    if (read_points(f, n[0], &polyline) || read_ids(f, n[1], &entry) ||
        read_ids(f, n[2], &exit_) || read_boundaries(f, n[3], &left_b) ||
        read_boundaries(f, n[4], &right_b) || read_neighbors(f, n[5], &left_n) ||
        read_neighbors(f, n[6], &right_n)) {
        goto done;
    }
    lane.id = id;
    lane.lane_type = type;
    lane.speed_limit_mps = speed;
    lane.interpolating = (uint8_t)interpolating;
    lane.polyline = polyline;
    lane.polyline_len = n[0];
    lane.entry_lanes = entry;
    lane.entry_lanes_len = n[1];
    lane.exit_lanes = exit_;
    lane.exit_lanes_len = n[2];
    lane.left_boundaries = left_b;
    lane.left_boundaries_len = n[3];
    lane.right_boundaries = right_b;
    lane.right_boundaries_len = n[4];
    lane.left_neighbors = left_n;
    lane.left_neighbors_len = n[5];
    lane.right_neighbors = right_n;
    lane.right_neighbors_len = n[6];
    MUST(jam_scenario_add_lane(scenario, &lane));
    rc = 0;
done:
    free(polyline);
    free(entry);
    free(exit_);
    free(left_b);
    free(right_b);
    free(left_n);
    free(right_n);
    return rc;
}

/* road_line, road_edge (with a type) or crosswalk (without). */
static int read_polyline_feature(FILE *f, JamScenario *scenario, int kind) {
    long long id;
    int type = 0;
    size_t n;
    JamMapPoint *points = NULL;
    int rc = -1;
    if (fscanf(f, "%lld", &id) != 1 || (kind != 2 && fscanf(f, "%d", &type) != 1) ||
        fscanf(f, "%zu", &n) != 1) {
        return -1;
    }
    if (read_points(f, n, &points) == 0) {
        if (kind == 0) {
            MUST(jam_scenario_add_road_line(scenario, id, type, points, n));
        } else if (kind == 1) {
            MUST(jam_scenario_add_road_edge(scenario, id, type, points, n));
        } else {
            MUST(jam_scenario_add_crosswalk(scenario, id, points, n));
        }
        rc = 0;
    }
    free(points);
    return rc;
}

static int read_floats(FILE *f, FloatArray *out) {
    size_t n, i;
    if (fscanf(f, "%zu", &n) != 1) {
        return -1;
    }
    free(out->data);
    out->data = calloc(n ? n : 1, sizeof(float));
    out->len = n;
    if (out->data == NULL) {
        return -1;
    }
    for (i = 0; i < n; i++) {
        if (fscanf(f, "%f", &out->data[i]) != 1) {
            return -1;
        }
    }
    return 0;
}

int read_scenario_file(const char *path, JamScenario *scenario, ScenarioFile *out) {
    FILE *f = fopen(path, "r");
    char word[64];
    int rc = -1;
    memset(out, 0, sizeof *out);
    if (f == NULL) {
        fprintf(stderr, "cannot open %s\n", path);
        return -1;
    }
    while (fscanf(f, "%63s", word) == 1) {
        int ok = 0;
        if (strcmp(word, "end") == 0) {
            rc = 0;
            break;
        } else if (strcmp(word, "id") == 0) {
            char id[256];
            ok = fscanf(f, "%255s", id) == 1;
            if (ok) {
                MUST(jam_scenario_set_id(scenario, id));
            }
        } else if (strcmp(word, "track") == 0) {
            ok = read_track(f, scenario) == 0;
        } else if (strcmp(word, "lane") == 0) {
            ok = read_lane(f, scenario) == 0;
        } else if (strcmp(word, "road_line") == 0) {
            ok = read_polyline_feature(f, scenario, 0) == 0;
        } else if (strcmp(word, "road_edge") == 0) {
            ok = read_polyline_feature(f, scenario, 1) == 0;
        } else if (strcmp(word, "crosswalk") == 0) {
            ok = read_polyline_feature(f, scenario, 2) == 0;
        } else if (strcmp(word, "stop_sign") == 0) {
            long long id;
            size_t n;
            JamMapPoint at;
            int64_t *lanes = NULL;
            ok = fscanf(f, "%lld %lf %lf %lf %zu", &id, &at.x, &at.y, &at.z, &n) == 5 &&
                 read_ids(f, n, &lanes) == 0;
            if (ok) {
                MUST(jam_scenario_add_stop_sign(scenario, id, at, lanes, n));
            }
            free(lanes);
        } else if (strcmp(word, "signal") == 0) {
            long long lane;
            int state;
            JamMapPoint at;
            ok = fscanf(f, "%lld %d %lf %lf %lf", &lane, &state, &at.x, &at.y, &at.z) == 5;
            if (ok) {
                MUST(jam_scenario_add_traffic_signal(scenario, lane, state, at));
            }
        } else if (strcmp(word, "pair") == 0) {
            long long a, b;
            JamTrackPair *grown = realloc(out->pairs, (out->num_pairs + 1) * sizeof *grown);
            ok = grown != NULL && fscanf(f, "%lld %lld", &a, &b) == 2;
            if (grown != NULL) {
                out->pairs = grown;
            }
            if (ok) {
                out->pairs[out->num_pairs].agent0 = a;
                out->pairs[out->num_pairs].agent1 = b;
                out->num_pairs++;
            }
        } else if (strcmp(word, "golden") == 0 || strcmp(word, "input") == 0) {
            char name[64];
            FloatArray *target = NULL;
            if (fscanf(f, "%63s", name) == 1) {
                if (strcmp(name, "ego_state") == 0) {
                    target = &out->ego_state;
                } else if (strcmp(name, "neighbors_state") == 0) {
                    target = &out->neighbors_state;
                } else if (strcmp(name, "map_lanes") == 0) {
                    target = &out->map_lanes;
                } else if (strcmp(name, "map_crosswalks") == 0) {
                    target = &out->map_crosswalks;
                } else if (strcmp(name, "joint_interactions") == 0) {
                    target = &out->joint_interactions;
                } else if (strcmp(name, "joint_scores") == 0) {
                    target = &out->joint_scores;
                } else if (strcmp(name, "joint_probs") == 0) {
                    target = &out->joint_probs;
                } else if (strcmp(name, "marginal_interactions") == 0) {
                    target = &out->marginal_interactions;
                } else if (strcmp(name, "marginal_scores") == 0) {
                    target = &out->marginal_scores;
                }
            }
            ok = target != NULL && read_floats(f, target) == 0;
        }
        if (!ok) {
            fprintf(stderr, "%s: cannot read a `%s` record\n", path, word);
            break;
        }
    }
    fclose(f);
    if (rc != 0) {
        free_scenario_file(out);
    }
    return rc;
}

void free_scenario_file(ScenarioFile *file) {
    free(file->pairs);
    free(file->joint_interactions.data);
    free(file->joint_scores.data);
    free(file->joint_probs.data);
    free(file->marginal_interactions.data);
    free(file->marginal_scores.data);
    free(file->ego_state.data);
    free(file->neighbors_state.data);
    free(file->map_lanes.data);
    free(file->map_crosswalks.data);
    memset(file, 0, sizeof *file);
}

/* ---- Session files ------------------------------------------------------------------- */

static unsigned int *read_bits(FILE *f, size_t n) {
    size_t i;
    unsigned int *out = (unsigned int *)calloc(n ? n : 1, sizeof *out);
    if (out == NULL) {
        return NULL;
    }
    for (i = 0; i < n; i++) {
        if (fscanf(f, "%u", &out[i]) != 1) {
            free(out);
            return NULL;
        }
    }
    return out;
}

static int read_expected(FILE *f, ExpectedSet *set) {
    size_t n, i, r, k;
    if (fscanf(f, "%zu", &n) != 1) {
        return 1;
    }
    set->len = n;
    set->pairs = (ExpectedPair *)calloc(n ? n : 1, sizeof *set->pairs);
    if (set->pairs == NULL) {
        return 1;
    }
    for (i = 0; i < n; i++) {
        ExpectedPair *e = &set->pairs[i];
        char word[16];
        if (fscanf(f, "%15s %lld %lld %d", word, &e->ids[0], &e->ids[1], &e->predicted) != 4 ||
            strcmp(word, "pair") != 0) {
            return 1;
        }
        if (e->predicted) {
            if (fscanf(f, "%llu %llu %llu %zu", &e->pose[0], &e->pose[1], &e->pose[2],
                       &e->num_modes) != 4) {
                return 1;
            }
            e->probability = (unsigned int *)calloc(e->num_modes + 1, sizeof(unsigned int));
            e->index = (size_t *)calloc(e->num_modes + 1, sizeof(size_t));
            if (e->probability == NULL || e->index == NULL) {
                return 1;
            }
            for (k = 0; k < e->num_modes; k++) {
                if (fscanf(f, "%u %zu", &e->probability[k], &e->index[k]) != 2) {
                    return 1;
                }
            }
            for (r = 0; r < 4; r++) {
                if (fscanf(f, "%zu", &e->raw_len[r]) != 1 ||
                    (e->raw[r] = read_bits(f, e->raw_len[r])) == NULL) {
                    return 1;
                }
            }
        } else {
            if (fscanf(f, "%d %zu", &e->fallback, &e->num_steps) != 2 ||
                (e->points = read_bits(f, 2 * e->num_steps * 4)) == NULL) {
                return 1;
            }
        }
    }
    return 0;
}

int read_session_file(const char *path, SessionFile *out) {
    char word[32];
    int ok = 1;
    FILE *f = fopen(path, "r");
    memset(out, 0, sizeof *out);
    if (f == NULL) {
        return 1;
    }
    while (ok && fscanf(f, "%31s", word) == 1) {
        if (strcmp(word, "frame") == 0) {
            SessionFrame *grown = (SessionFrame *)realloc(
                out->frames, (out->num_frames + 1) * sizeof *out->frames);
            SessionFrame *fr;
            size_t i;
            ok = grown != NULL;
            if (!ok) {
                break;
            }
            out->frames = grown;
            fr = &out->frames[out->num_frames++];
            memset(fr, 0, sizeof *fr);
            ok = fscanf(f, "%lf %zu %zu", &fr->time, &fr->num_objects, &fr->num_signals) == 3;
            if (!ok) {
                break;
            }
            fr->objects = (JamObject *)calloc(fr->num_objects + 1, sizeof *fr->objects);
            fr->signals = (JamSignal *)calloc(fr->num_signals + 1, sizeof *fr->signals);
            ok = fr->objects != NULL && fr->signals != NULL;
            for (i = 0; ok && i < fr->num_objects; i++) {
                JamObject *o = &fr->objects[i];
                long long id;
                ok = fscanf(f, "%lld %d %lf %lf %lf %lf %lf %lf %lf %lf %lf", &id,
                            &o->object_type, &o->x, &o->y, &o->z, &o->heading, &o->vx, &o->vy,
                            &o->length, &o->width, &o->height) == 11;
                o->id = id;
            }
            for (i = 0; ok && i < fr->num_signals; i++) {
                JamSignal *s = &fr->signals[i];
                long long lane;
                ok = fscanf(f, "%lld %d %lf %lf %lf", &lane, &s->state, &s->stop_point.x,
                            &s->stop_point.y, &s->stop_point.z) == 5;
                s->lane_id = lane;
            }
        } else if (strcmp(word, "pairs") == 0) {
            size_t i;
            ok = fscanf(f, "%zu", &out->num_pairs) == 1;
            out->pairs = (long long *)calloc(2 * out->num_pairs + 1, sizeof(long long));
            ok = ok && out->pairs != NULL;
            for (i = 0; ok && i < 2 * out->num_pairs; i++) {
                ok = fscanf(f, "%lld", &out->pairs[i]) == 1;
            }
        } else if (strcmp(word, "ego") == 0) {
            ok = fscanf(f, "%lld", &out->ego) == 1;
        } else if (strcmp(word, "expect_pairs") == 0) {
            ok = read_expected(f, &out->expect_pairs) == 0;
        } else if (strcmp(word, "expect_around") == 0) {
            ok = read_expected(f, &out->expect_around) == 0;
        } else if (strcmp(word, "expect_deadline") == 0) {
            ok = read_expected(f, &out->expect_deadline) == 0;
        } else if (strcmp(word, "end") == 0) {
            break;
        } else {
            fprintf(stderr, "%s: unknown record %s\n", path, word);
            ok = 0;
        }
    }
    fclose(f);
    return ok ? 0 : 1;
}

static void free_expected(ExpectedSet *set) {
    size_t i, r;
    for (i = 0; i < set->len; i++) {
        ExpectedPair *e = &set->pairs[i];
        free(e->probability);
        free(e->index);
        for (r = 0; r < 4; r++) {
            free(e->raw[r]);
        }
        free(e->points);
    }
    free(set->pairs);
    set->pairs = NULL;
    set->len = 0;
}

void free_session_file(SessionFile *file) {
    size_t i;
    for (i = 0; i < file->num_frames; i++) {
        free(file->frames[i].objects);
        free(file->frames[i].signals);
    }
    free(file->frames);
    free(file->pairs);
    free_expected(&file->expect_pairs);
    free_expected(&file->expect_around);
    free_expected(&file->expect_deadline);
    memset(file, 0, sizeof *file);
}

static unsigned int float_bits(float v) {
    unsigned int b;
    memcpy(&b, &v, sizeof b);
    return b;
}

/* Differences between `n` floats and their expected bit patterns. */
static size_t bit_differences(const float *got, const unsigned int *want, size_t n) {
    size_t i, d = 0;
    for (i = 0; i < n; i++) {
        d += float_bits(got[i]) != want[i];
    }
    return d;
}

int compare_session_result(const JamSessionResult *result, const ExpectedSet *expected,
                           const char *what) {
    JamSessionResultInfo info;
    size_t i, k, a, t;
    int before = test_failures;
    MUST(jam_session_result_info(result, &info));
    CHECK(info.num_pairs == expected->len, "%s: %zu pairs, expected %zu", what, info.num_pairs,
          expected->len);
    for (i = 0; i < info.num_pairs && i < expected->len; i++) {
        const ExpectedPair *e = &expected->pairs[i];
        JamSessionPair p;
        MUST(jam_session_result_pair(result, i, &p));
        CHECK(p.track_ids[0] == e->ids[0] && p.track_ids[1] == e->ids[1],
              "%s: pair %zu is (%lld, %lld), expected (%lld, %lld)", what, i,
              (long long)p.track_ids[0], (long long)p.track_ids[1], e->ids[0], e->ids[1]);
        CHECK((int)p.predicted == e->predicted, "%s: pair %zu predicted %d, expected %d (%s)",
              what, i, (int)p.predicted, e->predicted, p.reason);
        if (p.predicted != (e->predicted != 0)) {
            continue;
        }
        if (e->predicted) {
            JamResultInfo ri;
            JamRawOutputs raw;
            const float *arrays[4];
            size_t lens[4];
            unsigned long long pose[3];
            CHECK(p.result != NULL && p.fallback == JAM_FALLBACK_NONE && p.reason[0] == '\0' &&
                      p.num_steps == 0 && p.fallback_agents[0] == NULL,
                  "%s: pair %zu: a predicted pair's fallback fields", what, i);
            MUST(jam_result_info(p.result, &ri));
            CHECK(ri.has_track_ids && ri.track_ids[0] == p.track_ids[0] &&
                      ri.track_ids[1] == p.track_ids[1],
                  "%s: pair %zu: the result's track ids", what, i);
            memcpy(&pose[0], &ri.pose.x, 8);
            memcpy(&pose[1], &ri.pose.y, 8);
            memcpy(&pose[2], &ri.pose.heading, 8);
            CHECK(ri.has_pose && pose[0] == e->pose[0] && pose[1] == e->pose[1] &&
                      pose[2] == e->pose[2],
                  "%s: pair %zu: pose (%.17g, %.17g, %.17g)", what, i, ri.pose.x, ri.pose.y,
                  ri.pose.heading);
            CHECK(ri.num_modes == e->num_modes, "%s: pair %zu: %zu modes, expected %zu", what, i,
                  ri.num_modes, e->num_modes);
            for (k = 0; k < ri.num_modes && k < e->num_modes; k++) {
                JamMode m;
                MUST(jam_result_mode(p.result, k, &m));
                CHECK(float_bits(m.probability) == e->probability[k] && m.index == e->index[k],
                      "%s: pair %zu, mode %zu: p = %.9g (index %zu)", what, i, k,
                      (double)m.probability, m.index);
            }
            MUST(jam_result_raw(p.result, &raw));
            arrays[0] = raw.marginal_interactions;
            lens[0] = raw.marginal_interactions_len;
            arrays[1] = raw.marginal_scores;
            lens[1] = raw.marginal_scores_len;
            arrays[2] = raw.joint_interactions;
            lens[2] = raw.joint_interactions_len;
            arrays[3] = raw.joint_scores;
            lens[3] = raw.joint_scores_len;
            for (k = 0; k < 4; k++) {
                CHECK(lens[k] == e->raw_len[k] &&
                          bit_differences(arrays[k], e->raw[k], lens[k]) == 0,
                      "%s: pair %zu: raw array %zu differs (%zu values, expected %zu)", what, i,
                      k, lens[k], e->raw_len[k]);
            }
        } else {
            CHECK(p.result == NULL && (int)p.fallback == e->fallback && p.reason[0] != '\0',
                  "%s: pair %zu: fallback %d (%s), expected %d", what, i, (int)p.fallback,
                  p.reason, e->fallback);
            CHECK(p.num_steps == e->num_steps, "%s: pair %zu: %zu fallback steps", what, i,
                  p.num_steps);
            for (a = 0; a < 2 && p.num_steps == e->num_steps; a++) {
                size_t d = 0;
                for (t = 0; t < p.num_steps; t++) {
                    const JamPoint *q = &p.fallback_agents[a][t];
                    const unsigned int *w = &e->points[(a * p.num_steps + t) * 4];
                    d += float_bits((float)q->x) != w[0] || float_bits((float)q->y) != w[1] ||
                         float_bits(q->heading) != w[2] || float_bits(q->speed) != w[3] ||
                         q->sigma_x != 0.0f || q->sigma_y != 0.0f;
                }
                CHECK(d == 0, "%s: pair %zu, agent %zu: %zu fallback points differ", what, i, a,
                      d);
            }
        }
    }
    return test_failures - before;
}
