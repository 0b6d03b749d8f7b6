//! The trajectory classifier, object-type buckets and averages, accumulation and merging,
//! validation, and building a scenario from a JAM prediction.

use crate::metrics_support;

use jam::metrics::{
    EvalScenario, EvalState, MetricsAccumulator, MotionMetricsConfig, ObjectType, TrajectoryType,
    classify_track, joint_trajectory_type,
};
use jam::{AgentTrajectory, Error, JointMode, JointModes, RawOutputs, TrajectoryPoint};
use metrics_support::*;
use std::f32::consts::PI;

// ---------------------------------------------------------------- trajectory types

/// A track invalid everywhere except the current state (index 10, at the origin, heading 0,
/// speed `v0` along x) and index 90 (`end`, heading `h1`, speed `v1` along its heading).
fn two_states(end: (f64, f64), h1: f32, v0: f32, v1: f32) -> Vec<EvalState> {
    let mut states = vec![
        EvalState {
            valid: false,
            ..state(0.0, 0.0, 0.0, 0.0, 0.0)
        };
        91
    ];
    states[10] = state(0.0, 0.0, 0.0, v0, 0.0);
    states[90] = state(end.0, end.1, h1, v1 * h1.cos(), v1 * h1.sin());
    states
}

/// The same states turned by `theta` about the origin and moved by (100, −50); headings
/// wrapped to [−π, π).
fn rotated(states: &[EvalState], theta: f64) -> Vec<EvalState> {
    let (s, c) = theta.sin_cos();
    let wrap = |h: f32| (h + PI).rem_euclid(2.0 * PI) - PI;
    states
        .iter()
        .map(|st| EvalState {
            x: c * st.x - s * st.y + 100.0,
            y: s * st.x + c * st.y - 50.0,
            heading: wrap(st.heading + theta as f32),
            vx: (c * st.vx as f64 - s * st.vy as f64) as f32,
            vy: (s * st.vx as f64 + c * st.vy as f64) as f32,
            ..*st
        })
        .collect()
}

#[test]
fn every_trajectory_class_in_every_rotation() {
    use TrajectoryType::*;
    let half_turn = PI - 0.05;
    let cases = [
        // Max speed 1 < 2 and displacement √1.25 ≈ 1.12 < 3.
        ((1.0, 0.5), 0.3, 0.5, 1.0, Stationary),
        // Slow but 5 m away: not stationary; heading unchanged, 0 m lateral.
        ((5.0, 0.0), 0.0, 1.0, 1.0, Straight),
        // Near but 3 m/s at the start: not stationary.
        ((1.0, 0.0), 0.0, 3.0, 0.0, Straight),
        // |Δheading| 0.1 < π/6, 1 m lateral < 2.5.
        ((50.0, 1.0), 0.1, 10.0, 10.0, Straight),
        // |Δheading| 0.2 < π/6 but 3 m to the right / left.
        ((50.0, -3.0), -0.2, 10.0, 10.0, StraightRight),
        ((50.0, 3.0), 0.2, 10.0, 10.0, StraightLeft),
        // Turned by π/2, ending ahead (dx ≥ 0) to the right / left.
        ((20.0, -20.0), -PI / 2.0, 10.0, 10.0, RightTurn),
        ((20.0, 20.0), PI / 2.0, 10.0, 10.0, LeftTurn),
        // Turned by almost π, ending behind (dx < 0) to the left / right.
        ((-5.0, 10.0), half_turn, 10.0, 10.0, LeftUTurn),
        ((-5.0, -10.0), -half_turn, 10.0, 10.0, RightUTurn),
    ];
    for (end, h1, v0, v1, expected) in cases {
        let states = two_states(end, h1, v0, v1);
        assert_eq!(classify_track(10, &states), Some(expected), "{end:?}");
        // The class is a property of the motion, not of the frame.
        for theta in [0.7, 1.9, -2.4, 3.1, -3.1] {
            let turned = rotated(&states, theta);
            assert_eq!(
                classify_track(10, &turned),
                Some(expected),
                "{end:?} θ {theta}"
            );
        }
    }
}

