//! Waymo Open Motion Dataset input: TFRecord files of `waymo.open_dataset.Scenario` protos,
//! decoded into the source-neutral [`ScenarioInput`].
//!
//! ```no_run
//! for scenario in jam::sources::womd::read_scenarios("womd_scenario_input.tfrecord")? {
//!     let scenario = scenario?;
//!     println!("{}: {} tracks", scenario.scenario_id, scenario.tracks.len());
//! }
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! [`write`] goes the other way: [`ScenarioInput`]s → `Scenario` protos and TFRecord files.

pub mod proto;
pub mod tfrecord;
pub(crate) mod wire;

use crate::error::{Error, Result};
use crate::scene::input::{
    Boundary, Crosswalk, Lane, LaneNeighbor, MapPoint, RoadEdge, RoadLine, ScenarioInput, StopSign,
    Track, TrackState, TrafficSignal,
};
use prost::Message;
use std::path::{Path, PathBuf};
pub use tfrecord::TfRecordReader;

/// Decodes one serialized `Scenario` proto. `source` names it in errors (file and record).
///
/// The counts of its repeated fields (tracks, states, map features, points, links, signals,
/// tracks to predict) are checked against [`crate::limits`] on the wire, before anything is
/// decoded; a count over its limit is an [`Error::Limit`] naming the limit, the record and the
/// track or feature. A valid state with a negative box size, a signal lane state without a
/// stop point and a stop sign without a position are [`Error::Invalid`]s naming them.
pub fn decode_scenario(bytes: &[u8], source: &str) -> Result<ScenarioInput> {
    wire::check_scenario_counts(bytes, source)?;
    let scenario = proto::Scenario::decode(bytes)
        .map_err(|e| Error::Invalid(format!("{source}: not a WOMD Scenario proto: {e}")))?;
    if scenario.scenario_id.is_empty() && scenario.tracks.is_empty() {
        return Err(Error::Invalid(format!(
            "{source}: not a WOMD Scenario proto: it has neither a scenario_id nor tracks"
        )));
    }
    check_decoded(&scenario, source)?;
    Ok(ScenarioInput::from(scenario))
}

/// What decoding refuses beyond the wire: a valid state with a negative box size (WOMD gives
/// −1 only for invalid steps), a signal lane state without its stop point and a stop sign
/// without its position (the scene model would put them at the origin). Each error names the
/// record and the track and step, or the lane and step, or the feature.
fn check_decoded(scenario: &proto::Scenario, source: &str) -> Result<()> {
    for (i, t) in scenario.tracks.iter().enumerate() {
        for (step, s) in t.states.iter().enumerate().filter(|(_, s)| s.valid) {
            let sizes = [
                ("length", s.length),
                ("width", s.width),
                ("height", s.height),
            ];
            if let Some((field, v)) = sizes.iter().find(|(_, v)| *v < 0.0) {
                return Err(Error::Invalid(format!(
                    "{source}: track id {} (index {i}) step {step}: valid, but its {field} is \
                     {v} (a box size cannot be negative)",
                    t.id
                )));
            }
        }
    }
    for (step, d) in scenario.dynamic_map_states.iter().enumerate() {
        if let Some(ls) = d.lane_states.iter().find(|ls| ls.stop_point.is_none()) {
            return Err(Error::Invalid(format!(
                "{source}: the signal state of lane {} at step {step} has no stop_point",
                ls.lane
            )));
        }
    }
    for f in &scenario.map_features {
        if let Some(proto::FeatureData::StopSign(s)) = &f.feature_data
            && s.position.is_none()
        {
            return Err(Error::Invalid(format!(
                "{source}: stop sign {} has no position",
                f.id
            )));
        }
    }
    Ok(())
}

/// Streams the scenarios of a TFRecord file, one record at a time. A broken framing (length
/// checksum mismatch, truncation) ends the stream after being yielded once; a record that is
/// skipped (data checksum mismatch, over [`crate::limits::MAX_TFRECORD_RECORD_BYTES`]) or does
/// not decode yields an error naming it, and the stream goes on with the next record.
pub fn read_scenarios(
    path: impl AsRef<Path>,
) -> Result<impl Iterator<Item = Result<ScenarioInput>>> {
    let path: PathBuf = path.as_ref().to_path_buf();
    let records = TfRecordReader::open(&path)?;
    Ok(records.enumerate().map(move |(index, record)| {
        let bytes = record?;
        decode_scenario(&bytes, &format!("{}: record {index}", path.display()))
    }))
}

