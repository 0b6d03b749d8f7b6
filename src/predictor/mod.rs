//! The public pipeline: weights in, [`JointModes`] out.

pub mod batch;

use crate::error::Result;
use crate::model::weights::LayerPrecision;
use crate::model::weights::Weights;
use crate::model::{Jam, JamConfig, Kernels, Precision};
use crate::modes::JointModes;
use crate::scene::Scene;
use candle_core::{DType, Device};
use std::borrow::Cow;
use std::path::{Path, PathBuf};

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
    /// [`Kernels::CandleOnly`]: plain candle ops everywhere (device-neutral);
    /// [`Kernels::Required`]: the fast kernels everywhere, or an error.
    pub kernels: Kernels,
    /// The dense layers' arithmetic: [`Precision::F32`] (default, exact) or the opt-in, faster
    /// [`Precision::Int8`] and [`Precision::Bf16`] (f32 compute dtype on the CPU only). Which
    /// layers took it: [`Predictor::layer_precisions`].
    pub precision: Precision,
    /// Encode what the scenes of one batch share bit for bit once (default `true`): the
    /// ego's map and the agents' histories in a session's pairs around one ego, the padding
    /// rows of every scene. Exact (the same outputs up to summation order); `false` runs every
    /// row in full, as the reference does.
    pub share_identical: bool,
}

impl Default for PredictorOptions {
    fn default() -> Self {
        PredictorOptions {
            device: Device::Cpu,
            dtype: DType::F32,
            kernels: Kernels::Auto,
            precision: Precision::F32,
            share_identical: true,
        }
    }
}

impl From<&Device> for PredictorOptions {
    /// The default options on `device`.
    fn from(device: &Device) -> Self {
        PredictorOptions {
            device: device.clone(),
            ..PredictorOptions::default()
        }
    }
}

impl From<&PredictorOptions> for PredictorOptions {
    fn from(options: &PredictorOptions) -> Self {
        options.clone()
    }
}

/// Where [`Predictor::load`] reads weights from: a file, or a file's bytes in memory. Made
/// from a path (`&str`, `String`, `&Path`, `PathBuf`) or from bytes (`&[u8]`, `&Vec<u8>`).
#[derive(Clone, Debug)]
pub enum WeightSource<'a> {
    /// A weight file.
    Path(Cow<'a, Path>),
    /// The bytes of a weight file; errors name the source `<memory buffer>`.
    Bytes(&'a [u8]),
}

impl<'a> From<&'a Path> for WeightSource<'a> {
    fn from(path: &'a Path) -> Self {
        WeightSource::Path(Cow::Borrowed(path))
    }
}

impl<'a> From<&'a PathBuf> for WeightSource<'a> {
    fn from(path: &'a PathBuf) -> Self {
        WeightSource::Path(Cow::Borrowed(path.as_path()))
    }
}

impl From<PathBuf> for WeightSource<'_> {
    fn from(path: PathBuf) -> Self {
        WeightSource::Path(Cow::Owned(path))
    }
}

impl<'a> From<&'a str> for WeightSource<'a> {
    fn from(path: &'a str) -> Self {
        WeightSource::Path(Cow::Borrowed(Path::new(path)))
    }
}

impl<'a> From<&'a String> for WeightSource<'a> {
    fn from(path: &'a String) -> Self {
        WeightSource::Path(Cow::Borrowed(Path::new(path.as_str())))
    }
}

impl From<String> for WeightSource<'_> {
    fn from(path: String) -> Self {
        WeightSource::Path(Cow::Owned(PathBuf::from(path)))
    }
}

impl<'a> From<&'a [u8]> for WeightSource<'a> {
    fn from(bytes: &'a [u8]) -> Self {
        WeightSource::Bytes(bytes)
    }
}

impl<'a> From<&'a Vec<u8>> for WeightSource<'a> {
    fn from(bytes: &'a Vec<u8>) -> Self {
        WeightSource::Bytes(bytes.as_slice())
    }
}

/// A loaded JAM model, ready to predict.
pub struct Predictor {
    model: Jam,
    layers: Vec<LayerPrecision>,
    precision: Precision,
    share: bool,
    device: Device,
}

