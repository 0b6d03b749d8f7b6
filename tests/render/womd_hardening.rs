//! Hostile WOMD input, one test per class of problem: sizes over the limits (refused before
//! anything of that size is allocated), searches that would explode (refused by their budget),
//! corrupted records (skipped, the next one read), repeated track ids, non-finite numbers (the
//! documented rules, with warnings). Every input is built here; each test finishes in well
//! under a second in release mode (asserted with a generous margin).

use crate::common;

use jam::ScenarioInput;
use jam::scene::input::{Boundary, Lane, MapPoint, RoadLine, Track, TrackState};
use jam::scene::map_index::MapIndex;
use jam::scene::{PairMode, SceneBuilder};
use jam::sources::womd::proto;
use jam::sources::womd::tfrecord::{TfRecordReader, encode_record, masked_crc32c};
use prost::Message;
use std::io::{Cursor, Read};
use std::time::{Duration, Instant};

/// Fails when `f` takes longer than `limit`: these inputs must be refused or handled quickly.
fn quickly<T>(limit_s: u64, f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let out = f();
    let took = start.elapsed();
    assert!(
        took < Duration::from_secs(limit_s),
        "took {took:?}, over {limit_s} s"
    );
    out
}

fn err<T: std::fmt::Debug>(r: jam::Result<T>) -> jam::Error {
    match r {
        Ok(v) => panic!("expected an error, got {v:?}"),
        Err(e) => e,
    }
}

/// The error of an item that must be one.
fn error_of<T: std::fmt::Debug>(r: &jam::Result<T>) -> &jam::Error {
    match r {
        Ok(v) => panic!("expected an error, got {v:?}"),
        Err(e) => e,
    }
}

/// Asserts that `e` is the limit `name` and returns its message.
fn limit(e: impl std::borrow::Borrow<jam::Error>, name: &str) -> String {
    let e = e.borrow();
    let msg = e.to_string();
    match e {
        jam::Error::Limit { name: n, .. } => assert_eq!(*n, name, "{msg}"),
        other => panic!("expected limit {name}, got: {other}"),
    }
    assert!(msg.contains(name), "{msg}");
    msg
}

// ---- Hand-built scenarios ----

/// A vehicle along +x at 5 m/s, at `(x, y)` at step 10, observed throughout.
fn vehicle(id: i64, x: f64, y: f64) -> Track {
    Track {
        id,
        object_type: 1,
        states: (0..91)
            .map(|t| TrackState {
                x: x + 0.5 * (t as f64 - 10.0),
                y,
                z: 0.0,
                heading: 0.0,
                vx: 5.0,
                vy: 0.0,
                length: 4.5,
                width: 2.0,
                height: 1.5,
                valid: true,
            })
            .collect(),
    }
}

fn straight_lane(id: i64, y: f64, points: usize) -> Lane {
    Lane {
        id,
        lane_type: 2,
        speed_limit_mph: 25.0,
        polyline: (0..points)
            .map(|i| MapPoint {
                x: i as f64,
                y,
                z: 0.0,
            })
            .collect(),
        ..Lane::default()
    }
}

/// Two vehicles (ids 7 and 8, tracks to predict) and a parked car (id 9) on a straight lane.
fn base_scenario() -> ScenarioInput {
    ScenarioInput {
        scenario_id: "hostile".into(),
        current_time_index: 10,
        tracks: vec![
            vehicle(7, 100.0, 50.0),
            vehicle(8, 115.0, 51.0),
            vehicle(9, 130.0, 47.0),
        ],
        lanes: vec![straight_lane(1, 50.0, 301)],
        tracks_to_predict: vec![0, 1],
        ..ScenarioInput::default()
    }
}

