//! The prediction: scene-level joint modes, marginal proposals and the raw tensors.
//!
//! Frames: the **scene frame** is agent 0's frame at the current step (origin at agent 0, +x
//! along its heading), the frame of every [`crate::Scene`] array. The **global frame** is the
//! frame the scene pose ([`crate::scene::Pose`]) is given in (for WOMD: the scenario's
//! world frame); global outputs exist only when the scene has a pose.

use crate::scene::{HISTORY, Pose, STATE_DIM, Scene, wrap_to_pi_f64};
use serde::{Deserialize, Serialize};

/// Time between two predicted steps (s): [`crate::scene::STEP_SECONDS`] in `f32`.
pub const STEP_SECONDS: f32 = crate::scene::STEP_SECONDS as f32;

/// One predicted state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryPoint {
    /// Mean position x (m).
    pub x: f32,
    /// Mean position y (m).
    pub y: f32,
    /// Standard deviation along x (m): `exp(clamp(raw, 0, 5))` of raw channel 2, as the
    /// reference's loss reads it.
    pub std_x: f32,
    /// Standard deviation along y (m), from raw channel 3 likewise.
    pub std_y: f32,
    /// Heading of travel (rad), from the step's displacement (the previous heading where the
    /// agent does not move; the current heading before it first moves).
    pub heading: f32,
    /// Speed (m/s): the step's displacement over 0.1 s.
    pub speed: f32,
}

/// One agent's trajectory in one mode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AgentTrajectory {
    /// Track id of the agent, when the scene knows it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track_id: Option<i64>,
    /// The future steps in the scene frame, [`crate::JamConfig::future_len`] of them (the
    /// paper's 80: t = 11..=90 at 10 Hz).
    pub scene: Vec<TrajectoryPoint>,
    /// The same steps in the global frame (headings rotated by the pose), when the pose is known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub global: Option<Vec<TrajectoryPoint>>,
}

/// One scene-level joint mode: a future for both target agents.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointMode {
    /// The mode's index in the network output (before sorting).
    pub index: usize,
    /// Scene-level probability: softmax over modes of the two agents' joint scores summed.
    pub probability: f32,
    /// Agents 0 and 1.
    pub agents: [AgentTrajectory; 2],
}

/// One stage-1 marginal proposal of one agent.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MarginalProposal {
    /// The proposal's index among the marginal mode queries.
    pub index: usize,
    /// Softmax of the agent's marginal scores.
    pub probability: f32,
    /// The future steps in the scene frame.
    pub trajectory: Vec<TrajectoryPoint>,
}

/// The raw decoder outputs of one scene, flat row-major, under the reference's names.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RawOutputs {
    /// `[2, M, T, 4]`: mean x, mean y (scene frame), raw scale x, raw scale y.
    pub marginal_interactions: Vec<f32>,
    /// `[2, M]` marginal mode logits.
    pub marginal_scores: Vec<f32>,
    /// `[2, K, T, 4]`, channels as above.
    pub joint_interactions: Vec<f32>,
    /// `[2, K]` joint mode logits per agent.
    pub joint_scores: Vec<f32>,
    /// M: marginal proposals per agent.
    pub marginal_modes: usize,
    /// K: joint modes.
    pub joint_modes: usize,
    /// T: future steps.
    pub future_len: usize,
}

/// The prediction for one scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointModes {
    /// The scene's name, when it has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The scene's scenario id, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario_id: Option<String>,
    /// The scene pose used for the global frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<Pose>,
    /// The K joint modes, most probable first.
    pub modes: Vec<JointMode>,
    /// Per agent, the stage-1 proposals, most probable first.
    pub marginals: [Vec<MarginalProposal>; 2],
    /// The raw tensors.
    pub raw: RawOutputs,
}

fn softmax(logits: &[f32]) -> Vec<f32> {
    let max = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let exps: Vec<f32> = logits.iter().map(|&l| (l - max).exp()).collect();
    let sum: f32 = exps.iter().sum();
    exps.into_iter().map(|e| e / sum).collect()
}

