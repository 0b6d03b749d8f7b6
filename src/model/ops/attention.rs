//! The heads of `nn.MultiheadAttention` between its projections: scaled dot-product
//! attention with an additive key bias, the heads side by side.

use super::element::Float;
use super::fastmath::vectorized;
use super::gemm::{Operand, matmul_into};
use super::parallel::threads;
use super::reductions::lanes_reduce;
use super::{Kernels, Path, by_float, kernel_bug, unfit_cpu_float};
use crate::error::Result;
use candle_core::{Storage, Tensor};
use rayon::prelude::*;

const OP: &str = "attention";

/// Scaled dot-product attention over `heads` heads as `nn.MultiheadAttention` computes it
/// between its projections: `q` `[B, Lq, D]`, `k`, `v` `[B, Lk, D]` (column ranges of a packed
/// projection are fine), `bias` `[B or 1, 1, 1, Lk]` added to the scores (0 or −∞). Returns the
/// heads concatenated, `[B, Lq, D]`, before the output projection. The kernel runs per (batch,
/// head) one GEMM for the scores and one for the values, the heads in parallel, reading the
/// projections in place.
pub(crate) fn attention(
    q: &Tensor,
    k: &Tensor,
    v: &Tensor,
    bias: Option<&Tensor>,
    heads: usize,
    kernels: Kernels,
) -> Result<Tensor> {
    let (b, lq, d) = q.dims3()?;
    let (bk, lk, dk) = k.dims3()?;
    if bk != b || dk != d || v.dims() != k.dims() || heads == 0 || d % heads != 0 {
        return Err(kernel_bug(OP, "the projections' shapes do not match"));
    }
    let bias_rows = match bias {
        Some(bias) if bias.elem_count() != bias.dim(0)? * lk => {
            return Err(kernel_bug(
                OP,
                "the key bias is not one row of keys per batch row",
            ));
        }
        Some(bias) => bias.dim(0)?,
        None => 1,
    };
    let unfit = unfit_cpu_float(&[q, k, v]).or_else(|| {
        if [q, k, v].iter().any(|t| row_stride(t).is_none()) {
            Some("a projection is not laid out in rows")
        } else if bias.is_some_and(|bias| !bias.device().is_cpu()) {
            Some("the key bias is not on the CPU")
        } else if bias_rows != b && bias_rows != 1 {
            Some("the key bias has neither one row nor one per batch row")
        } else {
            None
        }
    });
    match kernels.choose(OP, unfit)? {
        Path::Fast => by_float!(OP, q.dtype(), attention_fast(q, k, v, bias, heads)),
        Path::Generic => {
            let scale = 1.0 / ((d / heads) as f64).sqrt();
            let split = |x: &Tensor| -> Result<Tensor> {
                let (b, l, _) = x.dims3()?;
                Ok(x.reshape((b, l, heads, d / heads))?
                    .transpose(1, 2)?
                    .contiguous()?)
            };
            let (q, k, v) = (split(q)?, split(k)?, split(v)?);
            let mut scores = (q.matmul(&k.t()?)? * scale)?;
            if let Some(bias) = bias {
                scores = scores.broadcast_add(&bias.to_dtype(scores.dtype())?)?;
            }
            let attn = candle_nn::ops::softmax_last_dim(&scores)?;
            Ok(attn.matmul(&v)?.transpose(1, 2)?.reshape((b, lq, d))?)
        }
    }
}

/// One head's rows of a projection: element (row i, column d) of head `h` of batch `b` is at
/// `data[(b * len + i) * row_stride + h * head_dim + d]`.
#[derive(Clone, Copy)]
struct HeadView<'a, T> {
    data: &'a [T],
    len: usize,
    row_stride: usize,
}

impl<T> HeadView<'_, T> {
    fn ptr(&self, b: usize, h: usize, head_dim: usize) -> *const T {
        // In bounds for b < batch and h < heads: `with_rows` checked the data holds every row.
        self.data[(b * self.len) * self.row_stride + h * head_dim..].as_ptr()
    }
}

