//! Maxima: over one dimension ([`max_over`]), and over the runs of points of map segments
//! ([`segment_max`]); and the vectorising folds the other kernels reduce rows with.

use super::bridge::with_slice;
use super::element::Float;
use super::fastmath::vectorized;
use super::parallel::threads;
use super::{Kernels, Path, by_float, unfit_cpu_float};
use crate::error::Result;
use candle_core::Tensor;
use rayon::prelude::*;

/// `x.max(dim)`. The kernel is one contiguous pass per output row, its rows split over the
/// threads when there are many. The maximum is exact whichever order it is taken in, and a
/// NaN propagates.
pub(crate) fn max_over(x: &Tensor, dim: usize, kernels: Kernels) -> Result<Tensor> {
    let x = x.contiguous()?;
    match kernels.choose("max_over", unfit_reduction(&x, dim))? {
        Path::Fast => by_float!("max_over", x.dtype(), max_over_fast(&x, dim)),
        Path::Generic => Ok(x.max(dim)?),
    }
}

/// `x.mean(dim)`, the same arithmetic as candle's (the sum from 0 in index order, then
/// `sum · (1 / n) + 0`, so bit for bit), in one contiguous pass per output row instead of an
/// index computation per element; rows split over the threads when there are many.
pub(crate) fn mean_over(x: &Tensor, dim: usize, kernels: Kernels) -> Result<Tensor> {
    let x = x.contiguous()?;
    let unfit = unfit_reduction(&x, dim).or_else(|| {
        (dim + 1 == x.rank()).then_some("the last dimension (candle sums it in its own order)")
    });
    match kernels.choose("mean_over", unfit)? {
        Path::Fast => by_float!("mean_over", x.dtype(), mean_over_fast(&x, dim)),
        Path::Generic => Ok(x.mean(dim)?),
    }
}

/// Why a reduction's kernel does not take `x` over `dim` (`None`: it does).
fn unfit_reduction(x: &Tensor, dim: usize) -> Option<&'static str> {
    unfit_cpu_float(&[x]).or_else(|| match x.dims().get(dim) {
        None => Some("no such dimension"),
        Some(0) => Some("an empty dimension"),
        Some(_) if x.elem_count() == 0 => Some("an empty tensor"),
        Some(_) => None,
    })
}

fn max_over_fast<T: Float>(x: &Tensor, dim: usize) -> Result<Tensor> {
    reduce_over("max_over", x, dim, max_rows::<T>)
}

fn mean_over_fast<T: Float>(x: &Tensor, dim: usize) -> Result<Tensor> {
    let steps = x.dim(dim)?;
    // candle's `mean`: `affine(1 / n, 0)` on the sum, the factors rounded to T.
    let (scale, zero) = (T::from_f64(1.0 / steps as f64), T::from_f64(0.0));
    reduce_over("mean_over", x, dim, |block: &[T], dst: &mut [T]| {
        vectorized(
            #[inline(always)]
            || {
                for row in block.chunks_exact(dst.len()) {
                    for (d, &v) in dst.iter_mut().zip(row) {
                        *d += v;
                    }
                }
                for d in dst.iter_mut() {
                    *d = *d * scale + zero;
                }
            },
        )
    })
}

/// `x` (contiguous) reduced over `dim` by `reduce(block, dst)`: for each index of the
/// dimensions before `dim`, `block` is its `steps × inner` values and `dst` its `inner`
/// outputs, zeros when called. The blocks split over the threads when there are many.
fn reduce_over<T: Float>(
    op: &str,
    x: &Tensor,
    dim: usize,
    reduce: impl Fn(&[T], &mut [T]) + Sync,
) -> Result<Tensor> {
    let dims = x.dims();
    let steps = x.dim(dim)?;
    let outer: usize = dims[..dim].iter().product();
    let inner: usize = dims[dim + 1..].iter().product();
    let out = with_slice::<T, _>(op, x, |xs| {
        let mut out = vec![T::zero(); outer * inner];
        let block = |o: usize| &xs[o * steps * inner..(o + 1) * steps * inner];
        if threads() > 1 && xs.len() >= 1 << 16 && outer > 1 {
            out.par_chunks_mut(inner)
                .enumerate()
                .for_each(|(o, dst)| reduce(block(o), dst));
        } else {
            for (o, dst) in out.chunks_exact_mut(inner).enumerate() {
                reduce(block(o), dst);
            }
        }
        out
    })?;
    let mut shape = dims.to_vec();
    shape.remove(dim);
    Ok(Tensor::from_vec(out, shape, x.device())?)
}

