//! The result handle: one pair's joint modes, marginal proposals and raw tensors, and the
//! functions that read it.

use crate::ffi::{Out, arg, free_handle};
use crate::status::{Failure, JamStatus, boundary};
use jam_core::modes::{JointModes, RawOutputs, TrajectoryPoint};
use jam_core::scene::Pose;

/// One predicted state. In the global frame when the result has a pose (`JamResultInfo`),
/// else in the scene frame (agent 0 at the origin facing +x at the current step).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JamPoint {
    /// Mean position x (m).
    pub x: f64,
    /// Mean position y (m).
    pub y: f64,
    /// Heading of travel (rad, in [-pi, pi]), from the step's displacement (the previous
    /// heading while the agent does not move).
    pub heading: f32,
    /// Speed (m/s): the step's displacement over 0.1 s.
    pub speed: f32,
    /// Standard deviation of the position (m) along the agent's first axis:
    /// exp(clamp(raw, 0, 5)) of the network's scale channel, as the reference's loss reads it.
    pub sigma_x: f32,
    /// Standard deviation along the agent's second axis (m), likewise.
    pub sigma_y: f32,
}

/// A pose: position (m) and heading (rad).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JamPose {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Heading (rad).
    pub heading: f64,
}

/// What a result holds.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JamResultInfo {
    /// K: joint modes (`jam_result_mode` ranks 0..K-1).
    pub num_modes: usize,
    /// M: marginal proposals per agent (`jam_result_proposal` ranks 0..M-1).
    pub num_proposals: usize,
    /// T: points per trajectory, 0.1 s apart, the first 0.1 s after the current step.
    pub num_steps: usize,
    /// Whether `track_ids` is known (always for scenario predictions).
    pub has_track_ids: bool,
    /// Track ids of agents 0 and 1.
    pub track_ids: [i64; 2],
    /// Whether `pose` is known (always for scenario predictions). When it is, every
    /// `JamPoint` of the result is in the global frame; when not, in the scene frame.
    pub has_pose: bool,
    /// The scene frame in the global frame: agent 0's position and heading at the current step.
    pub pose: JamPose,
}

/// One scene-level joint mode: a future for both agents.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct JamMode {
    /// The mode's probability: softmax over the modes of the two agents' joint scores summed.
    pub probability: f32,
    /// The mode's index in the network output (`JamRawOutputs`), before sorting.
    pub index: usize,
    /// Per agent (0, 1), `num_steps` points, owned by the result: valid until it is freed.
    pub agents: [*const JamPoint; 2],
}

/// One stage-1 marginal proposal of one agent.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct JamProposal {
    /// Softmax of the agent's marginal scores.
    pub probability: f32,
    /// The proposal's index among the marginal mode queries (`JamRawOutputs`).
    pub index: usize,
    /// `num_steps` points, owned by the result: valid until it is freed.
    pub points: *const JamPoint,
}

/// The raw decoder outputs of one pair, flat row-major float arrays under the reference's
/// names, in the scene frame (agent 0 at the origin facing +x). Channels of the
/// interaction arrays: mean x, mean y, raw scale x, raw scale y. The arrays are owned by the
/// result: valid until it is freed.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct JamRawOutputs {
    /// `[2, M, T, 4]`.
    pub marginal_interactions: *const f32,
    /// Elements in `marginal_interactions` (2·M·T·4).
    pub marginal_interactions_len: usize,
    /// `[2, M]`: marginal mode logits.
    pub marginal_scores: *const f32,
    /// Elements in `marginal_scores` (2·M).
    pub marginal_scores_len: usize,
    /// `[2, K, T, 4]`.
    pub joint_interactions: *const f32,
    /// Elements in `joint_interactions` (2·K·T·4).
    pub joint_interactions_len: usize,
    /// `[2, K]`: joint mode logits per agent.
    pub joint_scores: *const f32,
    /// Elements in `joint_scores` (2·K).
    pub joint_scores_len: usize,
    /// M.
    pub marginal_modes: usize,
    /// K.
    pub joint_modes: usize,
    /// T.
    pub future_steps: usize,
}

struct Mode {
    probability: f32,
    index: usize,
    agents: [Vec<JamPoint>; 2],
}

struct Proposal {
    probability: f32,
    index: usize,
    points: Vec<JamPoint>,
}

