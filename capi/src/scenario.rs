//! The scenario handle: tracks, map and signals added one by one, mirroring
//! `jam::ScenarioInput`.

use crate::ffi::{Out, arg, arg_mut, free_handle, into_handle, slice, string};
use crate::status::{Failure, JamStatus, Result, boundary};
use jam_core::scene::HISTORY;
use jam_core::scene::input::{
    Boundary, Crosswalk, Lane, LaneNeighbor, MPH_PER_MPS, MapPoint, RoadEdge, RoadLine,
    ScenarioInput, StopSign, Track, TrackState, TrafficSignal,
};
use std::collections::HashMap;
use std::ffi::c_char;

/// History steps a track must provide up to and including its current step (10 Hz, 1 s).
pub const JAM_HISTORY_STEPS: usize = 11;

/// Object type: unset.
pub const JAM_OBJECT_UNSET: i32 = 0;
/// Object type: vehicle.
pub const JAM_OBJECT_VEHICLE: i32 = 1;
/// Object type: pedestrian.
pub const JAM_OBJECT_PEDESTRIAN: i32 = 2;
/// Object type: cyclist.
pub const JAM_OBJECT_CYCLIST: i32 = 3;
/// Object type: other.
pub const JAM_OBJECT_OTHER: i32 = 4;

/// Lane type: undefined.
pub const JAM_LANE_UNDEFINED: i32 = 0;
/// Lane type: freeway.
pub const JAM_LANE_FREEWAY: i32 = 1;
/// Lane type: surface street.
pub const JAM_LANE_SURFACE_STREET: i32 = 2;
/// Lane type: bike lane.
pub const JAM_LANE_BIKE_LANE: i32 = 3;

/// Road-line type: unknown.
pub const JAM_ROAD_LINE_UNKNOWN: i32 = 0;
/// Road-line type: broken single white.
pub const JAM_ROAD_LINE_BROKEN_SINGLE_WHITE: i32 = 1;
/// Road-line type: solid single white.
pub const JAM_ROAD_LINE_SOLID_SINGLE_WHITE: i32 = 2;
/// Road-line type: solid double white.
pub const JAM_ROAD_LINE_SOLID_DOUBLE_WHITE: i32 = 3;
/// Road-line type: broken single yellow.
pub const JAM_ROAD_LINE_BROKEN_SINGLE_YELLOW: i32 = 4;
/// Road-line type: broken double yellow.
pub const JAM_ROAD_LINE_BROKEN_DOUBLE_YELLOW: i32 = 5;
/// Road-line type: solid single yellow.
pub const JAM_ROAD_LINE_SOLID_SINGLE_YELLOW: i32 = 6;
/// Road-line type: solid double yellow.
pub const JAM_ROAD_LINE_SOLID_DOUBLE_YELLOW: i32 = 7;
/// Road-line type: passing double yellow.
pub const JAM_ROAD_LINE_PASSING_DOUBLE_YELLOW: i32 = 8;

/// Road-edge type: unknown.
pub const JAM_ROAD_EDGE_UNKNOWN: i32 = 0;
/// Road-edge type: road boundary.
pub const JAM_ROAD_EDGE_BOUNDARY: i32 = 1;
/// Road-edge type: median.
pub const JAM_ROAD_EDGE_MEDIAN: i32 = 2;

/// Traffic-signal state: unknown.
pub const JAM_SIGNAL_UNKNOWN: i32 = 0;
/// Traffic-signal state: arrow stop.
pub const JAM_SIGNAL_ARROW_STOP: i32 = 1;
/// Traffic-signal state: arrow caution.
pub const JAM_SIGNAL_ARROW_CAUTION: i32 = 2;
/// Traffic-signal state: arrow go.
pub const JAM_SIGNAL_ARROW_GO: i32 = 3;
/// Traffic-signal state: stop.
pub const JAM_SIGNAL_STOP: i32 = 4;
/// Traffic-signal state: caution.
pub const JAM_SIGNAL_CAUTION: i32 = 5;
/// Traffic-signal state: go.
pub const JAM_SIGNAL_GO: i32 = 6;
/// Traffic-signal state: flashing stop.
pub const JAM_SIGNAL_FLASHING_STOP: i32 = 7;
/// Traffic-signal state: flashing caution.
pub const JAM_SIGNAL_FLASHING_CAUTION: i32 = 8;

