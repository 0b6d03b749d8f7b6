//! Loading weights: safetensors or a reference training checkpoint, into one name → tensor map
//! that the modules read by their reference paths (`encoder.agent_encoder.pre_mlp...`).

mod pickle;
mod pth;
mod safetensors;

use super::ops::lowp::{Packed, worth_packing};
use super::ops::{Kernels, Precision};
use crate::error::{Error, Result};
use crate::formats::read_file;
use crate::limits;
use candle_core::{DType, Device, Tensor};
use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// A view on the weight map under a path prefix, as `VarBuilder` but with this crate's errors.
#[derive(Clone)]
pub struct Weights {
    tensors: Arc<HashMap<String, Tensor>>,
    prefix: String,
    device: Device,
    dtype: DType,
    kernels: Kernels,
    precision: Precision,
    /// Why layers under this view stay f32 whatever the precision (`None`: they may not).
    exact: Option<&'static str>,
    /// Every dense layer built from these weights (any view) with the precision it took.
    layers: Arc<Mutex<Vec<LayerPrecision>>>,
}

/// The precision one dense layer took at load, and why (see
/// [`crate::Predictor::layer_precisions`]).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct LayerPrecision {
    /// The layer's weight path, as in the weight file (`encoder.lane_encoder.line2type_mlp.0`).
    pub layer: String,
    /// Its input and output widths.
    pub shape: [usize; 2],
    /// The precision its multiplication runs in.
    pub precision: Precision,
    /// Why it runs in f32 though another precision was asked for (`None` when it took the one
    /// asked for).
    pub kept_f32: Option<&'static str>,
}

/// The DDP prefix the reference's training script puts on every key.
const DDP_PREFIX: &str = "module.";

/// A matrix `[out, in]` kept as the transpose of a contiguous `[in, out]`: the layout the
/// layers' GEMMs read (`x @ Wᵀ`), so that [`super::layers::Linear`] takes `weight.t()` without
/// a second copy. Any other rank is kept as it is.
fn column_major(t: Tensor) -> Result<Tensor> {
    Ok(if t.rank() == 2 {
        t.t()?.contiguous()?.t()?
    } else {
        t
    })
}

/// The two weight file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum WeightFormat {
    Safetensors,
    Checkpoint,
}

impl WeightFormat {
    /// The format `bytes` begin like, if any.
    fn sniff(bytes: &[u8]) -> Option<Self> {
        if bytes.starts_with(b"PK\x03\x04") {
            return Some(WeightFormat::Checkpoint);
        }
        match bytes.get(8) {
            Some(b'{') => Some(WeightFormat::Safetensors),
            _ => None,
        }
    }
}

/// The float types weights may be stored and computed in.
const FLOATS: [DType; 4] = [DType::F32, DType::F16, DType::BF16, DType::F64];

impl Weights {
    /// Wraps a name → tensor map; float tensors (f32, f16, bf16, f64) are converted to the
    /// compute `dtype` on `device`, integer buffers are kept as they are. `dtype` must be one
    /// of those floats; a tensor of another float type (f8, f6, f4) is an error naming it.
    pub fn from_tensors(
        tensors: impl IntoIterator<Item = (String, Tensor)>,
        dtype: DType,
        device: &Device,
    ) -> Result<Self> {
        if !FLOATS.contains(&dtype) {
            return Err(Error::Invalid(format!(
                "compute dtype {dtype:?}: weights compute in f32, f16, bf16 or f64"
            )));
        }
        let mut map = HashMap::new();
        for (name, t) in tensors {
            let name = name.strip_prefix(DDP_PREFIX).unwrap_or(&name).to_string();
            let t = if FLOATS.contains(&t.dtype()) {
                column_major(t.to_dtype(dtype)?.to_device(device)?)?
            } else if t.dtype().is_float() {
                return Err(Error::Config(format!(
                    "weight `{name}` has dtype {:?}; weights are f32, f16, bf16 or f64",
                    t.dtype()
                )));
            } else {
                t
            };
            map.insert(name, t);
        }
        Ok(Weights {
            tensors: Arc::new(map),
            prefix: String::new(),
            device: device.clone(),
            dtype,
            kernels: Kernels::Auto,
            precision: Precision::F32,
            exact: None,
            layers: Arc::default(),
        })
    }

