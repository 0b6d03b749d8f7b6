/*
 * jam.hpp: a header-only C++17 wrapper of jam.h: RAII handles that free themselves, and
 * exceptions (jam::Error, carrying the JamStatus and the library's message) for errors.
 *
 *   jam::Predictor predictor("weights/jam_paper_f16.safetensors");
 *   jam::Scenario scenario;
 *   scenario.add_track(101, JAM_OBJECT_VEHICLE, states101, 10);   // std::vector<JamTrackState>
 *   scenario.add_track(202, JAM_OBJECT_VEHICLE, states202, 10);
 *   scenario.add_lane(lane);                                        // ... and the rest of the map
 *   jam::Result result = predictor.predict(scenario, 101, 202);
 *   for (std::size_t k = 0; k < result.num_modes(); ++k) {          // most probable first
 *       jam::Mode mode = result.mode(k);
 *       const JamPoint &end = mode.agent(0).back();                 // global frame, 8 s ahead
 *   }
 *
 * In a 10 Hz loop (jam::Session: the map indexed once, frames in, a deadline):
 *
 *   jam::Session session(predictor, map, options);                  // or Session::from_map_file
 *   session.warm_up();                                              // measures the cost per pair
 *   session.set_deadline(std::chrono::milliseconds(80));
 *   for (;;) {                                                      // every tracker frame:
 *       session.observe(frame.time, frame.objects, frame.signals); // std::vector<JamObject>, ...
 *       jam::SessionResult out = session.predict_around(ego_id);    // k = 4 within 60 m
 *       for (const jam::SessionPair &pair : out.pairs())
 *           if (pair.predicted()) use(pair.result().mode(0));       // else pair.fallback_agent(a)
 *   }
 *
 * Ownership, lifetimes, units, frames and threads are those of jam.h: a Predictor may be used
 * from many threads at once through const references; a Scenario needs exclusive access while
 * it is changed; a Session is driven by one thread at a time; Mode, Proposal and the spans of
 * Raw borrow from their Result (or ResultView's owner) and are valid while it lives, and a
 * SessionPair borrows from its SessionResult. Handles are move-only.
 */
#ifndef JAM_HPP
#define JAM_HPP

#include "jam.h"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace jam {

/** A failed call: its status and the library's message (jam_last_error()). */
class Error : public std::runtime_error {
public:
    Error(JamStatus status, const std::string &message)
        : std::runtime_error(std::string(jam_status_name(status)) + ": " + message),
          status_(status) {}

    /** The status the call returned. */
    JamStatus status() const noexcept { return status_; }

private:
    JamStatus status_;
};

namespace detail {

/** Throws jam::Error for a status other than JAM_OK. */
inline void check(JamStatus status) {
    if (status != JAM_OK) {
        throw Error(status, jam_last_error());
    }
}

/** An owning handle: frees with `Free` (a jam_*_free taking T **), move-only. */
template <typename T, JamStatus (*Free)(T **)>
class Handle {
public:
    Handle() noexcept = default;
    explicit Handle(T *raw) noexcept : raw_(raw) {}
    ~Handle() { Free(&raw_); }
    Handle(const Handle &) = delete;
    Handle &operator=(const Handle &) = delete;
    Handle(Handle &&other) noexcept : raw_(std::exchange(other.raw_, nullptr)) {}
    Handle &operator=(Handle &&other) noexcept {
        if (this != &other) {
            Free(&raw_);
            raw_ = std::exchange(other.raw_, nullptr);
        }
        return *this;
    }
    T *get() const noexcept { return raw_; }

private:
    T *raw_ = nullptr;
};

}  // namespace detail

