//! `Decoder` of `model/JAM.py` and its modules from `model/modules_JAM.py`: stage 1
//! (`MarginalInitialDecoder`: classified mode queries → GMM proposals), the proposal state
//! processing and keypoints, and stage 2 (`JointInitialDecoder` with `GMMFutureEncoder` and
//! `KeyPointEncoder`: scene-level joint modes). Both target agents run as one batch, and the
//! joint stage's part that is identical for both (future and keypoint encodings,
//! before-mode-to-mode and agent-to-agent attention) is computed once.

mod frames;

pub use frames::gmm_state_process;

use super::encoder::{EncoderOutput, category};
use super::geometry::sine_embed;
use super::layers::{
    Activation, CrossTransformer, D_MODEL, Embedding, Mlp, SelfTransformer, key_padding_bias,
};
use super::ops::{mean_over, per_sequence, valid_tokens};
use super::weights::Weights;
use super::{Kernels, Precision, Stage};
use crate::error::Result;
use candle_core::{D, DType, IndexOp, Tensor};
use frames::{future_frame, to_scene_frame};

/// The fixed future time indices of the first two keypoints (the reference's `30:31` and
/// `50:51`); the third is the last step, `future_len - 1` ([`keypoint_steps`]).
pub const FIXED_KEYPOINT_STEPS: [usize; 2] = [30, 50];

/// The shortest future a JAM model can have: the reference indexes step 50 for a keypoint.
pub const MIN_FUTURE_LEN: usize = FIXED_KEYPOINT_STEPS[1] + 1;

/// Future time indices of the keypoints for `future_len` steps: 30, 50 and the last, as the
/// reference's `find_keypoint` takes them (`[30, 50, -1]`); `future_len` is at least
/// [`MIN_FUTURE_LEN`] ([`super::JamConfig::infer`] refuses shorter models).
pub fn keypoint_steps(future_len: usize) -> [usize; 3] {
    [
        FIXED_KEYPOINT_STEPS[0],
        FIXED_KEYPOINT_STEPS[1],
        future_len.saturating_sub(1),
    ]
}

/// `GMMPredictor`: the Gaussian head (→ T × 4) and the mode score head.
///
/// On the exact path the Gaussian head computes in f64 whatever the compute dtype, then rounds
/// to it (under a reduced precision in f32, see [`GmmPredictor::new`]). The
/// reference computes it in float32, but the proposals' headings downstream are the angles of
/// step-to-step differences of these means (`gmm_state_process`), which amplify the last bits
/// of the head's float32 sums: with the head in f32 the headings differ from the reference's
/// by up to 5.6e-3 rad on the golden batch, over the golden tests' 5e-3; in f64 (then rounded)
/// they stay within it. The head is one 512 × 4T GEMM per mode, a small part of the forward pass.
pub struct GmmPredictor {
    gaussian: Mlp,
    modal_score: Mlp,
    future_len: usize,
}

impl GmmPredictor {
    /// Loads `gaussian.{0,3}` and `modal_score.{0,3}`. The Gaussian head is f64 on the exact
    /// path ([`Precision::F32`]), f32 under a reduced precision (whose results are not the
    /// reference's to the last bits anyway; f64 there would be a tenth of the pass).
    pub fn new(w: &Weights, future_len: usize) -> Result<Self> {
        let (why, dtype) = match w.precision() {
            Precision::F32 => ("the Gaussian head computes in f64", DType::F64),
            _ => ("the Gaussian head computes in f32", DType::F32),
        };
        Ok(GmmPredictor {
            gaussian: Mlp::new(
                &w.pp("gaussian").kept_exact(why),
                &[(0, D_MODEL, 512), (3, 512, future_len * 4)],
                Activation::Elu,
            )?
            .to_dtype(dtype)?,
            modal_score: Mlp::new(
                &w.pp("modal_score"),
                &[(0, D_MODEL, 64), (3, 64, 1)],
                Activation::Elu,
            )?,
            future_len,
        })
    }

    /// `x` `[N, M, 256]` → (trajectories `[N, M, T, 4]`, scores `[N, M]`).
    pub fn forward(&self, x: &Tensor) -> Result<(Tensor, Tensor)> {
        let (n, m, _) = x.dims3()?;
        let res = self
            .gaussian
            .forward(&x.to_dtype(self.gaussian.dtype())?)?
            .to_dtype(x.dtype())?
            .reshape((n, m, self.future_len, 4))?;
        let score = self.modal_score.forward(x)?.squeeze(D::Minus1)?;
        Ok((res, score))
    }
}