/// `softmax(q kᵀ · scale + bias) v` for one (batch, head): `scores` is scratch `[lq, lk]`, the
/// result `[lq, head_dim]` goes to `out`.
#[allow(clippy::too_many_arguments)]
fn attend_head<T: Float>(
    q: HeadView<'_, T>,
    k: HeadView<'_, T>,
    v: HeadView<'_, T>,
    bias: Option<&[T]>,
    (b, h, head_dim): (usize, usize, usize),
    scale: T,
    scores: &mut [T],
    out: &mut [T],
) {
    let (lq, lk) = (q.len, k.len);
    // SAFETY: scores is lq × lk; q's rows (stride q.row_stride) hold head_dim columns from
    // the head's offset; kᵀ is read as head_dim × lk through k's strides; all in bounds.
    unsafe {
        matmul_into(
            (lq, lk, head_dim),
            scores.as_mut_ptr(),
            lk,
            false,
            Operand::rows(q.ptr(b, h, head_dim), q.row_stride),
            Operand::transposed(k.ptr(b, h, head_dim), k.row_stride),
            scale,
            ::gemm::Parallelism::None,
        )
    };
    vectorized(
        #[inline(always)]
        || {
            for row in scores.chunks_exact_mut(lk) {
                if let Some(bias) = bias {
                    for (s, &b) in row.iter_mut().zip(bias) {
                        *s += b;
                    }
                }
                let max = lanes_reduce(row, T::from_f64(f64::NEG_INFINITY), Float::max);
                for s in row.iter_mut() {
                    *s = Float::exp(*s - max);
                }
                let sum = lanes_reduce(row, T::zero(), |a, b| a + b);
                for s in row.iter_mut() {
                    *s /= sum;
                }
            }
        },
    );
    // SAFETY: out is lq × head_dim; scores lq × lk; v's rows hold head_dim columns.
    unsafe {
        matmul_into(
            (lq, head_dim, lk),
            out.as_mut_ptr(),
            head_dim,
            false,
            Operand::rows(scores.as_ptr(), lk),
            Operand::rows(v.ptr(b, h, head_dim), v.row_stride),
            T::one(),
            ::gemm::Parallelism::None,
        )
    };
}

/// The row stride of a rank-3 CPU tensor `[B, L, D]` that the kernel can read as rows: its
/// last dimension contiguous, its rows evenly spaced and not overlapping (a broadcast view has
/// stride 0), batches following rows. A contiguous tensor or a column range of one; `None`
/// for anything else.
fn row_stride(t: &Tensor) -> Option<usize> {
    let (b, l, d) = t.dims3().ok()?;
    let stride = t.stride();
    // One row per sequence: the row stride is the batch stride (any, when there is one row).
    let row_stride = match (b, l) {
        (1, 1) => d,
        (_, 1) => stride[0],
        _ => stride[1],
    };
    let batches_follow = l == 1 || b == 1 || stride[0] == l * row_stride;
    let fits = (d <= 1 || stride[2] == 1) && row_stride >= d && batches_follow;
    (fits && t.device().is_cpu()).then_some(row_stride)
}

