//! The JAM network, module for module as `model/JAM.py` and `model/modules_JAM.py`: a weight
//! name such as `decoder.initial_stage.keypoint_encoder.pre_mlp.0.weight` reads as the path
//! [`Jam`] → [`decoder::Decoder`] → [`decoder::JointInitialDecoder`] →
//! [`decoder::KeyPointEncoder`] → its first Linear.

pub mod decoder;
pub mod encoder;
pub mod geometry;
pub mod layers;
pub(crate) mod ops;
pub mod weights;

pub use ops::{Kernels, Precision};

use crate::error::{Error, Result};
use candle_core::{DType, Device, Tensor};
use decoder::{Decoder, DecoderOutput};
use encoder::{Encoder, EncoderOutput};
use serde::{Deserialize, Serialize};
use std::path::Path;
use weights::Weights;

/// The stages of one forward pass, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The scene encoder (agents, lanes, crosswalks, their fusion).
    Encoder,
    /// Stage 1: the marginal decoder's proposals.
    MarginalDecoder,
    /// The proposals' states and keypoints.
    ProposalsKeypoints,
    /// Stage 2: the joint decoder.
    JointDecoder,
}

impl Stage {
    /// Every stage, in order.
    pub const ALL: [Stage; 4] = [
        Stage::Encoder,
        Stage::MarginalDecoder,
        Stage::ProposalsKeypoints,
        Stage::JointDecoder,
    ];

    /// A short snake-case name (`encoder`, `marginal_decoder`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Stage::Encoder => "encoder",
            Stage::MarginalDecoder => "marginal_decoder",
            Stage::ProposalsKeypoints => "proposals_keypoints",
            Stage::JointDecoder => "joint_decoder",
        }
    }
}

/// The configuration of a JAM model, inferred from its weights' shapes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct JamConfig {
    /// Layers of the encoder's scene transformer (`encoder_layers`; paper: 6).
    pub encoder_layers: usize,
    /// Stage-1 marginal mode queries per agent (`class_query_N × class_query_topK`; paper: 64).
    pub marginal_modes: usize,
    /// Stage-2 joint modes (`modalities`; paper: 6).
    pub joint_modes: usize,
    /// Future steps predicted (`future_len`; paper: 80).
    pub future_len: usize,
    /// Target agents predicted jointly (`neighbors_to_predict + 1`; paper: 2).
    pub predicted_agents: usize,
}

impl JamConfig {
    /// Infers the configuration from the weights and checks that it is consistent.
    pub fn infer(w: &Weights) -> Result<Self> {
        let dim0 = |name: &str| -> Result<usize> {
            w.get_any(name)?.dims().first().copied().ok_or_else(|| {
                Error::Config(format!("weight `{name}` is a scalar, expected a matrix"))
            })
        };
        let mut encoder_layers = 0;
        while w.contains(&format!(
            "encoder.agent2map_attn.layers.{encoder_layers}.linear1.weight"
        )) {
            encoder_layers += 1;
        }
        if encoder_layers == 0 {
            return Err(Error::MissingWeight {
                name: "encoder.agent2map_attn.layers.0.linear1.weight".into(),
            });
        }
        let marginal_modes = dim0("decoder.pre_initial_stage.multi_modal_query_embedding.weight")?;
        let joint_modes = dim0("decoder.initial_stage.multi_modal_query_embedding.weight")?;
        let out_marginal = dim0("decoder.pre_initial_stage.predictor.gaussian.3.weight")?;
        let out_joint = dim0("decoder.initial_stage.decoder.gaussian.3.weight")?;
        if out_marginal % 4 != 0 || out_marginal != out_joint {
            return Err(Error::Config(format!(
                "GMM head widths {out_marginal} (marginal) and {out_joint} (joint) must be equal \
                 multiples of 4"
            )));
        }
        let predicted_agents = dim0("decoder.pre_initial_stage.agent_query_embedding.weight")?;
        let joint_agents = dim0("decoder.initial_stage.agent_query_embedding.weight")?;
        if predicted_agents != joint_agents {
            return Err(Error::Config(format!(
                "stage 1 predicts {predicted_agents} agents, stage 2 {joint_agents}"
            )));
        }
        if predicted_agents != crate::scene::PREDICTED {
            return Err(Error::Config(format!(
                "{predicted_agents} predicted agents; this crate's scenes carry {}",
                crate::scene::PREDICTED
            )));
        }
        let future_len = out_marginal / 4;
        if future_len < decoder::MIN_FUTURE_LEN {
            return Err(Error::Config(format!(
                "future length {future_len} (GMM head width {out_marginal} / 4): the reference \
                 takes keypoints at future steps {:?} and the last, so it needs at least {} steps",
                decoder::FIXED_KEYPOINT_STEPS,
                decoder::MIN_FUTURE_LEN
            )));
        }
        if marginal_modes == 0 || joint_modes == 0 {
            return Err(Error::Config("zero modes".into()));
        }
        Ok(JamConfig {
            encoder_layers,
            marginal_modes,
            joint_modes,
            future_len,
            predicted_agents,
        })
    }
}