/// A decoding stage's mode queries over the scene: `query` `[S, M, 256]` cross-attends `kv`
/// `[S, L, 256]` (keys where `mask` `[S, L]` is 1 left out: their softmax weight is exactly 0),
/// then self-attention over the modes and the GMM head. Each of the `S` (row, target agent)
/// sequences alone, in parallel. Returns (mode2scene, content, local GMM, scores) for all `S`.
fn decode_per_agent(
    (cross, after, head): (&CrossTransformer, &SelfTransformer, &GmmPredictor),
    query: &Tensor,
    kv: &Tensor,
    mask: &Tensor,
) -> Result<[Tensor; 4]> {
    let parts = per_sequence(query.dim(0)?, query.device(), |i| {
        let (keys, _) = valid_tokens(&kv.get(i)?, &mask.get(i)?)?;
        let mode2scene = cross.forward(&query.narrow(0, i, 1)?, &keys, None)?;
        let content = after.forward(&mode2scene, None)?;
        let (local_gmm, scores) = head.forward(&content)?;
        Ok([mode2scene, content, local_gmm, scores])
    })?;
    let mut out = Vec::with_capacity(4);
    for k in 0..4 {
        let column: Vec<&Tensor> = parts.iter().map(|p| &p[k]).collect();
        out.push(Tensor::cat(&column, 0)?);
    }
    out.try_into()
        .map_err(|_| crate::Error::Internal("per-sequence parts".into()))
}

/// Token `i` of target agent `i`'s encoding, for every `i`: `[B, N, S, 256]` → `[B, N, 256]`.
fn own_tokens(encodings: &Tensor) -> Result<Tensor> {
    let n = encodings.dim(1)?;
    let tokens = (0..n)
        .map(|i| encodings.i((.., i, i)))
        .collect::<candle_core::Result<Vec<_>>>()?;
    Ok(Tensor::stack(&tokens, 1)?)
}

/// `MarginalInitialDecoder`: stage 1.
pub struct MarginalInitialDecoder {
    multi_modal_query_embedding: Embedding,
    agent_query_embedding: Embedding,
    mode2scene_crs_attn: CrossTransformer,
    after_mode2mode_attn: SelfTransformer,
    predictor: GmmPredictor,
    kernels: Kernels,
}

/// Stage-1 outputs, target agents as a batch dimension.
pub struct MarginalOutput {
    /// `[B, N, M, 256]`: `after_mode2mode` content.
    pub content: Tensor,
    /// `[B, N, M, T, 4]`: proposals in the scene frame.
    pub interactions: Tensor,
    /// `[B, N, M]`
    pub scores: Tensor,
    /// `[B, N, M, 256]`
    pub mode2scene: Tensor,
    /// `[B, N, M, T, 4]`: the GMM head's raw output.
    pub local_gmm: Tensor,
}

impl MarginalInitialDecoder {
    /// Loads stage 1 with `modes` mode queries for `agents` target agents.
    pub fn new(w: &Weights, modes: usize, agents: usize, future_len: usize) -> Result<Self> {
        Ok(MarginalInitialDecoder {
            multi_modal_query_embedding: Embedding::new(
                &w.pp("multi_modal_query_embedding"),
                modes,
                D_MODEL,
            )?,
            agent_query_embedding: Embedding::new(&w.pp("agent_query_embedding"), agents, D_MODEL)?,
            mode2scene_crs_attn: CrossTransformer::new(&w.pp("mode2scene_crs_attn"))?,
            after_mode2mode_attn: SelfTransformer::new(&w.pp("after_mode2mode_attn"))?,
            predictor: GmmPredictor::new(&w.pp("predictor"), future_len)?,
            kernels: w.kernels(),
        })
    }