/// The proto of `input`'s tracks and tracks to predict (no map), for record-level tests.
fn proto_tracks(input: &ScenarioInput) -> proto::Scenario {
    let tracks_only = ScenarioInput {
        scenario_id: input.scenario_id.clone(),
        current_time_index: input.current_time_index,
        tracks: input.tracks.clone(),
        tracks_to_predict: input.tracks_to_predict.clone(),
        ..ScenarioInput::default()
    };
    jam::sinks::womd::scenario_proto(&tracks_only, &Default::default())
        .expect("the test scenario encodes")
}

// ---- Limits on claimed sizes ----

#[test]
fn a_hundred_thousand_tracks_to_predict_are_refused_before_decoding() {
    let mut scenario = proto_tracks(&base_scenario());
    scenario.tracks_to_predict = vec![
        proto::RequiredPrediction {
            track_index: 0,
            ..Default::default()
        };
        100_000
    ];
    let bytes = scenario.encode_to_vec();
    let e = quickly(2, || {
        err(jam::sources::womd::decode_scenario(
            &bytes,
            "t.tfrecord: record 0",
        ))
    });
    let msg = limit(e, "MAX_TRACKS_TO_PREDICT");
    assert!(
        msg.contains("t.tfrecord: record 0") && msg.contains("1001"),
        "{msg}"
    );

    // The same list handed over as a ScenarioInput (no proto) is refused by the builder.
    let mut input = base_scenario();
    input.tracks_to_predict = vec![0; 100_000];
    let e = quickly(2, || err(SceneBuilder::new(&input).map(|_| ())));
    limit(e, "MAX_TRACKS_TO_PREDICT");
    let e = err(jam::scene::select_pairs(&input, PairMode::Training));
    limit(e, "MAX_TRACKS_TO_PREDICT");
}

#[test]
fn pair_selection_stops_at_the_pair_limit() {
    // 1000 tracks to predict (the limit), each pairs with its 2 nearest: 2000 pairs, over
    // MAX_SCENARIO_PAIRS (256). Refused as soon as the count passes it, before any scene.
    let mut input = base_scenario();
    input.tracks = (0..1000)
        .map(|i| vehicle(i, 100.0 + 3.0 * i as f64, 50.0))
        .collect();
    input.tracks_to_predict = (0..1000).collect();
    let builder = SceneBuilder::new(&input).unwrap();
    let e = quickly(2, || err(builder.pairs(PairMode::Training)));
    let msg = limit(e, "MAX_SCENARIO_PAIRS");
    assert!(
        msg.contains("scenario hostile") && msg.contains("257"),
        "{msg}"
    );
    // Test mode yields one pair, whatever the list's length.
    assert_eq!(builder.pairs(PairMode::Test).unwrap().len(), 1);
}

#[test]
fn a_track_claiming_ten_million_states_is_refused_without_decoding_them() {
    // Scenario.tracks (field 2) holding one Track whose states (field 3) are 10^7 empty
    // ObjectStates: 20 MB on the wire, 560 MB once decoded.
    let bytes = len_field(2, &[0x1a, 0x00].repeat(10_000_000));
    let e = quickly(5, || {
        err(jam::sources::womd::decode_scenario(&bytes, "big: record 0"))
    });
    let msg = limit(e, "MAX_TRACK_STATES");
    assert!(
        msg.contains("track index 0") && msg.contains("1001"),
        "{msg}"
    );
}

/// A length-delimited field: key, varint length, payload.
fn len_field(field: u8, payload: &[u8]) -> Vec<u8> {
    let mut out = vec![(field << 3) | 2];
    let mut n = payload.len();
    while n >= 0x80 {
        out.push((n as u8) | 0x80);
        n >>= 7;
    }
    out.push(n as u8);
    out.extend_from_slice(payload);
    out
}

#[test]
fn empty_sub_messages_are_bounded_by_the_element_limit() {
    // 400 signal steps of 10 000 empty lane states each: every count within its own limit,
    // 4 million entries together (2 bytes each on the wire, 48 decoded).
    let step = [0x0a, 0x00].repeat(10_000);
    let bytes = len_field(7, &step).repeat(400);
    let e = quickly(5, || {
        err(jam::sources::womd::decode_scenario(
            &bytes,
            "signals: record 0",
        ))
    });
    limit(e, "MAX_SCENARIO_ELEMENTS");
}