/** A read-only view of `size` contiguous elements. */
template <typename T>
class Span {
public:
    Span(const T *data, std::size_t size) noexcept : data_(data), size_(size) {}
    const T *data() const noexcept { return data_; }
    std::size_t size() const noexcept { return size_; }
    bool empty() const noexcept { return size_ == 0; }
    const T *begin() const noexcept { return data_; }
    const T *end() const noexcept { return data_ + size_; }
    /** Element `i`; std::out_of_range past the end. */
    const T &at(std::size_t i) const {
        if (i >= size_) {
            throw std::out_of_range("jam::Span index out of range");
        }
        return data_[i];
    }
    const T &operator[](std::size_t i) const noexcept { return data_[i]; }
    const T &front() const noexcept { return data_[0]; }
    const T &back() const noexcept { return data_[size_ - 1]; }

private:
    const T *data_;
    std::size_t size_;
};

/** One joint mode of a Result (borrowed from it). */
struct Mode {
    /** Scene-level probability. */
    float probability;
    /** Index in the network output. */
    std::size_t index;
    /** Agent 0's and agent 1's trajectories. */
    Span<JamPoint> agents[2];
    /** The trajectory of agent `a` (0 or 1); std::out_of_range otherwise. */
    const Span<JamPoint> &agent(std::size_t a) const {
        if (a > 1) {
            throw std::out_of_range("jam::Mode::agent: the agent is 0 or 1");
        }
        return agents[a];
    }
};

/** One marginal proposal of a Result (borrowed from it). */
struct Proposal {
    /** Probability among the agent's proposals. */
    float probability;
    /** Index among the marginal mode queries. */
    std::size_t index;
    /** The trajectory. */
    Span<JamPoint> points;
};

/** The raw decoder outputs of a Result (borrowed from it), scene frame. */
struct Raw {
    Span<float> marginal_interactions;  // [2, M, T, 4]
    Span<float> marginal_scores;        // [2, M]
    Span<float> joint_interactions;     // [2, K, T, 4]
    Span<float> joint_scores;           // [2, K]
    std::size_t marginal_modes, joint_modes, future_steps;
};

/** A read-only view of one pair's prediction (a Result, or a predicted pair of a
 * SessionResult): valid while what it views lives. Readable from many threads at once. */
class ResultView {
public:
    /** Views a result owned elsewhere. */
    explicit ResultView(const JamResult *raw) noexcept : raw_(raw) {}

    /** Sizes, track ids and pose. */
    JamResultInfo info() const {
        JamResultInfo info;
        detail::check(jam_result_info(raw_, &info));
        return info;
    }
    /** K. */
    std::size_t num_modes() const { return info().num_modes; }
    /** T. */
    std::size_t num_steps() const { return info().num_steps; }

    /** Joint mode `rank` (0 = most probable); jam::Error past the last. */
    Mode mode(std::size_t rank) const {
        JamMode m;
        detail::check(jam_result_mode(raw_, rank, &m));
        const std::size_t t = num_steps();
        return Mode{m.probability, m.index, {Span<JamPoint>(m.agents[0], t), Span<JamPoint>(m.agents[1], t)}};
    }

    /** Marginal proposal `rank` of agent `agent`; jam::Error when out of range. */
    Proposal proposal(std::size_t agent, std::size_t rank) const {
        JamProposal p;
        detail::check(jam_result_proposal(raw_, agent, rank, &p));
        return Proposal{p.probability, p.index, Span<JamPoint>(p.points, num_steps())};
    }

    /** The raw tensors. */
    Raw raw() const {
        JamRawOutputs r;
        detail::check(jam_result_raw(raw_, &r));
        return Raw{Span<float>(r.marginal_interactions, r.marginal_interactions_len),
                   Span<float>(r.marginal_scores, r.marginal_scores_len),
                   Span<float>(r.joint_interactions, r.joint_interactions_len),
                   Span<float>(r.joint_scores, r.joint_scores_len),
                   r.marginal_modes,
                   r.joint_modes,
                   r.future_steps};
    }

    /** The C handle (not owned by the view). */
    const JamResult *get() const noexcept { return raw_; }

protected:
    const JamResult *raw_;
};

