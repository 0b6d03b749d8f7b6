//! The public pipeline: weights in, [`JointModes`] out.

use crate::error::Result;
use crate::model::{Jam, JamConfig};
use crate::modes::JointModes;
use crate::scene::Scene;
use candle_core::{DType, Device};
use std::path::Path;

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
    /// f64 is slower and closer to exact, f16/bf16 are for accelerators.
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
        let weights = crate::model::weights::Weights::from_safetensors_bytes(
            bytes,
            Path::new("<memory buffer>"),
            DType::F32,
            device,
        )?;
        Ok(Predictor {
            model: Jam::new(weights)?,
            device: device.clone(),
        })
    }

    /// Loads `.pth`/`.pt`/`.ckpt`/`.bin` files as checkpoints and everything else as
    /// safetensors; computes in f32.
    pub fn load(path: impl AsRef<Path>, device: &Device) -> Result<Self> {
        let path = path.as_ref();
        match path.extension().and_then(|e| e.to_str()) {
            Some("pth" | "pt" | "ckpt" | "bin") => Self::from_checkpoint(path, device),
            _ => Self::from_safetensors(path, device),
        }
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