#[test]
fn a_polyline_over_the_point_limit_is_refused() {
    let long = 200_000;
    let mut input = base_scenario();
    input.lanes = vec![straight_lane(1, 50.0, long)];
    let e = quickly(2, || err(SceneBuilder::new(&input).map(|_| ())));
    let msg = limit(e, "MAX_POLYLINE_POINTS");
    assert!(msg.contains("lane 1") && msg.contains("200000"), "{msg}");

    // The same on the wire: a road line of 200 000 points.
    let mut scenario = proto_tracks(&base_scenario());
    scenario.map_features = vec![proto::MapFeature {
        id: 5,
        feature_data: Some(proto::FeatureData::RoadLine(proto::RoadLine {
            r#type: 1,
            polyline: vec![proto::MapPoint::default(); long],
        })),
    }];
    let bytes = scenario.encode_to_vec();
    let e = quickly(2, || {
        err(jam::sources::womd::decode_scenario(
            &bytes,
            "line: record 0",
        ))
    });
    let msg = limit(e, "MAX_POLYLINE_POINTS");
    assert!(msg.contains("map feature index 0"), "{msg}");
}

// ---- TFRecord framing ----

fn header(len: u64) -> Vec<u8> {
    let len = len.to_le_bytes();
    let mut out = len.to_vec();
    out.extend_from_slice(&masked_crc32c(&len).to_le_bytes());
    out
}

fn good_record() -> Vec<u8> {
    encode_record(&proto_tracks(&base_scenario()).encode_to_vec())
}

#[test]
fn a_bad_data_checksum_skips_that_record_and_reading_goes_on() {
    let good = good_record();
    let mut bad = good.clone();
    bad[100] ^= 0x01; // inside the data: the length and its checksum are intact
    let file = [bad.clone(), good.clone()].concat();
    let records: Vec<_> = TfRecordReader::new(Cursor::new(file.clone()), "crc.tfrecord").collect();
    assert_eq!(records.len(), 2);
    let msg = error_of(&records[0]).to_string();
    assert!(
        msg.contains("crc.tfrecord")
            && msg.contains("record 0 at byte offset 0")
            && msg.contains("data checksum mismatch")
            && msg.contains("skipped"),
        "{msg}"
    );
    assert_eq!(records[1].as_ref().unwrap().len() + 16, good.len());

    // The same through the scenario reader, with the corrupted record second: its offset is
    // the first record's length.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("crc.tfrecord");
    std::fs::write(&path, [good.clone(), bad, good.clone()].concat()).unwrap();
    let all: Vec<_> = jam::sources::womd::read_scenarios(&path).unwrap().collect();
    assert_eq!(all.len(), 3);
    assert_eq!(all[0].as_ref().unwrap().scenario_id, "hostile");
    let msg = error_of(&all[1]).to_string();
    let offset = format!("record 1 at byte offset {}", good.len());
    assert!(msg.contains(&offset), "{msg}");
    assert_eq!(all[2].as_ref().unwrap().scenario_id, "hostile");
}