/// One pair's prediction (opaque): K joint modes, most probable first, the marginal proposals
/// of both agents and the raw tensors. Immutable: any number of threads may read one result at
/// once. Free it with `jam_result_free`; everything it hands out lives until then.
pub struct JamResult {
    info: JamResultInfo,
    modes: Vec<Mode>,
    proposals: [Vec<Proposal>; 2],
    raw: RawOutputs,
}

/// A scene-frame point in the frame the result reports: global (positions in f64, so that
/// large map coordinates keep their precision) when the pose is known.
fn point(p: &TrajectoryPoint, pose: Option<&Pose>) -> JamPoint {
    let (x, y, heading) = match pose {
        Some(pose) => p.global(pose),
        None => (f64::from(p.x), f64::from(p.y), p.heading),
    };
    JamPoint {
        x,
        y,
        heading,
        speed: p.speed,
        sigma_x: p.std_x,
        sigma_y: p.std_y,
    }
}

fn points(trajectory: &[TrajectoryPoint], pose: Option<&Pose>) -> Vec<JamPoint> {
    trajectory.iter().map(|p| point(p, pose)).collect()
}

/// Map-frame points (a session's fallbacks) as the C API reports them.
pub(crate) fn map_points(trajectory: &[TrajectoryPoint]) -> Vec<JamPoint> {
    points(trajectory, None)
}

impl JamResult {
    /// The C view of one prediction.
    pub(crate) fn new(modes: JointModes) -> JamResult {
        let pose = modes.pose;
        let track_ids = modes.modes.first().and_then(|m| {
            let [a, b] = &m.agents;
            Some([a.track_id?, b.track_id?])
        });
        let info = JamResultInfo {
            num_modes: modes.raw.joint_modes,
            num_proposals: modes.raw.marginal_modes,
            num_steps: modes.raw.future_len,
            has_track_ids: track_ids.is_some(),
            track_ids: track_ids.unwrap_or([0, 0]),
            has_pose: pose.is_some(),
            pose: pose.map_or(JamPose::default(), |p| JamPose {
                x: p.x,
                y: p.y,
                heading: p.heading,
            }),
        };
        let pose = pose.as_ref();
        let result_modes = modes
            .modes
            .iter()
            .map(|m| Mode {
                probability: m.probability,
                index: m.index,
                agents: [0, 1].map(|a| points(&m.agents[a].scene, pose)),
            })
            .collect();
        let proposals = [0, 1].map(|a| {
            modes.marginals[a]
                .iter()
                .map(|p| Proposal {
                    probability: p.probability,
                    index: p.index,
                    points: points(&p.trajectory, pose),
                })
                .collect()
        });
        JamResult {
            info,
            modes: result_modes,
            proposals,
            raw: modes.raw,
        }
    }
}

/// Writes what the result holds (sizes, track ids, pose) to `*out`. Errors:
/// `JAM_ERROR_NULL_ARGUMENT`.
///
/// # Safety
/// `result` is NULL or a live result; `out` is NULL or points to a writable `JamResultInfo`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_result_info(
    result: *const JamResult,
    out: *mut JamResultInfo,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `result`.
        let result = unsafe { arg(result, "result") }?;
        let out = Out::new(out, "out")?;
        // SAFETY: `out` points to a writable `JamResultInfo` (the caller's contract).
        unsafe { out.write(result.info) };
        Ok(())
    })
}

/// Writes joint mode `rank` (0 = most probable) to `*out`; its point arrays belong to the
/// result. Errors: `JAM_ERROR_NULL_ARGUMENT`, `JAM_ERROR_INVALID_INPUT` (`rank` >= K).
///
/// # Safety
/// `result` is NULL or a live result; `out` is NULL or points to a writable `JamMode`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_result_mode(
    result: *const JamResult,
    rank: usize,
    out: *mut JamMode,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `result`.
        let result = unsafe { arg(result, "result") }?;
        let out = Out::new(out, "out")?;
        let Some(m) = result.modes.get(rank) else {
            return Err(Failure::invalid(format!(
                "mode rank {rank} is outside the result's {} modes",
                result.modes.len()
            )));
        };
        let mode = JamMode {
            probability: m.probability,
            index: m.index,
            agents: [m.agents[0].as_ptr(), m.agents[1].as_ptr()],
        };
        // SAFETY: `out` points to a writable `JamMode` (the caller's contract).
        unsafe { out.write(mode) };
        Ok(())
    })
}

