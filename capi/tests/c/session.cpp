// The 10 Hz loop through the C++ wrapper's jam::Session:
//
//   session-cxx WEIGHTS MAP.tfrecord SESSION.txt
//
// replays the frames of SESSION.txt (the shared WOMD scenario, written by c_api.rs) and
// compares the predictions with the Rust Session's, bit for bit, read through the wrapper
// (SessionResult, SessionPair, ResultView); then a zero deadline (only fallbacks), the
// deadline removed, and the exceptions of misuse.
#include "jam.hpp"
#include "support.h"

#include <chrono>
#include <cstring>
#include <iostream>
#include <vector>

namespace {

unsigned int bits(float v) {
    unsigned int b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

unsigned long long bits(double v) {
    unsigned long long b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

std::size_t differences(const jam::Span<float> &got, const unsigned int *want, std::size_t n) {
    std::size_t d = got.size() == n ? 0 : 1;
    for (std::size_t i = 0; i < got.size() && i < n; ++i) {
        d += bits(got[i]) != want[i];
    }
    return d;
}

void compare(const jam::SessionResult &result, const ExpectedSet &expected, const char *what) {
    const std::vector<jam::SessionPair> pairs = result.pairs();
    CHECK(pairs.size() == expected.len, "%s: %zu pairs, expected %zu", what, pairs.size(),
          expected.len);
    for (std::size_t i = 0; i < pairs.size() && i < expected.len; ++i) {
        const jam::SessionPair &p = pairs[i];
        const ExpectedPair &e = expected.pairs[i];
        CHECK(p.track_id(0) == e.ids[0] && p.track_id(1) == e.ids[1], "%s: pair %zu ids", what,
              i);
        CHECK(p.predicted() == (e.predicted != 0), "%s: pair %zu predicted: %d (%s)", what, i,
              static_cast<int>(p.predicted()), p.reason().c_str());
        if (p.predicted() != (e.predicted != 0)) {
            continue;
        }
        if (e.predicted) {
            const jam::ResultView r = p.result();
            const JamResultInfo info = r.info();
            CHECK(bits(info.pose.x) == e.pose[0] && bits(info.pose.y) == e.pose[1] &&
                      bits(info.pose.heading) == e.pose[2],
                  "%s: pair %zu pose", what, i);
            CHECK(r.num_modes() == e.num_modes, "%s: pair %zu modes", what, i);
            for (std::size_t k = 0; k < r.num_modes() && k < e.num_modes; ++k) {
                const jam::Mode m = r.mode(k);
                CHECK(bits(m.probability) == e.probability[k] && m.index == e.index[k] &&
                          m.agent(0).size() == 80 && m.agent(1).size() == 80,
                      "%s: pair %zu, mode %zu", what, i, k);
            }
            const jam::Raw raw = r.raw();
            CHECK(differences(raw.marginal_interactions, e.raw[0], e.raw_len[0]) == 0 &&
                      differences(raw.marginal_scores, e.raw[1], e.raw_len[1]) == 0 &&
                      differences(raw.joint_interactions, e.raw[2], e.raw_len[2]) == 0 &&
                      differences(raw.joint_scores, e.raw[3], e.raw_len[3]) == 0,
                  "%s: pair %zu raw outputs differ", what, i);
        } else {
            CHECK(static_cast<int>(p.fallback()) == e.fallback && !p.reason().empty(),
                  "%s: pair %zu fallback %d", what, i, static_cast<int>(p.fallback()));
            bool threw = false;
            try {
                (void)p.result();
            } catch (const jam::Error &error) {
                threw = error.status() == JAM_ERROR_INVALID_INPUT;
            }
            CHECK(threw, "%s: pair %zu: result() of a fallback did not throw", what, i);
            for (std::size_t a = 0; a < 2; ++a) {
                const jam::Span<JamPoint> points = p.fallback_agent(a);
                std::size_t d = points.size() == e.num_steps ? 0 : 1;
                for (std::size_t t = 0; t < points.size() && t < e.num_steps; ++t) {
                    const unsigned int *w = &e.points[(a * e.num_steps + t) * 4];
                    d += bits(static_cast<float>(points[t].x)) != w[0] ||
                         bits(static_cast<float>(points[t].y)) != w[1] ||
                         bits(points[t].heading) != w[2] || bits(points[t].speed) != w[3];
                }
                CHECK(d == 0, "%s: pair %zu, agent %zu: fallback points differ", what, i, a);
            }
        }
    }
}

template <typename F>
void expect_throw(F f, JamStatus status, const char *needle, const char *what) {
    try {
        f();
        CHECK(false, "%s: no exception", what);
    } catch (const jam::Error &e) {
        CHECK(e.status() == status && std::strstr(e.what(), needle) != nullptr, "%s: %s", what,
              e.what());
    }
}

}  // namespace

int main(int argc, char **argv) {
    if (argc != 4) {
        std::cerr << "usage: session-cxx WEIGHTS MAP.tfrecord SESSION.txt\n";
        return 2;
    }
    SessionFile file;
    if (read_session_file(argv[3], &file) != 0) {
        std::cerr << "cannot read " << argv[3] << "\n";
        return 2;
    }
    try {
        const jam::Predictor predictor(argv[1]);
        jam::Session session = jam::Session::from_map_file(predictor, argv[2]);
        expect_throw([&] { session.predict_around(1, jam_around_policy_default()); },
                     JAM_ERROR_INVALID_INPUT, "before any frame", "predict before a frame");
        for (std::size_t i = 0; i < file.num_frames; ++i) {
            const SessionFrame &f = file.frames[i];
            const std::vector<JamObject> objects(f.objects, f.objects + f.num_objects);
            const std::vector<JamSignal> signals(f.signals, f.signals + f.num_signals);
            const JamObserveReport report = session.observe(f.time, objects, signals);
            CHECK(report.step == static_cast<std::int64_t>(i), "frame %zu: step %lld", i,
                  static_cast<long long>(report.step));
        }
        // A frame on the step already filled is refused, and changes nothing.
        const SessionFrame &last = file.frames[file.num_frames - 1];
        expect_throw([&] { session.observe(last.time, last.objects, last.num_objects); },
                     JAM_ERROR_INVALID_INPUT, "not after", "the last frame again");

        std::vector<JamTrackPair> pairs;
        for (std::size_t i = 0; i < file.num_pairs; ++i) {
            pairs.push_back(JamTrackPair{file.pairs[2 * i], file.pairs[2 * i + 1]});
        }
        compare(session.predict(pairs), file.expect_pairs, "pairs at step 10");
        compare(session.predict_around(file.ego), file.expect_around, "around the ego");
        session.set_deadline(std::chrono::milliseconds(0));
        compare(session.predict(pairs), file.expect_deadline, "zero deadline");
        session.clear_deadline();
        const jam::SessionResult again = session.predict(pairs);
        compare(again, file.expect_pairs, "pairs again, no deadline");
        CHECK(again.info().num_predicted == pairs.size(), "all predicted again");
        expect_throw([&] { (void)again.pair(pairs.size()); }, JAM_ERROR_INVALID_INPUT,
                     "pair index", "a pair past the last");
        expect_throw([&] { session.predict({JamTrackPair{pairs[0].agent0, 123456789}}); },
                     JAM_ERROR_INVALID_INPUT, "not held", "an unknown id");
        // Moving a session keeps it working.
        jam::Session moved = std::move(session);
        compare(moved.predict(pairs), file.expect_pairs, "a moved session");
    } catch (const jam::Error &e) {
        std::cerr << "unexpected jam::Error: " << e.what() << "\n";
        free_session_file(&file);
        return 2;
    }
    free_session_file(&file);
    if (test_failures != 0) {
        std::cerr << "session-cxx: " << test_failures << " checks failed\n";
        return 1;
    }
    std::cout << "session-cxx: all checks passed\n";
    return 0;
}