    /// Decodes every target agent's proposals. `current` `[B, N, 9]`.
    pub fn forward(&self, enc: &EncoderOutput, current: &Tensor) -> Result<MarginalOutput> {
        let (b, n, s, d) = enc.encodings.dims4()?;
        let modal = self.multi_modal_query_embedding.table();
        let m = modal.dim(0)?;
        let agent = self.agent_query_embedding.table().narrow(0, 0, n)?;
        let mode_agent_query = modal.unsqueeze(0)?.broadcast_add(&agent.unsqueeze(1)?)?; // [N, M, D]
        let query = own_tokens(&enc.encodings)?
            .unsqueeze(2)?
            .broadcast_add(&mode_agent_query.unsqueeze(0)?)?
            .reshape((b * n, m, d))?;
        let encodings = enc.encodings.reshape((b * n, s, d))?;
        let masks = enc.masks.reshape((b * n, s))?;
        // Each (row, target agent) alone, attending to its valid tokens only (a padding key's
        // softmax weight is exactly 0).
        let [mode2scene, content, local_gmm, scores] = decode_per_agent(
            (
                &self.mode2scene_crs_attn,
                &self.after_mode2mode_attn,
                &self.predictor,
            ),
            &query,
            &encodings,
            &masks,
        )?;
        let interactions = to_scene_frame(&local_gmm, &current.reshape((b * n, 9))?, self.kernels)?;
        let t = local_gmm.dim(2)?;
        Ok(MarginalOutput {
            content: content.reshape((b, n, m, d))?,
            interactions: interactions.reshape((b, n, m, t, 4))?,
            scores: scores.reshape((b, n, m))?,
            mode2scene: mode2scene.reshape((b, n, m, d))?,
            local_gmm: local_gmm.reshape((b, n, m, t, 4))?,
        })
    }
}

/// `Decoder.find_keypoint`: (x, y, vx, vy) of every proposal at [`keypoint_steps`]`(T)`.
/// `[B, N, M, T, 10]` → `[B, N, M, 3, 4]`; an error when `T` is under [`MIN_FUTURE_LEN`].
pub fn find_keypoints(traj: &Tensor) -> Result<Tensor> {
    let t = traj.dim(3)?;
    if t < MIN_FUTURE_LEN {
        return Err(crate::Error::Invalid(format!(
            "find_keypoints: {t} future steps, the keypoints need at least {MIN_FUTURE_LEN}"
        )));
    }
    let states = Tensor::cat(
        &[traj.narrow(D::Minus1, 0, 2)?, traj.narrow(D::Minus1, 5, 2)?],
        D::Minus1,
    )?;
    let steps = keypoint_steps(t)
        .iter()
        .map(|&s| states.narrow(3, s, 1))
        .collect::<candle_core::Result<Vec<_>>>()?;
    Ok(Tensor::cat(&steps, 3)?)
}

/// `GMMFutureEncoder`: proposals in each agent's rotated frame → MLP, max over time, plus
/// type and sine pose embeddings.
pub struct GmmFutureEncoder {
    mlp: Mlp,
    type_emb: Embedding,
    kernels: Kernels,
}

impl GmmFutureEncoder {
    /// Loads `mlp.{0,2}` and `type_emb`.
    pub fn new(w: &Weights) -> Result<Self> {
        Ok(GmmFutureEncoder {
            mlp: Mlp::new(
                &w.pp("mlp"),
                &[(0, 10, 64), (2, 64, D_MODEL)],
                Activation::Relu,
            )?,
            type_emb: Embedding::new(&w.pp("type_emb"), 4, D_MODEL)?,
            kernels: w.kernels(),
        })
    }

    /// `traj` `[B, N, M, T, 10]`, `current` `[B, N, 9]` → `[B, N, M, 256]`.
    pub fn forward(&self, traj: &Tensor, current: &Tensor) -> Result<Tensor> {
        let rot = future_frame(traj, current, self.kernels)?;
        let traj_feature = self.mlp.forward_max(&rot)?; // [B, N, M, 256]
        let pose = current.narrow(D::Minus1, 0, 3)?;
        let h = pose.narrow(D::Minus1, 2, 1)?;
        let pose = Tensor::cat(
            &[pose.narrow(D::Minus1, 0, 2)?, h.cos()?, h.sin()?],
            D::Minus1,
        )?;
        let cur_pos = sine_embed(&pose)?.unsqueeze(2)?; // [B, N, 1, 256]
        let type_feature =
            self.type_emb
                .forward(&category(&current.narrow(D::Minus1, 8, 1)?)?)?; // [B, N, 1, 256]
        Ok(traj_feature
            .broadcast_add(&type_feature)?
            .broadcast_add(&cur_pos)?)
    }
}

