// The C++17 wrapper jam.hpp: RAII handles, exceptions carrying the status and the message,
// move semantics, and the same numbers as the C API.
//
// usage: wrapper WEIGHTS SCENE.json MAP.osm TRACKS.csv
//   (MAP.osm and TRACKS.csv: the INTERACTION test map, origin 0, 0, and its track file)
#include "jam.hpp"
#include "support.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

// Runs `f`, which must throw jam::Error with `status` and a message containing `needle`.
template <typename F>
void expect_error(F f, JamStatus status, const char *needle, int line) {
    try {
        f();
        std::fprintf(stderr, "line %d: no exception\n", line);
        test_failures++;
    } catch (const jam::Error &e) {
        if (e.status() != status || std::strstr(e.what(), needle) == nullptr) {
            std::fprintf(stderr, "line %d: %s (status %d)\n", line, e.what(), e.status());
            test_failures++;
        }
    }
}

}  // namespace

int main(int argc, char **argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: %s WEIGHTS SCENE.json MAP.osm TRACKS.csv\n", argv[0]);
        return 2;
    }
    try {
        const jam::Predictor predictor(argv[1]);
        CHECK(predictor.config().joint_modes == 6, "config");
        CHECK(jam::version() == jam_version(), "version");

        jam::Scenario scenario;
        add_demo_scenario(scenario.get());
        jam::Result result = predictor.predict(scenario, DEMO_EGO, DEMO_CROSSING);
        CHECK(result.num_modes() == 6 && result.num_steps() == 80, "sizes");
        float previous = 2.0f;
        for (std::size_t k = 0; k < result.num_modes(); ++k) {
            jam::Mode mode = result.mode(k);
            CHECK(mode.probability <= previous, "sorted");
            previous = mode.probability;
            CHECK(mode.agent(0).size() == 80 && std::isfinite(mode.agent(1).back().x), "points");
        }
        jam::Raw raw = result.raw();
        CHECK(raw.joint_interactions.size() == 2 * 6 * 80 * 4 && raw.joint_modes == 6, "raw");
        jam::Proposal best = result.proposal(1, 0);
        CHECK(best.points.size() == 80 && best.index < 64, "proposal");

        // The wrapper computes what the C API does.
        JamResult *c_result = nullptr;
        MUST(jam_predict(predictor.get(), scenario.get(), DEMO_EGO, DEMO_CROSSING, &c_result));
        CHECK(results_identical(result.get(), c_result, "wrapper vs C"), "same numbers");
        MUST(jam_result_free(&c_result));

        // Moving hands the handle over; the moved-from object frees nothing.
        jam::Result moved = std::move(result);
        CHECK(moved.num_modes() == 6, "moved result");
        std::vector<jam::Result> batch = predictor.predict_batch(
            scenario, {{DEMO_EGO, DEMO_CROSSING}, {DEMO_PEDESTRIAN, DEMO_EGO}});
        CHECK(batch.size() == 2 && batch[1].info().track_ids[0] == DEMO_PEDESTRIAN, "batch");
        batch[0] = std::move(batch[1]);
        CHECK(batch[0].info().track_ids[0] == DEMO_PEDESTRIAN, "move-assigned");

        jam::Result scene = predictor.predict_scene_file(argv[2]);
        CHECK(scene.info().has_pose && scene.info().track_ids[1] == 202, "scene file");

        std::ifstream file(argv[1], std::ios::binary);
        std::vector<char> bytes((std::istreambuf_iterator<char>(file)),
                                std::istreambuf_iterator<char>());
        jam::Predictor from_memory = jam::Predictor::from_buffer(bytes.data(), bytes.size());
        jam::Result again = from_memory.predict(scenario, DEMO_EGO, DEMO_CROSSING);
        CHECK(results_identical(again.get(), moved.get(), "from memory"), "same weights");

        // Errors are exceptions with the status and the library's message.
        expect_error([&] { predictor.predict(scenario, DEMO_EGO, 4242); },
                     JAM_ERROR_INVALID_INPUT, "no track with id 4242", __LINE__);
        expect_error([&] { jam::Predictor("/nonexistent.safetensors"); }, JAM_ERROR_IO,
                     "JAM_ERROR_IO: /nonexistent.safetensors", __LINE__);
        expect_error([&] { jam::Predictor(argv[1], 9); }, JAM_ERROR_INVALID_INPUT,
                     "precision 9", __LINE__);
        {
            const jam::Predictor int8(argv[1], JAM_PRECISION_INT8);
            jam::Result r = int8.predict(scenario, DEMO_EGO, DEMO_CROSSING);
            CHECK(r.num_modes() == 6 && r.num_steps() == 80, "int8 sizes");
        }
        expect_error([&] { moved.mode(6); }, JAM_ERROR_INVALID_INPUT, "mode rank 6", __LINE__);
        expect_error(
            [&] {
                std::vector<JamTrackState> states(5);
                scenario.add_track(1, JAM_OBJECT_VEHICLE, states, 4);
            },
            JAM_ERROR_INVALID_INPUT, "the model reads 11", __LINE__);
        try {
            (void)moved.mode(0).agent(2);
            CHECK(false, "agent 2 did not throw");
        } catch (const std::out_of_range &) {
        }

        // INTERACTION tracks on the Lanelet2 map: jam::Tracks into jam::Session, which
        // predicts the two cars once both have two steps (car 2 appears in frame 30).
        expect_error([&] { jam::Session::from_map_file(predictor, argv[3]); },
                     JAM_ERROR_INVALID_INPUT, "origin", __LINE__);
        jam::Session session = jam::Session::from_map_file(predictor, argv[3], 0.0, 0.0);
        (void)session.map_warnings();
        const jam::Tracks tracks({argv[4]});
        CHECK(tracks.size() == 100, "%zu frames", tracks.size());
        const std::vector<JamObject> first = tracks.objects(0);
        CHECK(tracks.time(0) == 0.1 && first.size() == 1 && first[0].id == 1 && first[0].x == 1.0 &&
                  first[0].y == 2.5 && first[0].vx == 10.0 && first[0].object_type == JAM_OBJECT_VEHICLE,
              "frame 0: the CSV's first row");
        for (std::size_t k = 0; k <= 31; ++k) {
            session.observe(tracks.time(k), tracks.objects(k));
        }
        jam::SessionResult out = session.predict({{1, 2}});
        CHECK(out.pairs().size() == 1 && out.pairs()[0].predicted(), "the cars predicted");
        expect_error([&] { (void)tracks.objects(100); }, JAM_ERROR_INVALID_INPUT, "frame 100",
                     __LINE__);
        expect_error([&] { jam::Tracks({"/nonexistent/vehicle_tracks_000.csv"}); }, JAM_ERROR_IO,
                     "/nonexistent", __LINE__);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "unexpected exception: %s\n", e.what());
        return 1;
    }
    if (test_failures != 0) {
        std::fprintf(stderr, "%d checks failed\n", test_failures);
        return 1;
    }
    std::printf("wrapper: all checks passed\n");
    return 0;
}
