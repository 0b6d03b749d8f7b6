//! Property tests of the WOMD path: random mutations of a valid TFRecord and of a valid
//! `Scenario` proto never panic (the same bodies as the fuzz targets, `fuzz/bodies/womd.rs`);
//! random valid `ScenarioInput`s (random tracks, lanes, boundaries, crosswalks, signals) give
//! scenes for every pair, and those scenes through the shipped weights give finite outputs or a
//! named error. A few seconds in release mode.

use crate::fuzz_womd as womd;

use jam::scene::input::{
    Boundary, Crosswalk, Lane, MapPoint, RoadEdge, RoadLine, ScenarioInput, StopSign, Track,
    TrackState, TrafficSignal,
};
use jam::scene::{PairMode, SceneBuilder};
use jam::sources::womd::proto;
use jam::sources::womd::tfrecord::encode_record;
use jam::{Predictor, Scene};
use proptest::prelude::*;
use prost::Message;
use std::sync::OnceLock;

// ---- A valid, rich Scenario proto to mutate ----

fn point(x: f64, y: f64) -> proto::MapPoint {
    proto::MapPoint { x, y, z: 0.0 }
}

fn feature(id: i64, data: proto::FeatureData) -> proto::MapFeature {
    proto::MapFeature {
        id,
        feature_data: Some(data),
    }
}

/// Three vehicles on two parallel lanes joined by a third, with boundaries, a neighbour, a
/// crosswalk, a stop sign and a signal at every step.
fn rich_scenario() -> proto::Scenario {
    let track = |id: i32, x0: f64, y: f64| proto::Track {
        id,
        object_type: 1 + id % 3,
        states: (0..91)
            .map(|t| proto::ObjectState {
                center_x: x0 + 0.8 * (t as f64 - 10.0),
                center_y: y,
                center_z: 0.0,
                length: 4.5,
                width: 2.0,
                height: 1.5,
                heading: 0.0,
                velocity_x: 8.0,
                velocity_y: 0.0,
                valid: t != 3,
            })
            .collect(),
    };
    let line = |y: f64, n: usize| (0..n).map(|i| point(60.0 + i as f64, y)).collect();
    let boundary = |road: i64, ty: i32| proto::BoundarySegment {
        lane_start_index: 0,
        lane_end_index: 80,
        boundary_feature_id: road,
        boundary_type: ty,
    };
    let lane = |exits: Vec<i64>, y: f64, left: i64| proto::LaneCenter {
        speed_limit_mph: 30.0,
        r#type: 2,
        polyline: line(y, 120),
        exit_lanes: exits,
        left_boundaries: vec![boundary(left, 0)],
        right_boundaries: vec![boundary(21, 2)],
        left_neighbors: vec![proto::LaneNeighbor {
            feature_id: 2,
            self_start_index: 0,
            self_end_index: 119,
            neighbor_start_index: 0,
            neighbor_end_index: 119,
        }],
        ..Default::default()
    };
    proto::Scenario {
        scenario_id: "rich".into(),
        current_time_index: 10,
        tracks: vec![
            track(7, 100.0, 50.0),
            track(8, 112.0, 53.5),
            track(9, 90.0, 50.0),
        ],
        dynamic_map_states: (0..91)
            .map(|_| proto::DynamicMapState {
                lane_states: vec![proto::TrafficSignalLaneState {
                    lane: 3,
                    state: 4,
                    stop_point: Some(point(170.0, 50.0)),
                }],
            })
            .collect(),
        map_features: vec![
            feature(1, proto::FeatureData::Lane(lane(vec![3], 50.0, 20))),
            feature(2, proto::FeatureData::Lane(lane(vec![3], 53.5, 22))),
            feature(3, proto::FeatureData::Lane(lane(vec![], 50.0, 20))),
            feature(
                20,
                proto::FeatureData::RoadEdge(proto::RoadEdge {
                    r#type: 1,
                    polyline: line(48.0, 150),
                }),
            ),
            feature(
                21,
                proto::FeatureData::RoadLine(proto::RoadLine {
                    r#type: 2,
                    polyline: line(51.8, 150),
                }),
            ),
            feature(
                8,
                proto::FeatureData::Crosswalk(proto::Crosswalk {
                    polygon: vec![
                        point(130.0, 45.0),
                        point(134.0, 45.0),
                        point(134.0, 58.0),
                        point(130.0, 58.0),
                    ],
                }),
            ),
            feature(
                9,
                proto::FeatureData::StopSign(proto::StopSign {
                    lane: vec![3],
                    position: Some(point(175.0, 48.0)),
                }),
            ),
        ],
        objects_of_interest: vec![7, 8],
        tracks_to_predict: (0..3)
            .map(|i| proto::RequiredPrediction {
                track_index: i,
                ..Default::default()
            })
            .collect(),
        ..Default::default()
    }
}

