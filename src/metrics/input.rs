//! What the metrics read: one scenario's ground-truth tracks and its joint prediction.
//!
//! The serde forms are the `jam metrics` input schema (see [`MetricsCase`]).

use super::config::MotionMetricsConfig;
use crate::error::{Error, Result};
use crate::formats::{in_file, json};
use crate::limits;
use crate::modes::JointModes;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// WOMD object type. The declaration order is Waymo's priority for choosing a joint
/// prediction's type (unset < other < vehicle < pedestrian < cyclist).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectType {
    /// `TYPE_UNSET`.
    Unset,
    /// `TYPE_OTHER`.
    Other,
    /// `TYPE_VEHICLE`.
    Vehicle,
    /// `TYPE_PEDESTRIAN`.
    Pedestrian,
    /// `TYPE_CYCLIST`.
    Cyclist,
}

impl ObjectType {
    /// Every type, in priority order.
    pub const ALL: [ObjectType; 5] = [
        ObjectType::Unset,
        ObjectType::Other,
        ObjectType::Vehicle,
        ObjectType::Pedestrian,
        ObjectType::Cyclist,
    ];

    /// Waymo's enum name, e.g. `TYPE_VEHICLE` (the prefix of breakdown names).
    pub fn waymo_name(self) -> &'static str {
        match self {
            ObjectType::Unset => "TYPE_UNSET",
            ObjectType::Other => "TYPE_OTHER",
            ObjectType::Vehicle => "TYPE_VEHICLE",
            ObjectType::Pedestrian => "TYPE_PEDESTRIAN",
            ObjectType::Cyclist => "TYPE_CYCLIST",
        }
    }

    /// The type of a WOMD `Track.ObjectType` code (0 unset, 1 vehicle, 2 pedestrian,
    /// 3 cyclist, 4 other).
    pub fn from_womd(code: i32) -> Option<ObjectType> {
        match code {
            0 => Some(ObjectType::Unset),
            1 => Some(ObjectType::Vehicle),
            2 => Some(ObjectType::Pedestrian),
            3 => Some(ObjectType::Cyclist),
            4 => Some(ObjectType::Other),
            _ => None,
        }
    }
}

/// One ground-truth state (Waymo's `ObjectState`; single-precision fields as in its proto).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalState {
    /// Box centre x (m).
    pub x: f64,
    /// Box centre y (m).
    pub y: f64,
    /// Box length (m).
    pub length: f32,
    /// Box width (m).
    pub width: f32,
    /// Heading of the box (rad).
    pub heading: f32,
    /// Velocity x (m/s).
    pub vx: f32,
    /// Velocity y (m/s).
    pub vy: f32,
    /// Whether the state is observed.
    pub valid: bool,
}

/// One ground-truth track: `track_len()` states (91 for the challenge), current at index 10.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalTrack {
    /// Track id (the `object_id` predictions refer to).
    pub id: i64,
    /// Object type.
    pub object_type: ObjectType,
    /// The states at the track rate.
    pub states: Vec<EvalState>,
}

/// One agent's predicted positions in one mode (Waymo's `SingleTrajectory`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalTrajectory {
    /// Track id of the predicted agent.
    pub id: i64,
    /// `trajectory_len()` points (16 for the challenge): point i is compared with track index
    /// `(i + 1) · 5 + 10`.
    pub xy: Vec<[f32; 2]>,
}

/// One scene-level joint mode (Waymo's `JointTrajectories`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalMode {
    /// Confidence, not normalised within the scenario (mAP ranks raw confidences across
    /// scenarios).
    pub confidence: f32,
    /// One trajectory per predicted agent.
    pub trajectories: Vec<EvalTrajectory>,
}

/// One scenario to score: every track of the scenario (overlap looks at all of them), the two
/// predicted agents, and the modes in submission order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalScenario {
    /// The scenario id (used in messages only).
    pub scenario_id: String,
    /// All tracks of the scenario.
    pub tracks: Vec<EvalTrack>,
    /// Track ids of the two agents predicted jointly.
    pub predicted_ids: [i64; 2],
    /// The joint modes, at most `max_predictions`.
    pub modes: Vec<EvalMode>,
}