fn point(p: &proto::MapPoint) -> MapPoint {
    MapPoint {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

fn points(ps: &[proto::MapPoint]) -> Vec<MapPoint> {
    ps.iter().map(point).collect()
}

/// A proto index (`int32`) as an index; negative values become `usize::MAX`, which every
/// consumer rejects as out of range.
fn index(i: i32) -> usize {
    usize::try_from(i).unwrap_or(usize::MAX)
}

fn boundary(b: &proto::BoundarySegment) -> Boundary {
    Boundary {
        lane_start_index: b.lane_start_index.into(),
        lane_end_index: b.lane_end_index.into(),
        boundary_feature_id: b.boundary_feature_id,
        boundary_type: b.boundary_type,
    }
}

fn neighbor(n: &proto::LaneNeighbor) -> LaneNeighbor {
    LaneNeighbor {
        feature_id: n.feature_id,
        self_start_index: n.self_start_index.into(),
        self_end_index: n.self_end_index.into(),
        neighbor_start_index: n.neighbor_start_index.into(),
        neighbor_end_index: n.neighbor_end_index.into(),
    }
}

fn track(t: proto::Track) -> Track {
    Track {
        id: t.id.into(),
        object_type: t.object_type,
        states: t
            .states
            .iter()
            .map(|s| TrackState {
                x: s.center_x,
                y: s.center_y,
                z: s.center_z,
                heading: s.heading,
                vx: s.velocity_x,
                vy: s.velocity_y,
                length: s.length,
                width: s.width,
                height: s.height,
                valid: s.valid,
            })
            .collect(),
    }
}

impl From<proto::Scenario> for ScenarioInput {
    fn from(s: proto::Scenario) -> Self {
        let mut input = ScenarioInput {
            scenario_id: s.scenario_id,
            current_time_index: index(s.current_time_index),
            tracks: s.tracks.into_iter().map(track).collect(),
            tracks_to_predict: s
                .tracks_to_predict
                .iter()
                .map(|r| index(r.track_index))
                .collect(),
            objects_of_interest: s.objects_of_interest.iter().map(|&id| id.into()).collect(),
            traffic_signals: s
                .dynamic_map_states
                .iter()
                .map(|step| {
                    step.lane_states
                        .iter()
                        .map(|ls| TrafficSignal {
                            lane: ls.lane,
                            state: ls.state,
                            stop_point: ls.stop_point.as_ref().map(point).unwrap_or_default(),
                        })
                        .collect()
                })
                .collect(),
            ..ScenarioInput::default()
        };
        for feature in s.map_features {
            let id = feature.id;
            match feature.feature_data {
                Some(proto::FeatureData::Lane(l)) => input.lanes.push(Lane {
                    id,
                    lane_type: l.r#type,
                    speed_limit_mph: l.speed_limit_mph,
                    interpolating: l.interpolating,
                    polyline: points(&l.polyline),
                    entry_lanes: l.entry_lanes,
                    exit_lanes: l.exit_lanes,
                    left_boundaries: l.left_boundaries.iter().map(boundary).collect(),
                    right_boundaries: l.right_boundaries.iter().map(boundary).collect(),
                    left_neighbors: l.left_neighbors.iter().map(neighbor).collect(),
                    right_neighbors: l.right_neighbors.iter().map(neighbor).collect(),
                }),
                Some(proto::FeatureData::RoadLine(r)) => input.road_lines.push(RoadLine {
                    id,
                    line_type: r.r#type,
                    polyline: points(&r.polyline),
                }),
                Some(proto::FeatureData::RoadEdge(r)) => input.road_edges.push(RoadEdge {
                    id,
                    edge_type: r.r#type,
                    polyline: points(&r.polyline),
                }),
                Some(proto::FeatureData::StopSign(s)) => input.stop_signs.push(StopSign {
                    id,
                    lanes: s.lane,
                    position: s.position.as_ref().map(point).unwrap_or_default(),
                }),
                Some(proto::FeatureData::Crosswalk(c)) => input.crosswalks.push(Crosswalk {
                    id,
                    polygon: points(&c.polygon),
                }),
                None => {}
            }
        }
        input
    }
}
