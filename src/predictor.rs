//! The public pipeline: weights in, [`JointModes`] out.

use crate::error::Result;
use crate::model::{Jam, JamConfig, Kernels};
use crate::modes::JointModes;
use crate::scene::Scene;
use candle_core::{DType, Device};
use std::path::Path;

/// How a [`Predictor`] computes: where, in which dtype, and with which layer implementations.
#[derive(Clone, Debug)]
pub struct PredictorOptions {
    /// The candle device the network runs on (default: the CPU).
    pub device: Device,
    /// The dtype the network computes in (default f32, which reproduces the reference; f64
    /// is slower and closer to exact; f16/bf16 halve the weights' memory. The Gaussian heads
    /// always compute in f64, see [`crate::model::decoder::GmmPredictor`]).
    pub dtype: DType,
    /// [`Kernels::Auto`] (default): the fast CPU kernels where they apply;
    /// [`Kernels::CandleOnly`]: plain candle ops everywhere (device-neutral).
    pub kernels: Kernels,
}

impl Default for PredictorOptions {
    fn default() -> Self {
        PredictorOptions {
            device: Device::Cpu,
            dtype: DType::F32,
            kernels: Kernels::Auto,
        }
    }
}

/// A loaded JAM model, ready to predict.
pub struct Predictor {
    model: Jam,
    device: Device,
}

impl Predictor {
    /// Loads weights from a safetensors file with the reference's key names (f32, f16 or bf16);
    /// computes in f32.
    pub fn from_safetensors(path: impl AsRef<Path>, device: &Device) -> Result<Self> {
        Self::from_safetensors_in(path, device, DType::F32)
    }

    /// Loads a reference training checkpoint (`.pth`; tensors under `model_states` with the
    /// DDP `module.` prefix, or a plain state dict); computes in f32.
    pub fn from_checkpoint(path: impl AsRef<Path>, device: &Device) -> Result<Self> {
        Self::from_checkpoint_in(path, device, DType::F32)
    }

    /// [`Predictor::from_safetensors`], computing in `dtype`: f32 reproduces the reference,
    /// f64 is slower and closer to exact, f16/bf16 halve the weights' memory.
    pub fn from_safetensors_in(
        path: impl AsRef<Path>,
        device: &Device,
        dtype: DType,
    ) -> Result<Self> {
        let model = Jam::from_safetensors(path.as_ref(), device, dtype)?;
        Ok(Predictor {
            model,
            device: device.clone(),
        })
    }

    /// Loads `.pth`/`.pt`/`.ckpt`/`.bin` files as checkpoints and everything else as
    /// safetensors, computing as `options` say.
    pub fn load_with(path: impl AsRef<Path>, options: &PredictorOptions) -> Result<Self> {
        let path = path.as_ref();
        let PredictorOptions {
            device,
            dtype,
            kernels,
        } = options;
        let model = if is_checkpoint(path) {
            Jam::from_checkpoint_with(path, device, *dtype, *kernels)?
        } else {
            Jam::from_safetensors_with(path, device, *dtype, *kernels)?
        };
        Ok(Predictor {
            model,
            device: device.clone(),
        })
    }

    /// [`Predictor::from_checkpoint`], computing in `dtype`.
    pub fn from_checkpoint_in(
        path: impl AsRef<Path>,
        device: &Device,
        dtype: DType,
    ) -> Result<Self> {
        let model = Jam::from_checkpoint(path.as_ref(), device, dtype)?;
        Ok(Predictor {
            model,
            device: device.clone(),
        })
    }

    /// Loads weights from safetensors bytes in memory (as [`Predictor::from_safetensors`]);
    /// errors name the source `<memory buffer>`.
    pub fn from_safetensors_buffer(bytes: &[u8], device: &Device) -> Result<Self> {
        let weights =
            crate::model::weights::Weights::from_safetensors_bytes(bytes, DType::F32, device)?;
        Self::from_weights(weights, device)
    }

    /// Loads a reference training checkpoint from its bytes in memory (as
    /// [`Predictor::from_checkpoint`]); errors name the source `<memory buffer>`.
    pub fn from_checkpoint_buffer(bytes: &[u8], device: &Device) -> Result<Self> {
        let weights =
            crate::model::weights::Weights::from_checkpoint_bytes(bytes, DType::F32, device)?;
        Self::from_weights(weights, device)
    }

    fn from_weights(weights: crate::model::weights::Weights, device: &Device) -> Result<Self> {
        Ok(Predictor {
            model: Jam::new(weights)?,
            device: device.clone(),
        })
    }

    /// Loads `.pth`/`.pt`/`.ckpt`/`.bin` files as checkpoints and everything else as
    /// safetensors; computes in f32.
    pub fn load(path: impl AsRef<Path>, device: &Device) -> Result<Self> {
        Self::load_with(
            path,
            &PredictorOptions {
                device: device.clone(),
                ..PredictorOptions::default()
            },
        )
    }

    /// The configuration inferred from the weights.
    pub fn config(&self) -> &JamConfig {
        self.model.config()
    }

    /// The underlying network.
    pub fn model(&self) -> &Jam {
        &self.model
    }

    /// Predicts one scene.
    pub fn predict(&self, scene: &Scene) -> Result<JointModes> {
        let mut out = self.predict_batch(std::slice::from_ref(scene))?;
        out.pop()
            .ok_or_else(|| crate::Error::Invalid("no prediction".into()))
    }

    /// Predicts several scenes as one batch (in order).
    pub fn predict_batch(&self, scenes: &[Scene]) -> Result<Vec<JointModes>> {
        let raw = self.model.forward_scenes(scenes, &self.device)?;
        Ok(scenes
            .iter()
            .zip(raw)
            .map(|(s, r)| JointModes::from_raw(s, r))
            .collect())
    }
}

/// Whether `path` names a PyTorch checkpoint by its extension.
fn is_checkpoint(path: &Path) -> bool {
    matches!(
        path.extension().and_then(|e| e.to_str()),
        Some("pth" | "pt" | "ckpt" | "bin")
    )
}
