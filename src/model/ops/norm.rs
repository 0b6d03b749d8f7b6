//! LayerNorm over the last dimension, with the post-norm blocks' residual folded in.

use super::bridge::with_slice;
use super::fastmath::vectorized;
use super::parallel::threads;
use super::reductions::lanes_map_reduce;
use super::{Kernels, Path, by_float, unfit_cpu_float};
use crate::error::Result;
use candle_core::{D, Tensor};
use rayon::prelude::*;

/// `LayerNorm(x + residual)` (or of `x` alone) over the last dimension, `weight` and `bias`
/// its affine parameters. The kernel forms the sum row by row and takes the statistics in
/// f64; the generic path is candle's ops in the tensors' dtype.
pub(crate) fn layer_norm(
    x: &Tensor,
    residual: Option<&Tensor>,
    weight: &Tensor,
    bias: &Tensor,
    eps: f64,
    kernels: Kernels,
) -> Result<Tensor> {
    let x = x.contiguous()?;
    let residual = residual.map(Tensor::contiguous).transpose()?;
    let mut tensors = vec![&x, weight, bias];
    tensors.extend(residual.as_ref());
    let unfit = unfit_cpu_float(&tensors).or_else(|| {
        if x.dim(D::Minus1).ok() != Some(weight.elem_count()) || bias.dims() != weight.dims() {
            Some("the parameters' width is not the input's")
        } else if residual.as_ref().is_some_and(|r| r.dims() != x.dims()) {
            Some("the residual's shape is not the input's")
        } else if !weight.is_contiguous() || !bias.is_contiguous() {
            Some("a parameter is strided")
        } else {
            None
        }
    });
    match kernels.choose("layer_norm", unfit)? {
        Path::Fast => by_float!(
            "layer_norm",
            x.dtype(),
            layer_norm_fast(&x, residual.as_ref(), weight, bias, eps)
        ),
        Path::Generic => {
            let x = match &residual {
                Some(r) => (&x + r)?,
                None => x,
            };
            let mean = x.mean_keepdim(D::Minus1)?;
            let centred = x.broadcast_sub(&mean)?;
            let var = centred.sqr()?.mean_keepdim(D::Minus1)?;
            let normed = centred.broadcast_div(&(var + eps)?.sqrt()?)?;
            Ok(normed.broadcast_mul(weight)?.broadcast_add(bias)?)
        }
    }
}

fn layer_norm_fast<T: candle_core::WithDType>(
    x: &Tensor,
    residual: Option<&Tensor>,
    weight: &Tensor,
    bias: &Tensor,
    eps: f64,
) -> Result<Tensor> {
    const OP: &str = "layer_norm";
    let d = weight.elem_count();
    let w: Vec<f64> = with_slice::<T, _>(OP, weight, |w| w.iter().map(|v| v.to_f64()).collect())?;
    let b: Vec<f64> = with_slice::<T, _>(OP, bias, |b| b.iter().map(|v| v.to_f64()).collect())?;
    // One row: `row` (+ `res`, added in T as the separate add would) normalised into `out`.
    let norm_row = |row: &[T], res: Option<&[T]>, out: &mut [T]| {
        vectorized(
            #[inline(always)]
            || {
                if let Some(res) = res {
                    for (o, (&v, &r)) in out.iter_mut().zip(row.iter().zip(res)) {
                        *o = v + r;
                    }
                } else {
                    out.copy_from_slice(row);
                }
                let sum = |a: f64, b: f64| a + b;
                let mean = lanes_map_reduce(out, 0.0, |v| v.to_f64(), sum) / d as f64;
                let centred = |v: T| (v.to_f64() - mean) * (v.to_f64() - mean);
                let var = lanes_map_reduce(out, 0.0, centred, sum) / d as f64;
                let rstd = 1.0 / (var + eps).sqrt();
                for (o, (w, b)) in out.iter_mut().zip(w.iter().zip(&b)) {
                    *o = T::from_f64((o.to_f64() - mean) * rstd * w + b);
                }
            },
        )
    };
    let threads = threads();
    let normalise = |xs: &[T], res: Option<&[T]>| {
        let mut out = vec![T::zero(); xs.len()];
        let rows = |out: &mut [T], start: usize| {
            for (i, o) in out.chunks_exact_mut(d).enumerate() {
                let at = start + i * d;
                norm_row(&xs[at..at + d], res.map(|r| &r[at..at + d]), o);
            }
        };
        // Rows are independent: split them over the threads when there are enough.
        if threads > 1 && xs.len() >= 1 << 14 && d > 0 {
            let rows_per_task = (xs.len() / d).div_ceil(threads) * d;
            out.par_chunks_mut(rows_per_task)
                .enumerate()
                .for_each(|(t, out)| rows(out, t * rows_per_task));
        } else if d > 0 {
            rows(&mut out, 0);
        }
        out
    };
    let out = with_slice::<T, _>(OP, x, |xs| match residual {
        Some(r) => with_slice::<T, _>(OP, r, |rs| normalise(xs, Some(rs))),
        None => Ok(normalise(xs, None)),
    })??;
    Ok(Tensor::from_vec(out, x.dims(), x.device())?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;

    fn values(len: usize, k: f32) -> Vec<f32> {
        (0..len)
            .map(|j| ((j as f32 * 0.37 + k).sin()) * 0.4)
            .collect()
    }

    /// `norm(x + residual)` in the kernel against the candle ops (f32 statistics there, f64 in
    /// the kernel: equal within float32 rounding), with and without the residual.
    #[test]
    fn layer_norm_kernel_matches_the_candle_ops() -> Result<()> {
        let dev = Device::Cpu;
        let (rows, d) = (37, 256);
        let w = Tensor::from_vec(values(d, 1.0), d, &dev)?;
        let b = Tensor::from_vec(values(d, 2.0), d, &dev)?;
        let x = Tensor::from_vec(values(rows * d, 3.0), (rows, d), &dev)?;
        let r = (Tensor::from_vec(values(rows * d, 4.0), (rows, d), &dev)? * 3.0)?;
        for residual in [None, Some(&r)] {
            let fast = layer_norm(&x, residual, &w, &b, 1e-5, Kernels::Required)?;
            let slow = layer_norm(&x, residual, &w, &b, 1e-5, Kernels::CandleOnly)?;
            let diff = (fast - slow)?.abs()?.max_all()?.to_scalar::<f32>()?;
            assert!(diff < 2e-6, "LayerNorm differs by {diff}");
        }
        Ok(())
    }
}
