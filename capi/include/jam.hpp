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
 * Ownership, lifetimes, units, frames and threads are those of jam.h: a Predictor may be used
 * from many threads at once through const references; a Scenario needs exclusive access while
 * it is changed; Mode, Proposal and the spans of Raw borrow from their Result and are valid
 * while it lives. Handles are move-only.
 */
#ifndef JAM_HPP
#define JAM_HPP

#include "jam.h"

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

/** One pair's prediction; immutable, readable from many threads at once. */
class Result {
public:
    /** Takes ownership of a result from the C API. */
    explicit Result(JamResult *raw) noexcept : handle_(raw) {}

    /** Sizes, track ids and pose. */
    JamResultInfo info() const {
        JamResultInfo info;
        detail::check(jam_result_info(handle_.get(), &info));
        return info;
    }
    /** K. */
    std::size_t num_modes() const { return info().num_modes; }
    /** T. */
    std::size_t num_steps() const { return info().num_steps; }

    /** Joint mode `rank` (0 = most probable); jam::Error past the last. */
    Mode mode(std::size_t rank) const {
        JamMode m;
        detail::check(jam_result_mode(handle_.get(), rank, &m));
        const std::size_t t = num_steps();
        return Mode{m.probability, m.index, {Span<JamPoint>(m.agents[0], t), Span<JamPoint>(m.agents[1], t)}};
    }

    /** Marginal proposal `rank` of agent `agent`; jam::Error when out of range. */
    Proposal proposal(std::size_t agent, std::size_t rank) const {
        JamProposal p;
        detail::check(jam_result_proposal(handle_.get(), agent, rank, &p));
        return Proposal{p.probability, p.index, Span<JamPoint>(p.points, num_steps())};
    }

    /** The raw tensors. */
    Raw raw() const {
        JamRawOutputs r;
        detail::check(jam_result_raw(handle_.get(), &r));
        return Raw{Span<float>(r.marginal_interactions, r.marginal_interactions_len),
                   Span<float>(r.marginal_scores, r.marginal_scores_len),
                   Span<float>(r.joint_interactions, r.joint_interactions_len),
                   Span<float>(r.joint_scores, r.joint_scores_len),
                   r.marginal_modes,
                   r.joint_modes,
                   r.future_steps};
    }

    /** The C handle, still owned by this object. */
    const JamResult *get() const noexcept { return handle_.get(); }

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

/** The library's version string. */
inline std::string version() { return jam_version(); }

}  // namespace jam

#endif  // JAM_HPP
