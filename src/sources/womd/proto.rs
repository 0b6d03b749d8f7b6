//! The subset of Waymo's `waymo.open_dataset.Scenario` proto (`scenario.proto`, `map.proto`)
//! that the scene builder reads, as hand-written `prost` messages.
//!
//! Field tags follow the upstream `.proto` files; fields we do not need (lidar and camera
//! data, speed bumps, driveways, a lane neighbour's boundaries) are left out and skipped as
//! unknown fields when decoding. Enums are kept as their raw `i32` values, which is what the
//! reference preprocessing writes into its arrays.
//!
//! The upstream files are `proto2`: repeated scalars are unpacked there unless marked
//! `packed`, and these messages encode them the same way (`packed = "false"`), so that what
//! [`super::write`] writes is what Waymo's own tools write. Decoding accepts both forms.

/// One track's state at one step (`ObjectState`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct ObjectState {
    /// Global x of the box centre (m).
    #[prost(double, tag = "2")]
    pub center_x: f64,
    /// Global y of the box centre (m).
    #[prost(double, tag = "3")]
    pub center_y: f64,
    /// Global z of the box centre (m).
    #[prost(double, tag = "4")]
    pub center_z: f64,
    /// Box length (m).
    #[prost(float, tag = "5")]
    pub length: f32,
    /// Box width (m).
    #[prost(float, tag = "6")]
    pub width: f32,
    /// Box height (m).
    #[prost(float, tag = "7")]
    pub height: f32,
    /// Heading (rad).
    #[prost(float, tag = "8")]
    pub heading: f32,
    /// Global x velocity (m/s).
    #[prost(float, tag = "9")]
    pub velocity_x: f32,
    /// Global y velocity (m/s).
    #[prost(float, tag = "10")]
    pub velocity_y: f32,
    /// Whether this step was observed.
    #[prost(bool, tag = "11")]
    pub valid: bool,
}

/// One object over the whole scenario (`Track`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Track {
    /// Track id, unique in the scenario.
    #[prost(int32, tag = "1")]
    pub id: i32,
    /// `Track.ObjectType`: 0 unset, 1 vehicle, 2 pedestrian, 3 cyclist, 4 other.
    #[prost(int32, tag = "2")]
    pub object_type: i32,
    /// One state per scenario step.
    #[prost(message, repeated, tag = "3")]
    pub states: Vec<ObjectState>,
}

/// Traffic-signal states at one step (`DynamicMapState`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct DynamicMapState {
    /// One entry per signal-controlled lane.
    #[prost(message, repeated, tag = "1")]
    pub lane_states: Vec<TrafficSignalLaneState>,
}

/// A track the benchmark asks to predict (`RequiredPrediction`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct RequiredPrediction {
    /// Index into `Scenario.tracks`.
    #[prost(int32, tag = "1")]
    pub track_index: i32,
    /// `RequiredPrediction.DifficultyLevel`: 0 none, 1 level 1, 2 level 2.
    #[prost(int32, tag = "2")]
    pub difficulty: i32,
}

/// One WOMD scenario (`Scenario`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Scenario {
    /// Unique scenario id.
    #[prost(string, tag = "5")]
    pub scenario_id: String,
    /// Time of each step (s), one entry per step.
    #[prost(double, repeated, packed = "false", tag = "1")]
    pub timestamps_seconds: Vec<f64>,
    /// Index of the current step in every track's states.
    #[prost(int32, tag = "10")]
    pub current_time_index: i32,
    /// All tracks.
    #[prost(message, repeated, tag = "2")]
    pub tracks: Vec<Track>,
    /// Traffic-signal states, one entry per step.
    #[prost(message, repeated, tag = "7")]
    pub dynamic_map_states: Vec<DynamicMapState>,
    /// The static map.
    #[prost(message, repeated, tag = "8")]
    pub map_features: Vec<MapFeature>,
    /// Index into `tracks` of the autonomous vehicle that recorded the scenario.
    #[prost(int32, tag = "6")]
    pub sdc_track_index: i32,
    /// Track ids (not indices) of interacting objects.
    #[prost(int32, repeated, packed = "false", tag = "4")]
    pub objects_of_interest: Vec<i32>,
    /// Tracks to predict.
    #[prost(message, repeated, tag = "11")]
    pub tracks_to_predict: Vec<RequiredPrediction>,
}

/// The state of one signal-controlled lane (`TrafficSignalLaneState`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct TrafficSignalLaneState {
    /// Id of the controlled lane.
    #[prost(int64, tag = "1")]
    pub lane: i64,
    /// `TrafficSignalLaneState.State` (0 unknown .. 8 flashing caution).
    #[prost(int32, tag = "2")]
    pub state: i32,
    /// Where the stop line crosses the lane.
    #[prost(message, optional, tag = "3")]
    pub stop_point: Option<MapPoint>,
}

/// One map feature (`MapFeature`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct MapFeature {
    /// Feature id, unique in the map.
    #[prost(int64, tag = "1")]
    pub id: i64,
    /// The feature itself; `None` for kinds we do not read (speed bumps, driveways).
    #[prost(oneof = "FeatureData", tags = "3, 4, 5, 7, 8")]
    pub feature_data: Option<FeatureData>,
}