#[test]
fn trajectory_class_boundaries() {
    use TrajectoryType::*;
    let class = |end, h1, v0, v1| classify_track(10, &two_states(end, h1, v0, v1));
    // Stationary needs max speed < 2 and displacement < 3, both strictly.
    assert_eq!(class((1.0, 0.0), 0.0, 1.9, 0.0), Some(Stationary));
    assert_eq!(class((1.0, 0.0), 0.0, 2.0, 0.0), Some(Straight));
    assert_eq!(class((2.9, 0.0), 0.0, 0.0, 0.0), Some(Stationary));
    assert_eq!(class((3.0, 0.0), 0.0, 0.0, 0.0), Some(Straight));
    // Straight needs |dy| < 2.5; 2.5 exactly is straight-left (or -right).
    assert_eq!(class((50.0, 2.4), 0.0, 10.0, 10.0), Some(Straight));
    assert_eq!(class((50.0, 2.5), 0.0, 10.0, 10.0), Some(StraightLeft));
    assert_eq!(class((50.0, -2.5), 0.0, 10.0, 10.0), Some(StraightRight));
    // |Δheading| < π/6 ≈ 0.5236.
    assert_eq!(class((50.0, 10.0), 0.52, 10.0, 10.0), Some(StraightLeft));
    assert_eq!(class((50.0, 10.0), 0.53, 10.0, 10.0), Some(LeftTurn));
    // A U-turn needs dx < 0: dx = 0 is a turn.
    assert_eq!(class((0.0, 10.0), PI / 2.0, 10.0, 10.0), Some(LeftTurn));
    assert_eq!(class((0.0, -10.0), -PI / 2.0, 10.0, 10.0), Some(RightTurn));
    assert_eq!(class((-0.1, 10.0), PI / 2.0, 10.0, 10.0), Some(LeftUTurn));
    // Headings wrap: from 3.0 to −3.0 is a change of 2π − 6 ≈ 0.28 rad, not 6.
    let mut states = two_states((-50.0, 0.0), -3.0, 10.0, 10.0);
    states[10].heading = 3.0;
    // The end is 50 m along −x; in the start frame (rotated by −3.0) that is
    // dx = −50·cos 3 ≈ 49.5 and dy = 50·sin 3 ≈ 7.06 (|dy| ≥ 2.5, to the left).
    assert_eq!(classify_track(10, &states), Some(StraightLeft));
}

#[test]
fn trajectory_class_uses_the_last_valid_state() {
    // A left turn reached at index 50; the states after it are invalid.
    let mut states = two_states((20.0, 20.0), PI / 2.0, 10.0, 10.0);
    states.swap(50, 90);
    assert_eq!(classify_track(10, &states), Some(TrajectoryType::LeftTurn));
    // Invalid current state, or nothing valid after it: no class.
    let mut no_start = states.clone();
    no_start[10].valid = false;
    assert_eq!(classify_track(10, &no_start), None);
    let mut no_end = states;
    no_end[50].valid = false;
    assert_eq!(classify_track(10, &no_end), None);
}

#[test]
fn joint_trajectory_type_takes_the_highest_priority_then_bins_right_u_turns() {
    use TrajectoryType::*;
    assert_eq!(
        joint_trajectory_type(&[Some(Straight), Some(StraightLeft)]),
        Some(StraightLeft)
    );
    assert_eq!(
        joint_trajectory_type(&[Some(LeftTurn), Some(RightTurn)]),
        Some(LeftTurn)
    );
    // Right U-turn outranks left U-turn, and is then counted as a right turn.
    assert_eq!(
        joint_trajectory_type(&[Some(LeftUTurn), Some(RightUTurn)]),
        Some(RightTurn)
    );
    assert_eq!(
        joint_trajectory_type(&[None, Some(Stationary)]),
        Some(Stationary)
    );
    assert_eq!(joint_trajectory_type(&[None, None]), None);
}

// ---------------------------------------------------------------- object types, averages

/// A straight pair of the given types where A is `lateral` m off at every point: joint ADE
/// and FDE are lateral / 2 at every step.
fn typed(name: &str, types: [ObjectType; 2], lateral: f32) -> EvalScenario {
    let mut a = straight(1, 0.0, 20.0, 10);
    let mut b = straight(2, -20.0, 20.0, 10);
    a.object_type = types[0];
    b.object_type = types[1];
    let modes = vec![mode(
        1.0,
        (1, shifted(&a, |_| (0.0, lateral))),
        (2, gt_points(&b)),
    )];
    scenario(name, vec![a, b], [1, 2], modes)
}

