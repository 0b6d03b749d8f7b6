//! Waymo's own unit-test cases for the joint metrics (`motion_metrics_test.cc`,
//! `TestJointMetricsSynthetic`), rebuilt on our API with the expected values their tests
//! assert — an independent check of the port. Configuration: 10 Hz tracks and predictions,
//! no history (current = index 0), 4 future states, measurement step 3 (thresholds 1 / 2 m),
//! speed scale 1 unless changed. Boxes have no size (no overlaps).

use jam::metrics::{
    EvalMode, EvalScenario, EvalState, EvalTrack, EvalTrajectory, MeasurementStepConfig,
    MetricsAccumulator, MotionMetricsConfig, ObjectType,
};

fn config() -> MotionMetricsConfig {
    MotionMetricsConfig {
        track_steps_per_second: 10,
        prediction_steps_per_second: 10,
        track_history_samples: 0,
        track_future_samples: 4,
        speed_lower_bound: 1.4,
        speed_upper_bound: 11.0,
        speed_scale_lower: 1.0,
        speed_scale_upper: 1.0,
        step_configurations: vec![MeasurementStepConfig {
            measurement_step: 3,
            lateral_miss_threshold: 1.0,
            longitudinal_miss_threshold: 2.0,
        }],
        max_predictions: 6,
    }
}

fn st(x: f64, y: f64, heading: f32, vx: f32, vy: f32) -> EvalState {
    EvalState {
        x,
        y,
        length: 0.0,
        width: 0.0,
        heading,
        vx,
        vy,
        valid: true,
    }
}

/// Track 1 drives diagonally (2, 2) → (10, 10) at heading π/4, velocity (20, 20) at the
/// current state; track 2 drives west (−1, 0) → (−5, 0) at heading 3.14159, velocity
/// (−10, 0).
// Waymo's fixture writes π/4 as 0.78539816 and π as 3.14159; we keep its values.
#[allow(clippy::approx_constant)]
fn tracks() -> Vec<EvalTrack> {
    let h1 = std::f32::consts::FRAC_PI_4;
    let h2 = 3.14159;
    vec![
        EvalTrack {
            id: 1,
            object_type: ObjectType::Vehicle,
            states: (0..5)
                .map(|k| {
                    let p = 2.0 + 2.0 * k as f64;
                    let v = if k == 0 { 20.0 } else { 0.0 };
                    st(p, p, h1, v, v)
                })
                .collect(),
        },
        EvalTrack {
            id: 2,
            object_type: ObjectType::Vehicle,
            states: (0..5)
                .map(|k| {
                    let v = if k == 0 { -10.0 } else { 0.0 };
                    st(-1.0 - k as f64, 0.0, h2, v, 0.0)
                })
                .collect(),
        },
    ]
}

type Xy = [[f32; 2]; 4];

fn joint(confidence: f32, one: Xy, two: Xy) -> EvalMode {
    EvalMode {
        confidence,
        trajectories: vec![
            EvalTrajectory {
                id: 1,
                xy: one.to_vec(),
            },
            EvalTrajectory {
                id: 2,
                xy: two.to_vec(),
            },
        ],
    }
}

const ONE_EXACT: Xy = [[4.0, 4.0], [6.0, 6.0], [8.0, 8.0], [10.0, 10.0]];
const TWO_EXACT: Xy = [[-2.0, 0.0], [-3.0, 0.0], [-4.0, 0.0], [-5.0, 0.0]];
/// Track 2 2.01 m too far at the last point: longitudinal error 2.01 > 2.
const TWO_LONG: Xy = [[-2.0, 0.0], [-3.0, 0.0], [-4.0, 0.0], [-7.01, 0.0]];

fn scenario(tracks: Vec<EvalTrack>, modes: Vec<EvalMode>) -> EvalScenario {
    EvalScenario {
        scenario_id: "test".into(),
        tracks,
        predicted_ids: [1, 2],
        modes,
    }
}

fn score(config: MotionMetricsConfig, s: &EvalScenario) -> jam::metrics::MetricsReport {
    let mut acc = MetricsAccumulator::new(config).unwrap();
    acc.add(s).unwrap();
    acc.finish()
}

