//! One scenario's submission entry from its joint modes, as the reference's
//! `submission_interactive.py` builds it.

use super::proto::{
    ChallengeScenarioPredictions, JointPrediction, ObjectTrajectory, PredictionKind,
    ScoredJointTrajectory, Trajectory,
};
use crate::error::{Error, Result};
use crate::modes::{JointMode, JointModes};

/// Points per submitted trajectory: 8 s at 2 Hz.
pub const SUBMISSION_POINTS: usize = 16;

/// The future step (0-based at 10 Hz, step 0 is 0.1 s after the current step) of submission
/// point `i`: the server wants scenario steps 15, 20, …, 90, i.e. current step 10 plus
/// 5·(i + 1), which is future step 5·(i + 1) − 1 = 4, 9, …, 79 (the reference's `[4::5]`).
pub fn submission_future_step(i: usize) -> usize {
    5 * (i + 1) - 1
}

/// The entry of one scenario: its id, and its joint modes **in network order** (the order of
/// the model's mode queries, not sorted by probability), each with the scene-level
/// probability as confidence (softmax over modes of the two agents' joint scores summed) and
/// both agents' 16 points ([`submission_future_step`]) in the global frame, under their track
/// ids.
///
/// The global points are the modes' own ([`crate::modes::AgentTrajectory::global`]): scene-frame
/// points rotated and translated by agent 0's current pose in `f64` — the pose as the scenario
/// gives it, as the reference's inverse transform uses it (its normalisation goes through an
/// `f32` centre, its inverse does not) — then rounded to `f32`, the proto's type.
///
/// Fails when the prediction has no scenario id, no modes, no track ids or no global frame
/// (the scene had no pose), a track id outside `int32`, or fewer than 80 future steps.
pub fn scenario_entry(modes: &JointModes) -> Result<ChallengeScenarioPredictions> {
    let scenario_id = modes
        .scenario_id
        .clone()
        .ok_or_else(|| Error::Invalid("the prediction has no scenario id".into()))?;
    let fail = |m: String| Error::Invalid(format!("scenario {scenario_id}: {m}"));
    let mut ordered: Vec<&JointMode> = modes.modes.iter().collect();
    ordered.sort_by_key(|m| m.index);
    if ordered.is_empty() {
        return Err(fail("the prediction has no modes".into()));
    }
    let mut joint_trajectories = Vec::with_capacity(ordered.len());
    for mode in ordered {
        let mut trajectories = Vec::with_capacity(2);
        for (a, agent) in mode.agents.iter().enumerate() {
            let id = agent
                .track_id
                .ok_or_else(|| fail(format!("agent {a} has no track id")))?;
            let object_id = i32::try_from(id)
                .map_err(|_| fail(format!("track id {id} does not fit the proto's int32")))?;
            let global = agent.global.as_ref().ok_or_else(|| {
                fail("the prediction has no global frame (the scene has no pose)".into())
            })?;
            let points = (0..SUBMISSION_POINTS)
                .map(|i| global.get(submission_future_step(i)))
                .collect::<Option<Vec<_>>>()
                .ok_or_else(|| {
                    fail(format!(
                        "the model predicts {} future steps; a submission needs {} (8 s)",
                        global.len(),
                        submission_future_step(SUBMISSION_POINTS - 1) + 1
                    ))
                })?;
            trajectories.push(ObjectTrajectory {
                object_id: Some(object_id),
                trajectory: Some(Trajectory {
                    center_x: points.iter().map(|p| p.x).collect(),
                    center_y: points.iter().map(|p| p.y).collect(),
                }),
            });
        }
        joint_trajectories.push(ScoredJointTrajectory {
            trajectories,
            confidence: Some(mode.probability),
        });
    }
    Ok(ChallengeScenarioPredictions {
        scenario_id: Some(scenario_id),
        prediction_set: Some(PredictionKind::JointPrediction(JointPrediction {
            joint_trajectories,
        })),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sixteen_steps_are_scenario_steps_15_to_90() {
        // Scenario step = current step 10 + 1 + future step.
        let steps: Vec<usize> = (0..SUBMISSION_POINTS)
            .map(|i| 10 + 1 + submission_future_step(i))
            .collect();
        assert_eq!(steps, (15..=90).step_by(5).collect::<Vec<_>>());
    }
}