/// A scenario under construction (opaque): the tracks, map and traffic signals of one moment,
/// in one global metric frame. Adding needs exclusive access (`JamScenario *`, one thread at a
/// time); predicting only reads it (`const JamScenario *`), so several threads may predict from
/// one scenario at once while nobody adds to it. Free it with `jam_scenario_free`.
pub struct JamScenario {
    pub(crate) input: ScenarioInput,
    /// Track id → index into `input.tracks`.
    pub(crate) track_index: HashMap<i64, usize>,
}

impl JamScenario {
    fn new() -> Self {
        JamScenario {
            input: ScenarioInput {
                current_time_index: HISTORY - 1,
                traffic_signals: vec![Vec::new(); HISTORY],
                ..ScenarioInput::default()
            },
            track_index: HashMap::new(),
        }
    }

    /// The index of the track with id `id`.
    pub(crate) fn track(&self, id: i64) -> Option<usize> {
        self.track_index.get(&id).copied()
    }
}

/// A point of a map feature, global frame, metres.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JamMapPoint {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// z (m); not read by the model, kept for completeness.
    pub z: f64,
}

/// One observed state of a track, global frame. The fields of a state with `valid` = 0 are
/// ignored (they may hold anything).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JamTrackState {
    /// Box centre x (m).
    pub x: f64,
    /// Box centre y (m).
    pub y: f64,
    /// Box centre z (m).
    pub z: f64,
    /// Heading (rad, counter-clockwise from +x).
    pub heading: f64,
    /// Velocity x (m/s, global frame).
    pub vx: f64,
    /// Velocity y (m/s, global frame).
    pub vy: f64,
    /// Box length (m).
    pub length: f64,
    /// Box width (m).
    pub width: f64,
    /// Box height (m).
    pub height: f64,
    /// Nonzero when the agent was observed at this step.
    pub valid: u8,
}

/// The stretch `[lane_start_index, lane_end_index]` (inclusive indices into the lane's
/// polyline) of a lane bounded by one road line or road edge.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JamBoundary {
    /// First covered lane point.
    pub lane_start_index: i64,
    /// Last covered lane point (inclusive).
    pub lane_end_index: i64,
    /// Id of the road line or road edge.
    pub feature_id: i64,
    /// Road-line type 1..8 (`JAM_ROAD_LINE_*`) of the boundary, or 0 when it is a road edge
    /// (the edge's own type is then used).
    pub boundary_type: i32,
}

/// A lane adjacent to another over a stretch of both (inclusive polyline indices).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JamLaneNeighbor {
    /// Id of the neighbouring lane.
    pub feature_id: i64,
    /// First index of this lane along the neighbour.
    pub self_start_index: i64,
    /// Last index of this lane along the neighbour (inclusive).
    pub self_end_index: i64,
    /// First index of the neighbour along this lane.
    pub neighbor_start_index: i64,
    /// Last index of the neighbour along this lane (inclusive).
    pub neighbor_end_index: i64,
}

/// A lane centre line and its place in the lane graph. Every array is `pointer, length`; an
/// empty array may be NULL. The arrays are copied by `jam_scenario_add_lane`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct JamLane {
    /// Feature id (lane ids are unique among lanes).
    pub id: i64,
    /// Lane type, `JAM_LANE_*` (0..3).
    pub lane_type: i32,
    /// Nonzero for an interpolated lane (a virtual lane through an intersection).
    pub interpolating: u8,
    /// Speed limit (m/s; 0 when unknown).
    pub speed_limit_mps: f64,
    /// Centre-line points in driving direction (about every 0.5 m, as in WOMD).
    pub polyline: *const JamMapPoint,
    /// Points in `polyline`.
    pub polyline_len: usize,
    /// Ids of the lanes leading into this one.
    pub entry_lanes: *const i64,
    /// Entries in `entry_lanes`.
    pub entry_lanes_len: usize,
    /// Ids of the lanes this one leads into.
    pub exit_lanes: *const i64,
    /// Entries in `exit_lanes`.
    pub exit_lanes_len: usize,
    /// Boundary stretches on the left.
    pub left_boundaries: *const JamBoundary,
    /// Entries in `left_boundaries`.
    pub left_boundaries_len: usize,
    /// Boundary stretches on the right.
    pub right_boundaries: *const JamBoundary,
    /// Entries in `right_boundaries`.
    pub right_boundaries_len: usize,
    /// Adjacent lanes on the left.
    pub left_neighbors: *const JamLaneNeighbor,
    /// Entries in `left_neighbors`.
    pub left_neighbors_len: usize,
    /// Adjacent lanes on the right.
    pub right_neighbors: *const JamLaneNeighbor,
    /// Entries in `right_neighbors`.
    pub right_neighbors_len: usize,
}