/// One edit of a byte string.
#[derive(Clone, Debug)]
enum Edit {
    Flip(usize, u8),
    Set(usize, u8),
    Insert(usize, Vec<u8>),
    Remove(usize, usize),
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 0u8..8).prop_map(|(i, b)| Edit::Flip(i, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, v)| Edit::Set(i, v)),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..12))
            .prop_map(|(i, v)| Edit::Insert(i, v)),
        (any::<usize>(), 1usize..64).prop_map(|(i, n)| Edit::Remove(i, n)),
        any::<usize>().prop_map(Edit::Truncate),
    ]
}

fn apply(mut bytes: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let n = bytes.len().max(1);
        match e {
            Edit::Flip(i, b) => {
                if let Some(v) = bytes.get_mut(i % n) {
                    *v ^= 1 << b;
                }
            }
            Edit::Set(i, value) => {
                if let Some(v) = bytes.get_mut(i % n) {
                    *v = *value;
                }
            }
            Edit::Insert(i, v) => {
                let at = i % (bytes.len() + 1);
                bytes.splice(at..at, v.iter().copied());
            }
            Edit::Remove(i, k) => {
                let at = i % n;
                let end = (at + k).min(bytes.len());
                if at < end {
                    bytes.drain(at..end);
                }
            }
            Edit::Truncate(i) => bytes.truncate(i % n),
        }
    }
    bytes
}

fn rich_bytes() -> &'static [u8] {
    static BYTES: OnceLock<Vec<u8>> = OnceLock::new();
    BYTES.get_or_init(|| rich_scenario().encode_to_vec())
}