fn vehicle_3(s: &EvalScenario) -> jam::metrics::BucketMetrics {
    score(config(), s).breakdown["TYPE_VEHICLE_3"]
}

#[test]
fn no_misses() {
    // ComputeMissRateNoMisses: exact → miss rate 0, mAP 1.
    let m = vehicle_3(&scenario(tracks(), vec![joint(0.5, ONE_EXACT, TWO_EXACT)]));
    assert_eq!(m.miss_rate, 0.0);
    assert_eq!(m.map, 1.0);
}

#[test]
fn lateral_misses() {
    // ComputeMissRateLateral_2: track 2 1.01 m to the side → miss rate 1, mAP 0.
    let two_side = [[-2.0, 1.01], [-3.0, 1.01], [-4.0, 1.01], [-5.0, 1.01]];
    let m = vehicle_3(&scenario(tracks(), vec![joint(0.5, ONE_EXACT, two_side)]));
    assert_eq!((m.miss_rate, m.map), (1.0, 0.0));
    // ComputeMissRateLateral_1: track 1 at (9.292, 10.708) instead of (10, 10): the error
    // (−0.708, 0.708) is perpendicular to heading π/4, 0.708·√2 ≈ 1.0013 m > 1.
    let one_side = [[4.0, 4.0], [6.0, 6.0], [8.0, 8.0], [9.292, 10.708]];
    let m = vehicle_3(&scenario(tracks(), vec![joint(0.5, one_side, TWO_EXACT)]));
    assert_eq!((m.miss_rate, m.map), (1.0, 0.0));
}

#[test]
fn two_joint_predictions_no_miss() {
    // TwoJointPredictionsNoMiss: 0.8 misses (2.01 m long), 0.5 is exact → miss rate 0;
    // samples 0.8 F, 0.5 T over 1 trajectory → AP 1/2.
    let m = vehicle_3(&scenario(
        tracks(),
        vec![
            joint(0.8, ONE_EXACT, TWO_LONG),
            joint(0.5, ONE_EXACT, TWO_EXACT),
        ],
    ));
    assert_eq!(m.miss_rate, 0.0);
    assert_eq!(m.map, 0.5);
}

#[test]
fn two_joint_predictions_miss() {
    // TwoJointPredictionsMiss: 0.8 misses (track 2), 0.5 misses (track 1 at (14, 14), 5.66 m
    // ahead) → miss rate 1, mAP 0.
    let one_far = [[4.0, 4.0], [6.0, 6.0], [8.0, 8.0], [14.0, 14.0]];
    let m = vehicle_3(&scenario(
        tracks(),
        vec![
            joint(0.8, ONE_EXACT, TWO_LONG),
            joint(0.5, one_far, TWO_EXACT),
        ],
    ));
    assert_eq!((m.miss_rate, m.map), (1.0, 0.0));
}

#[test]
fn object_and_trajectory_types_come_from_the_higher_priority_agent() {
    // TwoJointPredictionsObjectAndTrajectoryTypes: track 1 parked at the origin (stationary),
    // track 2 a pedestrian (straight): the pedestrian bucket, no vehicle bucket; mAP 1/2 from
    // the straight bucket alone (0.8 F, 0.5 T).
    let mut t = tracks();
    for s in &mut t[0].states {
        (s.x, s.y, s.vx, s.vy) = (0.0, 0.0, 0.0, 0.0);
    }
    t[1].object_type = ObjectType::Pedestrian;
    let zero = [[0.0, 0.0]; 4];
    let r = score(
        config(),
        &scenario(
            t,
            vec![joint(0.8, zero, TWO_LONG), joint(0.5, zero, TWO_EXACT)],
        ),
    );
    assert!(!r.breakdown.contains_key("TYPE_VEHICLE_3"));
    let m = r.breakdown["TYPE_PEDESTRIAN_3"];
    assert_eq!(m.miss_rate, 0.0);
    assert_eq!(m.map, 0.5);
}