/** One pair's prediction, owned; immutable, readable from many threads at once. */
class Result : public ResultView {
public:
    /** Takes ownership of a result from the C API. */
    explicit Result(JamResult *raw) noexcept : ResultView(raw), handle_(raw) {}
    Result(Result &&other) noexcept
        : ResultView(std::exchange(other.raw_, nullptr)), handle_(std::move(other.handle_)) {}
    Result &operator=(Result &&other) noexcept {
        if (this != &other) {
            handle_ = std::move(other.handle_);
            raw_ = std::exchange(other.raw_, nullptr);
        }
        return *this;
    }

private:
    detail::Handle<JamResult, jam_result_free> handle_;
};

/** Tracks, map and signals of one moment; see jam.h for every field. */
class Scenario {
public:
    /** An empty scenario. */
    Scenario() {
        JamScenario *raw = nullptr;
        detail::check(jam_scenario_new(&raw));
        handle_ = Handle(raw);
    }

    /** Sets the id used in error messages. */
    Scenario &set_id(const std::string &id) {
        detail::check(jam_scenario_set_id(handle_.get(), id.c_str()));
        return *this;
    }
    /** Removes tracks and signal states, keeps the map. */
    Scenario &clear_dynamic() {
        detail::check(jam_scenario_clear_dynamic(handle_.get()));
        return *this;
    }
    /** Adds a track: `states[current_index]` is the current step; at least 11 history steps. */
    Scenario &add_track(std::int64_t id, std::int32_t object_type, const JamTrackState *states,
                        std::size_t states_len, std::size_t current_index) {
        detail::check(jam_scenario_add_track(handle_.get(), id, object_type, states, states_len,
                                             current_index));
        return *this;
    }
    /** Adds a track from a vector of states. */
    Scenario &add_track(std::int64_t id, std::int32_t object_type,
                        const std::vector<JamTrackState> &states, std::size_t current_index) {
        return add_track(id, object_type, states.data(), states.size(), current_index);
    }
    /** Adds a lane (everything it points to is copied). */
    Scenario &add_lane(const JamLane &lane) {
        detail::check(jam_scenario_add_lane(handle_.get(), &lane));
        return *this;
    }
    /** Adds a road line. */
    Scenario &add_road_line(std::int64_t id, std::int32_t line_type,
                            const std::vector<JamMapPoint> &points) {
        detail::check(jam_scenario_add_road_line(handle_.get(), id, line_type, points.data(),
                                                 points.size()));
        return *this;
    }
    /** Adds a road edge. */
    Scenario &add_road_edge(std::int64_t id, std::int32_t edge_type,
                            const std::vector<JamMapPoint> &points) {
        detail::check(jam_scenario_add_road_edge(handle_.get(), id, edge_type, points.data(),
                                                 points.size()));
        return *this;
    }
    /** Adds a crosswalk polygon. */
    Scenario &add_crosswalk(std::int64_t id, const std::vector<JamMapPoint> &polygon) {
        detail::check(
            jam_scenario_add_crosswalk(handle_.get(), id, polygon.data(), polygon.size()));
        return *this;
    }
    /** Adds a stop sign controlling `lanes`. */
    Scenario &add_stop_sign(std::int64_t id, JamMapPoint position,
                            const std::vector<std::int64_t> &lanes) {
        detail::check(jam_scenario_add_stop_sign(handle_.get(), id, position, lanes.data(),
                                                 lanes.size()));
        return *this;
    }
    /** Adds the current signal state of a lane. */
    Scenario &add_traffic_signal(std::int64_t lane_id, std::int32_t state, JamMapPoint stop_point) {
        detail::check(jam_scenario_add_traffic_signal(handle_.get(), lane_id, state, stop_point));
        return *this;
    }

    /** The C handle, still owned by this object. */
    JamScenario *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<JamScenario, jam_scenario_free>;
    Handle handle_;
};

/** A loaded model; predict with it from any number of threads at once. */
class Predictor {
public:
    /** Loads weights from a file (safetensors, or a .pth checkpoint). */
    explicit Predictor(const std::string &path) {
        JamPredictor *raw = nullptr;
        detail::check(jam_predictor_load(path.c_str(), &raw));
        handle_ = Handle(raw);
    }

