//! Loading weights: safetensors or a reference training checkpoint, into one name → tensor map
//! that the modules read by their reference paths (`encoder.agent_encoder.pre_mlp...`).

use super::kernels::Kernels;
use crate::error::{Error, Result};
use candle_core::{DType, Device, Tensor};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// A view on the weight map under a path prefix, as `VarBuilder` but with this crate's errors.
#[derive(Clone)]
pub struct Weights {
    tensors: Arc<HashMap<String, Tensor>>,
    prefix: String,
    device: Device,
    kernels: Kernels,
}

/// The DDP prefix the reference's training script puts on every key.
const DDP_PREFIX: &str = "module.";

impl Weights {
    /// Wraps a name → tensor map; float tensors are converted to `dtype` on `device`, integer
    /// buffers are kept as they are.
    pub fn from_tensors(
        tensors: impl IntoIterator<Item = (String, Tensor)>,
        dtype: DType,
        device: &Device,
    ) -> Result<Self> {
        let mut map = HashMap::new();
        for (name, t) in tensors {
            let name = name.strip_prefix(DDP_PREFIX).unwrap_or(&name).to_string();
            let t = if t.dtype().is_float() {
                t.to_dtype(dtype)?.to_device(device)?
            } else {
                t
            };
            map.insert(name, t);
        }
        Ok(Weights {
            tensors: Arc::new(map),
            prefix: String::new(),
            device: device.clone(),
            kernels: Kernels::Auto,
        })
    }

    /// Reads a safetensors file (f32, f16 or bf16 weights).
    pub fn from_safetensors(path: &Path, dtype: DType, device: &Device) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Self::from_safetensors_bytes(&bytes, path, dtype, device)
    }

    /// Reads safetensors bytes (f32, f16 or bf16 weights); `source` names them in errors.
    pub fn from_safetensors_bytes(
        bytes: &[u8],
        source: &Path,
        dtype: DType,
        device: &Device,
    ) -> Result<Self> {
        let tensors = candle_core::safetensors::load_buffer(bytes, &Device::Cpu)
            .map_err(|e| Error::format(source, format!("not a readable safetensors file: {e}")))?;
        Self::from_tensors(tensors, dtype, device)
    }

    /// Reads a PyTorch checkpoint: the tensors under `model_states` (the reference training
    /// script's format, keys prefixed `module.`), or a plain state dict.
    pub fn from_checkpoint(path: &Path, dtype: DType, device: &Device) -> Result<Self> {
        let read = |key: Option<&str>| -> candle_core::Result<Vec<(String, Tensor)>> {
            let pth = candle_core::pickle::PthTensors::new(path, key)?;
            let mut names: Vec<String> = pth.tensor_infos().keys().cloned().collect();
            names.sort();
            let mut out = Vec::with_capacity(names.len());
            for name in names {
                if let Some(t) = pth.get(&name)? {
                    out.push((name, t));
                }
            }
            Ok(out)
        };
        let tensors = match read(Some("model_states")) {
            Ok(t) if !t.is_empty() => t,
            _ => read(None).map_err(|e| {
                Error::format(path, format!("not a readable PyTorch checkpoint: {e}"))
            })?,
        };
        if tensors.is_empty() {
            return Err(Error::format(path, "the checkpoint holds no tensors"));
        }
        Self::from_tensors(tensors, dtype, device)
    }

    /// The view under `prefix.name`.
    pub fn pp(&self, name: impl std::fmt::Display) -> Weights {
        Weights {
            tensors: self.tensors.clone(),
            prefix: self.key(&name.to_string()),
            device: self.device.clone(),
            kernels: self.kernels,
        }
    }

    /// The same weights, for layers that run `kernels`.
    pub fn with_kernels(mut self, kernels: Kernels) -> Self {
        self.kernels = kernels;
        self
    }

    /// Which implementation the layers built from these weights run.
    pub fn kernels(&self) -> Kernels {
        self.kernels
    }

    fn key(&self, name: &str) -> String {
        if self.prefix.is_empty() {
            name.to_string()
        } else {
            format!("{}.{name}", self.prefix)
        }
    }

    /// The device the weights live on.
    pub fn device(&self) -> &Device {
        &self.device
    }

    /// Whether `name` exists under this view.
    pub fn contains(&self, name: &str) -> bool {
        self.tensors.contains_key(&self.key(name))
    }

    /// The tensor `name`, of any shape.
    pub fn get_any(&self, name: &str) -> Result<Tensor> {
        let key = self.key(name);
        self.tensors
            .get(&key)
            .cloned()
            .ok_or(Error::MissingWeight { name: key })
    }

    /// The tensor `name`, which must have `shape`.
    pub fn get(&self, name: &str, shape: &[usize]) -> Result<Tensor> {
        let t = self.get_any(name)?;
        if t.dims() != shape {
            return Err(Error::WeightShape {
                name: self.key(name),
                expected: shape.to_vec(),
                found: t.dims().to_vec(),
            });
        }
        Ok(t)
    }

    /// All keys (full names).
    pub fn names(&self) -> impl Iterator<Item = &String> {
        self.tensors.keys()
    }

    /// Writes every tensor to a safetensors file, float tensors as `dtype` (integer buffers as
    /// they are), with `metadata` in the header; keys sorted, reference names, no prefix.
    pub fn save_safetensors(
        &self,
        path: &Path,
        dtype: DType,
        metadata: HashMap<String, String>,
    ) -> Result<()> {
        let mut names: Vec<&String> = self.tensors.keys().collect();
        names.sort();
        let mut out = Vec::with_capacity(names.len());
        for name in names {
            let t = &self.tensors[name];
            let t = if t.dtype().is_float() {
                t.to_dtype(dtype)?
            } else {
                t.clone()
            };
            out.push((name.clone(), t.to_device(&Device::Cpu)?.contiguous()?));
        }
        safetensors::serialize_to_file(out, Some(metadata), path)
            .map_err(|e| Error::format(path, format!("writing safetensors: {e}")))
    }

    /// The whole map, for export.
    pub fn tensors(&self) -> &HashMap<String, Tensor> {
        &self.tensors
    }
}