/// `KeyPointEncoder`: sine embeddings of the keypoints → MLP, mean over keypoints, plus the
/// type embedding.
pub struct KeyPointEncoder {
    pre_mlp: Mlp,
    type_emb: Embedding,
    kernels: Kernels,
}

impl KeyPointEncoder {
    /// Loads `pre_mlp.{0,2}` and `type_emb`.
    pub fn new(w: &Weights) -> Result<Self> {
        Ok(KeyPointEncoder {
            pre_mlp: Mlp::new(
                &w.pp("pre_mlp"),
                &[(0, D_MODEL, D_MODEL), (2, D_MODEL, D_MODEL)],
                Activation::Relu,
            )?,
            type_emb: Embedding::new(&w.pp("type_emb"), 4, D_MODEL)?,
            kernels: w.kernels(),
        })
    }

    /// `keypoints` `[B, N, M, K, 4]`, `current` `[B, N, 9]` → `[B, N, M, 256]`.
    pub fn forward(&self, keypoints: &Tensor, current: &Tensor) -> Result<Tensor> {
        let pos = mean_over(
            &self.pre_mlp.forward(&sine_embed(keypoints)?)?,
            3,
            self.kernels,
        )?;
        let type_feature =
            self.type_emb
                .forward(&category(&current.narrow(D::Minus1, 8, 1)?)?)?;
        Ok(pos.broadcast_add(&type_feature)?)
    }
}

/// `JointInitialDecoder`: stage 2.
pub struct JointInitialDecoder {
    multi_modal_query_embedding: Embedding,
    agent_query_embedding: Embedding,
    before_mode2mode_attn: SelfTransformer,
    after_mode2mode_attn: SelfTransformer,
    agent2agent_attn: SelfTransformer,
    mode2scene_crs_attn: CrossTransformer,
    future_encoder: GmmFutureEncoder,
    keypoint_encoder: KeyPointEncoder,
    decoder: GmmPredictor,
    kernels: Kernels,
}

/// Stage-2 outputs and intermediates.
pub struct JointOutput {
    /// `[B, N, K, T, 4]`: joint modes in the scene frame.
    pub interactions: Tensor,
    /// `[B, N, K]`
    pub scores: Tensor,
    /// `[B, N, K, T, 4]`: the GMM head's raw output.
    pub local_gmm: Tensor,
    /// `[B, N, M, 256]`
    pub future_encoder: Tensor,
    /// `[B, N, M, 256]`
    pub keypoint_encoder: Tensor,
    /// `[B, N·M, 256]`
    pub before_mode2mode: Tensor,
    /// `[B, N, 256]`
    pub agent2agent: Tensor,
    /// `[B, N, K, 256]`
    pub mode2scene: Tensor,
    /// `[B, N, K, 256]`
    pub content: Tensor,
}

impl JointInitialDecoder {
    /// The proposal encoder.
    pub fn future_encoder(&self) -> &GmmFutureEncoder {
        &self.future_encoder
    }

    /// The keypoint encoder.
    pub fn keypoint_encoder(&self) -> &KeyPointEncoder {
        &self.keypoint_encoder
    }

    /// Loads stage 2 with `modes` joint modes for `agents` target agents.
    pub fn new(w: &Weights, modes: usize, agents: usize, future_len: usize) -> Result<Self> {
        Ok(JointInitialDecoder {
            multi_modal_query_embedding: Embedding::new(
                &w.pp("multi_modal_query_embedding"),
                modes,
                D_MODEL,
            )?,
            agent_query_embedding: Embedding::new(&w.pp("agent_query_embedding"), agents, D_MODEL)?,
            before_mode2mode_attn: SelfTransformer::new(&w.pp("before_mode2mode_attn"))?,
            after_mode2mode_attn: SelfTransformer::new(&w.pp("after_mode2mode_attn"))?,
            agent2agent_attn: SelfTransformer::new(&w.pp("agent2agent_attn"))?,
            mode2scene_crs_attn: CrossTransformer::new(&w.pp("mode2scene_crs_attn"))?,
            future_encoder: GmmFutureEncoder::new(&w.pp("future_encoder"))?,
            keypoint_encoder: KeyPointEncoder::new(&w.pp("keypoint_encoder"))?,
            decoder: GmmPredictor::new(&w.pp("decoder"), future_len)?,
            kernels: w.kernels(),
        })
    }