fn category(value: i32, max: i32, what: &str) -> Result<i32> {
    if (0..=max).contains(&value) {
        Ok(value)
    } else {
        Err(Failure::invalid(format!(
            "{what} {value} is outside 0..={max}"
        )))
    }
}

/// The points as the core takes them. Non-finite numbers pass through: the core's rule for
/// them (a map feature with one is left out, with a warning) is the same from every front end.
fn map_points(points: &[JamMapPoint]) -> Vec<MapPoint> {
    points
        .iter()
        .map(|p| MapPoint {
            x: p.x,
            y: p.y,
            z: p.z,
        })
        .collect()
}

/// The core's track state of one valid C state (the float fields the model reads as `f32`
/// rounded to it). Non-finite numbers, also from the rounding, pass through: the core treats
/// such a state as invalid, with a warning.
fn track_state(s: &JamTrackState) -> TrackState {
    TrackState {
        x: s.x,
        y: s.y,
        z: s.z,
        heading: s.heading as f32,
        vx: s.vx as f32,
        vy: s.vy as f32,
        length: s.length as f32,
        width: s.width as f32,
        height: s.height as f32,
        valid: true,
    }
}

fn boundaries(items: &[JamBoundary], what: &str) -> Result<Vec<Boundary>> {
    items
        .iter()
        .enumerate()
        .map(|(i, b)| {
            Ok(Boundary {
                lane_start_index: b.lane_start_index,
                lane_end_index: b.lane_end_index,
                boundary_feature_id: b.feature_id,
                boundary_type: category(
                    b.boundary_type,
                    JAM_ROAD_LINE_PASSING_DOUBLE_YELLOW,
                    &format!("{what} {i}: boundary_type"),
                )?,
            })
        })
        .collect()
}

fn neighbors(items: &[JamLaneNeighbor]) -> Vec<LaneNeighbor> {
    items
        .iter()
        .map(|n| LaneNeighbor {
            feature_id: n.feature_id,
            self_start_index: n.self_start_index,
            self_end_index: n.self_end_index,
            neighbor_start_index: n.neighbor_start_index,
            neighbor_end_index: n.neighbor_end_index,
        })
        .collect()
}

/// Runs `body` on the scenario `scenario` points to, with the checks every add-function
/// makes. `body` validates everything before it changes the scenario.
fn with_scenario(
    scenario: *mut JamScenario,
    body: impl FnOnce(&mut JamScenario) -> Result<()>,
) -> JamStatus {
    boundary(|| {
        // SAFETY: every caller passes on its own caller's contract: `scenario` is NULL or a
        // live scenario that no other thread uses during the call.
        let scenario = unsafe { arg_mut(scenario, "scenario") }?;
        body(scenario)
    })
}

/// Creates an empty scenario. On success `*out` receives it, owned by the caller (free it
/// with `jam_scenario_free`). Errors: `JAM_ERROR_NULL_ARGUMENT`.
///
/// # Safety
/// `out` is NULL or points to writable memory for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_new(out: *mut *mut JamScenario) -> JamStatus {
    boundary(|| {
        let out = Out::new(out, "out")?;
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe { out.write(into_handle(JamScenario::new())) };
        Ok(())
    })
}

