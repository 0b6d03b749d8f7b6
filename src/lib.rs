//! # jam
//!
//! Inference for JAM ("Keypoint-Guided Joint Prediction after Classification-Aware Marginal
//! Proposal for Multi-Agent Interaction", IROS 2025) in pure Rust on candle, from weights
//! trained with the reference PyTorch code.
//!
//! Weights in, a scene in, six scene-level joint modes out (the README's first example; the
//! crate's README documents the rest, from the scene builder to the C and Python front ends):
//!
//! ```no_run
//! # fn main() -> jam::Result<()> {
//! use jam::{Predictor, Scene};
//!
//! let predictor = Predictor::load("weights/jam_paper_f16.safetensors", &candle_core::Device::Cpu)?;
//! let scene = Scene::from_json("examples/intersection.json")?;   // or Scene::from_npz, Scene::new
//! let modes = predictor.predict(&scene)?;                          // predict_batch(&[Scene]) for batches
//! for mode in &modes.modes {                                       // most probable first
//!     if let Some(a0) = mode.agents[0].at_seconds(8.0) {            // None past the model's future_len
//!         println!("p = {:.3}: agent 0 at ({:.1}, {:.1}) after 8 s", mode.probability, a0.x, a0.y);
//!     }
//! }
//! # Ok(())
//! # }
//! ```
//!
//! With `default-features = false` the crate is the library alone, without the `cli` (the
//! `jam` binary) and `render` (`jam::sinks::render`) features. Every error is an [`Error`] with an
//! [`ErrorKind`].

pub mod error;
pub mod eval;
mod formats;
pub mod limits;
pub mod metrics;
pub mod model;
pub mod modes;
pub mod predictor;
pub mod scene;
pub mod session;
pub mod sinks;
pub mod sources;

pub use error::{Error, ErrorKind, Result};
pub use model::weights::LayerPrecision;
pub use model::{JamConfig, Kernels, Precision};
pub use modes::{
    AgentTrajectory, JointMode, JointModes, MarginalProposal, RawOutputs, TrajectoryPoint,
};
pub use predictor::{Predictor, PredictorOptions, WeightSource};
pub use scene::{
    AgentPair, PairArrays, PairMode, Pose, ScenarioInput, Scene, SceneArrays, SceneBuilder,
    SceneMeta,
};

#[cfg(test)]
mod readme {
    /// The crate's front page shows the README's first example, line for line.
    #[test]
    fn the_front_page_shows_the_readme_example() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let Ok(readme) = std::fs::read_to_string(root.join("README.md")) else {
            panic!("README.md is part of the crate");
        };
        let Some((_, rest)) = readme.split_once("```rust\n") else {
            panic!("README.md has no Rust example");
        };
        let example = rest.split("```").next().unwrap_or_default();
        let lib = include_str!("lib.rs");
        let doc: Vec<&str> = lib
            .lines()
            .filter_map(|l| l.strip_prefix("//!"))
            .map(|l| l.strip_prefix(' ').unwrap_or(l))
            .filter(|l| !l.starts_with('#'))
            .collect();
        let lines: Vec<&str> = example.lines().collect();
        assert!(
            doc.windows(lines.len()).any(|w| w == lines.as_slice()),
            "src/lib.rs's docs do not show README.md's first example verbatim"
        );
    }
}
