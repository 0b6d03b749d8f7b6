//! From scenario files to predictions: the scene pairs of a scenario, the prediction records
//! `jam predict` writes, and the raw-tensor file.
//!
//! ## The prediction JSON (`jam predict --out`)
//!
//! ```json
//! {
//!   "predictions": [{
//!     "pair": "ee519cf571686d19_18_234_interest",  "scenario_id": "ee519cf571686d19",
//!     "frame": "global",                       // "scene" when the pose is unknown
//!     "pose": {"x": .., "y": .., "heading": ..},  // agent 0 at the current step (global)
//!     "track_ids": [625, 2694], "object_types": [1, 2],
//!     "modes": [{                              // most probable first
//!       "index": 3, "probability": 0.41,
//!       "agents": [{"track_id": 625,
//!                   "x": [80 values], "y": [..], "heading": [..], "speed": [..],
//!                   "std_x": [..], "std_y": [..]}, {...agent 1...}]
//!     }, ...]
//!   }],
//!   "errors": [{"pair": "...", "error": "..."}], // pairs or scenarios that could not be predicted
//!   "warnings": ["..."]                      // only when a rule for non-finite input applied
//! }
//! ```
//!
//! x, y, heading are in `frame` (metres, radians); speed in m/s; std_x, std_y in metres along the
//! agent's axes, as the reference's loss reads its scale channels. Steps are 0.1 s apart,
//! starting 0.1 s after the current step.

use crate::error::{Error, Result};
use crate::modes::{AgentTrajectory, JointModes};
use crate::scene::{Pose, Scene};
use candle_core::{Device, Tensor};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::path::Path;

/// One agent's trajectory in a [`PairPrediction`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AgentRecord {
    /// Track id, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track_id: Option<i64>,
    /// Mean x per step (m).
    pub x: Vec<f64>,
    /// Mean y per step (m).
    pub y: Vec<f64>,
    /// Heading of travel per step (rad).
    pub heading: Vec<f32>,
    /// Speed per step (m/s).
    pub speed: Vec<f32>,
    /// Standard deviation along x per step (m).
    pub std_x: Vec<f32>,
    /// Standard deviation along y per step (m).
    pub std_y: Vec<f32>,
}

/// One joint mode in a [`PairPrediction`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeRecord {
    /// The mode's index in the network output.
    pub index: usize,
    /// Scene-level probability.
    pub probability: f32,
    /// Agents 0 and 1.
    pub agents: [AgentRecord; 2],
}

/// The joint modes of one pair, in the global frame when the pose is known.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairPrediction {
    /// The pair's name.
    pub pair: String,
    /// The scenario id, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario_id: Option<String>,
    /// `"global"` or `"scene"`.
    pub frame: String,
    /// The scene pose, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<Pose>,
    /// Track ids of agents 0 and 1, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track_ids: Option<[i64; 2]>,
    /// WOMD object types of agents 0 and 1, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object_types: Option<[i32; 2]>,
    /// The joint modes, most probable first.
    pub modes: Vec<ModeRecord>,
}

/// A pair (or scenario) that could not be predicted.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairFailure {
    /// The pair's name, or the file/scenario for a scenario-level error.
    pub pair: String,
    /// What went wrong.
    pub error: String,
}

/// The file `jam predict --out` writes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PredictionFile {
    /// Predicted pairs.
    pub predictions: Vec<PairPrediction>,
    /// Failures.
    pub errors: Vec<PairFailure>,
    /// Where the scene builder's rules for non-finite input applied
    /// ([`ScenarioInput::warnings`]); left out of the JSON when empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

fn agent_record(a: &AgentTrajectory) -> AgentRecord {
    points_record(a.track_id, a.global.as_ref().unwrap_or(&a.scene))
}

impl PairPrediction {
    /// The record of `modes` for `scene`.
    pub fn new(name: &str, scene: &Scene, modes: &JointModes) -> Self {
        PairPrediction {
            pair: name.to_string(),
            scenario_id: modes.scenario_id.clone(),
            frame: if modes.pose.is_some() {
                "global"
            } else {
                "scene"
            }
            .to_string(),
            pose: modes.pose,
            track_ids: scene.meta.track_ids,
            object_types: scene.meta.object_types,
            modes: mode_records(modes),
        }
    }
}

/// The records of every joint mode, most probable first (global frame when the pose is known).
pub fn mode_records(modes: &JointModes) -> Vec<ModeRecord> {
    modes
        .modes
        .iter()
        .map(|m| ModeRecord {
            index: m.index,
            probability: m.probability,
            agents: [agent_record(&m.agents[0]), agent_record(&m.agents[1])],
        })
        .collect()
}

/// The record of one agent's trajectory points (in whatever frame they are).
pub fn points_record(
    track_id: Option<i64>,
    points: &[crate::modes::TrajectoryPoint],
) -> AgentRecord {
    AgentRecord {
        track_id,
        x: points.iter().map(|p| p.x as f64).collect(),
        y: points.iter().map(|p| p.y as f64).collect(),
        heading: points.iter().map(|p| p.heading).collect(),
        speed: points.iter().map(|p| p.speed).collect(),
        std_x: points.iter().map(|p| p.std_x).collect(),
        std_y: points.iter().map(|p| p.std_y).collect(),
    }
}

/// Writes the raw decoder tensors of `predictions` (one batch row each, in order) to a
/// safetensors file under the reference's names, with the pair names as a JSON list under the
/// metadata key `pairs`.
pub fn write_raw_outputs(path: &Path, predictions: &[(String, JointModes)]) -> Result<()> {
    let first = predictions
        .first()
        .ok_or_else(|| Error::Invalid("no predictions to write".into()))?;
    let r = &first.1.raw;
    let (m, k, t) = (r.marginal_modes, r.joint_modes, r.future_len);
    let p = predictions.len();
    let stack = |get: fn(&JointModes) -> &Vec<f32>, shape: &[usize]| -> Result<Tensor> {
        let mut data = Vec::new();
        for (_, modes) in predictions {
            data.extend_from_slice(get(modes));
        }
        let mut dims = vec![p];
        dims.extend_from_slice(shape);
        Ok(Tensor::from_vec(data, dims, &Device::Cpu)?)
    };
    let tensors = vec![
        (
            "marginal_interactions".to_string(),
            stack(|j| &j.raw.marginal_interactions, &[2, m, t, 4])?,
        ),
        (
            "marginal_scores".to_string(),
            stack(|j| &j.raw.marginal_scores, &[2, m])?,
        ),
        (
            "joint_interactions".to_string(),
            stack(|j| &j.raw.joint_interactions, &[2, k, t, 4])?,
        ),
        (
            "joint_scores".to_string(),
            stack(|j| &j.raw.joint_scores, &[2, k])?,
        ),
    ];
    let names: Vec<&str> = predictions.iter().map(|(n, _)| n.as_str()).collect();
    let mut metadata = HashMap::new();
    metadata.insert("pairs".to_string(), serde_json::to_string(&names)?);
    safetensors::serialize_to_file(tensors, Some(metadata), path)
        .map_err(|e| Error::format(path, format!("writing safetensors: {e}")))
}