    /** Loads weights from a file with the dense layers in `precision` (`JAM_PRECISION_F32`,
        `JAM_PRECISION_INT8` or `JAM_PRECISION_BF16`; see `jam_predictor_load_precision`). */
    Predictor(const std::string &path, int precision) {
        JamPredictor *raw = nullptr;
        detail::check(jam_predictor_load_precision(path.c_str(), precision, &raw));
        handle_ = Handle(raw);
    }

    /** Loads a weights file's bytes from memory (safetensors or a .pth checkpoint; copied). */
    static Predictor from_buffer(const void *data, std::size_t len) {
        JamPredictor *raw = nullptr;
        detail::check(jam_predictor_load_buffer(data, len, &raw));
        return Predictor(Handle(raw));
    }

    /** The model's configuration. */
    JamModelConfig config() const {
        JamModelConfig config;
        detail::check(jam_predictor_config(handle_.get(), &config));
        return config;
    }

    /** Predicts the pair of tracks `agent0`, `agent1` (ids) of `scenario`. */
    Result predict(const Scenario &scenario, std::int64_t agent0, std::int64_t agent1) const {
        JamResult *raw = nullptr;
        detail::check(jam_predict(handle_.get(), scenario.get(), agent0, agent1, &raw));
        return Result(raw);
    }

    /** Predicts several pairs of one scenario as one batch. */
    std::vector<Result> predict_batch(const Scenario &scenario,
                                      const std::vector<JamTrackPair> &pairs) const {
        std::vector<JamResult *> raw(pairs.size(), nullptr);
        detail::check(jam_predict_batch(handle_.get(), scenario.get(), pairs.data(), pairs.size(),
                                        raw.data()));
        return adopt(raw);
    }

    /** Predicts a batch of raw model tensors. */
    std::vector<Result> predict_tensors(const JamTensorInputs &inputs) const {
        std::vector<JamResult *> raw(inputs.batch, nullptr);
        detail::check(jam_predict_tensors(handle_.get(), &inputs, raw.data()));
        return adopt(raw);
    }

    /** Predicts a scene file (scene JSON or reference .npz). */
    Result predict_scene_file(const std::string &path) const {
        JamResult *raw = nullptr;
        detail::check(jam_predict_scene_file(handle_.get(), path.c_str(), &raw));
        return Result(raw);
    }

    /** The C handle, still owned by this object. */
    const JamPredictor *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<JamPredictor, jam_predictor_free>;
    explicit Predictor(Handle handle) noexcept : handle_(std::move(handle)) {}

    /** Owns every pointer of `raw` at once (so none leaks if a later allocation throws). */
    static std::vector<Result> adopt(const std::vector<JamResult *> &raw) {
        std::vector<Result> results;
        std::size_t taken = 0;
        try {
            results.reserve(raw.size());
            for (; taken < raw.size(); ++taken) {
                results.emplace_back(raw[taken]);
            }
        } catch (...) {
            for (std::size_t i = taken; i < raw.size(); ++i) {
                JamResult *r = raw[i];
                jam_result_free(&r);
            }
            throw;
        }
        return results;
    }

    Handle handle_;
};

/** One pair of a SessionResult (borrowed from it): the network's prediction, or a
 * constant-velocity fallback with the reason. */
class SessionPair {
public:
    explicit SessionPair(const JamSessionPair &pair) noexcept : pair_(pair) {}

    /** Track id of agent `a` (0 or 1). */
    std::int64_t track_id(std::size_t a) const {
        if (a > 1) {
            throw std::out_of_range("jam::SessionPair::track_id: the agent is 0 or 1");
        }
        return pair_.track_ids[a];
    }
    /** Whether the network predicted the pair. */
    bool predicted() const noexcept { return pair_.predicted; }
    /** The prediction; jam::Error (JAM_ERROR_INVALID_INPUT) for a fallback. */
    ResultView result() const {
        if (!pair_.predicted) {
            throw Error(JAM_ERROR_INVALID_INPUT, "the pair is a fallback: " + reason());
        }
        return ResultView(pair_.result);
    }
    /** JAM_FALLBACK_NONE when predicted, else why not. */
    JamFallbackReason fallback() const noexcept { return pair_.fallback; }
    /** The reason as text ("" when predicted). */
    std::string reason() const { return pair_.reason; }
    /** Agent `a`'s fallback trajectory (global frame); empty when predicted. */
    Span<JamPoint> fallback_agent(std::size_t a) const {
        if (a > 1) {
            throw std::out_of_range("jam::SessionPair::fallback_agent: the agent is 0 or 1");
        }
        return Span<JamPoint>(pair_.fallback_agents[a], pair_.num_steps);
    }
    /** The C struct. */
    const JamSessionPair &get() const noexcept { return pair_; }

private:
    JamSessionPair pair_;
};