#[test]
fn the_rich_scenario_is_valid_and_builds() {
    // The mutation base must itself get through every stage, or the mutations test little.
    let input = jam::sources::womd::decode_scenario(rich_bytes(), "rich").unwrap();
    assert!(input.warnings().is_empty());
    let builder = SceneBuilder::new(&input).unwrap();
    let pairs = builder.pairs(PairMode::Training).unwrap();
    assert!(pairs.len() >= 4, "{pairs:?}");
    for pair in pairs {
        builder.scene(pair, PairMode::Training).unwrap();
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn mutated_tfrecords_never_panic(edits in prop::collection::vec(edit(), 1..8)) {
        let record = encode_record(rich_bytes());
        let file = apply([record.clone(), record].concat(), &edits);
        womd::tfrecord(&file);
    }

    #[test]
    fn mutated_scenarios_never_panic(edits in prop::collection::vec(edit(), 1..8)) {
        womd::scenario(&apply(rich_bytes().to_vec(), &edits));
    }
}

// ---- Random valid ScenarioInputs ----

/// A track: start, velocity, box, type, and which steps are observed (the current one always).
fn track() -> impl Strategy<Value = (f64, f64, f32, f32, f32, i32, Vec<bool>)> {
    (
        60.0..140.0f64,
        60.0..140.0f64,
        -12.0..12.0f32,
        -12.0..12.0f32,
        0.5..6.0f32,
        1..=3i32,
        prop::collection::vec(prop::bool::weighted(0.85), 91),
    )
}

/// A polyline: start, direction, point spacing and count.
fn polyline() -> impl Strategy<Value = Vec<MapPoint>> {
    (
        40.0..160.0f64,
        40.0..160.0f64,
        -3.2..3.2f64,
        0.3..2.0f64,
        2..80usize,
    )
        .prop_map(|(x, y, a, step, n)| {
            (0..n)
                .map(|i| MapPoint {
                    x: x + a.cos() * step * i as f64,
                    y: y + a.sin() * step * i as f64 + 0.02 * (i * i) as f64,
                    z: 0.0,
                })
                .collect()
        })
}

fn scenario_input() -> impl Strategy<Value = ScenarioInput> {
    let lane = (
        polyline(),
        0..=3i32,
        0.0..70.0f64,
        any::<bool>(),
        prop::collection::vec(0..6usize, 0..3),
        prop::option::of((0..3usize, 0..80i64, 0..80i64, 0..=8i32)),
    );
    (
        prop::collection::vec(track(), 2..8),
        prop::collection::vec(lane, 1..6),
        prop::collection::vec((polyline(), 1..=8i32), 0..3),
        prop::collection::vec((polyline(), 0..=2i32), 0..2),
        prop::collection::vec((60.0..140.0f64, 60.0..140.0f64, 1.0..8.0f64), 0..3),
        prop::collection::vec((0..6usize, 0..=8i32), 0..4),
        any::<bool>(),
    )
        .prop_map(|(tracks, lanes, lines, edges, crosswalks, signals, stop)| {
            let tracks = tracks
                .into_iter()
                .enumerate()
                .map(|(i, (x0, y0, vx, vy, size, object_type, mut valid))| {
                    valid[10] = true;
                    Track {
                        id: 100 + i as i64,
                        object_type,
                        states: (0..91)
                            .map(|t| {
                                let dt = 0.1 * (t as f64 - 10.0);
                                TrackState {
                                    x: x0 + vx as f64 * dt,
                                    y: y0 + vy as f64 * dt,
                                    z: 1.0,
                                    heading: vy.atan2(vx),
                                    vx,
                                    vy,
                                    length: size,
                                    width: size / 2.0,
                                    height: 1.5,
                                    valid: valid[t],
                                }
                            })
                            .collect(),
                    }
                })
                .collect();
            let lane_count = lanes.len();
            let lanes = lanes
                .into_iter()
                .enumerate()
                .map(
                    |(i, (polyline, lane_type, speed, interpolating, exits, boundary))| Lane {
                        id: 1 + i as i64,
                        lane_type,
                        speed_limit_mph: speed,
                        interpolating,
                        polyline,
                        // Exits only to later lanes: a lane graph without cycles, as real maps
                        // have (a cyclic graph of short lanes can explode, see womd_hardening).
                        exit_lanes: exits
                            .iter()
                            .filter(|_| i + 1 < lane_count)
                            .map(|&e| (i + 2 + e % (lane_count - i - 1)) as i64)
                            .collect(),
                        // A road line (ids 50, 51) with its line type 1..=8, or a road edge (52)
                        // with type 0, as WOMD writes them.
                        left_boundaries: boundary
                            .map(|(road, a, b, ty)| Boundary {
                                lane_start_index: a.min(b),
                                lane_end_index: a.max(b),
                                boundary_feature_id: 50 + road as i64,
                                boundary_type: if road < 2 { ty.max(1) } else { 0 },
                            })
                            .into_iter()
                            .collect(),
                        ..Lane::default()
                    },
                )
                .collect();
            let road_lines = lines
                .into_iter()
                .enumerate()
                .map(|(i, (polyline, line_type))| RoadLine {
                    id: 50 + i as i64,
                    line_type,
                    polyline,
                })
                .collect();
            let road_edges = edges
                .into_iter()
                .enumerate()
                .map(|(i, (polyline, edge_type))| RoadEdge {
                    id: 52 + i as i64,
                    edge_type,
                    polyline,
                })
                .collect();
            let crosswalks = crosswalks
                .into_iter()
                .enumerate()
                .map(|(i, (x, y, w))| Crosswalk {
                    id: 70 + i as i64,
                    polygon: [(0.0, 0.0), (w, 0.0), (w, 3.0 * w), (0.0, 3.0 * w)]
                        .iter()
                        .map(|&(dx, dy)| MapPoint {
                            x: x + dx,
                            y: y + dy,
                            z: 0.0,
                        })
                        .collect(),
                })
                .collect();
            let mut traffic_signals = vec![Vec::new(); 91];
            traffic_signals[10] = signals
                .into_iter()
                .map(|(lane, state)| TrafficSignal {
                    lane: 1 + (lane % lane_count) as i64,
                    state,
                    stop_point: MapPoint {
                        x: 100.0,
                        y: 100.0,
                        z: 0.0,
                    },
                })
                .collect();
            ScenarioInput {
                scenario_id: "random".into(),
                current_time_index: 10,
                tracks,
                lanes,
                road_lines,
                road_edges,
                crosswalks,
                stop_signs: if stop {
                    vec![StopSign {
                        id: 90,
                        lanes: vec![1],
                        position: MapPoint::default(),
                    }]
                } else {
                    Vec::new()
                },
                traffic_signals,
                tracks_to_predict: vec![0, 1],
                objects_of_interest: Vec::new(),
            }
        })
}

fn predictor() -> &'static Predictor {
    static PREDICTOR: OnceLock<Predictor> = OnceLock::new();
    PREDICTOR.get_or_init(|| {
        let weights = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/weights/jam_paper_f16.safetensors"
        );
        Predictor::load(weights, &candle_core::Device::Cpu).expect("shipped weights")
    })
}

