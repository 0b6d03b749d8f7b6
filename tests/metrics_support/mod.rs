//! Builders for hand-made metric cases (challenge configuration: 91 track states, current at
//! index 10; 16 prediction points, point i at track index (i + 1)·5 + 10).
#![allow(dead_code)]

use jam::metrics::{
    BucketMetrics, EvalMode, EvalScenario, EvalState, EvalTrack, EvalTrajectory,
    MetricsAccumulator, MetricsReport, MotionMetricsConfig, ObjectType,
};

/// Track index of prediction point `i`.
pub fn track_step(i: usize) -> usize {
    (i + 1) * 5 + 10
}

/// A valid 4 m × 2 m state.
pub fn state(x: f64, y: f64, heading: f32, vx: f32, vy: f32) -> EvalState {
    EvalState {
        x,
        y,
        length: 4.0,
        width: 2.0,
        heading,
        vx,
        vy,
        valid: true,
    }
}

/// A track from a function of the track index.
pub fn track(id: i64, object_type: ObjectType, at: impl Fn(usize) -> EvalState) -> EvalTrack {
    EvalTrack {
        id,
        object_type,
        states: (0..91).map(at).collect(),
    }
}

/// A vehicle driving along +x on the line `y` at `speed` m/s (heading 0, velocity (speed, 0)),
/// at x = 0 at track index `zero_at`: x(t) = speed · 0.1 · (t − zero_at).
pub fn straight(id: i64, y: f64, speed: f32, zero_at: usize) -> EvalTrack {
    track(id, ObjectType::Vehicle, |t| {
        let x = speed as f64 * 0.1 * (t as f64 - zero_at as f64);
        state(x, y, 0.0, speed, 0.0)
    })
}

/// A parked vehicle (speed 0) at (x, y), heading 0.
pub fn parked(id: i64, x: f64, y: f64) -> EvalTrack {
    track(id, ObjectType::Vehicle, |_| state(x, y, 0.0, 0.0, 0.0))
}

/// The track's positions at the 16 prediction points.
pub fn gt_points(track: &EvalTrack) -> Vec<[f32; 2]> {
    (0..16)
        .map(|i| {
            let s = &track.states[track_step(i)];
            [s.x as f32, s.y as f32]
        })
        .collect()
}

/// The track's positions at the prediction points, point i moved by `offset(i)`.
pub fn shifted(track: &EvalTrack, offset: impl Fn(usize) -> (f32, f32)) -> Vec<[f32; 2]> {
    gt_points(track)
        .into_iter()
        .enumerate()
        .map(|(i, [x, y])| {
            let (dx, dy) = offset(i);
            [x + dx, y + dy]
        })
        .collect()
}

/// A joint mode.
pub fn mode(confidence: f32, a: (i64, Vec<[f32; 2]>), b: (i64, Vec<[f32; 2]>)) -> EvalMode {
    EvalMode {
        confidence,
        trajectories: vec![
            EvalTrajectory { id: a.0, xy: a.1 },
            EvalTrajectory { id: b.0, xy: b.1 },
        ],
    }
}

/// A scenario predicting tracks `ids`.
pub fn scenario(
    name: &str,
    tracks: Vec<EvalTrack>,
    ids: [i64; 2],
    modes: Vec<EvalMode>,
) -> EvalScenario {
    EvalScenario {
        scenario_id: name.to_string(),
        tracks,
        predicted_ids: ids,
        modes,
    }
}

/// Accumulates `scenarios` with the challenge configuration.
pub fn accumulate(scenarios: &[EvalScenario]) -> MetricsAccumulator {
    let mut acc = MetricsAccumulator::new(MotionMetricsConfig::default()).unwrap();
    for s in scenarios {
        acc.add(s).unwrap();
    }
    acc
}

/// The report of `scenarios` with the challenge configuration.
pub fn report(scenarios: &[EvalScenario]) -> MetricsReport {
    accumulate(scenarios).finish()
}

/// One bucket of a report.
pub fn bucket(report: &MetricsReport, name: &str) -> BucketMetrics {
    match report.breakdown.get(name) {
        Some(b) => *b,
        None => panic!("no bucket {name} in {:?}", report.breakdown.keys()),
    }
}

/// Asserts |a − b| ≤ 1e-9.
#[track_caller]
pub fn close(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-9, "{a} != {b}");
}

/// Asserts |a − b| ≤ 1e-6: AP is computed from single-precision precision and recall, as the
/// server does.
#[track_caller]
pub fn close_ap(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-6, "{a} != {b}");
}
