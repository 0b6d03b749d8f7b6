//! What a pair gets when the network does not run for it: a constant-velocity extrapolation,
//! marked with the reason.

use crate::modes::TrajectoryPoint;
use crate::scene::input::TrackState;
use crate::scene::{HISTORY, STEP_SECONDS};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Why a pair was not predicted by the network.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum FallbackReason {
    /// The pair would not have finished within the frame's time budget.
    Deadline,
    /// An agent was observed at fewer steps of the history window than the session requires
    /// ([`crate::session::SessionOptions::min_history_steps`]).
    ShortHistory {
        /// The agent.
        track_id: i64,
        /// Observed steps among the last 11.
        observed_steps: usize,
    },
    /// An agent was not observed at the current step.
    NoCurrentState {
        /// The agent.
        track_id: i64,
    },
    /// The scene could not be built (the scene builder's error).
    Scene {
        /// The error.
        error: String,
    },
    /// The network failed on the batch this pair was in (an inference or internal error: a
    /// non-finite output, a candle error); the pairs of the frame's earlier batches keep their
    /// predictions.
    Inference {
        /// The error.
        error: String,
    },
}

impl fmt::Display for FallbackReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FallbackReason::Deadline => write!(f, "deadline: the pair would not finish in time"),
            FallbackReason::ShortHistory {
                track_id,
                observed_steps,
            } => write!(
                f,
                "short history: agent {track_id} was observed at {observed_steps} of the last \
                 {HISTORY} steps"
            ),
            FallbackReason::NoCurrentState { track_id } => {
                write!(f, "no current state: agent {track_id} is not observed now")
            }
            FallbackReason::Scene { error } => write!(f, "scene: {error}"),
            FallbackReason::Inference { error } => write!(f, "inference: {error}"),
        }
    }
}

/// The constant-velocity future of an agent last observed `age` seconds before now in state
/// `s`: `steps` points 0.1 s apart, the first 0.1 s after now, at `(x + vx·t, y + vy·t)` with
/// `t = age + 0.1·k` (k = 1..=steps), the observed heading, the observed speed `|(vx, vy)|`,
/// and no uncertainty (standard deviations 0). Map frame, f32 like every trajectory point.
pub fn constant_velocity(s: &TrackState, age: f64, steps: usize) -> Vec<TrajectoryPoint> {
    let (vx, vy) = (s.vx as f64, s.vy as f64);
    let speed = vx.hypot(vy) as f32;
    (1..=steps)
        .map(|k| {
            let t = age + STEP_SECONDS * k as f64;
            TrajectoryPoint {
                x: (s.x + vx * t) as f32,
                y: (s.y + vy * t) as f32,
                std_x: 0.0,
                std_y: 0.0,
                heading: s.heading,
                speed,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_velocity_by_hand() {
        // At (100, 50) moving (3, -4) m/s (5 m/s), last seen 0.2 s ago: step 1 is 0.3 s after
        // that observation, step 80 is 8.2 s after it.
        let s = TrackState {
            x: 100.0,
            y: 50.0,
            heading: -0.9273,
            vx: 3.0,
            vy: -4.0,
            valid: true,
            ..TrackState::default()
        };
        let p = constant_velocity(&s, 0.2, 80);
        assert_eq!(p.len(), 80);
        assert!((p[0].x - 100.9).abs() < 1e-4 && (p[0].y - 48.8).abs() < 1e-4);
        assert!((p[79].x - 124.6).abs() < 1e-4 && (p[79].y - 17.2).abs() < 1e-4);
        assert!(p.iter().all(|q| q.speed == 5.0 && q.heading == -0.9273));
        assert!(p.iter().all(|q| q.std_x == 0.0 && q.std_y == 0.0));
    }
}
