//! The 10 Hz loop (`jam::session`): frame-by-frame replays give, at every step, the scenes and
//! network outputs of the batch path (`SceneBuilder` on the scenario cut to that step's
//! window), also when the input is messy; the deadline and the fallbacks; the pair rule.
//!
//! The batch path is the reference here: its scenes are checked against the reference
//! preprocessing's files by `womd_golden`, and its network against the reference model by the
//! golden tests.

use crate::common;

use jam::scene::input::{
    Boundary, Crosswalk, Lane, MapPoint, RoadLine, ScenarioInput, Track, TrackState, TrafficSignal,
    object_type,
};
use jam::scene::{HdMap, PairMode, SceneBuilder};
use jam::session::{
    AroundPolicy, FallbackReason, Frame, PairOutcome, Session, SessionOptions, constant_velocity,
    scenario_frames,
};
use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};
use jam::sources::map::{MapFile, MapFormat, MapOptions};
use jam::sources::sumo::SumoMap;
use jam::{Predictor, Scene};
use std::sync::{Arc, OnceLock};
use std::time::Duration;

fn predictor() -> Arc<Predictor> {
    static P: OnceLock<Arc<Predictor>> = OnceLock::new();
    P.get_or_init(|| {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/weights/jam_paper_f16.safetensors"
        );
        Arc::new(Predictor::load(path, &candle_core::Device::Cpu).unwrap())
    })
    .clone()
}

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn assert_scenes_equal(a: &Scene, b: &Scene, what: &str) {
    let (a, b) = (a.arrays(), b.arrays());
    assert_eq!(bits(&a.ego_state), bits(&b.ego_state), "{what}: ego_state");
    assert_eq!(
        bits(&a.neighbors_state),
        bits(&b.neighbors_state),
        "{what}: neighbors_state"
    );
    assert_eq!(bits(&a.map_lanes), bits(&b.map_lanes), "{what}: map_lanes");
    assert_eq!(
        bits(&a.map_crosswalks),
        bits(&b.map_crosswalks),
        "{what}: map_crosswalks"
    );
}

/// The scenario cut to the 11-step window ending at `step` (current index 10), as the batch
/// path sees the world at that step; the future is dropped.
fn window(input: &ScenarioInput, step: usize) -> ScenarioInput {
    let first = step - 10;
    let mut out = input.clone();
    for t in &mut out.tracks {
        t.states = (first..=step)
            .map(|s| t.states.get(s).copied().unwrap_or_default())
            .collect();
    }
    out.traffic_signals = (first..=step)
        .map(|s| input.traffic_signals.get(s).cloned().unwrap_or_default())
        .collect();
    out.current_time_index = 10;
    out
}

/// Track id pairs of the scenario's pairs in `mode`.
fn id_pairs(input: &ScenarioInput, mode: PairMode) -> Vec<(i64, i64)> {
    SceneBuilder::new(input)
        .unwrap()
        .pairs(mode)
        .unwrap()
        .into_iter()
        .map(|p| (input.tracks[p.agents[0]].id, input.tracks[p.agents[1]].id))
        .collect()
}

/// The batch path's scenes for `pairs` (by track id) on `input` (current index 10), each or
/// its error.
fn batch_results(input: &ScenarioInput, pairs: &[(i64, i64)]) -> Vec<jam::Result<Scene>> {
    let builder = SceneBuilder::new(input).unwrap();
    let index = |id: i64| input.tracks.iter().position(|t| t.id == id).unwrap();
    pairs
        .iter()
        .map(|&(a, b)| {
            let pair = jam::AgentPair {
                agents: [index(a), index(b)],
                interest: false,
            };
            builder.scene(pair, PairMode::Test)
        })
        .collect()
}

/// Feeds `frames` and, at each step in `check_at`,
/// compares the session's scenes for `pairs` with the batch path's on `truth` cut to the
/// window; with `network`, also the raw outputs bit for bit (same batch).
fn replay_and_compare(
    map: &HdMap,
    truth: &ScenarioInput,
    frames: &[(usize, Frame)],
    pairs: &[(i64, i64)],
    check_at: &[usize],
    network: bool,
) {
    let mut session = Session::new(predictor(), map, SessionOptions::default()).unwrap();
    for (step, frame) in frames {
        session
            .observe(frame)
            .unwrap_or_else(|e| panic!("step {step}: {e}"));
        if !check_at.contains(step) {
            continue;
        }
        compare_now(
            &mut session,
            &window(truth, *step),
            pairs,
            network,
            &format!("step {step}"),
        );
    }
}