/// Writes marginal proposal `rank` (0 = most probable) of agent `agent` (0 or 1) to `*out`;
/// its points belong to the result. Errors: `JAM_ERROR_NULL_ARGUMENT`,
/// `JAM_ERROR_INVALID_INPUT` (`agent` > 1 or `rank` >= M).
///
/// # Safety
/// `result` is NULL or a live result; `out` is NULL or points to a writable `JamProposal`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_result_proposal(
    result: *const JamResult,
    agent: usize,
    rank: usize,
    out: *mut JamProposal,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `result`.
        let result = unsafe { arg(result, "result") }?;
        let out = Out::new(out, "out")?;
        let Some(proposals) = result.proposals.get(agent) else {
            return Err(Failure::invalid(format!("agent {agent} is not 0 or 1")));
        };
        let Some(p) = proposals.get(rank) else {
            return Err(Failure::invalid(format!(
                "proposal rank {rank} is outside agent {agent}'s {} proposals",
                proposals.len()
            )));
        };
        let proposal = JamProposal {
            probability: p.probability,
            index: p.index,
            points: p.points.as_ptr(),
        };
        // SAFETY: `out` points to a writable `JamProposal` (the caller's contract).
        unsafe { out.write(proposal) };
        Ok(())
    })
}

/// Writes the raw decoder outputs to `*out`; the arrays belong to the result. Errors:
/// `JAM_ERROR_NULL_ARGUMENT`.
///
/// # Safety
/// `result` is NULL or a live result; `out` is NULL or points to a writable `JamRawOutputs`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_result_raw(
    result: *const JamResult,
    out: *mut JamRawOutputs,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `result`.
        let result = unsafe { arg(result, "result") }?;
        let out = Out::new(out, "out")?;
        let r = &result.raw;
        let raw = JamRawOutputs {
            marginal_interactions: r.marginal_interactions.as_ptr(),
            marginal_interactions_len: r.marginal_interactions.len(),
            marginal_scores: r.marginal_scores.as_ptr(),
            marginal_scores_len: r.marginal_scores.len(),
            joint_interactions: r.joint_interactions.as_ptr(),
            joint_interactions_len: r.joint_interactions.len(),
            joint_scores: r.joint_scores.as_ptr(),
            joint_scores_len: r.joint_scores.len(),
            marginal_modes: r.marginal_modes,
            joint_modes: r.joint_modes,
            future_steps: r.future_len,
        };
        // SAFETY: `out` points to a writable `JamRawOutputs` (the caller's contract).
        unsafe { out.write(raw) };
        Ok(())
    })
}

/// Frees a result and sets `*result` to NULL; every pointer it handed out becomes invalid.
/// `result` NULL or `*result` NULL is a no-op (`JAM_OK`).
///
/// # Safety
/// `result` is NULL or points to a pointer that is NULL or came from a `jam_predict*`
/// function and has not been freed; no other call is using the result.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_result_free(result: *mut *mut JamResult) -> JamStatus {
    // SAFETY: the caller's contract for `result`.
    boundary(|| unsafe { free_handle(result, "result") })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Worked by hand: the pose (10, 20, pi/2) maps scene (1, 0) to (10, 21) and heading 0 to
    /// pi/2; 3pi/2 wraps to -pi/2, pi to -pi, and -3 stays.
    #[test]
    fn global_points() {
        use std::f64::consts::FRAC_PI_2;
        let pose = Pose {
            x: 10.0,
            y: 20.0,
            heading: FRAC_PI_2,
        };
        let p = TrajectoryPoint {
            x: 1.0,
            y: 0.0,
            std_x: 1.5,
            std_y: 2.5,
            heading: 0.0,
            speed: 3.0,
        };
        let g = point(&p, Some(&pose));
        assert!((g.x - 10.0).abs() < 1e-12 && (g.y - 21.0).abs() < 1e-12);
        assert!((f64::from(g.heading) - FRAC_PI_2).abs() < 1e-6);
        assert_eq!((g.speed, g.sigma_x, g.sigma_y), (3.0, 1.5, 2.5));
        let scene = point(&p, None);
        assert_eq!((scene.x, scene.y, scene.heading), (1.0, 0.0, 0.0));
    }
}