    /// Reads a safetensors file (f32, f16, bf16 or f64 weights; integer buffers kept), of at
    /// most [`limits::WEIGHTS_MAX_FILE_BYTES`].
    pub fn from_safetensors(path: &Path, dtype: DType, device: &Device) -> Result<Self> {
        let bytes = read_file(
            path,
            "WEIGHTS_MAX_FILE_BYTES",
            limits::WEIGHTS_MAX_FILE_BYTES,
        )?;
        let tensors = safetensors::read(&bytes, &path.display().to_string())?;
        Self::from_tensors(tensors, dtype, device)
    }

    /// [`Weights::from_safetensors`] on the bytes of a file.
    pub fn from_safetensors_bytes(bytes: &[u8], dtype: DType, device: &Device) -> Result<Self> {
        Self::from_tensors(safetensors::read(bytes, "<memory buffer>")?, dtype, device)
    }

    /// Reads a PyTorch checkpoint (`torch.save`'s zip format): the tensors under
    /// `model_states` (the reference training script's format, keys prefixed `module.`), or
    /// a plain state dict, of at most [`limits::WEIGHTS_MAX_FILE_BYTES`].
    ///
    /// The pickle is never executed: only the globals that rebuild tensors and dicts are
    /// allowed, any other one is an error naming it; sizes and nesting are bounded (see
    /// [`crate::limits`]); a tensor whose storage is missing or too small is an error naming
    /// both.
    pub fn from_checkpoint(path: &Path, dtype: DType, device: &Device) -> Result<Self> {
        let bytes = read_file(
            path,
            "WEIGHTS_MAX_FILE_BYTES",
            limits::WEIGHTS_MAX_FILE_BYTES,
        )?;
        let tensors = pth::read(&bytes, &path.display().to_string())?;
        Self::from_tensors(tensors, dtype, device)
    }

    /// [`Weights::from_checkpoint`] on the bytes of a file.
    pub fn from_checkpoint_bytes(bytes: &[u8], dtype: DType, device: &Device) -> Result<Self> {
        Self::from_tensors(pth::read(bytes, "<memory buffer>")?, dtype, device)
    }

    /// Reads weights of either format from `bytes`, the format told by its magic bytes: a
    /// PyTorch checkpoint is a zip (`PK\x03\x04`), a safetensors file an 8-byte header length
    /// and a JSON header (`{`). `source` names the bytes in errors (a path, `<memory buffer>`).
    pub fn from_bytes(bytes: &[u8], source: &str, dtype: DType, device: &Device) -> Result<Self> {
        match WeightFormat::sniff(bytes) {
            Some(WeightFormat::Checkpoint) => {
                Self::from_tensors(pth::read(bytes, source)?, dtype, device)
            }
            Some(WeightFormat::Safetensors) => {
                Self::from_tensors(safetensors::read(bytes, source)?, dtype, device)
            }
            None => Err(Error::format(
                source,
                "neither a safetensors file (an 8-byte header length, then `{`) nor a PyTorch \
                 checkpoint (a zip archive)",
            )),
        }
    }

    /// [`Weights::from_bytes`] on a file of at most [`limits::WEIGHTS_MAX_FILE_BYTES`].
    pub fn from_file(path: &Path, dtype: DType, device: &Device) -> Result<Self> {
        let bytes = read_file(
            path,
            "WEIGHTS_MAX_FILE_BYTES",
            limits::WEIGHTS_MAX_FILE_BYTES,
        )?;
        Self::from_bytes(&bytes, &path.display().to_string(), dtype, device)
    }

    /// The dtype float weights are held and computed in.
    pub fn dtype(&self) -> DType {
        self.dtype
    }

    /// The view under `prefix.name`.
    pub fn pp(&self, name: impl std::fmt::Display) -> Weights {
        Weights {
            tensors: self.tensors.clone(),
            prefix: self.key(&name.to_string()),
            device: self.device.clone(),
            dtype: self.dtype,
            kernels: self.kernels,
            precision: self.precision,
            exact: self.exact,
            layers: self.layers.clone(),
        }
    }

