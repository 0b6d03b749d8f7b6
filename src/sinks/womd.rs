//! [`ScenarioInput`] → `waymo.open_dataset.Scenario` protos and TFRecord files of them: the
//! inverse of [`ScenarioInput::from`]`(proto::Scenario)`, so that a scenario made elsewhere
//! (a simulation, a stack's log) is read by every `jam` command and by Waymo's own tools.
//!
//! ```no_run
//! use jam::scene::input::ScenarioMeta;
//! use jam::sinks::womd::ScenarioWriter;
//! # let scenarios: Vec<jam::ScenarioInput> = Vec::new();
//! let mut out = ScenarioWriter::create("scenarios.tfrecord")?;
//! for s in &scenarios {
//!     out.write(s, &ScenarioMeta::default())?;
//! }
//! out.finish()?;
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! What is written: every field [`crate::sources::womd::decode_scenario`] keeps (tracks and their
//! states, the current step, tracks to predict, objects of interest, lanes with their graph,
//! boundaries and neighbours, road lines, road edges, stop signs, crosswalks, one
//! `DynamicMapState` per entry of [`ScenarioInput::traffic_signals`]), in the precision the
//! input holds them, and map features in the order lanes, road lines, road edges, stop signs,
//! crosswalks (each kind in its own order, which is the order the reader gives back). What a
//! `Scenario` holds beyond a [`ScenarioInput`] comes from [`ScenarioMeta`]. A value that does
//! not fit its proto field (a track id or index beyond `i32`) is an error naming it; limits
//! ([`crate::limits`]) are the reader's business.

use crate::error::{Error, Result};
use crate::scene::input::{Boundary, LaneNeighbor, MapPoint, ScenarioInput, ScenarioMeta};
use crate::sources::womd::proto;
use crate::sources::womd::tfrecord::encode_record;
use prost::Message;
use std::io::Write;
use std::path::{Path, PathBuf};

fn int32(value: impl TryInto<i32> + Copy + std::fmt::Display, what: &str, id: &str) -> Result<i32> {
    value.try_into().map_err(|_| {
        Error::Invalid(format!(
            "scenario {id}: {what} {value} does not fit a proto int32"
        ))
    })
}

fn point(p: &MapPoint) -> proto::MapPoint {
    proto::MapPoint {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

fn points(ps: &[MapPoint]) -> Vec<proto::MapPoint> {
    ps.iter().map(point).collect()
}

fn boundaries(bs: &[Boundary], id: &str) -> Result<Vec<proto::BoundarySegment>> {
    bs.iter()
        .map(|b| {
            Ok(proto::BoundarySegment {
                lane_start_index: int32(b.lane_start_index, "boundary lane_start_index", id)?,
                lane_end_index: int32(b.lane_end_index, "boundary lane_end_index", id)?,
                boundary_feature_id: b.boundary_feature_id,
                boundary_type: b.boundary_type,
            })
        })
        .collect()
}

fn neighbors(ns: &[LaneNeighbor], id: &str) -> Result<Vec<proto::LaneNeighbor>> {
    ns.iter()
        .map(|n| {
            Ok(proto::LaneNeighbor {
                feature_id: n.feature_id,
                self_start_index: int32(n.self_start_index, "neighbour self_start_index", id)?,
                self_end_index: int32(n.self_end_index, "neighbour self_end_index", id)?,
                neighbor_start_index: int32(
                    n.neighbor_start_index,
                    "neighbour neighbor_start_index",
                    id,
                )?,
                neighbor_end_index: int32(
                    n.neighbor_end_index,
                    "neighbour neighbor_end_index",
                    id,
                )?,
            })
        })
        .collect()
}

fn feature(id: i64, data: proto::FeatureData) -> proto::MapFeature {
    proto::MapFeature {
        id,
        feature_data: Some(data),
    }
}

/// The `Scenario` proto of `input` with `meta`.
pub fn scenario_proto(input: &ScenarioInput, meta: &ScenarioMeta) -> Result<proto::Scenario> {
    let id = input.scenario_id.as_str();
    let tracks = track_protos(input)?;
    let timestamps_seconds = timestamps(input, meta);
    let sdc = meta
        .sdc_track_index
        .or_else(|| input.tracks_to_predict.first().copied())
        .unwrap_or(0);
    let tracks_to_predict = required_predictions(input, meta)?;
    let objects_of_interest = input
        .objects_of_interest
        .iter()
        .map(|&o| int32(o, "object of interest", id))
        .collect::<Result<Vec<_>>>()?;
    let dynamic_map_states = dynamic_map_states(input);
    let map_features = map_features(input)?;
    Ok(proto::Scenario {
        scenario_id: input.scenario_id.clone(),
        timestamps_seconds,
        current_time_index: int32(input.current_time_index, "current_time_index", id)?,
        tracks,
        dynamic_map_states,
        map_features,
        sdc_track_index: int32(sdc, "sdc_track_index", id)?,
        objects_of_interest,
        tracks_to_predict,
    })
}

/// The tracks with their states.
fn track_protos(input: &ScenarioInput) -> Result<Vec<proto::Track>> {
    let id = input.scenario_id.as_str();
    input
        .tracks
        .iter()
        .map(|t| {
            Ok(proto::Track {
                id: int32(t.id, "track id", id)?,
                object_type: t.object_type,
                states: t
                    .states
                    .iter()
                    .map(|s| proto::ObjectState {
                        center_x: s.x,
                        center_y: s.y,
                        center_z: s.z,
                        length: s.length,
                        width: s.width,
                        height: s.height,
                        heading: s.heading,
                        velocity_x: s.vx,
                        velocity_y: s.vy,
                        valid: s.valid,
                    })
                    .collect(),
            })
        })
        .collect()
}

/// `meta`'s timestamps, else one per step at 10 Hz from 0 (the most steps of any track or of
/// the signal states).
fn timestamps(input: &ScenarioInput, meta: &ScenarioMeta) -> Vec<f64> {
    if !meta.timestamps_seconds.is_empty() {
        return meta.timestamps_seconds.clone();
    }
    let steps = input
        .tracks
        .iter()
        .map(|t| t.states.len())
        .chain([input.traffic_signals.len()])
        .max()
        .unwrap_or(0);
    (0..steps).map(|k| k as f64 / 10.0).collect()
}

/// The tracks to predict, with `meta`'s difficulties (0 where it has none).
fn required_predictions(
    input: &ScenarioInput,
    meta: &ScenarioMeta,
) -> Result<Vec<proto::RequiredPrediction>> {
    let id = input.scenario_id.as_str();
    input
        .tracks_to_predict
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            Ok(proto::RequiredPrediction {
                track_index: int32(i, "track to predict", id)?,
                difficulty: meta.difficulty.get(k).copied().unwrap_or(0),
            })
        })
        .collect()
}

/// One `DynamicMapState` per step of the signal states.
fn dynamic_map_states(input: &ScenarioInput) -> Vec<proto::DynamicMapState> {
    input
        .traffic_signals
        .iter()
        .map(|step| proto::DynamicMapState {
            lane_states: step
                .iter()
                .map(|s| proto::TrafficSignalLaneState {
                    lane: s.lane,
                    state: s.state,
                    stop_point: Some(point(&s.stop_point)),
                })
                .collect(),
        })
        .collect()
}

/// The map features: lanes, road lines, road edges, stop signs, crosswalks, each kind in its
/// own order.
fn map_features(input: &ScenarioInput) -> Result<Vec<proto::MapFeature>> {
    let mut features = lane_features(input)?;
    features.extend(input.road_lines.iter().map(|r| {
        feature(
            r.id,
            proto::FeatureData::RoadLine(proto::RoadLine {
                r#type: r.line_type,
                polyline: points(&r.polyline),
            }),
        )
    }));
    features.extend(input.road_edges.iter().map(|r| {
        feature(
            r.id,
            proto::FeatureData::RoadEdge(proto::RoadEdge {
                r#type: r.edge_type,
                polyline: points(&r.polyline),
            }),
        )
    }));
    features.extend(input.stop_signs.iter().map(|s| {
        feature(
            s.id,
            proto::FeatureData::StopSign(proto::StopSign {
                lane: s.lanes.clone(),
                position: Some(point(&s.position)),
            }),
        )
    }));
    features.extend(input.crosswalks.iter().map(|c| {
        feature(
            c.id,
            proto::FeatureData::Crosswalk(proto::Crosswalk {
                polygon: points(&c.polygon),
            }),
        )
    }));
    Ok(features)
}

/// The lanes with their graph, boundaries and neighbours.
fn lane_features(input: &ScenarioInput) -> Result<Vec<proto::MapFeature>> {
    let id = input.scenario_id.as_str();
    input
        .lanes
        .iter()
        .map(|l| {
            Ok(feature(
                l.id,
                proto::FeatureData::Lane(proto::LaneCenter {
                    speed_limit_mph: l.speed_limit_mph,
                    r#type: l.lane_type,
                    interpolating: l.interpolating,
                    polyline: points(&l.polyline),
                    entry_lanes: l.entry_lanes.clone(),
                    exit_lanes: l.exit_lanes.clone(),
                    left_boundaries: boundaries(&l.left_boundaries, id)?,
                    right_boundaries: boundaries(&l.right_boundaries, id)?,
                    left_neighbors: neighbors(&l.left_neighbors, id)?,
                    right_neighbors: neighbors(&l.right_neighbors, id)?,
                }),
            ))
        })
        .collect()
}

/// The serialized `Scenario` proto of `input` with `meta` (what
/// [`crate::sources::womd::decode_scenario`] reads back as `input`).
pub fn encode_scenario(input: &ScenarioInput, meta: &ScenarioMeta) -> Result<Vec<u8>> {
    Ok(scenario_proto(input, meta)?.encode_to_vec())
}

/// Writes scenarios to a TFRecord file (or any writer), one `Scenario` record each.
pub struct ScenarioWriter<W: Write> {
    out: W,
    path: PathBuf,
    written: usize,
}

impl ScenarioWriter<std::io::BufWriter<std::fs::File>> {
    /// Creates (or truncates) the TFRecord file `path`.
    pub fn create(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let file = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
        Ok(Self::new(std::io::BufWriter::new(file), path))
    }
}

impl<W: Write> ScenarioWriter<W> {
    /// Writes to `out`; `path` names it in errors.
    pub fn new(out: W, path: impl Into<PathBuf>) -> Self {
        ScenarioWriter {
            out,
            path: path.into(),
            written: 0,
        }
    }

    /// Appends one scenario as a record.
    pub fn write(&mut self, input: &ScenarioInput, meta: &ScenarioMeta) -> Result<()> {
        let record = encode_record(&encode_scenario(input, meta)?);
        self.out
            .write_all(&record)
            .map_err(|e| Error::io(&self.path, e))?;
        self.written += 1;
        Ok(())
    }

    /// Records written so far.
    pub fn written(&self) -> usize {
        self.written
    }

    /// Flushes and returns the writer.
    pub fn finish(mut self) -> Result<W> {
        self.out.flush().map_err(|e| Error::io(&self.path, e))?;
        Ok(self.out)
    }
}