/// Frees a scenario and sets `*scenario` to NULL. `scenario` NULL or `*scenario` NULL is a
/// no-op (`JAM_OK`). Results predicted from it stay valid (they own their data).
///
/// # Safety
/// `scenario` is NULL or points to a pointer that is NULL or came from `jam_scenario_new` and
/// has not been freed; no other call is using the scenario.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_free(scenario: *mut *mut JamScenario) -> JamStatus {
    // SAFETY: the caller's contract for `scenario`.
    boundary(|| unsafe { free_handle(scenario, "scenario") })
}

/// Sets the scenario's id, used in error messages (default: empty). The string is copied.
/// Errors: `JAM_ERROR_NULL_ARGUMENT`, `JAM_ERROR_INVALID_INPUT` (not UTF-8).
///
/// # Safety
/// `scenario` is NULL or a live scenario used by no other thread during the call; `id` is
/// NULL or a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_set_id(
    scenario: *mut JamScenario,
    id: *const c_char,
) -> JamStatus {
    with_scenario(scenario, |s| {
        // SAFETY: the caller's contract for `id`.
        s.input.scenario_id = unsafe { string(id, "id") }?;
        Ok(())
    })
}

/// Removes every track and traffic-signal state and keeps the map, so that one scenario can
/// hold a static map while the tracks and signals are replaced at every prediction cycle.
/// Errors: `JAM_ERROR_NULL_ARGUMENT`.
///
/// # Safety
/// `scenario` is NULL or a live scenario used by no other thread during the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_clear_dynamic(scenario: *mut JamScenario) -> JamStatus {
    with_scenario(scenario, |s| {
        s.input.tracks.clear();
        s.track_index.clear();
        s.input.traffic_signals.iter_mut().for_each(Vec::clear);
        Ok(())
    })
}

/// Adds a track (an agent): its id, type and states at 10 Hz, `states[current_index]` being
/// the current step, the moment predicted from (the same moment for every track of the
/// scenario).
///
/// The model reads the 11 steps `states[current_index - 10 ..= current_index]`, so
/// `current_index` must be at least 10 (`JAM_HISTORY_STEPS - 1`): steps without an
/// observation are passed with `valid` = 0, and only the valid ones are read. A valid state
/// with a non-finite number (also after rounding to the model's `f32`) is treated as invalid,
/// as the library does from every front end; `jam_scenario_warnings` lists where. States after `current_index` (a future, as WOMD carries) and before the window are
/// ignored. A prediction target needs a valid current state; other tracks without one are
/// left out of the scene.
///
/// Errors: `JAM_ERROR_NULL_ARGUMENT` (`scenario`, or `states` with `states_len` > 0);
/// `JAM_ERROR_INVALID_INPUT`: `current_index` not below `states_len`, or below 10 (a
/// too-short history); `object_type` outside 0..4; an id already added.
///
/// # Safety
/// `scenario` is NULL or a live scenario used by no other thread during the call; `states` is
/// NULL or points to `states_len` readable `JamTrackState`s.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_add_track(
    scenario: *mut JamScenario,
    id: i64,
    object_type: i32,
    states: *const JamTrackState,
    states_len: usize,
    current_index: usize,
) -> JamStatus {
    with_scenario(scenario, |s| {
        // SAFETY: the caller's contract for `states`.
        let states = unsafe { slice(states, states_len, "states") }?;
        let object_type = category(
            object_type,
            JAM_OBJECT_OTHER,
            &format!("track {id}: object_type"),
        )?;
        if current_index >= states.len() {
            return Err(Failure::invalid(format!(
                "track {id}: current_index {current_index} is outside its {} states",
                states.len()
            )));
        }
        if current_index + 1 < JAM_HISTORY_STEPS {
            return Err(Failure::invalid(format!(
                "track {id}: the history holds {} steps up to the current one; the model reads \
                 {JAM_HISTORY_STEPS} (1 s at 10 Hz): pass the steps without an observation with \
                 valid = 0",
                current_index + 1
            )));
        }
        if s.track_index.contains_key(&id) {
            return Err(Failure::invalid(format!(
                "track {id}: a track with this id was already added"
            )));
        }
        let first = current_index + 1 - JAM_HISTORY_STEPS;
        let window = states[first..=current_index]
            .iter()
            .map(|state| {
                if state.valid == 0 {
                    TrackState::default()
                } else {
                    track_state(state)
                }
            })
            .collect::<Vec<_>>();
        s.track_index.insert(id, s.input.tracks.len());
        s.input.tracks.push(Track {
            id,
            object_type,
            states: window,
        });
        Ok(())
    })
}

