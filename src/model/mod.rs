//! The JAM network (stub; being ported).

use crate::error::{Error, Result};
use crate::modes::RawOutputs;
use crate::scene::Scene;
use candle_core::Device;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Configuration inferred from weight shapes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct JamConfig {
    /// Layers of the encoder's scene transformer.
    pub encoder_layers: usize,
    /// Stage-1 marginal mode queries per agent.
    pub marginal_modes: usize,
    /// Stage-2 joint modes.
    pub joint_modes: usize,
    /// Future steps predicted.
    pub future_len: usize,
    /// Target agents predicted jointly.
    pub predicted_agents: usize,
}

/// The network.
pub struct Jam {
    config: JamConfig,
}

impl Jam {
    pub fn from_safetensors(_path: &Path, _device: &Device) -> Result<Self> {
        Err(Error::Invalid("not yet".into()))
    }
    pub fn from_checkpoint(_path: &Path, _device: &Device) -> Result<Self> {
        Err(Error::Invalid("not yet".into()))
    }
    pub fn config(&self) -> &JamConfig {
        &self.config
    }
    pub fn forward_scenes(&self, _scenes: &[Scene], _device: &Device) -> Result<Vec<RawOutputs>> {
        Err(Error::Invalid("not yet".into()))
    }
}