/// Compares the session's scenes for `pairs` now with the batch path's on `truth` (current
/// index 10): the same pairs built, bit for bit, and the same pairs refused; with `network`,
/// the raw outputs of the built pairs bit for bit (same batch).
fn compare_now(
    session: &mut Session,
    truth: &ScenarioInput,
    pairs: &[(i64, i64)],
    network: bool,
    step: &str,
) {
    let expected = batch_results(truth, pairs);
    let got = session.scenes(pairs).unwrap();
    let mut built = 0;
    for ((pair, e), g) in pairs.iter().zip(&expected).zip(got) {
        let what = format!("{step}, pair {pair:?}");
        match (e, g) {
            (Ok(e), Ok(g)) => {
                assert_scenes_equal(&g, e, &what);
                built += 1;
            }
            (Err(_), Err(_)) => {}
            (e, g) => panic!("{what}: batch {:?}, session {:?}", e.is_ok(), g.is_ok()),
        }
    }
    assert!(built > 0, "{step}: no pair could be built");
    if network {
        let (ok, expected): (Vec<(i64, i64)>, Vec<Scene>) = pairs
            .iter()
            .zip(expected)
            .filter_map(|(p, e)| Some((*p, e.ok()?)))
            .unzip();
        let out = session.predict(&ok).unwrap();
        let batch = predictor().predict_batch(&expected).unwrap();
        for ((pair, r), b) in ok.iter().zip(&out.pairs).zip(&batch) {
            let m = r
                .modes()
                .unwrap_or_else(|| panic!("{pair:?} fell back: {:?}", r.fallback()));
            assert_eq!(m.raw, b.raw, "{step}, pair {pair:?}: raw outputs");
        }
    }
}

// ---- A synthetic scenario: a crossroads with signals, a crosswalk and 24 moving agents.

fn point(x: f64, y: f64) -> MapPoint {
    MapPoint { x, y, z: 0.0 }
}

fn line(from: (f64, f64), to: (f64, f64), n: usize) -> Vec<MapPoint> {
    (0..n)
        .map(|k| {
            let t = k as f64 / (n - 1) as f64;
            point(from.0 + (to.0 - from.0) * t, from.1 + (to.1 - from.1) * t)
        })
        .collect()
}

/// 4 approach lanes into a junction and 4 exits, each with a boundary road line; a crosswalk;
/// 24 agents (vehicles, pedestrians, cyclists) with 91 states, some missing; signals.
fn synthetic() -> ScenarioInput {
    let mut lanes = Vec::new();
    let mut road_lines = Vec::new();
    let dirs = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)];
    for (d, &(dx, dy)) in dirs.iter().enumerate() {
        let (nx, ny) = (-dy, dx); // left normal
        let id_in = 100 + d as i64;
        let id_out = 200 + d as i64;
        let off = -2.0; // drive on the right
        let start = (-120.0 * dx + off * nx, -120.0 * dy + off * ny);
        let stop = (-8.0 * dx + off * nx, -8.0 * dy + off * ny);
        let far = (120.0 * dx + off * nx, 120.0 * dy + off * ny);
        let exit_start = (8.0 * dx + off * nx, 8.0 * dy + off * ny);
        let rl = 300 + d as i64;
        road_lines.push(RoadLine {
            id: rl,
            line_type: 2,
            polyline: line(
                (-120.0 * dx - 4.0 * nx, -120.0 * dy - 4.0 * ny),
                (120.0 * dx - 4.0 * nx, 120.0 * dy - 4.0 * ny),
                480,
            ),
        });
        let boundary = |n: usize| {
            vec![Boundary {
                lane_start_index: 0,
                lane_end_index: n as i64 - 1,
                boundary_feature_id: rl,
                boundary_type: 0,
            }]
        };
        lanes.push(Lane {
            id: id_in,
            lane_type: 2,
            speed_limit_mph: 25.0,
            polyline: line(start, stop, 225),
            exit_lanes: vec![id_out, 200 + ((d + 1) % 4) as i64],
            right_boundaries: boundary(225),
            ..Lane::default()
        });
        lanes.push(Lane {
            id: id_out,
            lane_type: 2,
            speed_limit_mph: 25.0,
            polyline: line(exit_start, far, 225),
            entry_lanes: vec![id_in],
            right_boundaries: boundary(225),
            ..Lane::default()
        });
    }
    let crosswalks = vec![Crosswalk {
        id: 400,
        polygon: vec![
            point(10.0, -6.0),
            point(14.0, -6.0),
            point(14.0, 6.0),
            point(10.0, 6.0),
        ],
    }];
    let mut tracks = Vec::new();
    for i in 0..24 {
        let d = i % 4;
        let (dx, dy) = dirs[d];
        let (nx, ny) = (-dy, dx);
        let kind = [
            object_type::VEHICLE,
            object_type::VEHICLE,
            object_type::PEDESTRIAN,
            object_type::CYCLIST,
        ][i % 4];
        let speed: f64 = [9.0, 7.5, 1.4, 4.0][i % 4];
        let s0 = -70.0 + 11.0 * (i / 4) as f64 + 0.37 * i as f64;
        let states = (0..91)
            .map(|t| {
                let s = s0 + speed * 0.1 * t as f64;
                let lat = -2.0 + 0.05 * (i as f64) * ((t as f64) * 0.07).sin();
                TrackState {
                    x: s * dx + lat * nx,
                    y: s * dy + lat * ny,
                    z: 0.0,
                    heading: dy.atan2(dx) as f32,
                    vx: (speed * dx) as f32,
                    vy: (speed * dy) as f32,
                    length: 4.5,
                    width: 2.0,
                    height: 1.6,
                    // A few gaps, and two agents that appear late or leave early.
                    valid: !(i % 5 == 1 && t % 4 == 2 || i == 7 && t < 6 || i == 11 && t > 8),
                }
            })
            .map(|s| if s.valid { s } else { TrackState::default() })
            .collect();
        tracks.push(Track {
            id: 1000 + i as i64,
            object_type: kind,
            states,
        });
    }
    let traffic_signals = (0..91)
        .map(|t| {
            vec![
                TrafficSignal {
                    lane: 100,
                    state: if t < 40 { 6 } else { 4 },
                    stop_point: point(-8.0, -2.0),
                },
                TrafficSignal {
                    lane: 101,
                    state: if t < 40 { 4 } else { 6 },
                    stop_point: point(2.0, -8.0),
                },
            ]
        })
        .collect();
    ScenarioInput {
        scenario_id: "synthetic".into(),
        current_time_index: 10,
        tracks,
        lanes,
        road_lines,
        crosswalks,
        traffic_signals,
        tracks_to_predict: vec![0, 1, 4, 5],
        ..ScenarioInput::default()
    }
}

