//! # jam
//!
//! Inference for JAM ("Keypoint-Guided Joint Prediction after Classification-Aware Marginal
//! Proposal for Multi-Agent Interaction", IROS 2025) in pure Rust on candle, from weights
//! trained with the reference PyTorch code.
//!
//! ```no_run
//! use jam::{Predictor, Scene};
//! let predictor = Predictor::from_safetensors("weights/jam_paper_f16.safetensors", &candle_core::Device::Cpu)?;
//! let scene = Scene::from_json("examples/intersection.json")?;
//! let modes = predictor.predict(&scene)?;
//! println!("most likely joint mode: p = {:.3}", modes.modes[0].probability);
//! # Ok::<(), jam::Error>(())
//! ```

pub mod error;
pub mod eval;
mod formats;
pub mod limits;
pub mod metrics;
pub mod model;
pub mod modes;
pub mod pipeline;
pub mod predictor;
#[cfg(feature = "render")]
pub mod render;
pub mod scene;
pub mod session;
pub mod submit;
pub mod womd;

pub use error::{Error, ErrorKind, Result};
pub use model::{JamConfig, Kernels};
pub use modes::{
    AgentTrajectory, JointMode, JointModes, MarginalProposal, RawOutputs, TrajectoryPoint,
};
pub use predictor::{Predictor, PredictorOptions, WeightSource};
pub use scene::{
    AgentPair, PairArrays, PairMode, Pose, ScenarioInput, Scene, SceneArrays, SceneBuilder,
    SceneMeta,
};