/// Adds a lane centre line with its type, speed limit, boundaries, neighbours and entry and
/// exit lanes. Lanes are searched in the order they are added (it decides ties, as map order
/// does in WOMD). References to features that are never added (an exit lane outside the map
/// crop) are treated as absent. Everything `lane` points to is copied.
///
/// Errors: `JAM_ERROR_NULL_ARGUMENT` (`scenario`, `lane`, or one of its arrays NULL with a
/// nonzero length); `JAM_ERROR_INVALID_INPUT`: a negative speed limit, `lane_type` outside
/// 0..3, a `boundary_type` outside 0..8. A lane with a non-finite point or speed limit is left
/// out of the map (`jam_scenario_warnings` lists it), as the library does from every front end.
///
/// # Safety
/// `scenario` is NULL or a live scenario used by no other thread during the call; `lane` is
/// NULL or points to a `JamLane` whose arrays are NULL or hold their stated lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_add_lane(
    scenario: *mut JamScenario,
    lane: *const JamLane,
) -> JamStatus {
    with_scenario(scenario, |s| {
        // SAFETY: the caller's contract for `lane`.
        let l = unsafe { arg(lane, "lane") }?;
        let id = l.id;
        let what = format!("lane {id}");
        // SAFETY: the caller's contract for `l.polyline` (and below, for each array of `lane`).
        let polyline = unsafe { slice(l.polyline, l.polyline_len, "lane.polyline") }?;
        // SAFETY: the caller's contract for `l.entry_lanes`.
        let entry = unsafe { slice(l.entry_lanes, l.entry_lanes_len, "lane.entry_lanes") }?;
        // SAFETY: the caller's contract for `l.exit_lanes`.
        let exit = unsafe { slice(l.exit_lanes, l.exit_lanes_len, "lane.exit_lanes") }?;
        // SAFETY: the caller's contract for `l.left_boundaries`.
        let left_b = unsafe {
            slice(
                l.left_boundaries,
                l.left_boundaries_len,
                "lane.left_boundaries",
            )
        }?;
        // SAFETY: the caller's contract for `l.right_boundaries`.
        let right_b = unsafe {
            slice(
                l.right_boundaries,
                l.right_boundaries_len,
                "lane.right_boundaries",
            )
        }?;
        // SAFETY: the caller's contract for `l.left_neighbors`.
        let left_n = unsafe {
            slice(
                l.left_neighbors,
                l.left_neighbors_len,
                "lane.left_neighbors",
            )
        }?;
        // SAFETY: the caller's contract for `l.right_neighbors`.
        let right_n = unsafe {
            slice(
                l.right_neighbors,
                l.right_neighbors_len,
                "lane.right_neighbors",
            )
        }?;
        let speed = l.speed_limit_mps;
        if speed < 0.0 {
            return Err(Failure::invalid(format!(
                "{what}: speed_limit_mps {speed} is negative"
            )));
        }
        let lane = Lane {
            id,
            lane_type: category(
                l.lane_type,
                JAM_LANE_BIKE_LANE,
                &format!("{what}: lane_type"),
            )?,
            speed_limit_mph: speed * MPH_PER_MPS,
            interpolating: l.interpolating != 0,
            polyline: map_points(polyline),
            entry_lanes: entry.to_vec(),
            exit_lanes: exit.to_vec(),
            left_boundaries: boundaries(left_b, &format!("{what}, left boundary"))?,
            right_boundaries: boundaries(right_b, &format!("{what}, right boundary"))?,
            left_neighbors: neighbors(left_n),
            right_neighbors: neighbors(right_n),
        };
        s.input.lanes.push(lane);
        Ok(())
    })
}