fn numbered(frames: Vec<Frame>) -> Vec<(usize, Frame)> {
    frames.into_iter().enumerate().collect()
}

#[test]
fn replay_equals_the_batch_path_at_every_step_synthetic() {
    let input = synthetic();
    let map = HdMap::from_scenario(&input);
    let pairs = id_pairs(&input, PairMode::Training);
    assert!(pairs.len() >= 4, "{pairs:?}");
    let frames = numbered(scenario_frames(&input));
    replay_and_compare(&map, &input, &frames, &pairs, &[10, 11, 25, 47, 90], false);
    replay_and_compare(&map, &input, &frames, &pairs[..2], &[10, 47], true);
}

#[test]
fn dropped_frames_are_unobserved_steps() {
    let input = synthetic();
    let map = HdMap::from_scenario(&input);
    let pairs = id_pairs(&input, PairMode::Training);
    let dropped = [3usize, 7, 8, 15, 19];
    let frames: Vec<(usize, Frame)> = numbered(scenario_frames(&input))
        .into_iter()
        .filter(|(s, _)| !dropped.contains(s))
        .collect();
    let mut truth = input.clone();
    for t in &mut truth.tracks {
        for &s in &dropped {
            t.states[s] = TrackState::default();
        }
    }
    replay_and_compare(&map, &truth, &frames, &pairs, &[10, 11, 16, 20, 25], false);
}

#[test]
fn jittered_timestamps_within_the_tolerance_change_nothing() {
    let input = synthetic();
    let map = HdMap::from_scenario(&input);
    let pairs = id_pairs(&input, PairMode::Training);
    let jitter = [0.0, 0.019, -0.019, 0.011, -0.007, 0.015, -0.018];
    let frames: Vec<(usize, Frame)> = numbered(scenario_frames(&input))
        .into_iter()
        .map(|(s, mut f)| {
            f.time = 100.0 + s as f64 * 0.1 + jitter[s % jitter.len()];
            (s, f)
        })
        .collect();
    replay_and_compare(&map, &input, &frames, &pairs, &[10, 30], false);
}

#[test]
fn agents_appearing_and_leaving() {
    let input = synthetic();
    let map = HdMap::from_scenario(&input);
    let pairs = id_pairs(&input, PairMode::Training);
    // Agents 1012..1019 appear only from step 13 on; 1020..1023 leave after step 14 (and are
    // dropped once unobserved for the whole window).
    let mut truth = input.clone();
    for t in &mut truth.tracks {
        for (s, st) in t.states.iter_mut().enumerate() {
            if (1012..1020).contains(&t.id) && s < 13 || (1020..1024).contains(&t.id) && s > 14 {
                *st = TrackState::default();
            }
        }
    }
    let frames = numbered(scenario_frames(&truth));
    replay_and_compare(
        &map,
        &truth,
        &frames,
        &pairs,
        &[10, 13, 14, 20, 24, 25, 26],
        false,
    );
    // The leavers are gone once the window no longer holds them (last seen at 14: held
    // through step 24, dropped at 25).
    let mut session = Session::new(predictor(), &map, SessionOptions::default()).unwrap();
    for (s, f) in &frames {
        let report = session.observe(f).unwrap();
        let held = |id: i64| session.agents().iter().any(|a| a.0 == id);
        if *s == 24 {
            assert!(held(1020));
        }
        if *s == 25 {
            assert!(!held(1020) && report.dropped >= 1, "step 25: {report:?}");
        }
    }
}