/// Every number a caller reads from the prediction is finite.
fn all_finite(modes: &jam::JointModes) -> bool {
    let points = modes
        .modes
        .iter()
        .flat_map(|m| m.agents.iter())
        .flat_map(|a| a.scene.iter().chain(a.global.iter().flatten()))
        .chain(
            modes
                .marginals
                .iter()
                .flatten()
                .flat_map(|m| m.trajectory.iter()),
        );
    let probabilities = modes
        .modes
        .iter()
        .map(|m| m.probability)
        .chain(modes.marginals.iter().flatten().map(|m| m.probability));
    probabilities.into_iter().all(f32::is_finite)
        && points.into_iter().all(|p| {
            [p.x, p.y, p.std_x, p.std_y, p.heading, p.speed]
                .iter()
                .all(|v| v.is_finite())
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_valid_scenarios_give_scenes(input in scenario_input()) {
        prop_assert!(input.warnings().is_empty());
        let builder = SceneBuilder::new(&input).unwrap();
        for mode in [PairMode::Training, PairMode::Test] {
            let pairs = builder.pairs(mode).unwrap();
            prop_assert!(!pairs.is_empty());
            for pair in pairs {
                let scene = builder.scene(pair, mode);
                prop_assert!(scene.is_ok(), "{pair:?}: {}", scene.unwrap_err());
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn random_valid_scenes_give_finite_outputs_or_a_named_error(input in scenario_input()) {
        let builder = SceneBuilder::new(&input).unwrap();
        let scenes: Vec<Scene> = builder
            .pairs(PairMode::Training)
            .unwrap()
            .into_iter()
            .take(2)
            .map(|pair| builder.scene(pair, PairMode::Training).unwrap())
            .collect();
        match predictor().predict_batch(&scenes) {
            Ok(all) => {
                prop_assert_eq!(all.len(), scenes.len());
                for modes in &all {
                    prop_assert!(all_finite(modes));
                }
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