/// Adds a painted road line (a lane boundary) of type `line_type` (`JAM_ROAD_LINE_*`, 0..8).
/// The points are copied. Errors: `JAM_ERROR_NULL_ARGUMENT`, `JAM_ERROR_INVALID_INPUT` (a
/// type outside 0..8). A non-finite point leaves the feature out (see `jam_scenario_warnings`).
///
/// # Safety
/// `scenario` is NULL or a live scenario used by no other thread during the call; `points` is
/// NULL or points to `points_len` readable `JamMapPoint`s.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_add_road_line(
    scenario: *mut JamScenario,
    id: i64,
    line_type: i32,
    points: *const JamMapPoint,
    points_len: usize,
) -> JamStatus {
    with_scenario(scenario, |s| {
        // SAFETY: the caller's contract for `points`.
        let points = unsafe { slice(points, points_len, "points") }?;
        let what = format!("road line {id}");
        let line = RoadLine {
            id,
            line_type: category(
                line_type,
                JAM_ROAD_LINE_PASSING_DOUBLE_YELLOW,
                &format!("{what}: line_type"),
            )?,
            polyline: map_points(points),
        };
        s.input.road_lines.push(line);
        Ok(())
    })
}

/// Adds a road edge (a lane boundary) of type `edge_type` (`JAM_ROAD_EDGE_*`, 0..2). The
/// points are copied. Errors: `JAM_ERROR_NULL_ARGUMENT`, `JAM_ERROR_INVALID_INPUT` (a type
/// outside 0..2). A non-finite point leaves the feature out (see `jam_scenario_warnings`).
///
/// # Safety
/// As `jam_scenario_add_road_line`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_add_road_edge(
    scenario: *mut JamScenario,
    id: i64,
    edge_type: i32,
    points: *const JamMapPoint,
    points_len: usize,
) -> JamStatus {
    with_scenario(scenario, |s| {
        // SAFETY: the caller's contract for `points`.
        let points = unsafe { slice(points, points_len, "points") }?;
        let what = format!("road edge {id}");
        let edge = RoadEdge {
            id,
            edge_type: category(
                edge_type,
                JAM_ROAD_EDGE_MEDIAN,
                &format!("{what}: edge_type"),
            )?,
            polyline: map_points(points),
        };
        s.input.road_edges.push(edge);
        Ok(())
    })
}

/// Adds a crosswalk polygon (vertices in order, not closed: the last connects back to the
/// first). Polygons of fewer than 3 vertices are accepted and never used. The points are
/// copied. Errors: `JAM_ERROR_NULL_ARGUMENT`. A non-finite vertex leaves the crosswalk out
/// (see `jam_scenario_warnings`).
///
/// # Safety
/// `scenario` is NULL or a live scenario used by no other thread during the call; `polygon` is
/// NULL or points to `polygon_len` readable `JamMapPoint`s.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_add_crosswalk(
    scenario: *mut JamScenario,
    id: i64,
    polygon: *const JamMapPoint,
    polygon_len: usize,
) -> JamStatus {
    with_scenario(scenario, |s| {
        // SAFETY: the caller's contract for `polygon`.
        let polygon = unsafe { slice(polygon, polygon_len, "polygon") }?;
        let crosswalk = Crosswalk {
            id,
            polygon: map_points(polygon),
        };
        s.input.crosswalks.push(crosswalk);
        Ok(())
    })
}

/// Adds a stop sign at `position` controlling the lanes with the ids in `lanes` (copied).
/// Errors: `JAM_ERROR_NULL_ARGUMENT`. A non-finite position leaves the stop sign out (see
/// `jam_scenario_warnings`).
///
/// # Safety
/// `scenario` is NULL or a live scenario used by no other thread during the call; `lanes` is
/// NULL or points to `lanes_len` readable ids.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_add_stop_sign(
    scenario: *mut JamScenario,
    id: i64,
    position: JamMapPoint,
    lanes: *const i64,
    lanes_len: usize,
) -> JamStatus {
    with_scenario(scenario, |s| {
        // SAFETY: the caller's contract for `lanes`.
        let lanes = unsafe { slice(lanes, lanes_len, "lanes") }?;
        let position = map_points(&[position]);
        s.input.stop_signs.push(StopSign {
            id,
            lanes: lanes.to_vec(),
            position: position[0],
        });
        Ok(())
    })
}