#[test]
fn a_record_over_the_length_limit_is_skipped_without_reading_it_into_memory() {
    let len = jam::limits::MAX_TFRECORD_RECORD_BYTES + 1;
    // The oversized record's data and checksum are zeros streamed from `repeat`, never held.
    let stream = Cursor::new(header(len))
        .chain(std::io::repeat(0).take(len + 4))
        .chain(Cursor::new(good_record()));
    let records: Vec<_> = quickly(5, || TfRecordReader::new(stream, "big.tfrecord").collect());
    assert_eq!(records.len(), 2);
    let msg = limit(error_of(&records[0]), "MAX_TFRECORD_RECORD_BYTES");
    assert!(msg.contains("big.tfrecord: TFRecord record 0"), "{msg}");
    assert!(records[1].is_ok());

    // A 1.2 GB claim in a small file: refused at once, naming the limit; the file ends there.
    let claim = [header(1_200_000_000), vec![0; 100]].concat();
    let records: Vec<_> = TfRecordReader::new(Cursor::new(claim), "claim.tfrecord").collect();
    assert_eq!(records.len(), 1);
    let msg = limit(error_of(&records[0]), "MAX_TFRECORD_RECORD_BYTES");
    assert!(msg.contains("1200000000"), "{msg}");
}

// ---- Bounded searches ----

/// A lane of one point at `(x, y)`.
fn dot(id: i64, x: f64, y: f64, exits: Vec<i64>) -> Lane {
    Lane {
        id,
        lane_type: 2,
        polyline: vec![MapPoint { x, y, z: 0.0 }],
        exit_lanes: exits,
        ..Lane::default()
    }
}

#[test]
fn an_exploding_lane_graph_is_refused_by_the_search_budget() {
    // A root lane under agent 0, then 400 layers of two one-point lanes, each exiting to both
    // lanes of the next layer: 2^300 paths before one holds 300 points.
    let mut input = base_scenario();
    let layer = |l: i64| vec![10 + 2 * l, 11 + 2 * l];
    input.lanes = vec![dot(1, 100.0, 50.0, layer(0))];
    for l in 0..400 {
        for k in 0..2 {
            let exits = if l < 399 { layer(l + 1) } else { Vec::new() };
            input.lanes.push(dot(
                10 + 2 * l + k,
                1000.0 + l as f64,
                1000.0 + k as f64,
                exits,
            ));
        }
    }
    let builder = SceneBuilder::new(&input).unwrap();
    let pair = builder.pairs(PairMode::Test).unwrap()[0];
    let e = quickly(5, || err(builder.build(pair, PairMode::Test)));
    let msg = limit(e, "MAX_LANE_SEARCH_WORK");
    assert!(msg.contains("lane graph search from lane"), "{msg}");

    // A cycle of empty lanes: refused at the depth limit (the reference's RecursionError).
    let mut input = base_scenario();
    let empty = Lane {
        id: 2,
        exit_lanes: vec![2],
        ..Lane::default()
    };
    input.lanes = vec![dot(1, 100.0, 50.0, vec![2]), empty];
    let builder = SceneBuilder::new(&input).unwrap();
    let e = quickly(5, || err(builder.build(pair, PairMode::Test)));
    limit(e, "MAX_LANE_SEARCH_DEPTH");
}

/// A lane with a left boundary over all its points.
fn bounded_lane(lane: Vec<MapPoint>, road: i64) -> Lane {
    Lane {
        id: 1,
        lane_type: 2,
        left_boundaries: vec![Boundary {
            lane_start_index: 0,
            lane_end_index: lane.len() as i64 - 1,
            boundary_feature_id: road,
            boundary_type: 2,
        }],
        polyline: lane,
        ..Lane::default()
    }
}

#[test]
fn a_long_lane_beside_a_long_boundary_is_matched_exactly_and_fast() {
    // Lane points at x = 0.5 i, boundary points 3 m beside them at x = 0.5 j + 0.25: lane point
    // i ≥ 1 is equally far (exactly, in binary) from boundary points i - 1 and i, and the
    // brute force's first minimum is i - 1; lane point 0 is nearest to boundary point 0.
    let n = 100_000;
    let point = |x: f64, y: f64| MapPoint { x, y, z: 0.0 };
    let mut input = base_scenario();
    input.lanes = vec![bounded_lane(
        (0..n).map(|i| point(0.5 * i as f64, 0.0)).collect(),
        5,
    )];
    input.road_lines = vec![RoadLine {
        id: 5,
        line_type: 2,
        polyline: (0..n).map(|j| point(0.5 * j as f64 + 0.25, 3.0)).collect(),
    }];
    let map = quickly(5, || MapIndex::new(&input).unwrap());
    for (i, row) in map.lanes[0].rows.iter().enumerate() {
        let j = i.saturating_sub(1);
        assert_eq!(row[3], (0.5 * j as f64 + 0.25) as f32, "lane point {i}");
        assert_eq!(row[4], 3.0, "lane point {i}");
        assert_eq!(row[11], 2.0, "lane point {i}");
    }
}