/// Converts `future_len` rows of 4 raw channels into trajectory points, starting from the
/// agent's current position and heading.
fn trajectory(raw: &[f32], start: (f32, f32, f32)) -> Vec<TrajectoryPoint> {
    let (mut px, mut py, mut heading) = start;
    raw.chunks_exact(4)
        .map(|c| {
            let (dx, dy) = (c[0] - px, c[1] - py);
            let dist = dx.hypot(dy);
            if dist > 1e-6 {
                heading = dy.atan2(dx);
            }
            (px, py) = (c[0], c[1]);
            TrajectoryPoint {
                x: c[0],
                y: c[1],
                std_x: c[2].clamp(0.0, 5.0).exp(),
                std_y: c[3].clamp(0.0, 5.0).exp(),
                heading,
                speed: dist / STEP_SECONDS,
            }
        })
        .collect()
}

fn to_global(points: &[TrajectoryPoint], pose: &Pose) -> Vec<TrajectoryPoint> {
    points
        .iter()
        .map(|p| {
            let (x, y, heading) = p.global(pose);
            TrajectoryPoint {
                x: x as f32,
                y: y as f32,
                heading,
                ..*p
            }
        })
        .collect()
}

impl TrajectoryPoint {
    /// This scene-frame point's position (m, in `f64`, so that large map coordinates keep
    /// their precision) and heading (rad, wrapped to [−π, π)) in the global frame that `pose`
    /// places the scene in. [`AgentTrajectory::global`] holds the same values rounded to
    /// `f32`; the C and Python front ends report these.
    pub fn global(&self, pose: &Pose) -> (f64, f64, f32) {
        let (x, y) = pose.to_global(f64::from(self.x), f64::from(self.y));
        let heading = wrap_to_pi_f64(f64::from(self.heading) + pose.heading) as f32;
        (x, y, heading)
    }
}

/// Current (x, y, heading) of target agents 0 and 1.
fn current_states(scene: &Scene) -> [(f32, f32, f32); 2] {
    let cur = |rows: &[f32]| {
        let r = &rows[(HISTORY - 1) * STATE_DIM..];
        (r[0], r[1], r[2])
    };
    [cur(scene.ego_state()), cur(scene.neighbors_state())]
}

impl JointModes {
    /// Assembles the prediction of `scene` from its raw decoder outputs.
    pub fn from_raw(scene: &Scene, raw: RawOutputs) -> JointModes {
        let (m, k, t) = (raw.marginal_modes, raw.joint_modes, raw.future_len);
        let starts = current_states(scene);
        let pose = scene.meta.pose;
        let ids = scene.meta.track_ids;
        let scene_scores: Vec<f32> = (0..k)
            .map(|j| raw.joint_scores[j] + raw.joint_scores[k + j])
            .collect();
        let probs = softmax(&scene_scores);
        let mut modes: Vec<JointMode> = (0..k)
            .map(|j| {
                let agent = |a: usize| {
                    let off = (a * k + j) * t * 4;
                    let scene_pts =
                        trajectory(&raw.joint_interactions[off..off + t * 4], starts[a]);
                    AgentTrajectory {
                        track_id: ids.map(|i| i[a]),
                        global: pose.map(|p| to_global(&scene_pts, &p)),
                        scene: scene_pts,
                    }
                };
                JointMode {
                    index: j,
                    probability: probs[j],
                    agents: [agent(0), agent(1)],
                }
            })
            .collect();
        modes.sort_by(|a, b| b.probability.total_cmp(&a.probability));
        let marginals = [0, 1].map(|a| {
            let probs = softmax(&raw.marginal_scores[a * m..(a + 1) * m]);
            let mut props: Vec<MarginalProposal> = (0..m)
                .map(|i| {
                    let off = (a * m + i) * t * 4;
                    MarginalProposal {
                        index: i,
                        probability: probs[i],
                        trajectory: trajectory(
                            &raw.marginal_interactions[off..off + t * 4],
                            starts[a],
                        ),
                    }
                })
                .collect();
            props.sort_by(|a, b| b.probability.total_cmp(&a.probability));
            props
        });
        JointModes {
            name: scene.meta.name.clone(),
            scenario_id: scene.meta.scenario_id.clone(),
            pose,
            modes,
            marginals,
            raw,
        }
    }

    /// Scene-level mode probabilities in network order (what the reference's submission code
    /// computes: softmax over modes of the joint scores summed over agents).
    pub fn probabilities_in_network_order(&self) -> Vec<f32> {
        let mut p = vec![0.0; self.modes.len()];
        for m in &self.modes {
            p[m.index] = m.probability;
        }
        p
    }
}

/// Index of the future step `seconds` after the current step (3 s → 29; anything up to the
/// first step → 0). Whether the model predicts that far is the model's
/// [`crate::JamConfig::future_len`]; [`AgentTrajectory::at_seconds`] checks it.
pub fn step_at_seconds(seconds: f32) -> usize {
    let step = (seconds / STEP_SECONDS).round();
    if step.is_nan() || step < 1.0 {
        return 0;
    }
    (step as usize).saturating_sub(1)
}