/// Adds the state, at the current step, of the traffic signal controlling lane `lane_id`
/// (`JAM_SIGNAL_*`, 0..8), with the point where its stop line crosses the lane. A later state
/// for the same lane replaces an earlier one. Errors: `JAM_ERROR_NULL_ARGUMENT`,
/// `JAM_ERROR_INVALID_INPUT` (a state outside 0..8). A non-finite stop point leaves the
/// signal out (see `jam_scenario_warnings`).
///
/// # Safety
/// `scenario` is NULL or a live scenario used by no other thread during the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_add_traffic_signal(
    scenario: *mut JamScenario,
    lane_id: i64,
    state: i32,
    stop_point: JamMapPoint,
) -> JamStatus {
    with_scenario(scenario, |s| {
        let what = format!("traffic signal of lane {lane_id}");
        let state = category(
            state,
            JAM_SIGNAL_FLASHING_CAUTION,
            &format!("{what}: state"),
        )?;
        let stop = map_points(&[stop_point]);
        let signal = TrafficSignal {
            lane: lane_id,
            state,
            stop_point: stop[0],
        };
        match s.input.traffic_signals.get_mut(HISTORY - 1) {
            Some(current) => current.push(signal),
            None => return Err(Failure::internal("the scenario has no current signal step")),
        }
        Ok(())
    })
}

/// Where the library's rules for non-finite numbers applied to the scenario so far: one line
/// per track with a non-finite state (treated as invalid) and per map feature or signal with a
/// non-finite number (left out), and the crosswalks left out as degenerate, the lines joined
/// by `\n`; "" for clean input. The same rules and lines as the Rust library's
/// `ScenarioInput::warnings`, whatever the front end.
///
/// On success `*out` receives a new NUL-terminated string owned by the caller: free it with
/// `jam_string_free`. Errors: `JAM_ERROR_NULL_ARGUMENT` (`scenario` or `out`).
///
/// # Safety
/// `scenario` is NULL or a live scenario no other thread adds to during the call; `out` is
/// NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_scenario_warnings(
    scenario: *const JamScenario,
    out: *mut *mut c_char,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `scenario`.
        let scenario = unsafe { arg(scenario, "scenario") }?;
        let out = Out::new(out, "out")?;
        let text = scenario.input.warnings().join("\n").replace('\0', "\\0");
        let text = std::ffi::CString::new(text)
            .map_err(|_| Failure::internal("a warning with a NUL byte"))?;
        // SAFETY: `out` was checked by `Out::new`; writable (the caller's contract).
        unsafe { out.write(text.into_raw()) };
        Ok(())
    })
}