/// Runs `f` on `t` read as a [`HeadView`]. `t` passed [`row_stride`] (the op's fitness check);
/// that its storage holds every row is checked here, as the reads rely on it.
fn with_rows<T: candle_core::WithDType, R>(
    t: &Tensor,
    f: impl FnOnce(HeadView<'_, T>) -> R,
) -> Result<R> {
    let (b, l, d) = t.dims3()?;
    let row_stride =
        row_stride(t).ok_or_else(|| kernel_bug(OP, "a projection is not laid out in rows"))?;
    let (storage, layout) = t.storage_and_layout();
    let Storage::Cpu(cpu) = &*storage else {
        return Err(kernel_bug(OP, "a projection is not on the CPU"));
    };
    let data = cpu
        .as_slice::<T>()
        .ok()
        .and_then(|s| s.get(layout.start_offset()..))
        .ok_or_else(|| kernel_bug(OP, "a projection's storage is not of its dtype"))?;
    if b > 0 && l > 0 && data.len() < (b * l - 1) * row_stride + d {
        return Err(kernel_bug(
            OP,
            "a projection's storage does not hold every row",
        ));
    }
    Ok(f(HeadView {
        data,
        len: l,
        row_stride,
    }))
}

fn attention_fast<T: Float>(
    q: &Tensor,
    k: &Tensor,
    v: &Tensor,
    bias: Option<&Tensor>,
    heads: usize,
) -> Result<Tensor> {
    let (b, lq, d) = q.dims3()?;
    let lk = k.dim(1)?;
    let head_dim = d / heads;
    let scale = T::from_f64(1.0 / (head_dim as f64).sqrt());
    let bias: Option<Vec<T>> = match bias {
        Some(bias) => Some(bias.to_dtype(T::DTYPE)?.flatten_all()?.to_vec1::<T>()?),
        None => None,
    };
    let bias_rows = bias.as_ref().map_or(0, |s| s.len() / lk.max(1));
    let threads = threads();
    let heads_out: Vec<Vec<T>> = with_rows::<T, _>(q, |qv| {
        with_rows::<T, _>(k, |kv| {
            with_rows::<T, _>(v, |vv| {
                // `scores` is scratch, one buffer per worker.
                let task = |scores: &mut Vec<T>, bh: usize| {
                    let (bi, h) = (bh / heads, bh % heads);
                    let bias = bias
                        .as_ref()
                        .map(|s| &s[(bi % bias_rows.max(1)) * lk..][..lk]);
                    let mut out = vec![T::zero(); lq * head_dim];
                    attend_head(qv, kv, vv, bias, (bi, h, head_dim), scale, scores, &mut out);
                    out
                };
                let scratch = || vec![T::zero(); lq * lk];
                if threads > 1 && b * heads > 1 {
                    (0..b * heads)
                        .into_par_iter()
                        .map_init(scratch, task)
                        .collect()
                } else {
                    let mut scores = scratch();
                    (0..b * heads).map(|bh| task(&mut scores, bh)).collect()
                }
            })
        })
    })???;
    // Heads back side by side: [B, Lq, heads · head_dim].
    let mut out = vec![T::zero(); b * lq * d];
    for (bh, head) in heads_out.iter().enumerate() {
        let (bi, h) = (bh / heads, bh % heads);
        for (i, row) in head.chunks_exact(head_dim).enumerate() {
            let at = (bi * lq + i) * d + h * head_dim;
            out[at..at + head_dim].copy_from_slice(row);
        }
    }
    Ok(Tensor::from_vec(out, (b, lq, d), q.device())?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{D, Device};

    const D_MODEL: usize = 256;
    const HEADS: usize = 8;

    fn max_diff(a: &Tensor, b: &Tensor) -> Result<f32> {
        Ok((a - b)?.abs()?.max_all()?.to_scalar::<f32>()?)
    }

    /// The kernel against the candle-ops path, on column views of a packed projection (as
    /// self-attention passes them), without and with padded keys (a `[B, 1, 1, L]` bias of
    /// 0 and −∞, as `key_padding_bias` makes).
    #[test]
    fn attention_kernel_matches_the_generic_attention() -> Result<()> {
        let dev = Device::Cpu;
        let (b, l) = (3, 9);
        let values: Vec<f32> = (0..b * l * 3 * D_MODEL)
            .map(|j| (j as f32 * 0.013).sin())
            .collect();
        let qkv = Tensor::from_vec(values, (b, l, 3 * D_MODEL), &dev)?;
        let q = qkv.narrow(D::Minus1, 0, D_MODEL)?;
        let k = qkv.narrow(D::Minus1, D_MODEL, D_MODEL)?;
        let v = qkv.narrow(D::Minus1, 2 * D_MODEL, D_MODEL)?;
        let mut bias = vec![0f32; b * l];
        bias[l - 1] = f32::NEG_INFINITY;
        bias[2 * l + 3] = f32::NEG_INFINITY;
        let bias = Tensor::from_vec(bias, (b, 1, 1, l), &dev)?;
        for bias in [None, Some(&bias)] {
            let fast = attention(&q, &k, &v, bias, HEADS, Kernels::Required)?;
            let generic = attention(&q, &k, &v, bias, HEADS, Kernels::CandleOnly)?;
            let diff = max_diff(&fast, &generic)?;
            assert!(diff < 1e-6, "kernel and generic attention differ by {diff}");
        }

        // Views the kernel cannot read row by row (a batch broadcast, rows of a transpose,
        // one key row broadcast over the batch) are unfit: `Required` refuses them by name,
        // and `Auto` computes them with candle's ops, never reading them as rows.
        let shared = qkv.narrow(0, 0, 1)?.narrow(D::Minus1, D_MODEL, D_MODEL)?;
        let broadcast = shared.broadcast_as((b, l, D_MODEL))?;
        let square = Tensor::from_vec(
            (0..b * D_MODEL * D_MODEL)
                .map(|j| (j as f32 * 0.007).cos())
                .collect::<Vec<_>>(),
            (b, D_MODEL, D_MODEL),
            &dev,
        )?;
        let transposed = square.transpose(1, 2)?.narrow(1, 0, l)?;
        let q1 = q.narrow(1, 0, 1)?;
        let one = shared.narrow(1, 0, 1)?.broadcast_as((b, 1, D_MODEL))?;
        let cases = [
            (&q, &broadcast, Some(&bias)),
            (&q, &transposed, Some(&bias)),
            (&q1, &one, None),
        ];
        for (q, kv, bias) in cases {
            let e = attention(q, kv, kv, bias, HEADS, Kernels::Required).unwrap_err();
            assert!(e.to_string().contains("not laid out in rows"), "{e}");
            let auto = attention(q, kv, kv, bias, HEADS, Kernels::Auto)?;
            let generic = attention(q, kv, kv, bias, HEADS, Kernels::CandleOnly)?;
            assert_eq!(max_diff(&auto, &generic)?, 0.0);
        }
        Ok(())
    }
}