/// A batch of model inputs as tensors (shapes as [`crate::scene`], with a batch dimension).
pub struct Inputs {
    /// `[B, 11, 9]`
    pub ego_state: Tensor,
    /// `[B, 33, 11, 9]`
    pub neighbors_state: Tensor,
    /// `[B, 2, 6, 100, 17]`
    pub map_lanes: Tensor,
    /// `[B, 2, 4, 50, 3]`
    pub map_crosswalks: Tensor,
}

impl Inputs {
    /// The same inputs in `dtype`.
    pub fn to_dtype(&self, dtype: DType) -> Result<Self> {
        Ok(Inputs {
            ego_state: self.ego_state.to_dtype(dtype)?,
            neighbors_state: self.neighbors_state.to_dtype(dtype)?,
            map_lanes: self.map_lanes.to_dtype(dtype)?,
            map_crosswalks: self.map_crosswalks.to_dtype(dtype)?,
        })
    }
}

/// Everything one forward pass computes.
pub struct Outputs {
    /// The encoder's output and intermediates.
    pub encoder: EncoderOutput,
    /// The decoder's output and intermediates.
    pub decoder: DecoderOutput,
}

impl Outputs {
    /// `marginal_interactions` `[B, 2, M, T, 4]`
    pub fn marginal_interactions(&self) -> &Tensor {
        &self.decoder.marginal.interactions
    }
    /// `marginal_scores` `[B, 2, M]`
    pub fn marginal_scores(&self) -> &Tensor {
        &self.decoder.marginal.scores
    }
    /// `joint_interactions` `[B, 2, K, T, 4]`
    pub fn joint_interactions(&self) -> &Tensor {
        &self.decoder.joint.interactions
    }
    /// `joint_scores` `[B, 2, K]`
    pub fn joint_scores(&self) -> &Tensor {
        &self.decoder.joint.scores
    }
}

/// The JAM network.
pub struct Jam {
    encoder: Encoder,
    decoder: Decoder,
    config: JamConfig,
    weights: Weights,
    dtype: DType,
}

impl Jam {
    /// Builds the network from loaded weights, inferring and checking the configuration; it
    /// computes in the weights' dtype ([`Weights::dtype`]).
    pub fn new(weights: Weights) -> Result<Self> {
        let dtype = weights.dtype();
        let config = JamConfig::infer(&weights)?;
        let encoder = Encoder::new(&weights.pp("encoder"), config.encoder_layers)?;
        let decoder = Decoder::new(
            &weights.pp("decoder"),
            config.marginal_modes,
            config.joint_modes,
            config.predicted_agents,
            config.future_len,
        )?;
        Ok(Jam {
            encoder,
            decoder,
            config,
            weights,
            dtype,
        })
    }

    /// Loads a safetensors file with the reference's key names (f32, f16 or bf16 weights),
    /// computing in `dtype` (f32 matches the reference; f64 is slower and closer to exact).
    pub fn from_safetensors(path: &Path, device: &Device, dtype: DType) -> Result<Self> {
        Self::from_safetensors_with(path, device, dtype, Kernels::Auto)
    }

