//! The predicted paths of one object: the joint modes of its pair, or constant velocity.
//!
//! Every path starts with the object's current pose (as tracked), then the 80 predicted
//! poses 0.1 s apart (8 s): positions in the map frame at the object's current height, the
//! heading as a yaw-only quaternion.

use super::convert::quaternion_of_yaw;
use crate::msg::{Duration, Point, Pose, PredictedPath};
use jam::modes::{JointModes, TrajectoryPoint};
use jam::scene::FUTURE;
use jam::session::{Object, constant_velocity};

/// The paths' time step: 0.1 s, the model's.
pub const TIME_STEP: Duration = Duration {
    sec: 0,
    nanosec: 100_000_000,
};

/// The path of `points` (map frame) after the current pose `now`, with `confidence`.
fn path(now: &Pose, points: &[TrajectoryPoint], confidence: f32) -> PredictedPath {
    let mut path = Vec::with_capacity(points.len() + 1);
    path.push(*now);
    path.extend(points.iter().map(|p| Pose {
        position: Point {
            x: p.x as f64,
            y: p.y as f64,
            z: now.position.z,
        },
        orientation: quaternion_of_yaw(p.heading as f64),
    }));
    PredictedPath {
        path,
        time_step: TIME_STEP,
        confidence,
    }
}

/// One path per joint mode of `modes` for agent `agent` (most probable first), each with
/// the mode's probability; `None` when the modes carry no map-frame trajectories.
pub fn network_paths(now: &Pose, modes: &JointModes, agent: usize) -> Option<Vec<PredictedPath>> {
    modes
        .modes
        .iter()
        .map(|m| {
            let global = m.agents.get(agent)?.global.as_ref()?;
            Some(path(now, global, m.probability))
        })
        .collect()
}

/// The constant-velocity path of `object` (observed now) with confidence 1: the same
/// extrapolation as the session's fallbacks ([`constant_velocity`]), 80 steps.
pub fn constant_velocity_path(now: &Pose, object: &Object) -> PredictedPath {
    let points = constant_velocity(&object.state(), 0.0, FUTURE);
    let mut p = path(now, &points, 1.0);
    // The heading does not change: keep the tracked orientation as it is.
    for pose in p.path.iter_mut().skip(1) {
        pose.orientation = now.orientation;
    }
    p
}

/// The path of an object that does not move (its pose repeated), with confidence 1: for an
/// object whose motion is unusable (a non-finite twist), at its finite position.
pub fn standing_path(now: &Pose) -> PredictedPath {
    PredictedPath {
        path: vec![*now; FUTURE + 1],
        time_step: TIME_STEP,
        confidence: 1.0,
    }
}