#[test]
fn boundary_matching_that_cannot_prune_is_refused_by_its_budget() {
    // 10 000 lane points at the centre of a 100 000-point circular boundary: every boundary
    // point is about equally far, so each search visits them all (10^9 distances in all).
    let mut input = base_scenario();
    let centre = vec![MapPoint::default(); 10_000];
    input.lanes.push(bounded_lane(centre, 5));
    input.lanes[1].id = 2;
    input.road_lines = vec![RoadLine {
        id: 5,
        line_type: 2,
        polyline: (0..100_000)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 100_000.0;
                MapPoint {
                    x: 10.0 * a.cos(),
                    y: 10.0 * a.sin(),
                    z: 0.0,
                }
            })
            .collect(),
    }];
    let e = quickly(10, || err(MapIndex::new(&input).map(|_| ())));
    let msg = limit(e, "MAX_BOUNDARY_MATCH_WORK");
    assert!(msg.contains("scenario hostile: lane 2"), "{msg}");
    let e = err(SceneBuilder::new(&input).map(|_| ()));
    limit(e, "MAX_BOUNDARY_MATCH_WORK");
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn boundary_matching_on_the_shared_maps_equals_the_brute_force() {
    for file in [
        "womd/womd_scenario_input.tfrecord",
        "womd/motion_data_one_scenario.tfrecord",
    ] {
        let Some(path) = common::fixture(file) else {
            return;
        };
        let input = jam::sources::womd::read_scenarios(path)
            .unwrap()
            .next()
            .unwrap()
            .unwrap();
        let map = MapIndex::new(&input).unwrap();
        // Road lines, then road edges overriding a line with the same id, as the builder.
        let mut roads = std::collections::HashMap::new();
        for (id, polyline) in input
            .road_lines
            .iter()
            .map(|r| (r.id, &r.polyline))
            .chain(input.road_edges.iter().map(|r| (r.id, &r.polyline)))
        {
            roads.insert(id, polyline);
        }
        // The definition: numpy's argmin of the Euclidean distances (first minimum).
        let brute = |p: &MapPoint, line: &[MapPoint]| {
            let d = |q: &MapPoint| ((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y)).sqrt();
            let mut best = 0;
            for (i, q) in line.iter().enumerate() {
                if d(q) < d(&line[best]) {
                    best = i;
                }
            }
            line[best]
        };
        let mut checked = 0;
        for indexed in &map.lanes {
            let lane = input.lanes.iter().rfind(|l| l.id == indexed.id).unwrap();
            for (k, row) in indexed.rows.iter().enumerate() {
                for (side, col) in [(&lane.left_boundaries, 3), (&lane.right_boundaries, 6)] {
                    let last = side.iter().rfind(|b| {
                        b.lane_start_index <= k as i64
                            && k as i64 <= b.lane_end_index
                            && roads
                                .get(&b.boundary_feature_id)
                                .is_some_and(|r| !r.is_empty())
                    });
                    let Some(b) = last else { continue };
                    let q = brute(&lane.polyline[k], roads[&b.boundary_feature_id]);
                    assert_eq!(
                        [row[col], row[col + 1]],
                        [q.x as f32, q.y as f32],
                        "{file}: lane {} point {k}",
                        lane.id
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000, "{file}: only {checked} boundary points");
    }
}

// ---- Silent wrongness ----

#[test]
fn repeated_track_ids_are_an_error_naming_the_id() {
    let mut input = base_scenario();
    input.tracks[2].id = 7;
    for result in [
        SceneBuilder::new(&input).map(|_| ()),
        jam::scene::select_pairs(&input, PairMode::Test).map(|_| ()),
    ] {
        let msg = err(result).to_string();
        assert!(
            msg.contains("scenario hostile")
                && msg.contains("track id 7")
                && msg.contains("indices 0 and 2"),
            "{msg}"
        );
    }
}

#[test]
fn a_neighbour_with_nan_coordinates_is_left_out_with_a_warning() {
    let clean = base_scenario();
    let builder = SceneBuilder::new(&clean).unwrap();
    let pair = builder.pairs(PairMode::Test).unwrap()[0];
    let with_neighbour = builder.build(pair, PairMode::Test).unwrap();
    // Track 9 is the one neighbour: its current row is in slot 0.
    assert_ne!(with_neighbour.neighbors[10 * 9], 0.0);
    assert!(clean.warnings().is_empty());

    let mut input = base_scenario();
    input.tracks[2].states[10].x = f64::NAN;
    input.tracks[2].states[3].vy = f32::INFINITY;
    let warnings = input.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("track id 9")
            && warnings[0].contains("2 of 91 states")
            && warnings[0].contains("first at step 3")
            && warnings[0].contains("treated as invalid"),
        "{warnings:?}"
    );
    let builder = SceneBuilder::new(&input).unwrap();
    let arrays = builder.build(pair, PairMode::Test).unwrap();
    // Invalid at the current step, so not a neighbour; the slot is padding, nothing is NaN.
    assert!(arrays.neighbors.iter().all(|&v| v == 0.0));
    assert_eq!(arrays.ego, with_neighbour.ego);
    arrays.to_scene().unwrap();

    // A target agent with a non-finite current state has no valid current state.
    let mut input = base_scenario();
    input.tracks[1].states[10].heading = f32::NAN;
    let builder = SceneBuilder::new(&input).unwrap();
    let msg = err(builder.build(pair, PairMode::Test)).to_string();
    assert!(msg.contains("no valid state"), "{msg}");
}

#[test]
fn a_map_feature_with_a_nan_point_is_left_out_with_a_warning() {
    let mut input = base_scenario();
    input.lanes.push(straight_lane(2, 52.0, 301));
    input.lanes[0].polyline[150].y = f64::NAN;
    let warnings = input.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("lane 1") && warnings[0].contains("left out"),
        "{warnings:?}"
    );
    let builder = SceneBuilder::new(&input).unwrap();
    let pair = builder.pairs(PairMode::Test).unwrap()[0];
    let arrays = builder.build(pair, PairMode::Test).unwrap();
    // Only lane 2 (y = 52) is left for agent 0 (track 1, at y = 51 heading +x): every lane
    // point written for it is 1 m to its left.
    let rows: Vec<&[f32]> = arrays.map_lanes[..6 * 300 * 17]
        .chunks_exact(17)
        .filter(|r| r[0] != 0.0)
        .collect();
    assert!(!rows.is_empty());
    assert!(rows.iter().all(|r| r[1] == 1.0), "a lane-1 point was used");
    arrays.to_scene().unwrap();
}

// ---- What the commands report ----

/// A file of three records: a corrupted copy of scenario `hostile` (bad data checksum), the
/// intact `hostile`, and `nan`, whose neighbour (track 9) has a NaN position at step 10.
fn write_reported_file(dir: &std::path::Path) -> std::path::PathBuf {
    let good = good_record();
    let mut bad = good.clone();
    bad[200] ^= 0x10;
    let mut nan = base_scenario();
    nan.scenario_id = "nan".into();
    nan.tracks[2].states[10].x = f64::NAN;
    let nan = encode_record(&proto_tracks(&nan).encode_to_vec());
    let path = dir.join("reported.tfrecord");
    std::fs::write(&path, [bad, good, nan].concat()).unwrap();
    path
}

fn jam_cli(args: &[&std::ffi::OsStr]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_jam"))
        .args(args)
        .output()
        .expect("run jam");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.success(), text(&out.stdout), text(&out.stderr))
}