#[test]
fn a_frame_out_of_order_is_refused_and_the_next_good_one_accepted() {
    let input = synthetic();
    let map = HdMap::from_scenario(&input);
    let pairs = id_pairs(&input, PairMode::Training);
    let frames = scenario_frames(&input);
    let mut session = Session::new(predictor(), &map, SessionOptions::default()).unwrap();
    for f in &frames[..=6] {
        session.observe(f).unwrap();
    }
    let before = (session.agents(), session.now());
    for bad in [&frames[4], &frames[6]] {
        let e = session.observe(bad).unwrap_err().to_string();
        assert!(e.contains("not after the previous frame"), "{e}");
        assert_eq!(
            (session.agents(), session.now()),
            before,
            "state changed by a refused frame"
        );
    }
    // Between steps: off the grid.
    let mut off = frames[7].clone();
    off.time -= 0.05;
    let e = session.observe(&off).unwrap_err().to_string();
    assert!(e.contains("off the 10 Hz grid"), "{e}");
    assert_eq!((session.agents(), session.now()), before);
    for f in &frames[7..=10] {
        session.observe(f).unwrap();
    }
    compare_now(
        &mut session,
        &window(&input, 10),
        &pairs,
        false,
        "after the refused frames",
    );
}

#[test]
fn bad_frames_are_named_errors_and_leave_the_session_unchanged() {
    let input = synthetic();
    let map = HdMap::from_scenario(&input);
    let pairs = id_pairs(&input, PairMode::Training);
    let frames = scenario_frames(&input);
    let mut session = Session::new(predictor(), &map, SessionOptions::default()).unwrap();
    for f in &frames[..6] {
        session.observe(f).unwrap();
    }
    let before = (session.agents(), session.now());
    let mut cases: Vec<(Frame, &str)> = Vec::new();
    let mut nan = frames[6].clone();
    nan.objects[3].vx = f32::NAN;
    cases.push((nan, "non-finite value NaN"));
    let mut inf = frames[6].clone();
    inf.objects[0].x = f64::INFINITY;
    cases.push((inf, "x: non-finite value inf"));
    let mut dup = frames[6].clone();
    dup.objects[2].id = dup.objects[1].id;
    cases.push((dup, "appears twice"));
    let mut kind = frames[6].clone();
    kind.objects[0].object_type = 9;
    cases.push((kind, "type: value 9"));
    let mut signal = frames[6].clone();
    signal.signals[0].state = 12;
    cases.push((signal, "state: value 12"));
    let mut time = frames[6].clone();
    time.time = f64::NAN;
    cases.push((time, "not finite"));
    let mut many = frames[6].clone();
    many.objects = (0..901)
        .map(|i| jam::session::Object {
            id: i,
            object_type: 1,
            ..jam::session::Object::default()
        })
        .collect();
    cases.push((many, "MAX_FRAME_OBJECTS"));
    for (frame, expected) in &cases {
        let e = session.observe(frame).unwrap_err().to_string();
        assert!(e.contains(expected), "expected «{expected}» in «{e}»");
        assert_eq!(
            (session.agents(), session.now()),
            before,
            "state changed by «{e}»"
        );
    }
    // The refused step 6 is then simply unobserved.
    for f in &frames[7..=10] {
        session.observe(f).unwrap();
    }
    let mut truth = input.clone();
    for t in &mut truth.tracks {
        t.states[6] = TrackState::default();
    }
    compare_now(
        &mut session,
        &window(&truth, 10),
        &pairs,
        true,
        "after the refused frames",
    );
}

fn session_at_step(input: &ScenarioInput, step: usize, options: SessionOptions) -> Session {
    let map = HdMap::from_scenario(input);
    let mut session = Session::new(predictor(), &map, options).unwrap();
    for f in &scenario_frames(input)[..=step] {
        session.observe(f).unwrap();
    }
    session
}

#[test]
fn a_zero_budget_gives_only_fallbacks_and_a_generous_one_none() {
    let input = synthetic();
    let pairs = id_pairs(&input, PairMode::Training);
    let zero = SessionOptions {
        deadline: Some(Duration::ZERO),
        ..SessionOptions::default()
    };
    let mut session = session_at_step(&input, 12, zero);
    let out = session.predict(&pairs).unwrap();
    assert_eq!(out.pairs.len(), pairs.len());
    for (r, p) in out.pairs.iter().zip(&pairs) {
        assert_eq!(r.track_ids, [p.0, p.1]);
        assert_eq!(r.fallback(), Some(&FallbackReason::Deadline), "{p:?}");
    }
    let generous = SessionOptions {
        deadline: Some(Duration::from_secs(600)),
        ..SessionOptions::default()
    };
    let mut session = session_at_step(&input, 12, generous);
    let out = session.predict(&pairs).unwrap();
    assert!(
        out.pairs.iter().all(|r| r.fallback().is_none()),
        "{:?}",
        out.pairs.iter().map(|r| r.fallback()).collect::<Vec<_>>()
    );
    assert!(session.pair_cost().is_some());
}

