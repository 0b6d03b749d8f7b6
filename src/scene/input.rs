//! [`ScenarioInput`]: a source-neutral description of one driving scenario — tracked agents,
//! the lane graph and map, traffic signals — from which the scene builder makes model inputs.
//!
//! # Integration point
//!
//! This is where an autonomy stack plugs in. WOMD scenarios decode into it
//! (`jam::sources::womd::read_scenarios`); a stack fills it from its own tracker and HD map and hands it
//! to [`crate::scene::SceneBuilder`], which reproduces the reference preprocessing.
//!
//! Conventions (those of the Waymo Open Motion Dataset):
//! - Everything is in one global, metric, right-handed frame; headings in radians from +x.
//! - Every track has one [`TrackState`] per step, 10 Hz. The builder reads steps
//!   `0..=current_time_index` as history and the 80 steps after it as ground truth; the reference
//!   model needs `current_time_index == 10` (11 history steps). Tracks may carry only the
//!   history (no future): the ground truth is then all invalid.
//! - Map features are referenced by id (`i64`); ids are unique per kind. A reference to a
//!   feature that is not present (an exit lane outside the map crop, a boundary that is not a
//!   road line or edge) is treated as absent.
//! - Order matters where the reference iterates: `lanes` and `crosswalks` keep map order,
//!   `tracks` keep track order (ties in distance rankings keep that order).
//! - The values are kept in the precision WOMD stores them: positions `f64`, the rest of an
//!   agent state `f32`.
//!
//! # What the scene builder refuses, and what it leaves out
//!
//! A scenario is refused as a whole (an error naming what is wrong) when it has a current step
//! other than 10, two tracks with the same id (which one an id or an interacting pair means
//! would be ambiguous), or more of anything than [`crate::limits`] allows (tracks, states,
//! tracks to predict, map features, points, lane links, signal steps, pairs).
//!
//! Non-finite numbers (NaN, ±∞) are not an error; two rules leave them out, and
//! [`ScenarioInput::warnings`] names every place a rule applied (the `jam` commands print these
//! as warnings, `jam eval` lists them among its skipped items):
//! - **a track state with a non-finite value** (any of x, y, z, heading, velocity, box size) is
//!   treated as invalid: as if unobserved and all zero, WOMD's convention. A target agent whose
//!   current state is non-finite therefore has no valid current state (its pairs fail), and a
//!   neighbour with non-finite coordinates is not chosen as a neighbour;
//! - **a map feature with a non-finite number** (a lane's, road line's or road edge's polyline
//!   point or a lane's speed limit, a crosswalk vertex, a stop sign's position, a signal's stop
//!   point) is left out of the map, as if absent: references to it are dangling and treated as
//!   absent (see [`crate::scene::builder`]).

use serde::{Deserialize, Serialize};

/// The reference preprocessing's speed-limit conversion: 2.237 mph per m/s.
pub const MPH_PER_MPS: f64 = 2.237;

/// One scenario: agents, map, signals, and which agents to predict.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ScenarioInput {
    /// Scenario id (names the output files).
    pub scenario_id: String,
    /// Index of the current step in every track's `states` (10 for WOMD).
    pub current_time_index: usize,
    /// All agents, in a fixed order; [`ScenarioInput::tracks_to_predict`] indexes into it.
    pub tracks: Vec<Track>,
    /// Lane centre lines with their graph, in map order.
    pub lanes: Vec<Lane>,
    /// Painted road lines (lane boundaries).
    pub road_lines: Vec<RoadLine>,
    /// Road edges (lane boundaries).
    pub road_edges: Vec<RoadEdge>,
    /// Crosswalk polygons, in map order.
    pub crosswalks: Vec<Crosswalk>,
    /// Stop signs.
    pub stop_signs: Vec<StopSign>,
    /// Traffic-signal lane states per step (`traffic_signals[t]` for step t). Only the current
    /// step is read; a missing step means no signals.
    pub traffic_signals: Vec<Vec<TrafficSignal>>,
    /// Indices into `tracks` of the agents to predict, in priority order.
    pub tracks_to_predict: Vec<usize>,
    /// Track ids (not indices) of agents known to interact; each must be in
    /// `tracks_to_predict`.
    pub objects_of_interest: Vec<i64>,
}