/** The pairs of one Session::predict call, in the order asked for; owned, immutable. */
class SessionResult {
public:
    /** Takes ownership of a session result from the C API. */
    explicit SessionResult(JamSessionResult *raw) noexcept : handle_(raw) {}

    /** Frame time and step, counts, timing. */
    JamSessionResultInfo info() const {
        JamSessionResultInfo info;
        detail::check(jam_session_result_info(handle_.get(), &info));
        return info;
    }
    /** Pairs. */
    std::size_t size() const { return info().num_pairs; }
    /** Pair `i` (borrowed from this result); jam::Error past the last. */
    SessionPair pair(std::size_t i) const {
        JamSessionPair p;
        detail::check(jam_session_result_pair(handle_.get(), i, &p));
        return SessionPair(p);
    }
    /** Every pair. */
    std::vector<SessionPair> pairs() const {
        std::vector<SessionPair> out;
        const std::size_t n = size();
        out.reserve(n);
        for (std::size_t i = 0; i < n; ++i) {
            out.push_back(pair(i));
        }
        return out;
    }

    /** The C handle, still owned by this object. */
    const JamSessionResult *get() const noexcept { return handle_.get(); }

private:
    detail::Handle<JamSessionResult, jam_session_result_free> handle_;
};

/** The 10 Hz loop: tracker frames in, predictions within a deadline out, on an HD map
 * indexed once. Driven by one thread at a time; any number of sessions may share one
 * Predictor (which a session keeps alive itself). */
class Session {
public:
    /** A session on the map of `map_source` (its tracks are not used). */
    Session(const Predictor &predictor, const Scenario &map_source,
            const JamSessionOptions &options = jam_session_options_default()) {
        JamSession *raw = nullptr;
        detail::check(jam_session_new(predictor.get(), map_source.get(), &options, &raw));
        handle_ = Handle(raw);
    }

    /** A session on a map file, in the format its name says: ScenarioInput / HdMap .json, a
     * WOMD .tfrecord, a Lanelet2 .osm with local coordinates, a SUMO .net.xml. */
    static Session from_map_file(const Predictor &predictor, const std::string &path,
                                 const JamSessionOptions &options = jam_session_options_default()) {
        JamSession *raw = nullptr;
        detail::check(jam_session_new_from_map_file(predictor.get(), path.c_str(), &options, &raw));
        return Session(Handle(raw));
    }

    /** A session on a Lanelet2 .osm map file whose nodes are projected from the origin
     * (`lat`, `lon`) in degrees (the INTERACTION maps: 0, 0). */
    static Session from_map_file(const Predictor &predictor, const std::string &path, double lat,
                                 double lon,
                                 const JamSessionOptions &options = jam_session_options_default()) {
        JamSession *raw = nullptr;
        detail::check(jam_session_new_from_map_file_origin(predictor.get(), path.c_str(), lat, lon,
                                                           &options, &raw));
        return Session(Handle(raw));
    }

    /** What the map file's reader warned about, one warning per line ("" for none). */
    std::string map_warnings() const {
        char *raw = nullptr;
        detail::check(jam_session_map_warnings(handle_.get(), &raw));
        std::string text(raw);
        jam_string_free(&raw);
        return text;
    }

