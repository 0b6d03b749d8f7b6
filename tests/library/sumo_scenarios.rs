//! SUMO simulations cut into WOMD scenarios (`jam::sources::sumo::scenarios`) and written as
//! `Scenario` TFRecords (`jam::sinks::womd`), on the files under `tests/data/sumo/`.
//!
//! Expected values come from the definitions (window starts, steps, the closest approach
//! worked out here by brute force over the FCD frames) and from the reader, never from the
//! writer's output alone.

use jam::scene::input::ScenarioMeta;
use jam::scene::input::{
    Boundary, Crosswalk, Lane, LaneNeighbor, MapPoint, RoadEdge, RoadLine, ScenarioInput, StopSign,
    Track, TrackState, TrafficSignal,
};
use jam::scene::{PairMode, SceneBuilder};
use jam::session::Frame;
use jam::sinks::womd::{ScenarioWriter, encode_scenario};
use jam::sources::sumo::scenarios::{CutOptions, WINDOW_STEPS, cut_scenarios};
use jam::sources::sumo::{SumoMap, TlsStates, VehicleTypes, read_fcd};
use jam::sources::womd::{proto, read_scenarios};
use prost::Message;
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::OnceLock;

fn data(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/sumo")
        .join(rel)
}

fn sim() -> &'static (SumoMap, Vec<Frame>) {
    static SIM: OnceLock<(SumoMap, Vec<Frame>)> = OnceLock::new();
    SIM.get_or_init(|| {
        let net = SumoMap::read(data("jam.net.xml")).unwrap();
        let types = VehicleTypes::read(&[data("types.add.xml"), data("bikes.trips.xml")]).unwrap();
        let mut tracks = read_fcd(data("fcd.xml"), &types).unwrap();
        net.add_signals(
            &mut tracks.frames,
            &TlsStates::read(data("tls.xml")).unwrap(),
        );
        (net, tracks.frames)
    })
}

/// Every window with a stride of 1 s.
fn cut() -> &'static jam::sources::sumo::scenarios::CutScenarios {
    static CUT: OnceLock<jam::sources::sumo::scenarios::CutScenarios> = OnceLock::new();
    CUT.get_or_init(|| {
        let (net, frames) = sim();
        cut_scenarios(net, frames, "jam", &CutOptions { stride_s: 1.0 }).unwrap()
    })
}

#[test]
fn windows_of_91_steps_every_stride_while_the_fcd_lasts() {
    // The FCD runs 0.0 ..= 14.9 s: windows of 9.0 s span start at 0, 1, .., 5 s.
    let c = cut();
    assert_eq!(c.skipped, 0);
    let starts: Vec<i64> = c.scenarios.iter().map(|s| s.start_ms).collect();
    assert_eq!(starts, vec![0, 1000, 2000, 3000, 4000, 5000]);
    let (_, frames) = sim();
    for s in &c.scenarios {
        let input = &s.input;
        assert_eq!(input.scenario_id, format!("jam_{}", s.start_ms));
        assert_eq!(input.current_time_index, 10);
        assert_eq!(input.traffic_signals.len(), WINDOW_STEPS);
        // Tracks: every object seen in one of the window's frames, once.
        let window: Vec<&Frame> = frames
            .iter()
            .filter(|f| {
                let ms = (f.time * 1000.0).round() as i64;
                ms >= s.start_ms && ms <= s.start_ms + 9000
            })
            .collect();
        assert_eq!(window.len(), WINDOW_STEPS);
        let seen: BTreeSet<i64> = window
            .iter()
            .flat_map(|f| f.objects.iter().map(|o| o.id))
            .collect();
        let ids: BTreeSet<i64> = input.tracks.iter().map(|t| t.id).collect();
        assert_eq!(ids, seen);
        assert_eq!(ids.len(), input.tracks.len());
        for (k, f) in window.iter().enumerate() {
            assert_eq!(input.traffic_signals[k], f.signals);
            for t in &input.tracks {
                let state = &t.states[k];
                match f.objects.iter().find(|o| o.id == t.id) {
                    Some(o) => assert_eq!(*state, o.state()),
                    None => assert_eq!(*state, TrackState::default()),
                }
            }
        }
        assert_eq!(input.lanes, sim().0.map.lanes);
        // Proto-only fields: simulation times of the steps; the SDC is agent 0 in test mode.
        let times: Vec<f64> = window.iter().map(|f| f.time).collect();
        assert_eq!(s.meta.timestamps_seconds, times);
        let pair = SceneBuilder::new(input)
            .unwrap()
            .pairs(PairMode::Test)
            .unwrap();
        assert_eq!(s.meta.sdc_track_index, Some(pair[0].agents[0]));
    }
}