#[test]
fn min_ade_and_min_fde() {
    // ComputeMinADE: mode 0 puts track 1 on the x axis (errors 4, 6, 8, 10 → ADE 7, FDE 10)
    // and track 2 on the y axis (errors √8, √18, √32, √50 = 2√2·(1, 1.5, 2, 2.5) → ADE
    // 3.5√2, FDE 5√2). Joint: ADE (7 + 3.5√2)/2 ≈ 5.97487, FDE (10 + 5√2)/2 ≈ 8.53553.
    // Mode 1 is 10 / 20 m further off.
    let m = vehicle_3(&scenario(
        tracks(),
        vec![
            joint(
                0.5,
                [[4.0, 0.0], [6.0, 0.0], [8.0, 0.0], [10.0, 0.0]],
                [[0.0, 2.0], [0.0, 3.0], [0.0, 4.0], [0.0, 5.0]],
            ),
            joint(
                0.5,
                [[14.0, 0.0], [16.0, 0.0], [18.0, 0.0], [20.0, 0.0]],
                [[0.0, 22.0], [0.0, 23.0], [0.0, 24.0], [0.0, 25.0]],
            ),
        ],
    ));
    assert!((m.min_ade - 5.97487).abs() < 1e-4, "{}", m.min_ade);
    assert!((m.min_fde - 8.53553).abs() < 1e-4, "{}", m.min_fde);
    let r2 = 2f64.sqrt();
    assert!((m.min_ade - (7.0 + 3.5 * r2) / 2.0).abs() < 1e-12);
    assert!((m.min_fde - (10.0 + 5.0 * r2) / 2.0).abs() < 1e-12);
}

#[test]
fn velocity_scaling_lateral() {
    // ComputeVelocityScalingLatitudinal: scale 0.5 below 1 m/s, 1.0 above 3 m/s; track 2 is
    // 0.75 m to the side at the last point.
    let cfg = MotionMetricsConfig {
        speed_scale_lower: 0.5,
        speed_scale_upper: 1.0,
        speed_lower_bound: 1.0,
        speed_upper_bound: 3.0,
        ..config()
    };
    let two_side = [[-2.0, 0.0], [-3.0, 0.0], [-4.0, 0.0], [-5.0, 0.75]];
    let miss_rate = |vx: f32| {
        let mut t = tracks();
        (t[1].states[0].vx, t[1].states[0].vy) = (vx, 0.0);
        let s = scenario(t, vec![joint(0.5, ONE_EXACT, two_side)]);
        score(cfg.clone(), &s).breakdown["TYPE_VEHICLE_3"].miss_rate
    };
    // 10 m/s: scale 1, 0.75 ≤ 1: hit.
    assert_eq!(miss_rate(-10.0), 0.0);
    // 0 m/s: scale 0.5, 0.75 > 0.5: miss.
    assert_eq!(miss_rate(0.0), 1.0);
    // 1.9999 m/s: scale 0.5 + 0.5·0.99990/2 ≈ 0.749975 < 0.75: miss.
    assert_eq!(miss_rate(1.9999), 1.0);
    // 2.001 m/s: scale ≈ 0.75025 ≥ 0.75: hit.
    assert_eq!(miss_rate(2.001), 0.0);
}

#[test]
fn invalid_and_missing_objects_are_rejected() {
    // InvalidJointPredictions: the second mode predicts object 1 twice.
    let mut bad = joint(0.5, ONE_EXACT, TWO_EXACT);
    bad.trajectories[1].id = 1;
    let s = scenario(tracks(), vec![joint(0.8, ONE_EXACT, TWO_LONG), bad]);
    let mut acc = MetricsAccumulator::new(config()).unwrap();
    assert!(acc.add(&s).is_err());
    // MissingObjectPredictions: objects 3 and 4 are not the required 1 and 2.
    let mut other = joint(0.8, ONE_EXACT, TWO_LONG);
    other.trajectories[0].id = 3;
    other.trajectories[1].id = 4;
    assert!(acc.add(&scenario(tracks(), vec![other])).is_err());
}