#[test]
fn object_type_buckets_and_averages() {
    use ObjectType::*;
    let r = report(&[
        typed("vp", [Vehicle, Pedestrian], 2.0), // pedestrian buckets, ADE 1
        typed("pc", [Pedestrian, Cyclist], 4.0), // cyclist buckets, ADE 2
        typed("vo", [Vehicle, Other], 6.0),      // vehicle buckets, ADE 3
        typed("ou", [Other, Unset], 8.0),        // other buckets, ADE 4
    ]);
    let mut expected: Vec<String> = ["CYCLIST", "OTHER", "PEDESTRIAN", "VEHICLE"]
        .iter()
        .flat_map(|t| [15, 5, 9].map(|s| format!("TYPE_{t}_{s}")))
        .collect();
    expected.sort();
    assert_eq!(r.breakdown.keys().cloned().collect::<Vec<_>>(), expected);
    close(bucket(&r, "TYPE_PEDESTRIAN_5").min_ade, 1.0);
    close(bucket(&r, "TYPE_CYCLIST_9").min_fde, 2.0);
    close(bucket(&r, "TYPE_VEHICLE_15").min_ade, 3.0);
    close(bucket(&r, "TYPE_OTHER_5").min_ade, 4.0);
    // All (Avg): vehicle, pedestrian and cyclist × 3 steps: (3·1 + 3·2 + 3·3) / 9 = 2; the
    // "other" buckets are not part of it. Vehicle (Avg) = 3.
    close(r.avg.unwrap().min_ade, 2.0);
    close(r.vehicle_avg.unwrap().min_ade, 3.0);
    assert_eq!(r.scenarios, 4);
}

#[test]
fn empty_report_has_no_buckets_and_no_averages() {
    let r = report(&[]);
    assert!(r.breakdown.is_empty());
    assert_eq!(r.avg, None);
    assert_eq!(r.vehicle_avg, None);
}

// ---------------------------------------------------------------- accumulation and merge

/// Scenarios with fractional errors (so that the order of floating-point sums would show)
/// and a spread of confidences, hits and misses.
fn mixed() -> Vec<EvalScenario> {
    (0..7)
        .map(|k| {
            let a = straight(1, 0.0, 20.0, 10);
            let b = straight(2, -20.0, 20.0, 10);
            let off = |m: usize| move |i: usize| (0.1 * (k + i + m) as f32, 0.37 * (k * m) as f32);
            let modes = (0..3)
                .map(|m| {
                    mode(
                        0.1 + 0.13 * ((k * 3 + m) % 5) as f32,
                        (1, shifted(&a, off(m))),
                        (2, shifted(&b, off(2 - m))),
                    )
                })
                .collect();
            scenario(&format!("s{k}"), vec![a, b], [1, 2], modes)
        })
        .collect()
}

#[test]
fn accumulating_in_any_order_or_in_merged_shards_gives_the_same_report() {
    let all = mixed();
    let whole = report(&all);
    let mut reversed = all.clone();
    reversed.reverse();
    assert_eq!(report(&reversed), whole);
    for split in [1, 3, 5] {
        let (left, right) = all.split_at(split);
        let mut ab = accumulate(left);
        ab.merge(accumulate(right)).unwrap();
        let mut ba = accumulate(right);
        ba.merge(accumulate(left)).unwrap();
        assert_eq!(ab.finish(), whole, "split {split}");
        assert_eq!(ba.finish(), whole, "split {split}");
    }
    // Three shards, merged into an empty accumulator.
    let mut acc = accumulate(&[]);
    for shard in all.chunks(3) {
        acc.merge(accumulate(shard)).unwrap();
    }
    assert_eq!(acc.finish(), whole);
    assert_eq!(acc.scenarios(), 7);
}

