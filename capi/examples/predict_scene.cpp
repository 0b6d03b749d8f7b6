// Predicts the joint futures of one scene and prints them: the C++ counterpart of
// examples/predict_scene.rs, through the C library and its C++17 wrapper jam.hpp.
//
//   predict_scene [WEIGHTS [SCENE]]
//
// WEIGHTS: safetensors or a reference .pth checkpoint (default: the shipped untrained test
// weights); SCENE: a scene JSON or a reference .npz pair file (default: the shipped
// intersection). Building from your own tracks and map instead: jam::Scenario (see jam.h).
#include <jam.hpp>

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char **argv) {
    const std::string weights =
        argc > 1 ? argv[1] : JAM_REPOSITORY "/weights/jam_paper_f16.safetensors";
    const std::string scene = argc > 2 ? argv[2] : JAM_REPOSITORY "/examples/intersection.json";
    try {
        const jam::Predictor predictor(weights);
        const jam::Result result = predictor.predict_scene_file(scene);
        const JamResultInfo info = result.info();
        const char *frame = info.has_pose ? "global frame" : "scene frame";

        std::printf("jam %s\n", jam::version().c_str());
        std::printf("scene: %s\nweights: %s\n", scene.c_str(), weights.c_str());
        std::printf("%zu joint modes, most probable first (%s, metres):\n", info.num_modes,
                    frame);
        std::printf("%4s %6s  %-14s %-22s %-22s %-22s\n", "mode", "prob", "", "x, y @ 3 s",
                    "x, y @ 5 s", "x, y @ 8 s");
        for (std::size_t k = 0; k < info.num_modes; ++k) {
            const jam::Mode mode = result.mode(k);
            for (std::size_t a = 0; a < 2; ++a) {
                const jam::Span<JamPoint> &points = mode.agent(a);
                // Steps are 0.1 s apart, the first 0.1 s after the current step.
                auto at = [&](std::size_t seconds) {
                    const JamPoint &p = points.at(seconds * 10 - 1);
                    char text[32];
                    std::snprintf(text, sizeof text, "(%8.2f, %8.2f)", p.x, p.y);
                    return std::string(text);
                };
                char agent[32];
                std::snprintf(agent, sizeof agent, "agent %lld:",
                              info.has_track_ids ? static_cast<long long>(info.track_ids[a])
                                                 : static_cast<long long>(a));
                if (a == 0) {
                    std::printf("%4zu %6.3f  ", k + 1, mode.probability);
                } else {
                    std::printf("%4s %6s  ", "", "");
                }
                std::printf("%-14s %-22s %-22s %-22s\n", agent, at(3).c_str(), at(5).c_str(),
                            at(8).c_str());
            }
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "predict_scene: %s\n", e.what());
        return 1;
    }
    return 0;
}
