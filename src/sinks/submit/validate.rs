//! The evaluation server's rules for an interaction-challenge submission (Waymo's
//! `motion_metrics_utils.cc`, `motion_metrics.cc`), applied before writing and by `--check`.
//!
//! Per scenario entry: a joint prediction; 1 to 6 modes; exactly 2 objects per mode, with ids,
//! the same 2 in every mode; 16 points per object with as many `center_x` as `center_y`; the
//! predicted ids equal to the scenario's `tracks_to_predict` (when the scenario is known).
//! Stricter than the server, by choice: an entry must have a scenario id and at least one mode,
//! and every coordinate and confidence must be finite (the server would score NaN as misses or
//! fail). Per archive member: the submission type and the required metadata (account name,
//! method name, the three `uses_*` flags, the number of parameters).

use super::entry::SUBMISSION_POINTS;
use super::proto::{ChallengeScenarioPredictions, MotionChallengeSubmission, PredictionKind};

/// The most modes the server evaluates per scenario.
pub const MAX_MODES: usize = 6;

/// Why a scenario entry would be refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EntryProblem {
    /// No `scenario_id`.
    NoScenarioId,
    /// No `joint_prediction` (`single` when it has single-object predictions instead).
    NotJoint {
        /// Whether it has single-object predictions.
        single: bool,
    },
    /// No modes.
    NoModes,
    /// More than [`MAX_MODES`] modes.
    TooManyModes {
        /// The modes.
        modes: usize,
    },
    /// A mode without exactly 2 objects.
    ObjectCount {
        /// The mode (0-based, in entry order).
        mode: usize,
        /// Its objects.
        objects: usize,
    },
    /// An object without `object_id`.
    MissingObjectId {
        /// The mode.
        mode: usize,
    },
    /// The same object twice in a mode.
    RepeatedObject {
        /// The mode.
        mode: usize,
        /// The object.
        id: i32,
    },
    /// A mode predicting other objects than the first mode.
    DifferentObjects {
        /// The mode.
        mode: usize,
        /// The first mode's objects (sorted).
        first: [i32; 2],
        /// This mode's objects (sorted).
        found: [i32; 2],
    },
    /// An object without `trajectory`.
    MissingTrajectory {
        /// The mode.
        mode: usize,
        /// The object.
        id: i32,
    },
    /// `center_x` and `center_y` of different lengths.
    UnequalLengths {
        /// The mode.
        mode: usize,
        /// The object.
        id: i32,
        /// `center_x` values.
        x: usize,
        /// `center_y` values.
        y: usize,
    },
    /// Not [`SUBMISSION_POINTS`] points.
    PointCount {
        /// The mode.
        mode: usize,
        /// The object.
        id: i32,
        /// Its points.
        points: usize,
    },
    /// A NaN or infinite coordinate.
    NonFiniteCoordinate {
        /// The mode.
        mode: usize,
        /// The object.
        id: i32,
    },
    /// A NaN or infinite confidence.
    NonFiniteConfidence {
        /// The mode.
        mode: usize,
    },
    /// The predicted objects are not the scenario's tracks to predict.
    WrongObjects {
        /// The predicted ids (sorted).
        predicted: [i32; 2],
        /// The scenario's `tracks_to_predict` ids, in proto order.
        expected: Vec<i64>,
    },
}

