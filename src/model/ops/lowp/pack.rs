//! A dense layer's weights in a reduced precision, laid out for the kernels, and the driver
//! that splits a multiplication over threads.

use super::Precision;
use super::kernel;
use crate::error::{Error, Result};
use rayon::prelude::*;

/// Output columns per block: four vectors of [`LANES`].
pub(super) const BLOCK: usize = 64;
/// f32 (or i32) lanes of one 512-bit vector.
pub(super) const LANES: usize = 16;
/// Vectors per block.
pub(super) const VECS: usize = BLOCK / LANES;

/// One 512-bit vector of packed weights: 16 columns × one group of inputs (four int8 or two
/// bf16 values per column, low input first).
#[repr(C, align(64))]
#[derive(Clone, Copy)]
pub(super) struct Line(pub(super) [u32; LANES]);

/// A Linear layer `y = x @ Wᵀ + b` packed for [`Precision::Int8`] or [`Precision::Bf16`].
pub(crate) struct Packed {
    pub(super) precision: Precision,
    pub(super) inp: usize,
    pub(super) out: usize,
    /// Groups of inputs: `inp` / 4 (int8) or / 2 (bf16), rounded up; the padding is zeros.
    pub(super) groups: usize,
    /// `[out / BLOCK][groups][VECS]`.
    pub(super) lines: Vec<Line>,
    /// int8: each column's scale (`max |w| / 127`); bf16: empty.
    pub(super) col_scale: Vec<f32>,
    /// int8: 128 × each column's sum of quantized weights, the offset the u8 inputs add;
    /// bf16: empty.
    pub(super) col_offset: Vec<i32>,
    pub(super) bias: Vec<f32>,
}

impl std::fmt::Debug for Packed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Packed({} {}→{})", self.precision, self.inp, self.out)
    }
}

/// `x` rounded to bfloat16 (to nearest, ties to even; NaN stays a quiet NaN), as its bits.
pub(super) fn bf16_bits(x: f32) -> u16 {
    let bits = x.to_bits();
    if x.is_nan() {
        return ((bits >> 16) | 0x40) as u16;
    }
    let rounded = bits.wrapping_add(0x7fff + ((bits >> 16) & 1));
    (rounded >> 16) as u16
}

/// The i8 value of `w` in units of `scale` (to nearest, ties to even).
pub(super) fn quantize(w: f32, scale: f32) -> i8 {
    if scale == 0.0 {
        return 0;
    }
    (w / scale).round_ties_even().clamp(-127.0, 127.0) as i8
}

impl Packed {
    /// Packs the weights `weight_t` `[inp, out]` (row-major: the transposed `W`) and `bias`
    /// `[out]` for `precision`. `out` must be a multiple of the block (see
    /// [`super::worth_packing`]); an error (our bug) otherwise.
    pub(crate) fn new(
        precision: Precision,
        weight_t: &[f32],
        bias: &[f32],
        inp: usize,
        out: usize,
    ) -> Result<Packed> {
        if inp == 0
            || weight_t.len() != inp * out
            || bias.len() != out
            || !out.is_multiple_of(BLOCK)
        {
            return Err(Error::Internal(format!(
                "packing a {inp}→{out} layer for {precision}: lengths or width unfit"
            )));
        }
        let at = |k: usize, j: usize| weight_t[k * out + j];
        match precision {
            Precision::Int8 => {
                let col_scale: Vec<f32> = (0..out)
                    .map(|j| (0..inp).fold(0f32, |m, k| m.max(at(k, j).abs())) / 127.0)
                    .collect();
                let q: Vec<i8> = (0..inp * out)
                    .map(|i| quantize(weight_t[i], col_scale[i % out]))
                    .collect();
                Ok(Self::from_int8(&q, col_scale, bias.to_vec(), inp, out))
            }
            Precision::Bf16 => {
                let groups = inp.div_ceil(2);
                let lines = Self::lay_out(
                    out,
                    groups,
                    |k, j| {
                        if k < inp {
                            bf16_bits(at(k, j)) as u32
                        } else {
                            0
                        }
                    },
                    2,
                    16,
                );
                Ok(Packed {
                    precision,
                    inp,
                    out,
                    groups,
                    lines,
                    col_scale: Vec::new(),
                    col_offset: Vec::new(),
                    bias: bias.to_vec(),
                })
            }
            Precision::F32 => Err(Error::Internal("packing a layer for f32".into())),
        }
    }