#[test]
fn a_fallback_is_the_constant_velocity_extrapolation() {
    let input = synthetic();
    let zero = SessionOptions {
        deadline: Some(Duration::ZERO),
        ..SessionOptions::default()
    };
    let mut session = session_at_step(&input, 12, zero);
    let out = session.predict(&[(1000, 1001)]).unwrap();
    let PairOutcome::Fallback { agents, .. } = &out.pairs[0].outcome else {
        panic!("expected a fallback");
    };
    // Track 1000 at step 12: by construction s = -70 + 9·1.2 along +x, lateral -2 + 0, v (9, 0).
    let s = &input.tracks[0].states[12];
    let x0 = -70.0 + 9.0 * 0.1 * 12.0;
    assert!((s.x - x0).abs() < 1e-9);
    for (k, p) in agents[0].iter().enumerate() {
        let t = 0.1 * (k + 1) as f64;
        assert!(
            (p.x as f64 - (x0 + 9.0 * t)).abs() < 1e-4,
            "step {k}: {}",
            p.x
        );
        assert!((p.y as f64 - s.y).abs() < 1e-5);
        assert_eq!(p.speed, 9.0);
    }
    assert_eq!(agents[0], constant_velocity(s, 0.0, 80));
}

#[test]
fn agents_without_a_current_state_or_history_fall_back_with_the_reason() {
    let input = synthetic();
    // Track 1011 leaves after step 8; at step 12 it is held but not observed now.
    let mut session = session_at_step(&input, 12, SessionOptions::default());
    let out = session.predict(&[(1000, 1011)]).unwrap();
    assert_eq!(
        out.pairs[0].fallback(),
        Some(&FallbackReason::NoCurrentState { track_id: 1011 })
    );
    // Its fallback starts from its last observation (step 8), 0.4 s before now.
    let PairOutcome::Fallback { agents, .. } = &out.pairs[0].outcome else {
        unreachable!()
    };
    assert_eq!(
        agents[1],
        constant_velocity(&input.tracks[11].states[8], 0.4, 80)
    );
    // Track 1007 appears at step 6: at step 6 it has one observed step, fewer than 2.
    let mut session = session_at_step(&input, 6, SessionOptions::default());
    let out = session.predict(&[(1007, 1000)]).unwrap();
    assert_eq!(
        out.pairs[0].fallback(),
        Some(&FallbackReason::ShortHistory {
            track_id: 1007,
            observed_steps: 1
        })
    );
    // Unknown ids and a pair of one agent are errors.
    assert!(
        session
            .predict(&[(1000, 5)])
            .unwrap_err()
            .to_string()
            .contains("not held")
    );
    assert!(
        session
            .predict(&[(1000, 1000)])
            .unwrap_err()
            .to_string()
            .contains("itself")
    );
}

#[test]
fn predict_around_ranks_by_closest_approach() {
    let input = synthetic();
    let session = session_at_step(&input, 10, SessionOptions::default());
    let policy = AroundPolicy {
        k: 3,
        ..AroundPolicy::default()
    };
    let pairs = session.pairs_around(1000, &policy).unwrap();
    assert_eq!(pairs.len(), 3);
    assert!(pairs.iter().all(|p| p.0 == 1000));
    // Independently: every candidate's closest approach, sorted.
    let ego = &input.tracks[0].states[10];
    let mut expected: Vec<(f64, f64, i64)> = input.tracks[1..]
        .iter()
        .map(|t| (t.id, t.states[10]))
        .filter(|(_, s)| s.valid && (s.x - ego.x).hypot(s.y - ego.y) <= 60.0)
        .map(|(id, s)| {
            let (px, py) = (s.x - ego.x, s.y - ego.y);
            let (vx, vy) = ((s.vx - ego.vx) as f64, (s.vy - ego.vy) as f64);
            let tc = if vx * vx + vy * vy > 0.0 {
                (-(px * vx + py * vy) / (vx * vx + vy * vy)).clamp(0.0, 8.0)
            } else {
                0.0
            };
            ((px + vx * tc).hypot(py + vy * tc), px.hypot(py), id)
        })
        .collect();
    expected.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let ids: Vec<i64> = pairs.iter().map(|p| p.1).collect();
    assert_eq!(
        ids,
        expected.iter().take(3).map(|e| e.2).collect::<Vec<_>>()
    );
}

// ---- The shared WOMD scenarios.