    /// Decodes the joint modes. `current` `[B, N, 9]`, `traj` `[B, N, M, T, 10]` from
    /// [`gmm_state_process`], `keypoints` `[B, N, M, 3, 4]`.
    pub fn forward(
        &self,
        enc: &EncoderOutput,
        current: &Tensor,
        traj: &Tensor,
        keypoints: &Tensor,
        marginal: &MarginalOutput,
    ) -> Result<JointOutput> {
        let (b, n, s, d) = enc.encodings.dims4()?;
        let m = marginal.scores.dim(2)?;
        // The part shared by every target agent, once.
        let future_encoder = self.future_encoder.forward(traj, current)?;
        let keypoint_encoder = self.keypoint_encoder.forward(keypoints, current)?;
        let weights = candle_nn::ops::softmax_last_dim(&marginal.scores)?.unsqueeze(D::Minus1)?;
        let fusion = (&future_encoder + &keypoint_encoder)?.broadcast_mul(&weights)?; // [B, N, M, D]
        let agent_mask = enc.masks.i((.., 0, ..n))?.contiguous()?; // [B, N]
        let fusion_mask = agent_mask
            .unsqueeze(2)?
            .broadcast_as((b, n, m))?
            .contiguous()?
            .reshape((b, n * m))?;
        // Each row on its own (single-threaded kernels, the rows in parallel).
        let tokens = fusion.reshape((b, n * m, d))?;
        let fusion_bias = key_padding_bias(&fusion_mask)?;
        let rows = per_sequence(b, tokens.device(), |i| {
            self.before_mode2mode_attn.forward(
                &tokens.narrow(0, i, 1)?,
                Some(&fusion_bias.narrow(0, i, 1)?),
            )
        })?;
        let before_mode2mode = Tensor::cat(&rows, 0)?;
        let agent_summary = mean_over(&before_mode2mode.reshape((b, n, m, d))?, 2, self.kernels)?;
        let agent2agent = self
            .agent2agent_attn
            .forward(&agent_summary, Some(&key_padding_bias(&agent_mask)?))?; // [B, N, D]

        // Per target agent i, as a batch of B·N.
        let modal = self.multi_modal_query_embedding.table();
        let k = modal.dim(0)?;
        let agent = self.agent_query_embedding.table().narrow(0, 0, n)?;
        let mode_agent_query = modal.unsqueeze(0)?.broadcast_add(&agent.unsqueeze(1)?)?; // [N, K, D]
        let last_content = mean_over(&marginal.content, 2, self.kernels)?.unsqueeze(2)?; // [B, N, 1, D]
        let query_fusion = mean_over(&fusion, 2, self.kernels)?.unsqueeze(2)?; // [B, N, 1, D]
        let query = own_tokens(&enc.encodings)?
            .unsqueeze(2)?
            .broadcast_add(&mode_agent_query.unsqueeze(0)?)?
            .broadcast_add(&query_fusion)?
            .broadcast_add(&last_content)?
            .reshape((b * n, k, d))?;
        let kv = Tensor::cat(
            &[
                agent2agent
                    .unsqueeze(1)?
                    .broadcast_as((b, n, n, d))?
                    .contiguous()?
                    .reshape((b * n, n, d))?,
                enc.encodings.reshape((b * n, s, d))?,
            ],
            1,
        )?;
        // Mask: the agents' own-token mask (agent i's interaction token masked out), then the
        // encoding's mask.
        let own = Tensor::eye(n, DType::F32, enc.masks.device())?.unsqueeze(0)?; // [1, N, N]
        let interaction_mask = agent_mask
            .unsqueeze(1)?
            .broadcast_as((b, n, n))?
            .broadcast_maximum(&own)?;
        let mask =
            Tensor::cat(&[interaction_mask, enc.masks.clone()], 2)?.reshape((b * n, n + s))?;
        // Each (row, target agent) alone, attending to its unmasked keys only.
        let [mode2scene, content, local_gmm, scores] = decode_per_agent(
            (
                &self.mode2scene_crs_attn,
                &self.after_mode2mode_attn,
                &self.decoder,
            ),
            &query,
            &kv,
            &mask,
        )?;
        let interactions = to_scene_frame(&local_gmm, &current.reshape((b * n, 9))?, self.kernels)?;
        let t = local_gmm.dim(2)?;
        Ok(JointOutput {
            interactions: interactions.reshape((b, n, k, t, 4))?,
            scores: scores.reshape((b, n, k))?,
            local_gmm: local_gmm.reshape((b, n, k, t, 4))?,
            future_encoder,
            keypoint_encoder,
            before_mode2mode,
            agent2agent,
            mode2scene: mode2scene.reshape((b, n, k, d))?,
            content: content.reshape((b, n, k, d))?,
        })
    }
}