    /// The int8 packing of already quantized weights `q` `[inp, out]` with their column
    /// scales.
    pub(super) fn from_int8(
        q: &[i8],
        col_scale: Vec<f32>,
        bias: Vec<f32>,
        inp: usize,
        out: usize,
    ) -> Packed {
        let groups = inp.div_ceil(4);
        let lines = Self::lay_out(
            out,
            groups,
            |k, j| {
                if k < inp {
                    q[k * out + j] as u8 as u32
                } else {
                    0
                }
            },
            4,
            8,
        );
        let col_offset = (0..out)
            .map(|j| 128 * (0..inp).map(|k| q[k * out + j] as i32).sum::<i32>())
            .collect();
        Packed {
            precision: Precision::Int8,
            inp,
            out,
            groups,
            lines,
            col_scale,
            col_offset,
            bias,
        }
    }

    /// The lines of `[out / BLOCK][groups][VECS]`: column `j`'s word in group `g` holds
    /// `value(k, j)` for the group's `per_group` inputs `k`, each `bits` wide, low input first.
    fn lay_out(
        out: usize,
        groups: usize,
        value: impl Fn(usize, usize) -> u32,
        per_group: usize,
        bits: u32,
    ) -> Vec<Line> {
        let mut lines = vec![Line([0; LANES]); out / BLOCK * groups * VECS];
        for (i, line) in lines.iter_mut().enumerate() {
            let (v, g, b) = (i % VECS, (i / VECS) % groups, i / (VECS * groups));
            for (c, word) in line.0.iter_mut().enumerate() {
                let j = b * BLOCK + v * LANES + c;
                *word = (0..per_group)
                    .map(|e| value(g * per_group + e, j) << (e as u32 * bits))
                    .fold(0, |w, part| w | part);
            }
        }
        lines
    }

    /// `dst ← src @ W + b` (or `dst += src @ W` when `accumulate`) for `rows` rows of `src`
    /// (row-major, `inp` wide) into the rows of `dst`, `dst_stride` apart. Splits the rows over
    /// `threads` when large; each row's result is the same however they are split.
    pub(crate) fn apply(
        &self,
        src: &[f32],
        rows: usize,
        dst: &mut [f32],
        dst_stride: usize,
        accumulate: bool,
        threads: usize,
    ) -> Result<()> {
        let fits = src.len() == rows * self.inp
            && dst_stride >= self.out
            && (rows == 0 || dst.len() >= (rows - 1) * dst_stride + self.out);
        if !fits {
            return Err(Error::Internal(format!(
                "the {} dense kernel: lengths do not match {rows} rows of {}→{}",
                self.precision, self.inp, self.out
            )));
        }
        if self.precision.unsupported().is_some() || self.precision == Precision::F32 {
            return Err(Error::Internal(format!(
                "the {} dense kernel ran on a CPU without it",
                self.precision
            )));
        }
        // SAFETY: the CPU has the kernel's instruction sets (checked just above), and every
        // call below gets whole rows of `src` (`inp` wide) and the rows of `dst` they write, as
        // checked above for the whole.
        let run = |s: &[f32], d: &mut [f32]| unsafe {
            kernel::rows(self, s, s.len() / self.inp, d, dst_stride, accumulate)
        };
        let chunk = match threads > 1 && rows * self.out * self.inp > 1 << 16 {
            true => rows.div_ceil(threads).next_multiple_of(kernel::ROWS),
            false => rows.max(1),
        };
        if chunk >= rows {
            run(src, dst);
        } else {
            dst.par_chunks_mut(chunk * dst_stride)
                .zip(src.par_chunks(chunk * self.inp))
                .for_each(|(d, s)| run(s, d));
        }
        Ok(())
    }
}