/// `Encoder.segment_map` for one target agent's map, with the map encoder's last broadcast
/// add folded in: `features` `[E, P, D]` plus `offset` (one row per element, `[E, D]` or
/// `[E, 1, D]`), times 1 where `valid` (one flag per point) else 0, max-pooled over each run
/// of `segment` points → `[E·P/segment, D]`. The kernel is the same products and maximum as
/// the candle ops, in one pass.
pub(crate) fn segment_max(
    valid: &[bool],
    features: &Tensor,
    offset: &Tensor,
    segment: usize,
    kernels: Kernels,
) -> Result<Tensor> {
    let (features, offset) = (features.contiguous()?, offset.contiguous()?);
    let (e, p, d) = features.dims3()?;
    if segment == 0 || p % segment != 0 || valid.len() != e * p || offset.elem_count() != e * d {
        return Err(crate::Error::Internal(format!(
            "segment_max: {e}×{p}×{d} features, {} offsets, {} flags and segments of {segment} \
             do not match",
            offset.elem_count(),
            valid.len()
        )));
    }
    let unfit = unfit_cpu_float(&[&features, &offset]);
    match kernels.choose("segment_max", unfit)? {
        Path::Fast => by_float!(
            "segment_max",
            features.dtype(),
            segment_max_fast(valid, &features, &offset, segment)
        ),
        Path::Generic => {
            let flags: Vec<f32> = valid.iter().map(|&v| f32::from(u8::from(v))).collect();
            let flags = Tensor::from_vec(flags, (e, p, 1), features.device())?
                .to_dtype(features.dtype())?;
            let zeroed = features
                .broadcast_add(&offset.reshape((e, 1, d))?)?
                .broadcast_mul(&flags)?;
            max_over(&zeroed.reshape((e * p / segment, segment, d))?, 1, kernels)
        }
    }
}

fn segment_max_fast<T: Float>(
    valid: &[bool],
    features: &Tensor,
    offset: &Tensor,
    segment: usize,
) -> Result<Tensor> {
    const OP: &str = "segment_max";
    let (e, p, d) = features.dims3()?;
    let out = with_slice::<T, _>(OP, features, |fs| {
        with_slice::<T, _>(OP, offset, |cs| {
            let mut out = vec![T::zero(); e * p / segment * d];
            let (zero, one) = (T::zero(), T::one());
            vectorized(
                #[inline(always)]
                || {
                    for (s, dst) in out.chunks_exact_mut(d).enumerate() {
                        let c = &cs[(s * segment / p) * d..][..d];
                        for k in 0..segment {
                            let point = s * segment + k;
                            let v = if valid[point] { one } else { zero };
                            let row = &fs[point * d..][..d];
                            for ((o, &f), &c) in dst.iter_mut().zip(row).zip(c) {
                                let x = (f + c) * v;
                                // The first point sets; then the maximum, a NaN kept.
                                #[allow(clippy::eq_op)]
                                if k == 0 || x > *o || x != x {
                                    *o = x;
                                }
                            }
                        }
                    }
                },
            );
            out
        })
    })??;
    Ok(Tensor::from_vec(
        out,
        (e * p / segment, d),
        features.device(),
    )?)
}

/// `dst[j] = max over the rows of block[.., j]` (a NaN propagates); `dst` one row wide.
pub(super) fn max_rows<T: Float>(block: &[T], dst: &mut [T]) {
    let inner = dst.len();
    dst.copy_from_slice(&block[..inner]);
    vectorized(
        #[inline(always)]
        || {
            for row in block.chunks_exact(inner).skip(1) {
                for (d, &v) in dst.iter_mut().zip(row) {
                    // `v != v`: NaN, which then stays.
                    #[allow(clippy::eq_op)]
                    if v > *d || v != v {
                        *d = v;
                    }
                }
            }
        },
    )
}

/// Lanes of [`lanes_reduce`]: one AVX-512 register of f32.
const LANES: usize = 16;

/// `f` folded over `row` from `init`, as `LANES` interleaved partial results combined at the
/// end, so that the loop vectorises (a single accumulator is one dependent chain, a few
/// cycles per element). For `max` the result is exact; a sum is reassociated, within
/// rounding of the one-by-one sum.
#[inline(always)]
pub(super) fn lanes_reduce<T: Copy>(row: &[T], init: T, f: impl Fn(T, T) -> T) -> T {
    lanes_map_reduce(row, init, |v| v, f)
}