impl AgentTrajectory {
    /// The scene-frame point `seconds` after the current step ([`step_at_seconds`]), or `None`
    /// past the model's last predicted step.
    pub fn at_seconds(&self, seconds: f32) -> Option<&TrajectoryPoint> {
        self.scene.get(step_at_seconds(seconds))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point's global position keeps f64 (a large map coordinate plus a small offset is
    /// exact), and its heading wraps into [−π, π): values worked out by hand.
    #[test]
    fn global_points_keep_f64_positions_and_wrap_headings() {
        use std::f64::consts::{FRAC_PI_2, PI};
        let pose = Pose {
            x: 4_000_000.25,
            y: -21.0,
            heading: FRAC_PI_2,
        };
        let p = |heading: f32| TrajectoryPoint {
            x: 1.0,
            y: 0.5,
            std_x: 1.0,
            std_y: 1.0,
            heading,
            speed: 0.0,
        };
        // Rotated by +90°: (1, 0.5) → (−0.5, 1).
        let (x, y, h) = p(0.0).global(&pose);
        assert_eq!((x, y), (4_000_000.25 - 0.5, -20.0));
        assert!((f64::from(h) - FRAC_PI_2).abs() < 1e-6);
        // π/2 + π/2 = π wraps to −π; 3π/2 − … wraps to −π/2.
        assert!((f64::from(p(FRAC_PI_2 as f32).global(&pose).2) + PI).abs() < 1e-6);
        assert!((f64::from(p(PI as f32).global(&pose).2) + FRAC_PI_2).abs() < 1e-6);
    }

    /// Worked by hand: from (0, 0) heading 0.3, steps (1, 0), (1, 0) (standing), (1, 1):
    /// speeds 10, 0, 10 m/s; headings 0, 0 (kept), π/2; std = exp(clamp(raw, 0, 5)).
    #[test]
    fn derived_heading_speed_and_std() {
        let raw = [1.0, 0.0, -1.0, 0.5, 1.0, 0.0, 7.0, 0.0, 1.0, 1.0, 0.0, 0.0];
        let p = trajectory(&raw, (0.0, 0.0, 0.3));
        assert!((p[0].speed - 10.0).abs() < 1e-5 && p[0].heading.abs() < 1e-7);
        assert_eq!(p[0].std_x, 1.0);
        assert!((p[0].std_y - 0.5f32.exp()).abs() < 1e-6);
        assert_eq!(p[1].speed, 0.0);
        assert_eq!(p[1].heading, 0.0);
        assert!((p[1].std_x - 5.0f32.exp()).abs() < 1e-3);
        assert!((p[2].heading - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
        assert!((p[2].speed - 10.0).abs() < 1e-5);
    }

    /// By hand: 0.1 s per step, step 0 is 0.1 s after the current step; no cap at 80 steps,
    /// a trajectory answers only for the steps it has.
    #[test]
    fn steps_follow_the_trajectory_length() {
        assert_eq!(step_at_seconds(3.0), 29);
        assert_eq!(step_at_seconds(8.0), 79);
        assert_eq!(step_at_seconds(9.0), 89);
        assert_eq!(step_at_seconds(0.0), 0);
        assert_eq!(step_at_seconds(-1.0), 0);
        assert_eq!(step_at_seconds(f32::NAN), 0);
        let point = |x| TrajectoryPoint {
            x,
            y: 0.0,
            std_x: 1.0,
            std_y: 1.0,
            heading: 0.0,
            speed: 0.0,
        };
        let short = AgentTrajectory {
            track_id: None,
            scene: (0..60).map(|i| point(i as f32)).collect(),
            global: None,
        };
        assert_eq!(short.at_seconds(6.0).map(|p| p.x), Some(59.0));
        assert!(short.at_seconds(6.1).is_none());
        assert!(short.at_seconds(8.0).is_none());
    }

    #[test]
    fn softmax_sums_to_one() {
        let p = softmax(&[1.0, 2.0, 3.0]);
        // e^-2, e^-1, 1 over their sum.
        let z = (-2f32).exp() + (-1f32).exp() + 1.0;
        assert!((p[2] - 1.0 / z).abs() < 1e-7);
        assert!((p.iter().sum::<f32>() - 1.0).abs() < 1e-6);
    }
}