/// WOMD `Track.ObjectType` values.
pub mod object_type {
    /// Unset (invalid).
    pub const UNSET: i32 = 0;
    /// Vehicle.
    pub const VEHICLE: i32 = 1;
    /// Pedestrian.
    pub const PEDESTRIAN: i32 = 2;
    /// Cyclist.
    pub const CYCLIST: i32 = 3;
    /// Other.
    pub const OTHER: i32 = 4;
}

/// One agent over the scenario.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Track {
    /// Track id (unique in the scenario; written to `object_index`).
    pub id: i64,
    /// Object type, see [`object_type`]: 1 vehicle, 2 pedestrian, 3 cyclist.
    pub object_type: i32,
    /// One state per step.
    pub states: Vec<TrackState>,
}

/// One agent's state at one step. Invalid steps should be all zero (WOMD's convention, which
/// the reference's imputation relies on).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrackState {
    /// Box centre x (m).
    pub x: f64,
    /// Box centre y (m).
    pub y: f64,
    /// Box centre z (m).
    pub z: f64,
    /// Heading (rad).
    pub heading: f32,
    /// Velocity x (m/s, global frame).
    pub vx: f32,
    /// Velocity y (m/s, global frame).
    pub vy: f32,
    /// Box length (m).
    pub length: f32,
    /// Box width (m).
    pub width: f32,
    /// Box height (m).
    pub height: f32,
    /// Whether the agent was observed at this step.
    pub valid: bool,
}

/// A map point (m).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MapPoint {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// z (m).
    pub z: f64,
}

impl TrackState {
    /// Whether every number of the state is finite; the builder treats a state for which this
    /// is false as invalid (see the [module docs](self)).
    pub fn is_finite(&self) -> bool {
        [self.x, self.y, self.z].iter().all(|v| v.is_finite())
            && [
                self.heading,
                self.vx,
                self.vy,
                self.length,
                self.width,
                self.height,
            ]
            .iter()
            .all(|v| v.is_finite())
    }
}

impl MapPoint {
    /// Whether x, y and z are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

/// Whether every point of `points` is finite.
pub(crate) fn all_finite(points: &[MapPoint]) -> bool {
    points.iter().all(MapPoint::is_finite)
}

/// WOMD `LaneCenter.LaneType` values.
pub mod lane_type {
    /// Undefined.
    pub const UNDEFINED: i32 = 0;
    /// Freeway.
    pub const FREEWAY: i32 = 1;
    /// Surface street.
    pub const SURFACE_STREET: i32 = 2;
    /// Bike lane.
    pub const BIKE_LANE: i32 = 3;
}

/// A lane centre line and its place in the lane graph.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Lane {
    /// Feature id.
    pub id: i64,
    /// Lane type, see [`lane_type`] (0..=3).
    pub lane_type: i32,
    /// Speed limit in **miles per hour**, as WOMD stores it; the builder writes
    /// `speed_limit_mph / MPH_PER_MPS` (m/s) into the lane arrays. Multiply m/s by
    /// [`MPH_PER_MPS`] to fill it.
    pub speed_limit_mph: f64,
    /// Whether the lane is interpolated (e.g. a virtual lane through an intersection).
    pub interpolating: bool,
    /// Centre-line points in driving direction (WOMD samples them every ~0.5 m).
    pub polyline: Vec<MapPoint>,
    /// Ids of lanes leading into this one.
    pub entry_lanes: Vec<i64>,
    /// Ids of lanes this one leads into.
    pub exit_lanes: Vec<i64>,
    /// Boundary segments on the left.
    pub left_boundaries: Vec<Boundary>,
    /// Boundary segments on the right.
    pub right_boundaries: Vec<Boundary>,
    /// Adjacent lanes on the left.
    pub left_neighbors: Vec<LaneNeighbor>,
    /// Adjacent lanes on the right.
    pub right_neighbors: Vec<LaneNeighbor>,
}

impl Lane {
    /// Whether its polyline and speed limit are finite; the builder leaves out a lane for which
    /// this is false (see the [module docs](self)).
    pub fn is_finite(&self) -> bool {
        self.speed_limit_mph.is_finite() && all_finite(&self.polyline)
    }
}