fn womd_scenarios() -> Vec<ScenarioInput> {
    let mut out = Vec::new();
    for file in [
        "womd/womd_scenario_input.tfrecord",
        "womd/motion_data_one_scenario.tfrecord",
        "womd/womd_interactive_style.tfrecord",
    ] {
        let path = common::fixture(file).unwrap();
        for s in jam::sources::womd::read_scenarios(path).unwrap() {
            out.push(s.unwrap());
        }
    }
    out
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn womd_replay_equals_the_batch_path_bit_for_bit() {
    let scenarios = womd_scenarios();
    assert!(scenarios.len() >= 3);
    let mut compared = 0;
    for input in &scenarios {
        let map = HdMap::from_scenario(input);
        let mut pairs = id_pairs(input, PairMode::Training);
        if let Ok(test) = SceneBuilder::new(input).unwrap().pairs(PairMode::Test) {
            pairs.extend(
                test.iter()
                    .map(|p| (input.tracks[p.agents[0]].id, input.tracks[p.agents[1]].id)),
            );
        }
        pairs.dedup();
        // Only the pairs the batch path can build (both agents valid now).
        let builder = SceneBuilder::new(input).unwrap();
        pairs.retain(|&(a, b)| {
            let i = |id| input.tracks.iter().position(|t| t.id == id).unwrap();
            builder
                .build(
                    jam::AgentPair {
                        agents: [i(a), i(b)],
                        interest: false,
                    },
                    PairMode::Test,
                )
                .is_ok()
        });
        assert!(!pairs.is_empty(), "{}", input.scenario_id);
        let frames = numbered(scenario_frames(input));
        // Scenes at the current step and later ones; the network at step 10 (one map for the
        // whole replay).
        let steps: Vec<usize> = [10, 40, 90]
            .into_iter()
            .filter(|&s| s < frames.len())
            .collect();
        replay_and_compare(
            &map,
            input,
            &frames[..=steps[steps.len() - 1]],
            &pairs,
            &steps,
            false,
        );
        replay_and_compare(&map, input, &frames[..=10], &pairs, &[10], true);
        compared += pairs.len();
    }
    eprintln!(
        "womd replay: {compared} pairs over {} scenarios equal bit for bit",
        scenarios.len()
    );
}

#[test]
fn a_session_map_is_checked_against_the_hd_map_limits() {
    let map = HdMap {
        lanes: vec![Lane {
            id: 1,
            polyline: vec![MapPoint::default(); 100_001],
            ..Lane::default()
        }],
        ..HdMap::default()
    };
    let e = Session::new(predictor(), &map, SessionOptions::default())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("MAX_POLYLINE_POINTS"), "{e}");
}

#[test]
#[cfg(feature = "cli")]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn jam_replay_at_step_10_equals_jam_predict_number_for_number() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = common::fixture("womd/womd_scenario_input.tfrecord").unwrap();
    let jam = env!("CARGO_BIN_EXE_jam");
    for test_mode in [false, true] {
        let flag: &[&str] = if test_mode { &["--test-mode"] } else { &[] };
        let replay = dir.path().join("replay.jsonl");
        let predict = dir.path().join("predict.json");
        let status = std::process::Command::new(jam)
            .arg("replay")
            .arg(&scenario)
            .args(flag)
            .args(["--last-step", "12", "--out"])
            .arg(&replay)
            .status()
            .unwrap();
        assert!(status.success());
        let status = std::process::Command::new(jam)
            .args(["predict", "--scenario"])
            .arg(&scenario)
            .args(flag)
            .arg("--out")
            .arg(&predict)
            .status()
            .unwrap();
        assert!(status.success());
        let lines: Vec<serde_json::Value> = std::fs::read_to_string(&replay)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(lines.len(), 3, "steps 10..=12");
        let first = &lines[0];
        assert_eq!(first["step"], 10);
        let predicted: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&predict).unwrap()).unwrap();
        let expected = predicted["predictions"].as_array().unwrap();
        let got = first["pairs"].as_array().unwrap();
        assert_eq!(got.len(), expected.len());
        for (g, e) in got.iter().zip(expected) {
            assert_eq!(g["track_ids"], e["track_ids"]);
            assert_eq!(g["fallback"], serde_json::Value::Null);
            assert_eq!(g["modes"], e["modes"], "pair {}", e["pair"]);
        }
    }
}

/// The session's scenes for `pairs` after the scenario's steps 0..=`step`, on `map`.
fn scenes_on(
    map: &HdMap,
    input: &ScenarioInput,
    pairs: &[(i64, i64)],
    step: usize,
) -> Vec<jam::Result<Scene>> {
    let mut session = Session::new(predictor(), map, SessionOptions::default()).unwrap();
    for f in &scenario_frames(input)[..=step] {
        session.observe(f).unwrap();
    }
    session.scenes(pairs).unwrap()
}

fn assert_same_scenes(a: &[jam::Result<Scene>], b: &[jam::Result<Scene>], what: &str) {
    assert_eq!(a.len(), b.len());
    for (i, (a, b)) in a.iter().zip(b).enumerate() {
        match (a, b) {
            (Ok(a), Ok(b)) => assert_scenes_equal(a, b, &format!("{what}, pair {i}")),
            (Err(_), Err(_)) => {}
            _ => panic!("{what}, pair {i}: built on one map only"),
        }
    }
}