/// The closest approach (m) of two constant-velocity agents over [0, 8] s, from the
/// definition: the relative motion p + v t is nearest the origin at t = -p·v / |v|².
fn approach(a: &TrackState, b: &TrackState) -> f64 {
    let p = [b.x - a.x, b.y - a.y];
    let v = [(b.vx - a.vx) as f64, (b.vy - a.vy) as f64];
    let vv = v[0] * v[0] + v[1] * v[1];
    let t = if vv == 0.0 {
        0.0
    } else {
        (-(p[0] * v[0] + p[1] * v[1]) / vv).clamp(0.0, 8.0)
    };
    (p[0] + v[0] * t).hypot(p[1] + v[1] * t)
}

#[test]
fn the_pair_is_the_closest_approach_by_brute_force_over_the_frames() {
    let (_, frames) = sim();
    let mut distinct_pairs = BTreeSet::new();
    for s in &cut().scenarios {
        let window: Vec<&Frame> = frames
            .iter()
            .filter(|f| {
                let ms = (f.time * 1000.0).round() as i64;
                ms >= s.start_ms && ms <= s.start_ms + 9000
            })
            .collect();
        // Candidates: vehicles, pedestrians, cyclists in all 91 frames.
        assert_eq!(window.len(), 91);
        let ids: BTreeSet<i64> = window[0].objects.iter().map(|o| o.id).collect();
        let full: Vec<(i64, TrackState, bool)> = ids
            .into_iter()
            .filter(|&id| {
                window.iter().all(|f| {
                    f.objects
                        .iter()
                        .any(|o| o.id == id && (1..=3).contains(&o.object_type))
                })
            })
            .map(|id| {
                let at = |k: usize| window[k].objects.iter().find(|o| o.id == id).unwrap();
                let (first, last) = (at(0).state(), at(90).state());
                let moves = (last.x - first.x).hypot(last.y - first.y) >= 5.0;
                (id, at(10).state(), moves)
            })
            .collect();
        let mut best: Option<(f64, f64, i64, i64)> = None;
        for (i, (ia, sa, ma)) in full.iter().enumerate() {
            for (ib, sb, mb) in &full[i + 1..] {
                // at least one of the two moves 5 m over the window
                if !ma && !mb {
                    continue;
                }
                let key = (
                    approach(sa, sb),
                    (sb.x - sa.x).hypot(sb.y - sa.y),
                    *ia.min(ib),
                    *ia.max(ib),
                );
                if best.is_none_or(|b| key.partial_cmp(&b) == Some(std::cmp::Ordering::Less)) {
                    best = Some(key);
                }
            }
        }
        let (_, _, lo, hi) = best.unwrap();
        let input = &s.input;
        let mut got = input.objects_of_interest.clone();
        got.sort();
        assert_eq!(got, vec![lo, hi], "{}", input.scenario_id);
        let to_predict: Vec<i64> = input
            .tracks_to_predict
            .iter()
            .map(|&i| input.tracks[i].id)
            .collect();
        assert_eq!(to_predict, input.objects_of_interest);
        assert!(input.tracks_to_predict[0] < input.tracks_to_predict[1]);
        distinct_pairs.insert((lo, hi));
    }
    // The pair changes over the windows (car1, from 3 s, is in full windows from 3 s on).
    assert!(distinct_pairs.len() >= 2, "{distinct_pairs:?}");
}

#[test]
fn written_then_read_back_is_what_was_written() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("jam.tfrecord");
    let scenarios = &cut().scenarios;
    let mut out = ScenarioWriter::create(&path).unwrap();
    for s in scenarios {
        out.write(&s.input, &s.meta).unwrap();
    }
    assert_eq!(out.written(), scenarios.len());
    out.finish().unwrap();
    let read: Vec<ScenarioInput> = read_scenarios(&path)
        .unwrap()
        .collect::<jam::Result<_>>()
        .unwrap();
    assert_eq!(read.len(), scenarios.len());
    for (r, s) in read.iter().zip(scenarios) {
        assert_eq!(*r, s.input);
        // What the reader drops, straight from the proto.
        let proto =
            proto::Scenario::decode(&encode_scenario(&s.input, &s.meta).unwrap()[..]).unwrap();
        assert_eq!(proto.timestamps_seconds, s.meta.timestamps_seconds);
        assert_eq!(
            proto.sdc_track_index as usize,
            s.meta.sdc_track_index.unwrap()
        );
        assert!(proto.tracks_to_predict.iter().all(|r| r.difficulty == 0));
        // Each scenario builds its test-mode scene.
        let builder = SceneBuilder::new(r).unwrap();
        let pair = builder.pairs(PairMode::Test).unwrap()[0];
        builder.scene(pair, PairMode::Test).unwrap();
    }
}