#[test]
fn merged_shards_pool_samples_before_ap() {
    // Shard 1: one hit at 0.4 (AP 1). Shard 2: one miss at 0.4 (AP 0). Averaging the shards
    // would give 1/2; pooled, the tie ranks the miss first over 2 trajectories:
    // (0, 0), (1/2, 1/2) → AP 1/4.
    let (a, b) = (straight(1, 0.0, 20.0, 10), straight(2, -20.0, 20.0, 10));
    let one = |lateral: f32| {
        scenario(
            "s",
            vec![a.clone(), b.clone()],
            [1, 2],
            vec![mode(
                0.4,
                (1, shifted(&a, |_| (0.0, lateral))),
                (2, gt_points(&b)),
            )],
        )
    };
    let mut acc = accumulate(&[one(0.0)]);
    acc.merge(accumulate(&[one(5.0)])).unwrap();
    close_ap(acc.finish().breakdown["TYPE_VEHICLE_5"].map, 0.25);
}

#[test]
fn merging_different_configurations_fails() {
    let mut acc = accumulate(&[]);
    let other = MetricsAccumulator::new(MotionMetricsConfig {
        max_predictions: 3,
        ..Default::default()
    })
    .unwrap();
    assert!(matches!(acc.merge(other), Err(Error::Invalid(_))));
}

// ---------------------------------------------------------------- validation

fn valid_case() -> EvalScenario {
    let (a, b) = (straight(1, 0.0, 20.0, 10), straight(2, -20.0, 20.0, 10));
    let modes = vec![
        mode(0.6, (1, gt_points(&a)), (2, gt_points(&b))),
        mode(0.4, (2, gt_points(&b)), (1, gt_points(&a))),
    ];
    scenario("case", vec![a, b, parked(3, 0.0, 50.0)], [1, 2], modes)
}

#[track_caller]
fn rejected(s: &EvalScenario, phrase: &str) {
    let mut acc = accumulate(&[]);
    match acc.add(s) {
        Err(Error::Invalid(msg)) => {
            assert!(msg.contains(phrase), "message {msg:?} lacks {phrase:?}");
            assert!(
                msg.contains("case"),
                "message {msg:?} lacks the scenario id"
            );
        }
        other => panic!("expected an Invalid error with {phrase:?}, got {other:?}"),
    }
    // Nothing was added.
    assert_eq!(acc.scenarios(), 0);
    assert!(acc.finish().breakdown.is_empty());
}

#[test]
fn valid_case_is_accepted_in_any_trajectory_order() {
    let mut acc = accumulate(&[]);
    acc.add(&valid_case()).unwrap();
    assert_eq!(acc.scenarios(), 1);
}

#[test]
fn malformed_predictions_are_rejected() {
    let mut s = valid_case();
    s.modes[1].trajectories[0].xy.pop();
    rejected(&s, "15 predicted points, expected 16");

    let mut s = valid_case();
    s.modes[1].trajectories[0].id = 3;
    rejected(&s, "mode 1 predicts objects [3, 1]");

    let mut s = valid_case();
    s.modes[0].trajectories[1].id = 1;
    rejected(&s, "mode 0 predicts objects [1, 1]");

    let mut s = valid_case();
    let extra = s.modes[0].trajectories[0].clone();
    s.modes[0].trajectories.push(extra);
    rejected(&s, "mode 0 predicts objects [1, 2, 1]");

    let mut s = valid_case();
    s.modes = (0..7).map(|_| s.modes[0].clone()).collect();
    rejected(&s, "7 modes, more than max_predictions = 6");

    let mut s = valid_case();
    s.modes.clear();
    rejected(&s, "no modes");

    let mut s = valid_case();
    s.modes[0].confidence = f32::NAN;
    rejected(&s, "non-finite confidence");

    let mut s = valid_case();
    s.modes[0].trajectories[0].xy[3][1] = f32::INFINITY;
    rejected(&s, "non-finite predicted point");
}

#[test]
fn inconsistent_scenarios_are_rejected() {
    let mut s = valid_case();
    s.predicted_ids = [1, 4];
    rejected(&s, "predicted object 4 has no track");

    let mut s = valid_case();
    s.predicted_ids = [1, 1];
    rejected(&s, "predicted_ids name object 1 twice");

    let mut s = valid_case();
    s.tracks[2].states.pop();
    rejected(&s, "track 3 has 90 states, expected 91");

    let mut s = valid_case();
    s.tracks[2].id = 2;
    rejected(&s, "track id 2 appears twice");

    let mut s = valid_case();
    s.tracks[0].states[30].x = f64::NAN;
    rejected(&s, "track 1 has a non-finite value at state 30");
}

