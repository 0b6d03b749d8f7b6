//! The trajectory-shape classes that split mAP into buckets (Waymo's `ClassifyTrack`).

use super::input::EvalState;
use serde::{Deserialize, Serialize};

/// Shape of a ground-truth future. The declaration order is Waymo's priority for choosing a
/// joint prediction's class (stationary lowest, right U-turn highest).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrajectoryType {
    /// Slow and hardly moving.
    Stationary,
    /// Heading change below 30° and lateral offset below 2.5 m.
    Straight,
    /// Heading change below 30°, offset ≥ 2.5 m to the right.
    StraightRight,
    /// Heading change below 30°, offset ≥ 2.5 m to the left.
    StraightLeft,
    /// Turning, ending to the right and not behind the start.
    RightTurn,
    /// Turning, ending to the left (or straight across) and not behind the start.
    LeftTurn,
    /// Turning, ending to the left (or straight across) and behind the start.
    LeftUTurn,
    /// Turning, ending to the right and behind the start.
    RightUTurn,
}

impl TrajectoryType {
    /// Number of classes (the number of mAP buckets).
    pub const COUNT: usize = 8;

    /// Index of the class among the [`TrajectoryType::COUNT`] buckets.
    pub fn index(self) -> usize {
        self as usize
    }
}

// Waymo's constants, in single precision as in its code.
const MAX_SPEED_FOR_STATIONARY: f32 = 2.0;
const MAX_DISPLACEMENT_FOR_STATIONARY: f32 = 3.0;
const MAX_LATERAL_DISPLACEMENT_FOR_STRAIGHT: f32 = 2.5;
const MIN_LONGITUDINAL_DISPLACEMENT_FOR_U_TURN: f32 = 0.0;
const MAX_ABS_HEADING_DIFF_FOR_STRAIGHT: f32 = (std::f64::consts::PI / 6.0) as f32;

/// Wraps an angle to [-π, π) in single precision.
fn normalize_angle(rad: f32) -> f32 {
    crate::scene::wrap_to_pi_f32(rad)
}

/// Classifies a track from its state at `current` to its last valid state after it. `None`
/// when the current state is invalid or no later state is valid.
///
/// The end point is rotated into the start state's frame (x forward, y left); the heading
/// change is wrapped to [-π, π); the speed is the larger of the start and end speeds.
pub fn classify_track(current: usize, states: &[EvalState]) -> Option<TrajectoryType> {
    let last = (current + 1..states.len())
        .rev()
        .find(|&i| states[i].valid)?;
    let start = states.get(current).filter(|s| s.valid)?;
    let end = &states[last];

    let (x_delta, y_delta) = (end.x - start.x, end.y - start.y);
    let final_displacement = x_delta.hypot(y_delta);
    let heading_diff = normalize_angle(end.heading - start.heading);
    let (sin, cos) = (-(start.heading as f64)).sin_cos();
    let forward = x_delta * cos - y_delta * sin;
    let left = x_delta * sin + y_delta * cos;
    let max_speed = start.vx.hypot(start.vy).max(end.vx.hypot(end.vy));
    let (dx, dy) = (forward as f32, left as f32);

    if max_speed < MAX_SPEED_FOR_STATIONARY
        && final_displacement < MAX_DISPLACEMENT_FOR_STATIONARY as f64
    {
        return Some(TrajectoryType::Stationary);
    }
    if heading_diff.abs() < MAX_ABS_HEADING_DIFF_FOR_STRAIGHT {
        if left.abs() < MAX_LATERAL_DISPLACEMENT_FOR_STRAIGHT as f64 {
            return Some(TrajectoryType::Straight);
        }
        return Some(if dy < 0.0 {
            TrajectoryType::StraightRight
        } else {
            TrajectoryType::StraightLeft
        });
    }
    let behind = dx < MIN_LONGITUDINAL_DISPLACEMENT_FOR_U_TURN;
    Some(match (dy < 0.0, behind) {
        (true, true) => TrajectoryType::RightUTurn,
        (true, false) => TrajectoryType::RightTurn,
        (false, true) => TrajectoryType::LeftUTurn,
        (false, false) => TrajectoryType::LeftTurn,
    })
}

/// The class of a joint prediction's bucket: the highest-priority class among the agents that
/// can be classified, right U-turns then counted as right turns (as Waymo bins them). `None`
/// when no agent can be classified.
pub fn joint_trajectory_type(classes: &[Option<TrajectoryType>]) -> Option<TrajectoryType> {
    let best = classes.iter().flatten().copied().max()?;
    Some(match best {
        TrajectoryType::RightUTurn => TrajectoryType::RightTurn,
        other => other,
    })
}