    /// [`Jam::from_safetensors`], with the layers running `kernels`.
    pub fn from_safetensors_with(
        path: &Path,
        device: &Device,
        dtype: DType,
        kernels: Kernels,
    ) -> Result<Self> {
        Self::new(Weights::from_safetensors(path, dtype, device)?.with_kernels(kernels))
    }

    /// Loads a reference training checkpoint (or a plain state dict) `.pth`, computing in
    /// `dtype`.
    pub fn from_checkpoint(path: &Path, device: &Device, dtype: DType) -> Result<Self> {
        Self::from_checkpoint_with(path, device, dtype, Kernels::Auto)
    }

    /// [`Jam::from_checkpoint`], with the layers running `kernels`.
    pub fn from_checkpoint_with(
        path: &Path,
        device: &Device,
        dtype: DType,
        kernels: Kernels,
    ) -> Result<Self> {
        Self::new(Weights::from_checkpoint(path, dtype, device)?.with_kernels(kernels))
    }

    /// The dtype the network computes in.
    pub fn dtype(&self) -> DType {
        self.dtype
    }

    /// Writes the weights as safetensors (reference key names, floats as `dtype`) with the
    /// configuration as JSON under the metadata key `jam_config`.
    pub fn export_safetensors(&self, path: &Path, dtype: DType) -> Result<()> {
        let mut metadata = std::collections::HashMap::new();
        metadata.insert("format".to_string(), "pt".to_string());
        metadata.insert(
            "jam_config".to_string(),
            serde_json::to_string(&self.config)?,
        );
        self.weights.save_safetensors(path, dtype, metadata)
    }

    /// The inferred configuration.
    pub fn config(&self) -> &JamConfig {
        &self.config
    }

    /// The encoder.
    pub fn encoder(&self) -> &Encoder {
        &self.encoder
    }

    /// The decoder.
    pub fn decoder(&self) -> &Decoder {
        &self.decoder
    }

    /// The loaded weights (as used for computation).
    pub fn weights(&self) -> &Weights {
        &self.weights
    }

    /// One forward pass over a batch, with every intermediate.
    pub fn forward(&self, inputs: &Inputs) -> Result<Outputs> {
        self.forward_with(inputs, &mut |_| {})
    }

    /// [`Jam::forward`], calling `lap` as each [`Stage`] ends (for per-stage timing).
    pub fn forward_with(&self, inputs: &Inputs, lap: &mut dyn FnMut(Stage)) -> Result<Outputs> {
        self.run(inputs, true, false, lap)
    }

    /// One forward pass for inference: the same outputs and decoder intermediates as
    /// [`Jam::forward`], without the encoder's per-module trace (`encoder.trace` is `None`),
    /// which saves its copies. What [`crate::Predictor`] runs.
    pub fn infer(&self, inputs: &Inputs) -> Result<Outputs> {
        self.infer_with(inputs, &mut |_| {})
    }

    /// [`Jam::infer`], calling `lap` as each [`Stage`] ends (what `jam bench` times).
    pub fn infer_with(&self, inputs: &Inputs, lap: &mut dyn FnMut(Stage)) -> Result<Outputs> {
        self.run(inputs, false, false, lap)
    }

    /// [`Jam::infer_with`], encoding the parts of the batch that are the same bit for bit
    /// once: the agent histories that rows share (and the padding ones), and the maps of the
    /// target agents that pairs share (the ego's, in a session's pairs around it). The
    /// outputs are the same up to the summation order of the GEMMs. What
    /// [`crate::Predictor`] runs.
    pub fn infer_sharing(&self, inputs: &Inputs, lap: &mut dyn FnMut(Stage)) -> Result<Outputs> {
        self.run(inputs, false, true, lap)
    }