/// [`lanes_reduce`] of `map` of each element (e.g. a sum in f64 of f32 values).
#[inline(always)]
pub(super) fn lanes_map_reduce<T: Copy, A: Copy>(
    row: &[T],
    init: A,
    map: impl Fn(T) -> A,
    f: impl Fn(A, A) -> A,
) -> A {
    let mut acc = [init; LANES];
    let mut chunks = row.chunks_exact(LANES);
    for chunk in &mut chunks {
        for (a, &v) in acc.iter_mut().zip(chunk) {
            *a = f(*a, map(v));
        }
    }
    for (a, &v) in acc.iter_mut().zip(chunks.remainder()) {
        *a = f(*a, map(v));
    }
    acc.into_iter().fold(init, f)
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::DType;

    /// The bits of every element of an f32 tensor.
    fn bits(t: &Tensor) -> Result<Vec<u32>> {
        Ok(t.flatten_all()?
            .to_vec1::<f32>()?
            .iter()
            .map(|v| v.to_bits())
            .collect())
    }

    /// The mean kernel and candle's `mean` are the same arithmetic: equal bit for bit over
    /// every inner dimension, with values whose sums round differently in another order.
    #[test]
    fn mean_kernel_equals_candle_bit_for_bit() -> Result<()> {
        let dev = candle_core::Device::Cpu;
        let dims = [3usize, 5, 7, 6];
        let n: usize = dims.iter().product();
        let v: Vec<f32> = (0..n)
            .map(|i| (i as f32 * 0.7).sin() * 10f32.powi((i % 7) as i32 - 3))
            .collect();
        let x = Tensor::from_vec(v, &dims[..], &dev)?;
        for dim in 0..3 {
            let fast = mean_over(&x, dim, Kernels::Required)?;
            let slow = x.mean(dim)?;
            assert_eq!(fast.dims(), slow.dims());
            assert_eq!(bits(&fast)?, bits(&slow)?, "dim {dim}");
        }
        let e = mean_over(&x, 3, Kernels::Required).unwrap_err();
        assert!(e.to_string().contains("last dimension"), "{e}");
        Ok(())
    }

    /// The kernel and candle's reduction are two implementations of the same maximum: equal
    /// bit for bit over every dimension, and a NaN anywhere in a reduced run comes out as NaN.
    #[test]
    fn max_over_matches_candle_and_propagates_nan() -> Result<()> {
        let dev = candle_core::Device::Cpu;
        let x = Tensor::randn(0f32, 1.0, (3, 5, 7, 64), &dev)?;
        for dim in 0..4 {
            let fast = max_over(&x, dim, Kernels::Required)?;
            let reference = max_over(&x, dim, Kernels::CandleOnly)?;
            assert_eq!(fast.dims(), reference.dims());
            let (a, b) = (
                fast.flatten_all()?.to_vec1::<f32>()?,
                reference.flatten_all()?.to_vec1::<f32>()?,
            );
            assert!(
                a.iter().zip(&b).all(|(a, b)| a.to_bits() == b.to_bits()),
                "dim {dim}"
            );
        }
        let mut v = x.flatten_all()?.to_vec1::<f32>()?;
        v[64 + 3] = f32::NAN; // element (0, 0, 1, 3)
        let x = Tensor::from_vec(v, (3, 5, 7, 64), &dev)?;
        let out = max_over(&x, 2, Kernels::Required)?.to_vec3::<f32>()?;
        assert!(out[0][0][3].is_nan());
        assert!(out[0][0][4].is_finite());
        Ok(())
    }

    /// The one-pass segment pooling against the candle ops (add, zero the padding, max over
    /// each run): bit for bit, with padding points (signed zeros among them), an all-padding
    /// segment and both offset layouts. A NaN feature propagates through the kernel, as
    /// through PyTorch's max (candle's max does not; the network's inputs are finite).
    #[test]
    fn segment_max_matches_candle_and_propagates_nan() -> Result<()> {
        let dev = candle_core::Device::Cpu;
        let (e, p, d, segment) = (3, 20, 16, 10);
        let features = Tensor::randn(0f32, 1.0, (e, p, d), &dev)?;
        let valid: Vec<bool> = (0..e * p)
            .map(|i| i % 7 != 2 && !(2 * p..2 * p + segment).contains(&i))
            .collect();
        for offset in [vec![e, d], vec![e, 1, d]] {
            let offset = Tensor::randn(0f32, 1.0, offset, &dev)?;
            let fast = segment_max(&valid, &features, &offset, segment, Kernels::Required)?;
            let slow = segment_max(&valid, &features, &offset, segment, Kernels::CandleOnly)?;
            assert_eq!(fast.dims(), &[e * p / segment, d]);
            assert_eq!(bits(&fast)?, bits(&slow)?);
            let rows = fast.to_vec2::<f32>()?;
            assert!(
                rows[4].iter().all(|&v| v == 0.0),
                "an all-padding segment is zeros"
            );
        }
        let mut f = features.flatten_all()?.to_vec1::<f32>()?;
        f[(p + 4) * d + 5] = f32::NAN; // element 1, point 4: segment 2
        let features = Tensor::from_vec(f, (e, p, d), &dev)?;
        let offset = Tensor::zeros((e, d), DType::F32, &dev)?;
        let rows = segment_max(&valid, &features, &offset, segment, Kernels::Required)?
            .to_vec2::<f32>()?;
        assert!(rows[2][5].is_nan() && rows[2][4].is_finite());
        Ok(())
    }
}