#[test]
fn a_city_sized_map_of_100_tiles_gives_the_single_tiles_scenes() {
    let input = synthetic();
    let pairs = id_pairs(&input, PairMode::Training);
    let tile = HdMap::from_scenario(&input);
    let city = tile.tiled(100);
    assert_eq!(city.lanes.len(), 100 * tile.lanes.len());
    for step in [10, 50] {
        assert_same_scenes(
            &scenes_on(&tile, &input, &pairs, step),
            &scenes_on(&city, &input, &pairs, step),
            &format!("step {step}"),
        );
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn womd_on_a_city_sized_map_of_100_tiles() {
    let input = &womd_scenarios()[0];
    let pairs = id_pairs(input, PairMode::Training);
    let tile = HdMap::from_scenario(input);
    let city = tile.tiled(100);
    let start = std::time::Instant::now();
    Session::index_map(&city, "city").unwrap();
    eprintln!(
        "city map ({} lanes): indexed in {:.2} s",
        city.lanes.len(),
        start.elapsed().as_secs_f64()
    );
    assert_same_scenes(
        &scenes_on(&tile, input, &pairs, 10),
        &scenes_on(&city, input, &pairs, 10),
        "womd step 10",
    );
}

#[test]
fn a_map_larger_than_a_crop_continues_the_lanes_a_crop_cuts_off() {
    // The documented difference: on a crop, an approach lane whose exit lane lies outside the
    // crop ends there; on the whole map the lane sequence continues along the exit. Agent
    // 1000 drives on lane 100 (exits 200, 201).
    let input = synthetic();
    let pairs = [(1000, 1004)];
    let whole = HdMap::from_scenario(&input);
    let mut crop = whole.clone();
    crop.lanes.retain(|l| l.id < 200);
    let on_whole = scenes_on(&whole, &input, &pairs, 10).remove(0).unwrap();
    let on_crop = scenes_on(&crop, &input, &pairs, 10).remove(0).unwrap();
    // Agent 0's lanes: count the real (x ≠ 0) points of its 6 lane slots.
    let points = |s: &Scene| {
        s.map_lanes()[..6 * 100 * 17]
            .chunks_exact(17)
            .filter(|p| p[0] != 0.0)
            .count()
    };
    assert!(
        points(&on_whole) > points(&on_crop),
        "whole map {} points, crop {}",
        points(&on_whole),
        points(&on_crop)
    );
    // Where the crop has a lane, its first points are those of the whole map's sequence.
    assert_eq!(
        bits(&on_whole.map_lanes()[..17]),
        bits(&on_crop.map_lanes()[..17])
    );
}

#[test]
#[cfg(all(feature = "cli", feature = "render"))]
fn jam_replay_on_a_lanelet2_map_with_interaction_tracks() {
    // The INTERACTION test files: car 1 over frames 1-100, car 2 over frames 31-100 (10 Hz), so
    // both have 11 observed steps from car 2's 11th frame on: 60 frames with the pair.
    let dir = tempfile::tempdir().unwrap();
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/lanelet2");
    let out = dir.path().join("replay.jsonl");
    let html = dir.path().join("replay.html");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_jam"))
        .arg("replay")
        .arg("--lanelet2")
        .arg(format!("{data}/interaction_test_map.osm"))
        .args(["--origin", "0,0", "--tracks"])
        .arg(format!("{data}/interaction_test_vehicle_tracks_000.csv"))
        .arg("--out")
        .arg(&out)
        .arg("--html")
        .arg(&html)
        .status()
        .unwrap();
    assert!(status.success());
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let with_pairs: Vec<&serde_json::Value> = lines
        .iter()
        .filter(|l| !l["pairs"].as_array().unwrap().is_empty())
        .collect();
    assert_eq!(with_pairs.len(), 60);
    for l in &with_pairs {
        let pair = &l["pairs"][0];
        assert_eq!(pair["track_ids"], serde_json::json!([1, 2]));
        assert_eq!(pair["fallback"], serde_json::Value::Null);
        assert_eq!(pair["modes"].as_array().unwrap().len(), 6);
    }
    assert!(std::fs::metadata(&html).unwrap().len() > 1000);
}

#[test]
fn a_bad_around_policy_is_an_error_not_a_panic() {
    let input = synthetic();
    let session = session_at_step(&input, 10, SessionOptions::default());
    let d = AroundPolicy::default();
    for policy in [
        AroundPolicy {
            horizon: f64::NAN,
            ..d
        },
        AroundPolicy { horizon: -1.0, ..d },
        AroundPolicy {
            horizon: f64::INFINITY,
            ..d
        },
        AroundPolicy {
            max_distance: f64::NAN,
            ..d
        },
        AroundPolicy {
            max_distance: -1.0,
            ..d
        },
    ] {
        let e = session.pairs_around(1000, &policy).unwrap_err().to_string();
        assert!(e.contains("around policy"), "{policy:?}: {e}");
    }
    // No distance limit is a valid policy: every observed agent is a candidate.
    let all = AroundPolicy {
        k: 1000,
        max_distance: f64::INFINITY,
        ..d
    };
    let observed = input.tracks[1..]
        .iter()
        .filter(|t| t.states[10].valid)
        .count();
    assert_eq!(session.pairs_around(1000, &all).unwrap().len(), observed);
}

#[test]
fn map_files_are_read_by_extension() {
    let read = |path: &std::path::Path| MapFile::read(path, &MapOptions::default());
    let input = synthetic();
    let map = HdMap::from_scenario(&input);
    let dir = tempfile::tempdir().unwrap();
    // ScenarioInput JSON (tracks and all; only the map is read) and HdMap JSON.
    let scenario_json = dir.path().join("scenario.json");
    std::fs::write(&scenario_json, serde_json::to_string(&input).unwrap()).unwrap();
    let file = read(&scenario_json).unwrap();
    assert_eq!(file.format(), MapFormat::Json);
    assert_eq!(file.into_hd_map(), map);
    let map_json = dir.path().join("map.json");
    std::fs::write(&map_json, serde_json::to_string(&map).unwrap()).unwrap();
    assert_eq!(read(&map_json).unwrap().into_hd_map(), map);
    // Lanelet2 and SUMO: what their own readers give, warnings included.
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let osm = data.join("lanelet2/mapping_example.osm");
    let origin = Some(GeoOrigin {
        lat: 49.0,
        lon: 8.4,
    });
    let file = MapFile::read(&osm, &MapOptions { origin }).unwrap();
    let l2 = Lanelet2Map::read(&osm, origin).unwrap();
    assert_eq!(file.format(), MapFormat::Lanelet2);
    assert_eq!(file.warnings(), l2.warnings.as_slice());
    assert_eq!(file.hd_map(), &l2.map);
    assert!(!l2.map.lanes.is_empty());
    let net = data.join("sumo/jam.net.xml");
    let file = read(&net).unwrap();
    assert_eq!(file.format(), MapFormat::Sumo);
    assert_eq!(file.into_hd_map(), SumoMap::read(&net).unwrap().map);
    // An origin is a Lanelet2 option: refused for another format, not ignored.
    let origin = Some(GeoOrigin {
        lat: 49.0,
        lon: 8.4,
    });
    let e = MapFile::read(&map_json, &MapOptions { origin }).unwrap_err();
    assert!(e.to_string().contains("Lanelet2 maps (.osm) only"), "{e}");
    let e = read(&dir.path().join("map.txt")).unwrap_err().to_string();
    assert!(e.contains("a map file is"), "{e}");
    let e = read(&dir.path().join("missing.json")).unwrap_err();
    assert!(matches!(e, jam::Error::Io { .. }), "{e}");
    let broken = dir.path().join("broken.json");
    std::fs::write(&broken, "{\"lanes\": [").unwrap();
    assert!(read(&broken).is_err());
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn a_womd_tfrecord_map_is_its_first_scenarios() {
    let path = common::fixture("womd/womd_scenario_input.tfrecord").unwrap();
    let first = jam::sources::womd::read_scenarios(&path)
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let file = MapFile::read(&path, &MapOptions::default()).unwrap();
    assert_eq!(file.format(), MapFormat::Womd);
    assert_eq!(file.into_hd_map(), HdMap::from_scenario(&first));
}

/// A network failure on one batch does not lose the frame: the batch before it keeps its
/// predictions, and the failed batch's pair and the one after it fall back with the
/// inference reason. The failure is real: a far lane whose speed limit (3e38 mph, finite)
/// overflows the network's first layer to infinity, in the scenes of the one agent on it.
#[test]
fn a_network_error_keeps_the_pairs_predicted_before_it() {
    let mut input = synthetic();
    let far = 5000.0;
    input.lanes.push(Lane {
        id: 900,
        lane_type: 2,
        speed_limit_mph: 3e38,
        polyline: line((far - 30.0, far), (far + 30.0, far), 60),
        ..Lane::default()
    });
    let mut states = input.tracks[0].states.clone();
    for s in states.iter_mut() {
        *s = TrackState {
            x: far,
            y: far,
            heading: 0.0,
            vx: 0.0,
            vy: 0.0,
            length: 4.5,
            width: 2.0,
            height: 1.6,
            valid: true,
            ..TrackState::default()
        };
    }
    input.tracks.push(Track {
        id: 9999,
        object_type: object_type::VEHICLE,
        states,
    });
    let one_at_a_time = SessionOptions {
        max_batch: 1,
        ..SessionOptions::default()
    };
    let mut session = session_at_step(&input, 12, one_at_a_time);
    let pairs = [(1000, 1001), (9999, 1004), (1001, 1004)];
    let out = session.predict(&pairs).unwrap();
    assert_eq!(out.pairs.len(), 3);
    assert!(
        out.pairs[0].fallback().is_none(),
        "{:?}",
        out.pairs[0].fallback()
    );
    for r in &out.pairs[1..] {
        let Some(FallbackReason::Inference { error }) = r.fallback() else {
            panic!(
                "{:?}: expected an inference fallback, got {:?}",
                r.track_ids,
                r.fallback()
            );
        };
        assert!(error.contains("non-finite"), "{error}");
    }
    // The same pairs without the poisoned one all predict: the failure was that batch's.
    let out = session.predict(&[(1000, 1001), (1001, 1004)]).unwrap();
    assert!(out.pairs.iter().all(|r| r.fallback().is_none()));
}