impl std::fmt::Display for EntryProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EntryProblem::NoScenarioId => write!(f, "the entry has no scenario_id"),
            EntryProblem::NotJoint { single: true } => write!(
                f,
                "the entry has single-object predictions; the interaction challenge needs a \
                 joint_prediction"
            ),
            EntryProblem::NotJoint { single: false } => {
                write!(f, "the entry has no predictions (no joint_prediction)")
            }
            EntryProblem::NoModes => write!(f, "the joint prediction has no modes"),
            EntryProblem::TooManyModes { modes } => write!(
                f,
                "{modes} modes: the server evaluates at most {MAX_MODES} (and drops the rest)"
            ),
            EntryProblem::ObjectCount { mode, objects } => write!(
                f,
                "mode {mode} has {objects} objects: a joint prediction needs exactly 2"
            ),
            EntryProblem::MissingObjectId { mode } => {
                write!(f, "mode {mode}: an object trajectory has no object_id")
            }
            EntryProblem::RepeatedObject { mode, id } => {
                write!(f, "mode {mode} predicts object {id} twice")
            }
            EntryProblem::DifferentObjects { mode, first, found } => write!(
                f,
                "mode {mode} predicts objects {found:?} but mode 0 {first:?}: every mode must \
                 predict the same objects"
            ),
            EntryProblem::MissingTrajectory { mode, id } => {
                write!(f, "mode {mode}: object {id} has no trajectory")
            }
            EntryProblem::UnequalLengths { mode, id, x, y } => write!(
                f,
                "mode {mode}, object {id}: {x} center_x but {y} center_y values"
            ),
            EntryProblem::PointCount { mode, id, points } => write!(
                f,
                "mode {mode}, object {id}: {points} points, the challenge needs \
                 {SUBMISSION_POINTS} (scenario steps 15, 20, …, 90)"
            ),
            EntryProblem::NonFiniteCoordinate { mode, id } => {
                write!(f, "mode {mode}, object {id}: a NaN or infinite coordinate")
            }
            EntryProblem::NonFiniteConfidence { mode } => {
                write!(f, "mode {mode}: a NaN or infinite confidence")
            }
            EntryProblem::WrongObjects {
                predicted,
                expected,
            } => write!(
                f,
                "the predicted objects {predicted:?} are not the scenario's tracks_to_predict \
                 {expected:?} (the interaction challenge predicts exactly its 2 tracks to \
                 predict)"
            ),
        }
    }
}

/// A valid entry, in short.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EntrySummary {
    /// The scenario id.
    pub scenario_id: String,
    /// Its modes.
    pub modes: usize,
    /// The predicted object ids, sorted.
    pub object_ids: [i32; 2],
}

/// Applies the per-entry rules: a joint prediction; 1 to [`MAX_MODES`] modes; exactly 2
/// objects per mode, with ids, the same 2 in every mode; [`SUBMISSION_POINTS`] points per
/// object with as many `center_x` as `center_y`, all finite, and finite confidences; a scenario
/// id. `tracks_to_predict` are the scenario's ids when it is known, and the predicted ids must
/// then be exactly these.
pub fn validate_entry(
    entry: &ChallengeScenarioPredictions,
    tracks_to_predict: Option<&[i64]>,
) -> Result<EntrySummary, EntryProblem> {
    let scenario_id = match entry.scenario_id.as_deref() {
        Some(id) if !id.is_empty() => id,
        _ => return Err(EntryProblem::NoScenarioId),
    };
    let joint = match &entry.prediction_set {
        Some(PredictionKind::JointPrediction(j)) => j,
        Some(PredictionKind::SinglePredictions(_)) => {
            return Err(EntryProblem::NotJoint { single: true });
        }
        None => return Err(EntryProblem::NotJoint { single: false }),
    };
    let modes = joint.joint_trajectories.len();
    if modes == 0 {
        return Err(EntryProblem::NoModes);
    }
    if modes > MAX_MODES {
        return Err(EntryProblem::TooManyModes { modes });
    }
    let mut first: Option<[i32; 2]> = None;
    for (mode, joint_mode) in joint.joint_trajectories.iter().enumerate() {
        let objects = &joint_mode.trajectories;
        if objects.len() != 2 {
            return Err(EntryProblem::ObjectCount {
                mode,
                objects: objects.len(),
            });
        }
        if joint_mode.confidence.is_some_and(|c| !c.is_finite()) {
            return Err(EntryProblem::NonFiniteConfidence { mode });
        }
        let mut ids = [0i32; 2];
        for (slot, object) in ids.iter_mut().zip(objects) {
            let id = object
                .object_id
                .ok_or(EntryProblem::MissingObjectId { mode })?;
            let trajectory = object
                .trajectory
                .as_ref()
                .ok_or(EntryProblem::MissingTrajectory { mode, id })?;
            let (x, y) = (trajectory.center_x.len(), trajectory.center_y.len());
            if x != y {
                return Err(EntryProblem::UnequalLengths { mode, id, x, y });
            }
            if x != SUBMISSION_POINTS {
                return Err(EntryProblem::PointCount {
                    mode,
                    id,
                    points: x,
                });
            }
            let finite = |v: &[f32]| v.iter().all(|c| c.is_finite());
            if !finite(&trajectory.center_x) || !finite(&trajectory.center_y) {
                return Err(EntryProblem::NonFiniteCoordinate { mode, id });
            }
            *slot = id;
        }
        ids.sort_unstable();
        if ids[0] == ids[1] {
            return Err(EntryProblem::RepeatedObject { mode, id: ids[0] });
        }
        match first {
            None => first = Some(ids),
            Some(first) if first != ids => {
                return Err(EntryProblem::DifferentObjects {
                    mode,
                    first,
                    found: ids,
                });
            }
            Some(_) => {}
        }
    }
    let object_ids = first.ok_or(EntryProblem::NoModes)?;
    if let Some(expected) = tracks_to_predict {
        let mut sorted = expected.to_vec();
        sorted.sort_unstable();
        let predicted: Vec<i64> = object_ids.iter().map(|&i| i64::from(i)).collect();
        if sorted != predicted {
            return Err(EntryProblem::WrongObjects {
                predicted: object_ids,
                expected: expected.to_vec(),
            });
        }
    }
    Ok(EntrySummary {
        scenario_id: scenario_id.to_string(),
        modes,
        object_ids,
    })
}