/// `Decoder`: stage 1, state processing and keypoints, stage 2.
pub struct Decoder {
    pre_initial_stage: MarginalInitialDecoder,
    initial_stage: JointInitialDecoder,
    agents: usize,
    kernels: Kernels,
}

/// Everything the decoder computes.
pub struct DecoderOutput {
    /// Stage 1.
    pub marginal: MarginalOutput,
    /// `[B, N, M, T, 10]`
    pub last_level_traj: Tensor,
    /// `[B, N, M, 3, 4]`
    pub keypoints: Tensor,
    /// Stage 2.
    pub joint: JointOutput,
}

impl Decoder {
    /// Stage 1.
    pub fn pre_initial_stage(&self) -> &MarginalInitialDecoder {
        &self.pre_initial_stage
    }

    /// Stage 2.
    pub fn initial_stage(&self) -> &JointInitialDecoder {
        &self.initial_stage
    }

    /// Loads both stages.
    pub fn new(
        w: &Weights,
        marginal_modes: usize,
        joint_modes: usize,
        agents: usize,
        future_len: usize,
    ) -> Result<Self> {
        Ok(Decoder {
            pre_initial_stage: MarginalInitialDecoder::new(
                &w.pp("pre_initial_stage"),
                marginal_modes,
                agents,
                future_len,
            )?,
            initial_stage: JointInitialDecoder::new(
                &w.pp("initial_stage"),
                joint_modes,
                agents,
                future_len,
            )?,
            agents,
            kernels: w.kernels(),
        })
    }

    /// Decodes the encoder's output.
    pub fn forward(&self, enc: &EncoderOutput) -> Result<DecoderOutput> {
        self.forward_with(enc, &mut |_| {})
    }

    /// [`Decoder::forward`], calling `lap` as each stage ends (for per-stage timing).
    pub fn forward_with(
        &self,
        enc: &EncoderOutput,
        lap: &mut dyn FnMut(Stage),
    ) -> Result<DecoderOutput> {
        let t = enc.agents.dim(2)?;
        let current = enc.agents.i((.., ..self.agents, t - 1))?.contiguous()?; // [B, N, 9]
        let marginal = self.pre_initial_stage.forward(enc, &current)?;
        lap(Stage::MarginalDecoder);
        let last_level_traj = gmm_state_process(&marginal.interactions, &current, self.kernels)?;
        let keypoints = find_keypoints(&last_level_traj)?;
        lap(Stage::ProposalsKeypoints);
        let joint =
            self.initial_stage
                .forward(enc, &current, &last_level_traj, &keypoints, &marginal)?;
        lap(Stage::JointDecoder);
        Ok(DecoderOutput {
            marginal,
            last_level_traj,
            keypoints,
            joint,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference's `find_keypoint` takes `[..., 30:31]`, `[..., 50:51]` and `[..., -1:]`:
    /// worked out by hand on a trajectory whose every channel holds its time index.
    #[test]
    fn keypoints_are_steps_30_50_and_the_last() -> Result<()> {
        for t in [51usize, 60, 80, 91] {
            let steps: Vec<f32> = (0..t)
                .flat_map(|s| std::iter::repeat_n(s as f32, 10))
                .collect();
            let traj = Tensor::from_vec(steps, (1, 1, 1, t, 10), &candle_core::Device::Cpu)?;
            let keypoints = find_keypoints(&traj)?.flatten_all()?.to_vec1::<f32>()?;
            let want: Vec<f32> = [30, 50, t - 1]
                .iter()
                .flat_map(|&s| [s as f32; 4])
                .collect();
            assert_eq!(keypoints, want, "T = {t}");
            assert_eq!(keypoint_steps(t), [30, 50, t - 1]);
        }
        let short = Tensor::zeros((1, 1, 1, 50, 10), DType::F32, &candle_core::Device::Cpu)?;
        let e = find_keypoints(&short).unwrap_err().to_string();
        assert!(e.contains("at least 51"), "{e}");
        Ok(())
    }
}