/// Frees a string returned by jam (`jam_scenario_warnings`) and sets `*string` to NULL. NULL,
/// or a pointer to NULL, is a no-op.
///
/// # Safety
/// `string` is NULL or points to a pointer that is NULL or a string jam returned, not freed
/// before.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_string_free(string: *mut *mut c_char) -> JamStatus {
    boundary(|| {
        if string.is_null() {
            return Ok(());
        }
        // SAFETY: non-NULL; points to the caller's pointer variable (the contract).
        let inner = unsafe { string.read() };
        if !inner.is_null() {
            // SAFETY: `inner` came from `CString::into_raw` and is freed once (the contract).
            drop(unsafe { std::ffi::CString::from_raw(inner) });
            // SAFETY: as for the read above.
            unsafe { string.write(std::ptr::null_mut()) };
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use jam_core::scene::input::signal_state;
    use jam_core::scene::input::{lane_type, object_type, road_edge_type, road_line_type};

    /// The header's constants are the core's WOMD values.
    #[test]
    fn constants_are_the_cores() {
        assert_eq!(JAM_HISTORY_STEPS, HISTORY);
        let objects = [
            (JAM_OBJECT_UNSET, object_type::UNSET),
            (JAM_OBJECT_VEHICLE, object_type::VEHICLE),
            (JAM_OBJECT_PEDESTRIAN, object_type::PEDESTRIAN),
            (JAM_OBJECT_CYCLIST, object_type::CYCLIST),
            (JAM_OBJECT_OTHER, object_type::OTHER),
        ];
        let lanes = [
            (JAM_LANE_UNDEFINED, lane_type::UNDEFINED),
            (JAM_LANE_FREEWAY, lane_type::FREEWAY),
            (JAM_LANE_SURFACE_STREET, lane_type::SURFACE_STREET),
            (JAM_LANE_BIKE_LANE, lane_type::BIKE_LANE),
        ];
        let lines = [
            (JAM_ROAD_LINE_UNKNOWN, road_line_type::UNKNOWN),
            (
                JAM_ROAD_LINE_BROKEN_SINGLE_WHITE,
                road_line_type::BROKEN_SINGLE_WHITE,
            ),
            (
                JAM_ROAD_LINE_SOLID_SINGLE_WHITE,
                road_line_type::SOLID_SINGLE_WHITE,
            ),
            (
                JAM_ROAD_LINE_SOLID_DOUBLE_WHITE,
                road_line_type::SOLID_DOUBLE_WHITE,
            ),
            (
                JAM_ROAD_LINE_BROKEN_SINGLE_YELLOW,
                road_line_type::BROKEN_SINGLE_YELLOW,
            ),
            (
                JAM_ROAD_LINE_BROKEN_DOUBLE_YELLOW,
                road_line_type::BROKEN_DOUBLE_YELLOW,
            ),
            (
                JAM_ROAD_LINE_SOLID_SINGLE_YELLOW,
                road_line_type::SOLID_SINGLE_YELLOW,
            ),
            (
                JAM_ROAD_LINE_SOLID_DOUBLE_YELLOW,
                road_line_type::SOLID_DOUBLE_YELLOW,
            ),
            (
                JAM_ROAD_LINE_PASSING_DOUBLE_YELLOW,
                road_line_type::PASSING_DOUBLE_YELLOW,
            ),
        ];
        let edges = [
            (JAM_ROAD_EDGE_UNKNOWN, road_edge_type::UNKNOWN),
            (JAM_ROAD_EDGE_BOUNDARY, road_edge_type::BOUNDARY),
            (JAM_ROAD_EDGE_MEDIAN, road_edge_type::MEDIAN),
        ];
        let signals = [
            (JAM_SIGNAL_UNKNOWN, signal_state::UNKNOWN),
            (JAM_SIGNAL_ARROW_STOP, signal_state::ARROW_STOP),
            (JAM_SIGNAL_ARROW_CAUTION, signal_state::ARROW_CAUTION),
            (JAM_SIGNAL_ARROW_GO, signal_state::ARROW_GO),
            (JAM_SIGNAL_STOP, signal_state::STOP),
            (JAM_SIGNAL_CAUTION, signal_state::CAUTION),
            (JAM_SIGNAL_GO, signal_state::GO),
            (JAM_SIGNAL_FLASHING_STOP, signal_state::FLASHING_STOP),
            (JAM_SIGNAL_FLASHING_CAUTION, signal_state::FLASHING_CAUTION),
        ];
        for table in [&objects[..], &lanes, &lines, &edges, &signals] {
            for (ours, core) in table {
                assert_eq!(ours, core);
            }
        }
    }

    /// A track keeps exactly its 11-step window, invalid steps zeroed, in the core's frame.
    #[test]
    fn track_window() {
        let mut s = JamScenario::new();
        let states: Vec<JamTrackState> = (0..13)
            .map(|t| JamTrackState {
                x: 100.0 + t as f64,
                y: 5.0,
                heading: 0.25,
                vx: 10.0,
                length: 4.0,
                width: 2.0,
                height: 1.5,
                valid: u8::from(t != 3),
                // An unobserved step may hold garbage: it is ignored.
                z: if t == 3 { f64::NAN } else { 0.0 },
                ..JamTrackState::default()
            })
            .collect();
        // Current step 11: the window is states 1..=11; state 12 is a future, ignored.
        // SAFETY: `s` is a live scenario; `states` holds 13 states.
        let status =
            unsafe { jam_scenario_add_track(&mut s, 7, 1, states.as_ptr(), states.len(), 11) };
        assert_eq!(status, JamStatus::JAM_OK);
        let track = &s.input.tracks[0];
        assert_eq!(track.states.len(), HISTORY);
        assert_eq!(track.states[0].x, 101.0);
        assert_eq!(track.states[10].x, 111.0);
        assert_eq!(track.states[2], TrackState::default(), "state 3 is invalid");
        assert_eq!(s.track(7), Some(0));
    }
}