/// Why a submission's metadata would be refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MetadataProblem {
    /// `submission_type` is not `INTERACTION_PREDICTION`.
    SubmissionType(Option<i32>),
    /// No (or an empty) `account_name`.
    NoAccountName,
    /// No (or an empty) `unique_method_name`.
    NoMethodName,
    /// A required flag that is not set.
    FlagNotSet(&'static str),
    /// No `num_model_parameters`.
    NoParameterCount,
    /// A `num_model_parameters` that is not an integer with a multiplier suffix.
    BadParameterCount(String),
}

impl std::fmt::Display for MetadataProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MetadataProblem::SubmissionType(t) => write!(
                f,
                "submission_type is {}, not INTERACTION_PREDICTION (2)",
                t.map_or("not set".to_string(), |t| t.to_string())
            ),
            MetadataProblem::NoAccountName => write!(
                f,
                "account_name is not set (the e-mail address registered at waymo.com/open)"
            ),
            MetadataProblem::NoMethodName => write!(f, "unique_method_name is not set"),
            MetadataProblem::FlagNotSet(name) => {
                write!(
                    f,
                    "{name} is not set (the server requires it, true or false)"
                )
            }
            MetadataProblem::NoParameterCount => write!(f, "num_model_parameters is not set"),
            MetadataProblem::BadParameterCount(s) => write!(
                f,
                "num_model_parameters `{s}` is not a number with a multiplier suffix such as \
                 200K or 12.2M"
            ),
        }
    }
}

/// Whether `s` is a parameter count as the server asks for it: a whole number (`950`), or a
/// number with one of the suffixes K, M, B, T, optionally with a decimal fraction (`200K`,
/// `12.2M`).
pub fn is_parameter_count(s: &str) -> bool {
    let digits = |d: &str| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit());
    match s.strip_suffix(['K', 'M', 'B', 'T']) {
        None => digits(s),
        Some(number) => match number.split_once('.') {
            Some((whole, fraction)) => digits(whole) && digits(fraction),
            None => digits(number),
        },
    }
}

/// Applies the metadata rules to one archive member (its entries are not looked at).
pub fn validate_metadata(submission: &MotionChallengeSubmission) -> Vec<MetadataProblem> {
    let mut problems = Vec::new();
    let interaction = super::proto::SubmissionType::InteractionPrediction as i32;
    if submission.submission_type != Some(interaction) {
        problems.push(MetadataProblem::SubmissionType(submission.submission_type));
    }
    let set = |s: &Option<String>| s.as_deref().is_some_and(|s| !s.trim().is_empty());
    if !set(&submission.account_name) {
        problems.push(MetadataProblem::NoAccountName);
    }
    if !set(&submission.unique_method_name) {
        problems.push(MetadataProblem::NoMethodName);
    }
    for (name, flag) in [
        ("uses_lidar_data", submission.uses_lidar_data),
        ("uses_camera_data", submission.uses_camera_data),
        (
            "uses_public_model_pretraining",
            submission.uses_public_model_pretraining,
        ),
    ] {
        if flag.is_none() {
            problems.push(MetadataProblem::FlagNotSet(name));
        }
    }
    match submission.num_model_parameters.as_deref() {
        None | Some("") => problems.push(MetadataProblem::NoParameterCount),
        Some(s) if !is_parameter_count(s) => {
            problems.push(MetadataProblem::BadParameterCount(s.to_string()))
        }
        Some(_) => {}
    }
    problems
}