/// The `jam metrics` input: an optional configuration and the scenarios.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsCase {
    /// The configuration; the challenge one when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub config: Option<MotionMetricsConfig>,
    /// The scenarios.
    pub scenarios: Vec<EvalScenario>,
}

impl MetricsCase {
    /// Reads a case from a JSON file of at most [`limits::METRICS_JSON_MAX_BYTES`], nested at
    /// most [`limits::JSON_MAX_DEPTH`] deep. The configuration, when present, is validated.
    pub fn from_json_file(path: impl AsRef<Path>) -> Result<MetricsCase> {
        let path = path.as_ref();
        let case: MetricsCase = json::read(
            path,
            "METRICS_JSON_MAX_BYTES",
            limits::METRICS_JSON_MAX_BYTES,
        )?;
        case.validate_config().map_err(|e| in_file(path, e))?;
        Ok(case)
    }

    /// [`MetricsCase::from_json_file`] on JSON text.
    pub fn from_json_str(text: &str) -> Result<MetricsCase> {
        let case: MetricsCase = json::parse(
            text,
            "metrics JSON",
            "METRICS_JSON_MAX_BYTES",
            limits::METRICS_JSON_MAX_BYTES,
        )?;
        case.validate_config()?;
        Ok(case)
    }

    fn validate_config(&self) -> Result<()> {
        self.config
            .as_ref()
            .map_or(Ok(()), MotionMetricsConfig::validate)
    }
}

/// A validated scenario: the two predicted tracks and each mode's trajectories in the order of
/// `predicted_ids`.
pub(crate) struct ScenarioView<'a> {
    pub tracks: &'a [EvalTrack],
    pub agents: [&'a EvalTrack; 2],
    pub modes: Vec<ModeView<'a>>,
}

/// One validated mode.
pub(crate) struct ModeView<'a> {
    pub confidence: f32,
    /// Per agent (in `predicted_ids` order), its points.
    pub xy: [&'a [[f32; 2]]; 2],
}

impl EvalScenario {
    /// Builds the scenario of a JAM prediction: confidence = the mode's scene-level
    /// probability; each agent's global-frame trajectory sampled at the track steps the
    /// metrics compare (future indices 4, 9, …, 79 → 16 points for the challenge). The modes
    /// keep `JointModes`' order (most probable first); track ids come from the trajectories.
    ///
    /// `tracks` must hold every track of the scenario (see [`EvalScenario::tracks`]). Fails if
    /// the prediction has no global frame (no scene pose), no track ids, or too few steps.
    pub fn from_joint_modes(
        prediction: &JointModes,
        tracks: Vec<EvalTrack>,
        config: &MotionMetricsConfig,
    ) -> Result<EvalScenario> {
        let scenario_id = prediction
            .scenario_id
            .clone()
            .or_else(|| prediction.name.clone())
            .unwrap_or_default();
        let first = prediction.modes.first().ok_or_else(|| {
            Error::Invalid(format!(
                "scenario {scenario_id}: the prediction has no modes"
            ))
        })?;
        let id_of = |a: usize| {
            first.agents[a].track_id.ok_or_else(|| {
                Error::Invalid(format!(
                    "scenario {scenario_id}: agent {a} of the prediction has no track id"
                ))
            })
        };
        let predicted_ids = [id_of(0)?, id_of(1)?];
        // Future index of prediction point i: track step minus the current step, minus one
        // because the future starts one step after the current one.
        let future_indices: Vec<usize> = (0..config.trajectory_len())
            .map(|i| config.prediction_to_track_step(i) - config.current_track_step() - 1)
            .collect();
        let mut modes = Vec::with_capacity(prediction.modes.len());
        for mode in &prediction.modes {
            let mut trajectories = Vec::with_capacity(2);
            for agent in &mode.agents {
                let global = agent.global.as_ref().ok_or_else(|| {
                    Error::Invalid(format!(
                        "scenario {scenario_id}: the prediction has no global-frame \
                         trajectories (the scene has no pose)"
                    ))
                })?;
                let xy = future_indices
                    .iter()
                    .map(|&t| global.get(t).map(|p| [p.x, p.y]))
                    .collect::<Option<Vec<_>>>()
                    .ok_or_else(|| {
                        Error::Invalid(format!(
                            "scenario {scenario_id}: predicted trajectories have {} steps, \
                             the metrics need {}",
                            global.len(),
                            future_indices.last().map_or(0, |t| t + 1)
                        ))
                    })?;
                let id = agent.track_id.ok_or_else(|| {
                    Error::Invalid(format!(
                        "scenario {scenario_id}: a trajectory has no track id"
                    ))
                })?;
                trajectories.push(EvalTrajectory { id, xy });
            }
            modes.push(EvalMode {
                confidence: mode.probability,
                trajectories,
            });
        }
        Ok(EvalScenario {
            scenario_id,
            tracks,
            predicted_ids,
            modes,
        })
    }

