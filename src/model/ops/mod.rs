//! The network's tensor ops, each with two implementations: a fast CPU kernel (f32 and f64
//! on CPU tensors) and a generic path of plain candle ops (any device, any float dtype).
//!
//! Every op chooses between them once, from the devices, dtypes and shapes of its inputs and
//! the layers' [`Kernels`] setting ([`Kernels::choose`]). After that choice nothing falls
//! back: a kernel that fails is an error ([`crate::Error::Internal`]: our bug), never a quiet
//! switch to the other path, and under [`Kernels::Required`] an op whose kernel does not apply
//! fails instead of taking the generic path. Callers do not branch.
//!
//! - [`parallel`]: the thread scheduling the kernels share;
//! - [`gemm`]: the GEMM wrapper behind every dense layer;
//! - [`linear`]: Linear with its activation, and an MLP followed by a max over time;
//! - [`norm`]: LayerNorm (with the post-norm blocks' residual);
//! - [`lowp`]: the int8 and bf16 dense layers of [`Precision::Int8`] and [`Precision::Bf16`];
//! - [`lstm`]: one LSTM layer;
//! - [`attention`]: the heads of multi-head attention;
//! - [`reductions`]: maxima (over a dimension, over map segments);
//! - [`fastmath`], [`element`] and [`bridge`]: the element functions and the way kernels
//!   read candle's CPU storage.
//!
//! Each kernel is the same arithmetic as its generic path, checked bit for bit or to the last
//! bits by the tests next to it, which run the kernel under [`Kernels::Required`] (so a kernel
//! that declined would fail them).

mod attention;
pub(crate) mod bridge;
pub(crate) mod element;
mod fastmath;
mod gemm;
mod linear;
pub(crate) mod lowp;
mod lstm;
mod norm;
mod parallel;
mod reductions;

pub(crate) use attention::attention;
pub(crate) use bridge::valid_tokens;
pub(crate) use linear::{DenseLayer, linear, mlp_max};
pub use lowp::Precision;
pub(crate) use lstm::lstm_layer;
pub(crate) use norm::layer_norm;
pub(crate) use parallel::{per_sequence, threads};
pub(crate) use reductions::{mean_over, segment_max};

use crate::error::{Error, Result};
use candle_core::{DType, Tensor};

/// Which implementation the network's ops run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Kernels {
    /// The fast CPU kernels wherever they apply (CPU tensors of matching f32/f64 dtype), plain
    /// candle ops everywhere else.
    #[default]
    Auto,
    /// Plain candle ops everywhere: the device-neutral path that a tensor on another device
    /// would take. Slower on the CPU; it exists so that path can be checked against the
    /// reference on the CPU (the crate enables no GPU backend of candle).
    CandleOnly,
    /// The fast CPU kernels everywhere, or an error: an op whose kernel does not apply (another
    /// device, dtype or layout) fails with [`Error::KernelUnavailable`] instead of taking
    /// candle's path. For checking that a run is entirely on the fast path (the golden tests
    /// run in this mode too).
    Required,
}

/// The implementation an op runs, chosen once by [`Kernels::choose`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Path {
    /// The CPU kernel.
    Fast,
    /// Plain candle ops.
    Generic,
}

impl Kernels {
    /// The one choice of `op` between its kernel and its generic path. `unfit` is why the
    /// kernel does not apply to these inputs (`None`: it does). [`Kernels::Required`] turns an
    /// unfit kernel into [`Error::KernelUnavailable`].
    pub(crate) fn choose(self, op: &'static str, unfit: Option<&'static str>) -> Result<Path> {
        match (self, unfit) {
            (Kernels::CandleOnly, _) => Ok(Path::Generic),
            (Kernels::Auto | Kernels::Required, None) => Ok(Path::Fast),
            (Kernels::Auto, Some(_)) => Ok(Path::Generic),
            (Kernels::Required, Some(reason)) => Err(Error::KernelUnavailable { op, reason }),
        }
    }
}

/// The activation after a dense layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Activation {
    /// `nn.ReLU`
    Relu,
    /// `nn.ELU` (alpha 1)
    Elu,
    /// `nn.GELU` / `F.gelu`: the exact (erf) form.
    Gelu,
}

impl Activation {
    /// The activation with candle ops (the generic path).
    pub(crate) fn apply(self, x: &Tensor) -> Result<Tensor> {
        Ok(match self {
            Activation::Relu => x.relu()?,
            Activation::Elu => x.elu(1.0)?,
            Activation::Gelu => x.gelu_erf()?,
        })
    }
}

/// Why the CPU kernels do not serve `tensors` (`None`: all on the CPU, in one dtype, f32 or
/// f64). The first condition of every op's fitness.
pub(crate) fn unfit_cpu_float(tensors: &[&Tensor]) -> Option<&'static str> {
    let dtype = tensors.first()?.dtype();
    if tensors.iter().any(|t| !t.device().is_cpu()) {
        Some("a tensor is not on the CPU")
    } else if tensors.iter().any(|t| t.dtype() != dtype) {
        Some("the inputs' dtypes differ")
    } else if !matches!(dtype, DType::F32 | DType::F64) {
        Some("the dtype is neither f32 nor f64")
    } else {
        None
    }
}

/// The [`Error::Internal`] of a kernel whose own precondition failed after it was chosen.
pub(crate) fn kernel_bug(op: &str, what: &str) -> Error {
    Error::Internal(format!("the `{op}` kernel: {what}"))
}

/// `$kernel::<f32>(args)` or `$kernel::<f64>(args)` by `$dtype` (the fitness checks admitted
/// only these): the typed body of an op's fast path.
macro_rules! by_float {
    ($op:expr, $dtype:expr, $kernel:ident($($arg:expr),* $(,)?)) => {
        match $dtype {
            candle_core::DType::F32 => $kernel::<f32>($($arg),*),
            candle_core::DType::F64 => $kernel::<f64>($($arg),*),
            _ => Err($crate::model::ops::kernel_bug($op, "chosen for a dtype it does not serve")),
        }
    };
}
pub(crate) use by_float;