#[test]
fn eval_lists_the_skipped_record_and_the_warning_and_scores_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_reported_file(dir.path());
    let (ok, stdout, stderr) = jam_cli(&["eval".as_ref(), path.as_ref(), "--json".as_ref()]);
    // A record could not be read, so the command fails, after reporting what it scored.
    assert!(!ok, "{stderr}");
    let report: serde_json::Value = serde_json::from_str(&stdout).expect("JSON report");
    assert_eq!(report["counts"]["records"], 2, "{stdout}");
    assert_eq!(report["counts"]["pairs_scored"], 2, "{stdout}");
    let skipped = report["skipped"].as_array().unwrap();
    assert_eq!(skipped.len(), 2, "{stdout}");
    assert_eq!(skipped[0]["stage"], "read");
    assert_eq!(skipped[0]["record"], 0);
    let error = skipped[0]["error"].as_str().unwrap();
    assert!(
        error.contains("byte offset 0") && error.contains("data checksum mismatch"),
        "{error}"
    );
    assert_eq!(skipped[1]["stage"], "warning");
    assert_eq!(skipped[1]["record"], 2);
    assert_eq!(skipped[1]["scenario_id"], "nan");
    assert!(skipped[1]["error"].as_str().unwrap().contains("track id 9"));
    assert!(
        stderr.contains("skipped: ") && stderr.contains("warning: "),
        "{stderr}"
    );
}