    fn run(
        &self,
        inputs: &Inputs,
        trace: bool,
        share: bool,
        lap: &mut dyn FnMut(Stage),
    ) -> Result<Outputs> {
        let encoder = self.encoder.forward(
            &inputs.ego_state,
            &inputs.neighbors_state,
            &inputs.map_lanes,
            &inputs.map_crosswalks,
            trace,
            share,
        )?;
        lap(Stage::Encoder);
        let decoder = self.decoder.forward_with(&encoder, lap)?;
        Ok(Outputs { encoder, decoder })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The GMM heads' last layers (`[T·4, 512]` and `[T·4]`, marginal and joint).
    const HEADS: [&str; 4] = [
        "decoder.pre_initial_stage.predictor.gaussian.3.weight",
        "decoder.pre_initial_stage.predictor.gaussian.3.bias",
        "decoder.initial_stage.decoder.gaussian.3.weight",
        "decoder.initial_stage.decoder.gaussian.3.bias",
    ];

    /// The shipped weights with both GMM heads cut or zero-padded to `future_len` steps: the
    /// weights of a model the reference builds with that `future_len`.
    fn weights_with_future(future_len: usize) -> Weights {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("weights/jam_paper_f16.safetensors");
        let shipped = Weights::from_safetensors(&path, DType::F32, &Device::Cpu).unwrap();
        let tensors = shipped.tensors().iter().map(|(name, t)| {
            let t = if HEADS.contains(&name.as_str()) {
                let rows = t.dim(0).unwrap();
                let want = future_len * 4;
                if want <= rows {
                    t.narrow(0, 0, want).unwrap()
                } else {
                    let mut pad = t.dims().to_vec();
                    pad[0] = want - rows;
                    let zeros = Tensor::zeros(pad, t.dtype(), t.device()).unwrap();
                    Tensor::cat(&[t, &zeros], 0).unwrap()
                }
            } else {
                t.clone()
            };
            (name.clone(), t)
        });
        Weights::from_tensors(tensors, DType::F32, &Device::Cpu).unwrap()
    }

    /// The reference indexes future step 50 for a keypoint, so it runs any `future_len` from
    /// 51 on and fails below; `infer` takes the same models and names why it refuses.
    #[test]
    fn infer_accepts_the_future_lengths_the_reference_runs() {
        for t in [51, 60, 80, 91] {
            let config = JamConfig::infer(&weights_with_future(t)).unwrap();
            assert_eq!(config.future_len, t);
        }
        for t in [50, 30] {
            let e = JamConfig::infer(&weights_with_future(t)).unwrap_err();
            let text = e.to_string();
            assert!(matches!(e, Error::Config(_)), "{text}");
            assert!(text.contains(&format!("future length {t}")), "{text}");
            assert!(text.contains("at least 51"), "{text}");
        }
    }

    /// A 60-step model predicts 60 steps per mode and agent (the modes read the length from
    /// the model), and a submission, which needs 8 s, is refused with the reason.
    #[test]
    fn a_shorter_model_predicts_its_own_step_count() {
        let jam = Jam::new(weights_with_future(60)).unwrap();
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/intersection.json");
        let mut scene = crate::Scene::from_json(&path).unwrap();
        let raw = crate::predictor::batch::forward_scenes(
            &jam,
            std::slice::from_ref(&scene),
            &Device::Cpu,
            true,
        )
        .unwrap();
        let raw = raw.into_iter().next().unwrap();
        assert_eq!(raw.future_len, 60);
        assert_eq!(raw.joint_interactions.len(), 2 * 6 * 60 * 4);
        scene.meta.scenario_id = Some("short".into());
        scene.meta.track_ids = Some([1, 2]);
        scene.meta.pose.get_or_insert(crate::scene::Pose {
            x: 0.0,
            y: 0.0,
            heading: 0.0,
        });
        let modes = crate::modes::JointModes::from_raw(&scene, raw);
        for mode in &modes.modes {
            for agent in &mode.agents {
                assert_eq!(agent.scene.len(), 60);
                assert!(agent.at_seconds(6.0).is_some() && agent.at_seconds(8.0).is_none());
            }
        }
        assert!(
            modes
                .marginals
                .iter()
                .all(|m| m.iter().all(|p| p.trajectory.len() == 60))
        );
        let e = crate::sinks::submit::scenario_entry(&modes)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("predicts 60 future steps") && e.contains("needs 80"),
            "{e}"
        );
    }
}