    /** Takes one frame (objects seen at `time` s, signal states); a refused frame throws
     * jam::Error and leaves the session unchanged. */
    JamObserveReport observe(double time, const JamObject *objects, std::size_t objects_len,
                             const JamSignal *signals = nullptr, std::size_t signals_len = 0) {
        JamObserveReport report;
        detail::check(jam_session_observe(handle_.get(), time, objects, objects_len, signals,
                                          signals_len, &report));
        return report;
    }
    /** Takes one frame from vectors. */
    JamObserveReport observe(double time, const std::vector<JamObject> &objects,
                             const std::vector<JamSignal> &signals = {}) {
        return observe(time, objects.data(), objects.size(), signals.data(), signals.size());
    }

    /** Predicts `pairs` (track ids, priority order) from the latest frame. */
    SessionResult predict(const std::vector<JamTrackPair> &pairs) {
        std::vector<std::int64_t> ids;
        ids.reserve(2 * pairs.size());
        for (const JamTrackPair &p : pairs) {
            ids.push_back(p.agent0);
            ids.push_back(p.agent1);
        }
        JamSessionResult *raw = nullptr;
        detail::check(jam_session_predict(handle_.get(), ids.data(), pairs.size(), &raw));
        return SessionResult(raw);
    }

    /** Predicts the ego with its most relevant partners (`policy`). */
    SessionResult predict_around(std::int64_t ego,
                                 const JamAroundPolicy &policy = jam_around_policy_default()) {
        JamSessionResult *raw = nullptr;
        detail::check(jam_session_predict_around(handle_.get(), ego, &policy, &raw));
        return SessionResult(raw);
    }

    /** Sets the time budget of each predict call. */
    template <typename Rep, typename Period>
    void set_deadline(std::chrono::duration<Rep, Period> deadline) {
        const double ms = std::chrono::duration<double, std::milli>(deadline).count();
        detail::check(jam_session_set_deadline_ms(handle_.get(), ms < 0.0 ? 0.0 : ms));
    }
    /** Removes the deadline. */
    void clear_deadline() { detail::check(jam_session_set_deadline_ms(handle_.get(), -1.0)); }

    /** Measures the cost per pair before the first frame; returns the milliseconds it took. */
    double warm_up() {
        double ms = 0.0;
        detail::check(jam_session_warm_up(handle_.get(), &ms));
        return ms;
    }

    /** The C handle, still owned by this object. */
    JamSession *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<JamSession, jam_session_free>;
    explicit Session(Handle handle) noexcept : handle_(std::move(handle)) {}
    Handle handle_;
};

/** Recorded tracks: the frames of INTERACTION track files, in time order, to feed a Session.
 */
class Tracks {
public:
    /** Reads the track files `paths` (merged). */
    explicit Tracks(const std::vector<std::string> &paths) {
        std::vector<const char *> raw_paths;
        raw_paths.reserve(paths.size());
        for (const std::string &p : paths) {
            raw_paths.push_back(p.c_str());
        }
        JamTracks *raw = nullptr;
        detail::check(jam_tracks_read(raw_paths.data(), raw_paths.size(), &raw));
        handle_ = Handle(raw);
    }

    /** The number of frames. */
    std::size_t size() const {
        std::size_t n = 0;
        detail::check(jam_tracks_frame_count(handle_.get(), &n));
        return n;
    }

    /** Frame `k`'s time (s). */
    double time(std::size_t k) const { return info(k).time; }

    /** Frame `k`'s objects, as Session::observe takes them. */
    std::vector<JamObject> objects(std::size_t k) const {
        std::vector<JamObject> out(info(k).objects_len);
        detail::check(jam_tracks_frame_objects(handle_.get(), k, out.data(), out.size()));
        return out;
    }

    /** The C handle, still owned by this object. */
    const JamTracks *get() const noexcept { return handle_.get(); }

private:
    JamTracksFrameInfo info(std::size_t k) const {
        JamTracksFrameInfo info;
        detail::check(jam_tracks_frame_info(handle_.get(), k, &info));
        return info;
    }
    using Handle = detail::Handle<JamTracks, jam_tracks_free>;
    Handle handle_;
};

/** The library's version string. */
inline std::string version() { return jam_version(); }

}  // namespace jam

#endif  // JAM_HPP