impl Predictor {
    /// Loads weights from a file or from bytes, computing as `options` say (a `&Device` gives
    /// the default options on it). The format is told by the data's first bytes, whatever the
    /// file is called: a reference training checkpoint (`.pth`, a zip; tensors under
    /// `model_states` with the DDP `module.` prefix, or a plain state dict) or safetensors
    /// with the reference's key names (f32, f16 or bf16). The one loading entry point: the
    /// other constructors, the C API and the Python package all come here.
    ///
    /// ```no_run
    /// use jam::{Kernels, Predictor, PredictorOptions};
    /// let predictor = Predictor::load("weights/jam_paper_f16.safetensors", &candle_core::Device::Cpu)?;
    /// let bytes = std::fs::read("runs/JAM/model_29.pth").unwrap_or_default();
    /// let options = PredictorOptions { kernels: Kernels::CandleOnly, ..PredictorOptions::default() };
    /// let from_memory = Predictor::load(&bytes, &options);
    /// # Ok::<(), jam::Error>(())
    /// ```
    pub fn load<'a>(
        source: impl Into<WeightSource<'a>>,
        options: impl Into<PredictorOptions>,
    ) -> Result<Self> {
        let options = options.into();
        let weights = match source.into() {
            WeightSource::Path(path) => Weights::from_file(&path, options.dtype, &options.device)?,
            WeightSource::Bytes(bytes) => {
                Weights::from_bytes(bytes, "<memory buffer>", options.dtype, &options.device)?
            }
        };
        Self::from_weights(weights, options)
    }

    /// [`Predictor::load`] of a file with `options`.
    pub fn load_with(path: impl AsRef<Path>, options: &PredictorOptions) -> Result<Self> {
        Self::load(path.as_ref(), options)
    }

    /// Loads weights from a safetensors file with the reference's key names (f32, f16 or bf16);
    /// computes in f32. [`Predictor::load`] takes either format.
    pub fn from_safetensors(path: impl AsRef<Path>, device: &Device) -> Result<Self> {
        Self::from_safetensors_in(path, device, DType::F32)
    }

    /// Loads a reference training checkpoint (`.pth`; tensors under `model_states` with the
    /// DDP `module.` prefix, or a plain state dict); computes in f32. [`Predictor::load`] takes
    /// either format.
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
        let weights = Weights::from_safetensors(path.as_ref(), dtype, device)?;
        Self::from_weights(weights, Self::options(device, dtype))
    }

    /// [`Predictor::from_checkpoint`], computing in `dtype`.
    pub fn from_checkpoint_in(
        path: impl AsRef<Path>,
        device: &Device,
        dtype: DType,
    ) -> Result<Self> {
        let weights = Weights::from_checkpoint(path.as_ref(), dtype, device)?;
        Self::from_weights(weights, Self::options(device, dtype))
    }

    /// Loads weights from safetensors bytes in memory (as [`Predictor::from_safetensors`]);
    /// errors name the source `<memory buffer>`.
    pub fn from_safetensors_buffer(bytes: &[u8], device: &Device) -> Result<Self> {
        let weights = Weights::from_safetensors_bytes(bytes, DType::F32, device)?;
        Self::from_weights(weights, device.into())
    }

    /// Loads a reference training checkpoint from its bytes in memory (as
    /// [`Predictor::from_checkpoint`]); errors name the source `<memory buffer>`.
    pub fn from_checkpoint_buffer(bytes: &[u8], device: &Device) -> Result<Self> {
        let weights = Weights::from_checkpoint_bytes(bytes, DType::F32, device)?;
        Self::from_weights(weights, device.into())
    }

    fn options(device: &Device, dtype: DType) -> PredictorOptions {
        PredictorOptions {
            device: device.clone(),
            dtype,
            ..PredictorOptions::default()
        }
    }

    /// Every constructor ends here: the network on `weights`, its layers running
    /// `options.kernels` in `options.precision`.
    fn from_weights(weights: Weights, options: PredictorOptions) -> Result<Self> {
        let weights = weights
            .with_kernels(options.kernels)
            .with_precision(options.precision)?;
        Ok(Predictor {
            model: Jam::new(weights.clone())?,
            layers: weights.layer_precisions(),
            precision: options.precision,
            share: options.share_identical,
            device: options.device,
        })
    }

    /// The precision asked for at load ([`PredictorOptions::precision`]).
    pub fn precision(&self) -> Precision {
        self.precision
    }

    /// Every dense layer of the network with the precision it runs in, and why it stays f32
    /// where another precision was asked for (too narrow to gain, the Gaussian head, a CPU
    /// without the instructions).
    pub fn layer_precisions(&self) -> &[LayerPrecision] {
        &self.layers
    }

    /// One line on the precision the dense layers took: `int8: 52 of 61 dense layers (the
    /// rest f32: 7 too narrow to gain, 2 the Gaussian head ...)`; `f32` when that was asked.
    pub fn precision_summary(&self) -> String {
        if self.precision == Precision::F32 {
            return "f32".into();
        }
        let took = self
            .layers
            .iter()
            .filter(|l| l.precision == self.precision)
            .count();
        let mut reasons: Vec<(&str, usize)> = Vec::new();
        for why in self.layers.iter().filter_map(|l| l.kept_f32) {
            match reasons.iter_mut().find(|(r, _)| *r == why) {
                Some((_, n)) => *n += 1,
                None => reasons.push((why, 1)),
            }
        }
        let rest: Vec<String> = reasons.iter().map(|(r, n)| format!("{n} {r}")).collect();
        let mut line = format!(
            "{}: {took} of {} dense layers",
            self.precision,
            self.layers.len()
        );
        if !rest.is_empty() {
            line.push_str(&format!(" (the rest f32: {})", rest.join("; ")));
        }
        line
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
        let raw =
            crate::predictor::batch::forward_scenes(&self.model, scenes, &self.device, self.share)?;
        Ok(scenes
            .iter()
            .zip(raw)
            .map(|(s, r)| JointModes::from_raw(s, r))
            .collect())
    }
}