/// A stretch `[lane_start_index, lane_end_index]` (inclusive, indices into the lane's
/// polyline) bounded by one road line or road edge.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Boundary {
    /// First covered lane point.
    pub lane_start_index: i64,
    /// Last covered lane point (inclusive).
    pub lane_end_index: i64,
    /// Id of the [`RoadLine`] or [`RoadEdge`].
    pub boundary_feature_id: i64,
    /// Road-line type 1..=8 of the boundary ([`road_line_type`]), or 0 when it is a road edge
    /// (the builder then uses the edge's own type + 8).
    pub boundary_type: i32,
}

/// An adjacent lane over the stretch `[self_start_index, self_end_index]` of this lane.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LaneNeighbor {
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

/// WOMD `RoadLine.RoadLineType` values.
pub mod road_line_type {
    /// Unknown.
    pub const UNKNOWN: i32 = 0;
    /// Broken single white.
    pub const BROKEN_SINGLE_WHITE: i32 = 1;
    /// Solid single white.
    pub const SOLID_SINGLE_WHITE: i32 = 2;
    /// Solid double white.
    pub const SOLID_DOUBLE_WHITE: i32 = 3;
    /// Broken single yellow.
    pub const BROKEN_SINGLE_YELLOW: i32 = 4;
    /// Broken double yellow.
    pub const BROKEN_DOUBLE_YELLOW: i32 = 5;
    /// Solid single yellow.
    pub const SOLID_SINGLE_YELLOW: i32 = 6;
    /// Solid double yellow.
    pub const SOLID_DOUBLE_YELLOW: i32 = 7;
    /// Passing double yellow.
    pub const PASSING_DOUBLE_YELLOW: i32 = 8;
}

/// A painted road line.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RoadLine {
    /// Feature id.
    pub id: i64,
    /// Type, see [`road_line_type`].
    pub line_type: i32,
    /// Points.
    pub polyline: Vec<MapPoint>,
}

/// WOMD `RoadEdge.RoadEdgeType` values.
pub mod road_edge_type {
    /// Unknown.
    pub const UNKNOWN: i32 = 0;
    /// Road boundary.
    pub const BOUNDARY: i32 = 1;
    /// Median.
    pub const MEDIAN: i32 = 2;
}

/// A road edge.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RoadEdge {
    /// Feature id.
    pub id: i64,
    /// Type, see [`road_edge_type`].
    pub edge_type: i32,
    /// Points.
    pub polyline: Vec<MapPoint>,
}

/// A crosswalk.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Crosswalk {
    /// Feature id.
    pub id: i64,
    /// Polygon vertices, not closed (the last vertex connects back to the first).
    pub polygon: Vec<MapPoint>,
}

/// A stop sign.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StopSign {
    /// Feature id.
    pub id: i64,
    /// Ids of the lanes it controls.
    pub lanes: Vec<i64>,
    /// Where it stands.
    pub position: MapPoint,
}

/// WOMD `TrafficSignalLaneState.State` values.
pub mod signal_state {
    /// Unknown.
    pub const UNKNOWN: i32 = 0;
    /// Arrow stop.
    pub const ARROW_STOP: i32 = 1;
    /// Arrow caution.
    pub const ARROW_CAUTION: i32 = 2;
    /// Arrow go.
    pub const ARROW_GO: i32 = 3;
    /// Stop.
    pub const STOP: i32 = 4;
    /// Caution.
    pub const CAUTION: i32 = 5;
    /// Go.
    pub const GO: i32 = 6;
    /// Flashing stop.
    pub const FLASHING_STOP: i32 = 7;
    /// Flashing caution.
    pub const FLASHING_CAUTION: i32 = 8;
}

/// The state of the signal controlling one lane at one step.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrafficSignal {
    /// Id of the controlled lane.
    pub lane: i64,
    /// State, see [`signal_state`] (0..=8).
    pub state: i32,
    /// Where the stop line crosses the lane.
    pub stop_point: MapPoint,
}

/// What a `Scenario` proto holds that a [`ScenarioInput`] does not.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScenarioMeta {
    /// `timestamps_seconds`, one per step; empty: `0.1 · k` s for step k, one per step of
    /// the longest track (or of the signals, if longer).
    pub timestamps_seconds: Vec<f64>,
    /// `sdc_track_index` (an index into `tracks`); `None`: the first track to predict, or 0.
    pub sdc_track_index: Option<usize>,
    /// `RequiredPrediction.difficulty` (0 none, 1 level 1, 2 level 2) of each track to
    /// predict, in order; missing entries are 0.
    pub difficulty: Vec<i32>,
}