fn p(x: f64, y: f64, z: f64) -> MapPoint {
    MapPoint { x, y, z }
}

#[test]
fn every_field_the_reader_keeps_survives_a_hand_made_scenario() {
    // Every map kind, links, boundaries, neighbours, invalid states, negative ids, values
    // that are not round in f32 or f64.
    let state = |x: f64, valid: bool| TrackState {
        x,
        y: -2.0 / 3.0,
        z: 0.1,
        heading: -1.1f32,
        vx: 0.3,
        vy: -7.7,
        length: 4.4,
        width: 1.9,
        height: 1.6,
        valid,
    };
    let input = ScenarioInput {
        scenario_id: "hand".into(),
        current_time_index: 10,
        tracks: vec![
            Track {
                id: -5,
                object_type: 2,
                states: (0..91).map(|k| state(k as f64 * 0.1, k % 3 != 0)).collect(),
            },
            Track {
                id: 7,
                object_type: 1,
                states: vec![state(1e6 + 1.0 / 3.0, true); 11],
            },
        ],
        lanes: vec![Lane {
            id: 3,
            lane_type: 2,
            speed_limit_mph: 25.0 * 2.237,
            interpolating: true,
            polyline: vec![p(0.1, 0.2, 0.3), p(1.0, 2.0, -3.0)],
            entry_lanes: vec![4, -1],
            exit_lanes: vec![9],
            left_boundaries: vec![Boundary {
                lane_start_index: 0,
                lane_end_index: 1,
                boundary_feature_id: 20,
                boundary_type: 7,
            }],
            right_boundaries: vec![Boundary {
                lane_start_index: 1,
                lane_end_index: 1,
                boundary_feature_id: 21,
                boundary_type: 0,
            }],
            left_neighbors: vec![LaneNeighbor {
                feature_id: 4,
                self_start_index: 0,
                self_end_index: 1,
                neighbor_start_index: 2,
                neighbor_end_index: 3,
            }],
            right_neighbors: Vec::new(),
        }],
        road_lines: vec![RoadLine {
            id: 20,
            line_type: 7,
            polyline: vec![p(5.0, 5.0, 0.0)],
        }],
        road_edges: vec![RoadEdge {
            id: 21,
            edge_type: 1,
            polyline: vec![p(-5.0, 5.0, 0.0), p(-6.0, 5.0, 0.0)],
        }],
        crosswalks: vec![Crosswalk {
            id: 30,
            polygon: vec![p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(1.0, 1.0, 0.0)],
        }],
        stop_signs: vec![StopSign {
            id: 40,
            lanes: vec![3, 4],
            position: p(2.0, 2.0, 0.0),
        }],
        traffic_signals: vec![
            Vec::new(),
            vec![TrafficSignal {
                lane: 3,
                state: 4,
                stop_point: p(0.5, 0.5, 0.0),
            }],
        ],
        tracks_to_predict: vec![1, 0],
        objects_of_interest: vec![7, -5],
    };
    let meta = ScenarioMeta {
        sdc_track_index: Some(1),
        difficulty: vec![2],
        ..ScenarioMeta::default()
    };
    let bytes = encode_scenario(&input, &meta).unwrap();
    assert_eq!(
        jam::sources::womd::decode_scenario(&bytes, "hand").unwrap(),
        input
    );
    let proto = proto::Scenario::decode(&bytes[..]).unwrap();
    let times: Vec<f64> = (0..91).map(|k| k as f64 / 10.0).collect();
    assert_eq!(proto.timestamps_seconds, times);
    assert_eq!(proto.sdc_track_index, 1);
    let difficulty: Vec<i32> = proto
        .tracks_to_predict
        .iter()
        .map(|r| r.difficulty)
        .collect();
    assert_eq!(difficulty, vec![2, 0]);
    // A track id beyond int32 is an error, not a wrapped id.
    let mut wide = input.clone();
    wide.tracks[1].id = i64::from(i32::MAX) + 1;
    let e = encode_scenario(&wide, &meta).unwrap_err();
    assert!(e.to_string().contains("does not fit"), "{e}");
}

#[test]
fn a_stride_below_one_step_is_an_error() {
    let (net, frames) = sim();
    for stride_s in [0.0, 0.01, -1.0, f64::NAN, f64::INFINITY] {
        let e = cut_scenarios(net, frames, "jam", &CutOptions { stride_s }).unwrap_err();
        assert!(e.to_string().contains("stride"), "{e}");
    }
}
