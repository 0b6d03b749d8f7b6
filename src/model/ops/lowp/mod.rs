//! The reduced-precision dense layers behind [`Precision::Int8`] and [`Precision::Bf16`]: a
//! Linear layer's weights packed once at load ([`Packed::new`]), and the GEMM that multiplies
//! f32 rows by them ([`Packed::apply`]).
//!
//! - **int8**: the weights are quantized per output column (scale `max |w| / 127`), the input
//!   per row at run time (scale `max |x| / 127`, the values offset by 128 into u8); AVX-512
//!   VNNI multiplies u8 by i8 into i32 (`vpdpbusd`, four products per lane), and the sums are
//!   exact integers. The output is `row scale · column scale · (sum − 128 · column sum) + bias`
//!   in f32.
//! - **bf16**: weights and inputs rounded to bfloat16 (to nearest, ties to even), multiplied in
//!   pairs into f32 sums (`vdpbf16ps`), then the bias.
//!
//! Both keep everything around the GEMM (the activation, normalisation, softmax, the LSTM's
//! cells) in f32. The packing ([`pack`]) and the kernels ([`kernel`]) are shared: a column
//! block of 64 outputs holds, for every group of inputs (four int8 or two bf16 values), 64
//! columns × 4 bytes, so one group of one block is four 512-bit vectors.

mod kernel;
mod pack;

pub(crate) use pack::Packed;

/// The arithmetic of the network's dense layers (the Linear layers of the encoders, the
/// attention blocks, the feed-forwards and the LSTM's projections).
///
/// [`Precision::F32`] is the exact path that reproduces the reference. The other two are
/// opt-in, faster and less exact: each dense layer big enough to gain is multiplied in the
/// reduced precision, and everything else stays f32 (the Gaussian heads f64 as always).
/// Which layers took which precision is in [`crate::Predictor::layer_precisions`].
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// f32 throughout (the default).
    #[default]
    F32,
    /// int8 weights (per output channel) and activations (per row), multiplied with AVX-512
    /// VNNI into exact i32 sums. Needs a CPU with AVX-512 VNNI.
    Int8,
    /// bfloat16 weights and activations multiplied into f32 sums. Needs a CPU with
    /// AVX-512 BF16.
    Bf16,
}

impl Precision {
    /// The name used by the CLI, C and Python: `f32`, `int8`, `bf16`.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::Int8 => "int8",
            Precision::Bf16 => "bf16",
        }
    }

    /// The precision named `name` (`f32`, `int8` or `bf16`), if any.
    pub fn from_name(name: &str) -> Option<Precision> {
        [Precision::F32, Precision::Int8, Precision::Bf16]
            .into_iter()
            .find(|p| p.name() == name)
    }

    /// Why this CPU cannot run this precision's kernels (`None`: it can, or nothing is
    /// needed).
    pub fn unsupported(self) -> Option<&'static str> {
        match self {
            Precision::F32 => None,
            Precision::Int8 if kernel::has_int8() => None,
            Precision::Int8 => Some("the CPU has no AVX-512 VNNI (avx512f, avx512bw, avx512vnni)"),
            Precision::Bf16 if kernel::has_bf16() => None,
            Precision::Bf16 => Some("the CPU has no AVX-512 BF16 (avx512f, avx512bw, avx512bf16)"),
        }
    }
}

impl std::fmt::Display for Precision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Precision {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Precision> {
        Precision::from_name(s).ok_or_else(|| {
            crate::Error::Invalid(format!("unknown precision {s:?} (f32, int8 or bf16)"))
        })
    }
}

/// Whether a dense layer of these sizes is packed in a reduced precision: wide enough that
/// the packing's 64-column blocks are full (`out` a multiple of 64) and the input long enough
/// (at least 32) for the row quantization to pay. Narrower layers (the 3-wide point inputs,
/// the heads' last layers) stay f32: they cost little and gain nothing.
pub(crate) fn worth_packing(inp: usize, out: usize) -> bool {
    inp >= 32 && out >= 64 && out.is_multiple_of(pack::BLOCK)
}

#[cfg(test)]
mod tests;