/// The kinds of map feature we read (`MapFeature.feature_data`).
#[derive(Clone, PartialEq, prost::Oneof)]
pub enum FeatureData {
    /// A lane centre line.
    #[prost(message, tag = "3")]
    Lane(LaneCenter),
    /// A painted road line.
    #[prost(message, tag = "4")]
    RoadLine(RoadLine),
    /// A road edge.
    #[prost(message, tag = "5")]
    RoadEdge(RoadEdge),
    /// A stop sign.
    #[prost(message, tag = "7")]
    StopSign(StopSign),
    /// A crosswalk polygon.
    #[prost(message, tag = "8")]
    Crosswalk(Crosswalk),
}

/// A map point (`MapPoint`), global frame (m).
#[derive(Clone, Copy, PartialEq, prost::Message)]
pub struct MapPoint {
    /// x (m).
    #[prost(double, tag = "1")]
    pub x: f64,
    /// y (m).
    #[prost(double, tag = "2")]
    pub y: f64,
    /// z (m).
    #[prost(double, tag = "3")]
    pub z: f64,
}

/// A stretch of a lane bounded by one road line or edge (`BoundarySegment`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct BoundarySegment {
    /// First lane polyline index covered.
    #[prost(int32, tag = "1")]
    pub lane_start_index: i32,
    /// Last lane polyline index covered (inclusive).
    #[prost(int32, tag = "2")]
    pub lane_end_index: i32,
    /// Id of the road line or edge feature.
    #[prost(int64, tag = "3")]
    pub boundary_feature_id: i64,
    /// `RoadLine.RoadLineType` of the boundary, 0 when it is a road edge.
    #[prost(int32, tag = "4")]
    pub boundary_type: i32,
}

/// An adjacent lane over a stretch of this lane (`LaneNeighbor`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct LaneNeighbor {
    /// Id of the neighbouring lane.
    #[prost(int64, tag = "1")]
    pub feature_id: i64,
    /// First index of this lane that the neighbour runs along.
    #[prost(int32, tag = "2")]
    pub self_start_index: i32,
    /// Last index of this lane that the neighbour runs along (inclusive).
    #[prost(int32, tag = "3")]
    pub self_end_index: i32,
    /// First index of the neighbour.
    #[prost(int32, tag = "4")]
    pub neighbor_start_index: i32,
    /// Last index of the neighbour (inclusive).
    #[prost(int32, tag = "5")]
    pub neighbor_end_index: i32,
}

/// A lane centre line (`LaneCenter`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct LaneCenter {
    /// Speed limit (mph).
    #[prost(double, tag = "1")]
    pub speed_limit_mph: f64,
    /// `LaneCenter.LaneType`: 0 undefined, 1 freeway, 2 surface street, 3 bike lane.
    #[prost(int32, tag = "2")]
    pub r#type: i32,
    /// Whether the lane is interpolated (e.g. through an intersection).
    #[prost(bool, tag = "3")]
    pub interpolating: bool,
    /// Centre-line points.
    #[prost(message, repeated, tag = "8")]
    pub polyline: Vec<MapPoint>,
    /// Lanes that lead into this one.
    #[prost(int64, repeated, tag = "9")]
    pub entry_lanes: Vec<i64>,
    /// Lanes this one leads into.
    #[prost(int64, repeated, tag = "10")]
    pub exit_lanes: Vec<i64>,
    /// Left boundary segments.
    #[prost(message, repeated, tag = "13")]
    pub left_boundaries: Vec<BoundarySegment>,
    /// Right boundary segments.
    #[prost(message, repeated, tag = "14")]
    pub right_boundaries: Vec<BoundarySegment>,
    /// Left neighbour lanes.
    #[prost(message, repeated, tag = "11")]
    pub left_neighbors: Vec<LaneNeighbor>,
    /// Right neighbour lanes.
    #[prost(message, repeated, tag = "12")]
    pub right_neighbors: Vec<LaneNeighbor>,
}

/// A road edge (`RoadEdge`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct RoadEdge {
    /// `RoadEdge.RoadEdgeType`: 0 unknown, 1 boundary, 2 median.
    #[prost(int32, tag = "1")]
    pub r#type: i32,
    /// Edge points.
    #[prost(message, repeated, tag = "2")]
    pub polyline: Vec<MapPoint>,
}

/// A painted road line (`RoadLine`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct RoadLine {
    /// `RoadLine.RoadLineType` (0 unknown, 1..8).
    #[prost(int32, tag = "1")]
    pub r#type: i32,
    /// Line points.
    #[prost(message, repeated, tag = "2")]
    pub polyline: Vec<MapPoint>,
}

/// A stop sign (`StopSign`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct StopSign {
    /// Ids of the lanes it controls.
    #[prost(int64, repeated, packed = "false", tag = "1")]
    pub lane: Vec<i64>,
    /// Where the sign stands.
    #[prost(message, optional, tag = "2")]
    pub position: Option<MapPoint>,
}

/// A crosswalk (`Crosswalk`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Crosswalk {
    /// Polygon vertices, not closed.
    #[prost(message, repeated, tag = "1")]
    pub polygon: Vec<MapPoint>,
}