#[test]
fn preprocess_and_predict_warn_and_go_on() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_reported_file(dir.path());
    let out = dir.path().join("npz");
    let (ok, _, stderr) = jam_cli(&[
        "preprocess".as_ref(),
        path.as_ref(),
        "--out".as_ref(),
        out.as_ref(),
        "--test-mode".as_ref(),
    ]);
    assert!(!ok, "the skipped record is a failure: {stderr}");
    assert!(
        stderr.contains("error: ") && stderr.contains("record 0 at byte offset 0"),
        "{stderr}"
    );
    let warning = stderr
        .lines()
        .find(|l| l.starts_with("warning: "))
        .unwrap_or_else(|| panic!("no warning: {stderr}"));
    assert!(warning.contains("scenario nan: track id 9"), "{warning}");
    let written = std::fs::read_dir(&out).unwrap().count();
    assert_eq!(written, 2, "{stderr}");

    let preds = dir.path().join("preds.json");
    let (ok, _, stderr) = jam_cli(&[
        "predict".as_ref(),
        "--scenario".as_ref(),
        path.as_ref(),
        "--test-mode".as_ref(),
        "--out".as_ref(),
        preds.as_ref(),
    ]);
    assert!(!ok, "{stderr}");
    let file: jam::sinks::predictions::PredictionFile =
        serde_json::from_str(&std::fs::read_to_string(&preds).unwrap()).unwrap();
    assert_eq!(file.predictions.len(), 2);
    assert_eq!(file.errors.len(), 1);
    assert!(file.errors[0].error.contains("data checksum mismatch"));
    assert_eq!(file.warnings.len(), 1);
    assert!(file.warnings[0].contains("track id 9"));
    assert!(stderr.contains("warning: scenario nan"), "{stderr}");

    let pictures = dir.path().join("png");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_jam"))
        .args(["render", "--scenario"])
        .arg(&path)
        .args(["--test-mode", "--no-predict", "--out"])
        .arg(&pictures)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("warning: scenario nan"), "{stderr}");
    assert_eq!(std::fs::read_dir(&pictures).unwrap().count(), 2, "{stderr}");
}