    /// The same weights, for dense layers in `precision`. A reduced precision needs the CPU
    /// kernels on f32 weights on the CPU: with [`Kernels::CandleOnly`], another dtype or
    /// device it is a configuration error, and on a CPU without its instructions
    /// [`Error::KernelUnavailable`] under [`Kernels::Required`] (under [`Kernels::Auto`] the
    /// layers stay f32, and [`Weights::layer_precisions`] says why).
    pub fn with_precision(mut self, precision: Precision) -> Result<Self> {
        if precision != Precision::F32 {
            let unfit = if self.kernels == Kernels::CandleOnly {
                Some("Kernels::CandleOnly (the reduced precisions are CPU kernels)")
            } else if self.dtype != DType::F32 {
                Some("a compute dtype other than f32")
            } else if !self.device.is_cpu() {
                Some("a device other than the CPU")
            } else {
                None
            };
            if let Some(unfit) = unfit {
                return Err(Error::Config(format!("precision {precision} with {unfit}")));
            }
            if let (Kernels::Required, Some(reason)) = (self.kernels, precision.unsupported()) {
                return Err(Error::KernelUnavailable {
                    op: precision.name(),
                    reason,
                });
            }
        }
        self.precision = precision;
        Ok(self)
    }

    /// The view whose dense layers stay out of the reduced precision (f32, or the f64 the
    /// layer converts itself to), for `why`.
    pub fn kept_exact(&self, why: &'static str) -> Weights {
        Weights {
            exact: Some(why),
            ..self.clone()
        }
    }

    /// The precision of dense layers built from these weights.
    pub fn precision(&self) -> Precision {
        self.precision
    }

    /// Every dense layer built so far from these weights, with the precision it took.
    pub fn layer_precisions(&self) -> Vec<LayerPrecision> {
        self.layers.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// The reduced-precision packing of the dense layer `name` under this view (`""` for the
    /// view itself; `weight_t` `[in, out]`, `bias` `[out]`), or `None` where it stays f32; the
    /// choice is recorded for [`Weights::layer_precisions`].
    pub(crate) fn packing(
        &self,
        name: &str,
        weight_t: &Tensor,
        bias: &Tensor,
    ) -> Result<Option<Arc<Packed>>> {
        let (inp, out) = weight_t.dims2()?;
        let kept_f32 = match self.precision {
            Precision::F32 => None,
            p => self.exact.or(p.unsupported()).or_else(|| {
                (!worth_packing(inp, out))
                    .then_some("too narrow to gain (in < 32, or out not a multiple of 64)")
            }),
        };
        let precision = match kept_f32 {
            Some(_) => Precision::F32,
            None => self.precision,
        };
        if let Ok(mut layers) = self.layers.lock() {
            layers.push(LayerPrecision {
                layer: match name {
                    "" => self.prefix.clone(),
                    name => self.key(name),
                },
                shape: [inp, out],
                precision,
                kept_f32,
            });
        }
        if precision == Precision::F32 {
            return Ok(None);
        }
        let w = weight_t.flatten_all()?.to_vec1::<f32>()?;
        let b = bias.to_vec1::<f32>()?;
        Ok(Some(Arc::new(Packed::new(precision, &w, &b, inp, out)?)))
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

    /// The float weight `name`, which must have `shape` (and, being a float, the compute
    /// dtype: an integer tensor here is an error naming it).
    pub fn get(&self, name: &str, shape: &[usize]) -> Result<Tensor> {
        let t = self.get_any(name)?;
        if t.dtype() != self.dtype {
            return Err(Error::Config(format!(
                "weight `{}` has dtype {:?}; it must be a float weight (f32, f16, bf16 or f64)",
                self.key(name),
                t.dtype()
            )));
        }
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
        ::safetensors::serialize_to_file(out, Some(metadata), path)
            .map_err(|e| Error::format(path, format!("writing safetensors: {e}")))
    }

    /// The whole map, for export.
    pub fn tensors(&self) -> &HashMap<String, Tensor> {
        &self.tensors
    }
}