#[test]
fn invalid_configurations_are_rejected() {
    let config = MotionMetricsConfig {
        track_steps_per_second: 10,
        prediction_steps_per_second: 4,
        ..Default::default()
    };
    assert!(matches!(
        MetricsAccumulator::new(config),
        Err(Error::Invalid(_))
    ));
}

// ---------------------------------------------------------------- from a JAM prediction

fn jam_prediction(pose: bool, ids: bool) -> JointModes {
    // Agent a's global point k (future step t = 11 + k) is at (k + a·100, −k).
    let agent = |a: usize| AgentTrajectory {
        track_id: ids.then_some(7 + a as i64),
        scene: vec![],
        global: pose.then(|| {
            (0..80)
                .map(|k| TrajectoryPoint {
                    x: k as f32 + 100.0 * a as f32,
                    y: -(k as f32),
                    std_x: 1.0,
                    std_y: 1.0,
                    heading: 0.0,
                    speed: 10.0,
                })
                .collect()
        }),
    };
    let joint = |index: usize, probability: f32| JointMode {
        index,
        probability,
        agents: [agent(0), agent(1)],
    };
    JointModes {
        name: Some("pair".into()),
        scenario_id: Some("abc".into()),
        pose: None,
        modes: vec![joint(1, 0.7), joint(0, 0.3)],
        marginals: [vec![], vec![]],
        raw: RawOutputs {
            marginal_interactions: vec![],
            marginal_scores: vec![],
            joint_interactions: vec![],
            joint_scores: vec![],
            marginal_modes: 0,
            joint_modes: 0,
            future_len: 80,
        },
    }
}

#[test]
fn scenario_from_joint_modes_samples_the_compared_steps() {
    let config = MotionMetricsConfig::default();
    // Ground truth equal to the prediction at the compared track indices: future step
    // t = 11 + k is track index 11 + k, and point i is at track index 5·(i + 1) + 10, so
    // k = 5·(i + 1) − 1 = 4, 9, …, 79.
    let gt = |id: i64, a: f64| {
        track(id, ObjectType::Vehicle, move |t| {
            let k = t as f64 - 11.0;
            state(k + 100.0 * a, -k, 0.0, 10.0, 0.0)
        })
    };
    let tracks = vec![gt(7, 0.0), gt(8, 1.0)];
    let s = EvalScenario::from_joint_modes(&jam_prediction(true, true), tracks, &config).unwrap();
    assert_eq!(s.scenario_id, "abc");
    assert_eq!(s.predicted_ids, [7, 8]);
    assert_eq!(s.modes.len(), 2);
    assert_eq!(s.modes[0].confidence, 0.7);
    assert_eq!(s.modes[1].confidence, 0.3);
    let xy = &s.modes[0].trajectories[1].xy;
    assert_eq!(xy.len(), 16);
    assert_eq!(xy[0], [104.0, -4.0]);
    assert_eq!(xy[1], [109.0, -9.0]);
    assert_eq!(xy[15], [179.0, -79.0]);
    // The prediction matches the ground truth exactly.
    let r = report(&[s]);
    assert_eq!(bucket(&r, "TYPE_VEHICLE_15").min_ade, 0.0);
    assert_eq!(bucket(&r, "TYPE_VEHICLE_15").miss_rate, 0.0);
}

#[test]
fn scenario_from_joint_modes_needs_the_global_frame_and_track_ids() {
    let config = MotionMetricsConfig::default();
    let no_pose = EvalScenario::from_joint_modes(&jam_prediction(false, true), vec![], &config);
    assert!(matches!(no_pose, Err(Error::Invalid(m)) if m.contains("global-frame")));
    let no_ids = EvalScenario::from_joint_modes(&jam_prediction(true, false), vec![], &config);
    assert!(matches!(no_ids, Err(Error::Invalid(m)) if m.contains("track id")));
}

#[test]
fn accumulators_can_move_between_threads() {
    // `jam eval --jobs N` scores shards on worker threads and merges them.
    fn send<T: Send + 'static>() {}
    send::<MetricsAccumulator>();
    send::<EvalScenario>();
    let handle = std::thread::spawn(|| accumulate(&[valid_case()]));
    let mut acc = accumulate(&[]);
    acc.merge(handle.join().unwrap()).unwrap();
    assert_eq!(acc.scenarios(), 1);
}