    /// Checks the scenario as Waymo's validation does (track lengths, prediction lengths, the
    /// same two objects in every mode and those the required ones), plus: at most
    /// `max_predictions` modes, unique track ids, finite numbers. Returns the resolved view.
    pub(crate) fn view(&self, config: &MotionMetricsConfig) -> Result<ScenarioView<'_>> {
        let id = &self.scenario_id;
        let invalid = |msg: String| Error::Invalid(format!("scenario {id}: {msg}"));

        let [a, b] = self.predicted_ids;
        if a == b {
            return Err(invalid(format!("predicted_ids name object {a} twice")));
        }
        if self.modes.is_empty() {
            return Err(invalid(
                "no modes: every scenario needs a joint prediction".into(),
            ));
        }
        if self.modes.len() > config.max_predictions {
            return Err(invalid(format!(
                "{} modes, more than max_predictions = {}",
                self.modes.len(),
                config.max_predictions
            )));
        }

        let track_len = config.track_len();
        let mut ids = std::collections::HashSet::with_capacity(self.tracks.len());
        for track in &self.tracks {
            if !ids.insert(track.id) {
                return Err(invalid(format!("track id {} appears twice", track.id)));
            }
            if track.states.len() != track_len {
                return Err(invalid(format!(
                    "track {} has {} states, expected {track_len}",
                    track.id,
                    track.states.len()
                )));
            }
            for (t, s) in track.states.iter().enumerate() {
                let finite = s.x.is_finite()
                    && s.y.is_finite()
                    && [s.length, s.width, s.heading, s.vx, s.vy]
                        .iter()
                        .all(|v| v.is_finite());
                if !finite {
                    return Err(invalid(format!(
                        "track {} has a non-finite value at state {t}",
                        track.id
                    )));
                }
            }
        }
        let track_of = |object: i64| {
            self.tracks
                .iter()
                .find(|t| t.id == object)
                .ok_or_else(|| invalid(format!("predicted object {object} has no track")))
        };
        let agents = [track_of(a)?, track_of(b)?];

        let points = config.trajectory_len();
        let mut modes = Vec::with_capacity(self.modes.len());
        for (m, mode) in self.modes.iter().enumerate() {
            if !mode.confidence.is_finite() {
                return Err(invalid(format!("mode {m} has a non-finite confidence")));
            }
            let ids: Vec<i64> = mode.trajectories.iter().map(|t| t.id).collect();
            let same_objects = ids.len() == 2 && ids.contains(&a) && ids.contains(&b);
            if !same_objects {
                return Err(invalid(format!(
                    "mode {m} predicts objects {ids:?}; every mode must predict exactly the \
                     objects of predicted_ids {:?}",
                    self.predicted_ids
                )));
            }
            for t in &mode.trajectories {
                if t.xy.len() != points {
                    return Err(invalid(format!(
                        "mode {m}, object {}: {} predicted points, expected {points}",
                        t.id,
                        t.xy.len()
                    )));
                }
                if t.xy.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(invalid(format!(
                        "mode {m}, object {}: non-finite predicted point",
                        t.id
                    )));
                }
            }
            let xy_of = |object: i64| {
                mode.trajectories
                    .iter()
                    .find(|t| t.id == object)
                    .map_or(&[][..], |t| &t.xy[..])
            };
            modes.push(ModeView {
                confidence: mode.confidence,
                xy: [xy_of(a), xy_of(b)],
            });
        }
        Ok(ScenarioView {
            tracks: &self.tracks,
            agents,
            modes,
        })
    }
}
