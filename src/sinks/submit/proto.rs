//! Waymo's challenge submission proto (`waymo.open_dataset.MotionChallengeSubmission`,
//! `motion_submission.proto`) as hand-written `prost` messages.
//!
//! The upstream file is `proto2`: every singular field has presence. It is kept here with
//! `Option` fields, so that a `false` flag or an empty string is written when it is set (the
//! server requires the three `uses_*` flags to be *set*, whatever their value) and a field that
//! is absent can be told from one that is set to its default. Field numbers and types follow the
//! upstream file; the single-agent messages (`PredictionSet` and below) are there so that an
//! archive holding them can be read and reported, not written.

/// The future positions of one object (`Trajectory`): for the challenges, 16 points at 2 Hz, at
/// scenario steps 15, 20, …, 90, in the scenario's global frame.
#[derive(Clone, PartialEq, prost::Message)]
pub struct Trajectory {
    /// x per point (m), packed.
    #[prost(float, repeated, packed = "true", tag = "2")]
    pub center_x: Vec<f32>,
    /// y per point (m), packed.
    #[prost(float, repeated, packed = "true", tag = "3")]
    pub center_y: Vec<f32>,
}

/// One object's trajectory in a single-object prediction (`ScoredTrajectory`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct ScoredTrajectory {
    /// The trajectory.
    #[prost(message, optional, tag = "1")]
    pub trajectory: Option<Trajectory>,
    /// Its confidence.
    #[prost(float, optional, tag = "2")]
    pub confidence: Option<f32>,
}

/// The modes of one object (`SingleObjectPrediction`, motion challenge only).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SingleObjectPrediction {
    /// The object's track id.
    #[prost(int32, optional, tag = "1")]
    pub object_id: Option<i32>,
    /// Up to 6 trajectories.
    #[prost(message, repeated, tag = "2")]
    pub trajectories: Vec<ScoredTrajectory>,
}

/// Single-object predictions of a scenario (`PredictionSet`, motion challenge only).
#[derive(Clone, PartialEq, prost::Message)]
pub struct PredictionSet {
    /// One entry per object to predict.
    #[prost(message, repeated, tag = "1")]
    pub predictions: Vec<SingleObjectPrediction>,
}

/// One object's trajectory within a joint mode (`ObjectTrajectory`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct ObjectTrajectory {
    /// The object's track id (`Track.id`, not its index).
    #[prost(int32, optional, tag = "1")]
    pub object_id: Option<i32>,
    /// Its trajectory.
    #[prost(message, optional, tag = "2")]
    pub trajectory: Option<Trajectory>,
}

/// One joint mode (`ScoredJointTrajectory`): a trajectory per object and a confidence.
#[derive(Clone, PartialEq, prost::Message)]
pub struct ScoredJointTrajectory {
    /// The objects' trajectories (exactly 2 for the interaction challenge).
    #[prost(message, repeated, tag = "2")]
    pub trajectories: Vec<ObjectTrajectory>,
    /// The mode's confidence.
    #[prost(float, optional, tag = "3")]
    pub confidence: Option<f32>,
}

/// The joint modes of a scenario (`JointPrediction`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct JointPrediction {
    /// Up to 6 modes, all for the same objects.
    #[prost(message, repeated, tag = "1")]
    pub joint_trajectories: Vec<ScoredJointTrajectory>,
}

/// What a scenario entry predicts (`ChallengeScenarioPredictions.prediction_set`).
#[derive(Clone, PartialEq, prost::Oneof)]
pub enum PredictionKind {
    /// Single-object predictions (motion challenge).
    #[prost(message, tag = "2")]
    SinglePredictions(PredictionSet),
    /// Joint predictions (interaction challenge).
    #[prost(message, tag = "3")]
    JointPrediction(JointPrediction),
}

/// The predictions for one scenario (`ChallengeScenarioPredictions`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct ChallengeScenarioPredictions {
    /// The scenario id.
    #[prost(string, optional, tag = "1")]
    pub scenario_id: Option<String>,
    /// The predictions.
    #[prost(oneof = "PredictionKind", tags = "2, 3")]
    pub prediction_set: Option<PredictionKind>,
}

/// `MotionChallengeSubmission.SubmissionType`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum SubmissionType {
    /// Unset.
    Unknown = 0,
    /// The motion prediction challenge.
    MotionPrediction = 1,
    /// The interaction prediction challenge.
    InteractionPrediction = 2,
}

/// A challenge submission (`MotionChallengeSubmission`): metadata and scenario entries. An
/// archive may hold several, each with the same metadata and a share of the entries.
#[derive(Clone, PartialEq, prost::Message)]
pub struct MotionChallengeSubmission {
    /// The scenario entries.
    #[prost(message, repeated, tag = "1")]
    pub scenario_predictions: Vec<ChallengeScenarioPredictions>,
    /// The challenge ([`SubmissionType`]).
    #[prost(enumeration = "SubmissionType", optional, tag = "2")]
    pub submission_type: Option<i32>,
    /// The e-mail address registered at waymo.com/open.
    #[prost(string, optional, tag = "3")]
    pub account_name: Option<String>,
    /// The method's name on the leaderboard.
    #[prost(string, optional, tag = "4")]
    pub unique_method_name: Option<String>,
    /// Authors.
    #[prost(string, repeated, tag = "5")]
    pub authors: Vec<String>,
    /// Affiliation.
    #[prost(string, optional, tag = "6")]
    pub affiliation: Option<String>,
    /// A short description of the method.
    #[prost(string, optional, tag = "7")]
    pub description: Option<String>,
    /// A link to a paper or page describing the method.
    #[prost(string, optional, tag = "8")]
    pub method_link: Option<String>,
    /// Whether the model uses the lidar data (required).
    #[prost(bool, optional, tag = "9")]
    pub uses_lidar_data: Option<bool>,
    /// Whether the model uses the camera data (required).
    #[prost(bool, optional, tag = "10")]
    pub uses_camera_data: Option<bool>,
    /// Whether the model was pre-trained from public LLM/VLMs (required).
    #[prost(bool, optional, tag = "11")]
    pub uses_public_model_pretraining: Option<bool>,
    /// The model's number of parameters, an integer with a multiplier suffix such as `12.2M`
    /// (required).
    #[prost(string, optional, tag = "12")]
    pub num_model_parameters: Option<String>,
    /// The public models used, if any.
    #[prost(string, repeated, tag = "13")]
    pub public_model_names: Vec<String>,
}
