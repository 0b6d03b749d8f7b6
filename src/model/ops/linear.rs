//! Dense layers: [`linear`] (`act(x @ Wᵀ + b)`) and [`mlp_max`] (an MLP, then the maximum
//! over time, in one pass).

use super::bridge::{cpu_slice, with_slice};
use super::element::{Act, Float};
use super::gemm::{Dense, dense_vec};
use super::lowp::Packed;
use super::parallel::threads;
use super::reductions::{max_over, max_rows};
use super::{Activation, Kernels, Path, by_float, kernel_bug, unfit_cpu_float};
use crate::error::Result;
use candle_core::{D, Tensor};
use rayon::prelude::*;

/// `act(x @ weight_t + bias)` over the last dimension of `x` (any rank): `weight_t` `[in,
/// out]` (the transposed weight), `bias` `[out]`. The kernel is one GEMM with the bias and
/// the activation fused.
pub(crate) fn linear(
    x: &Tensor,
    weight_t: &Tensor,
    bias: &Tensor,
    packed: Option<&Packed>,
    act: Option<Activation>,
    kernels: Kernels,
) -> Result<Tensor> {
    let x = x.contiguous()?;
    let unfit = unfit_cpu_float(&[&x, weight_t, bias]).or_else(|| {
        (!weight_t.is_contiguous() || !bias.is_contiguous()).then_some("a weight is strided")
    });
    match kernels.choose("linear", unfit)? {
        Path::Fast => by_float!(
            "linear",
            x.dtype(),
            linear_fast(&x, weight_t, bias, packed, act)
        ),
        Path::Generic => {
            let y = linear_generic(&x, weight_t, bias)?;
            match act {
                Some(act) => act.apply(&y),
                None => Ok(y),
            }
        }
    }
}

fn linear_fast<T: candle_core::WithDType + Act>(
    x: &Tensor,
    weight_t: &Tensor,
    bias: &Tensor,
    packed: Option<&Packed>,
    act: Option<Activation>,
) -> Result<Tensor> {
    let (inp, out) = weight_t.dims2()?;
    if x.dim(D::Minus1)? != inp {
        return Err(kernel_bug(
            "linear",
            "the input's width is not the weight's",
        ));
    }
    let dst = dense_vec::<T>("linear", x, weight_t, bias, packed, act)?;
    let mut dims = x.dims().to_vec();
    if let Some(last) = dims.last_mut() {
        *last = out;
    }
    Ok(Tensor::from_vec(dst, dims, x.device())?)
}

fn linear_generic(x: &Tensor, weight_t: &Tensor, bias: &Tensor) -> Result<Tensor> {
    let dims = x.dims();
    let inp = x.dim(D::Minus1)?;
    let rows = x.elem_count() / inp.max(1);
    let y = x
        .reshape((rows, inp))?
        .matmul(weight_t)?
        .broadcast_add(bias)?;
    let mut out_dims = dims.to_vec();
    if let Some(last) = out_dims.last_mut() {
        *last = weight_t.dim(1)?;
    }
    Ok(y.reshape(out_dims)?)
}

/// One layer of [`mlp_max`]: `weight_t` `[in, out]`, `bias` `[out]`, its reduced-precision
/// packing if any, the activation after it.
pub(crate) type DenseLayer<'a> = (
    &'a Tensor,
    &'a Tensor,
    Option<&'a Packed>,
    Option<Activation>,
);

/// Groups of rows handled by one task of [`mlp_max`]: enough rows for an efficient GEMM, few
/// enough that a task's activations stay in the L2 cache.
const MLP_MAX_ROWS: usize = 320;

/// `max over the second-to-last dimension of mlp(x)`: `x` `[..., steps, in]` through `layers`
/// (each a Linear with its activation) → `[..., out]`. The kernel takes a few groups of `steps`
/// rows at a time through every layer and into the maximum while they are in cache, so the
/// full `[..., steps, out]` activation never exists. Each output is the same dot products in
/// the same order as layer by layer, and the maximum is exact.
pub(crate) fn mlp_max(x: &Tensor, layers: &[DenseLayer<'_>], kernels: Kernels) -> Result<Tensor> {
    let x = x.contiguous()?;
    let rank = x.rank();
    let mut tensors = vec![&x];
    tensors.extend(layers.iter().flat_map(|(w, b, _, _)| [*w, *b]));
    let unfit = unfit_cpu_float(&tensors).or_else(|| mlp_max_unfit(&x, layers));
    match kernels.choose("mlp_max", unfit)? {
        Path::Fast => by_float!("mlp_max", x.dtype(), mlp_max_fast(&x, layers)),
        Path::Generic => {
            let mut y = x;
            for &(w, b, packed, act) in layers {
                y = linear(&y, w, b, packed, act, kernels)?;
            }
            max_over(&y, rank.saturating_sub(2), kernels)
        }
    }
}

/// Why [`mlp_max`]'s kernel does not take these shapes (`None`: it does).
fn mlp_max_unfit(x: &Tensor, layers: &[DenseLayer<'_>]) -> Option<&'static str> {
    let dims = x.dims();
    if dims.len() < 2 || dims[dims.len() - 2] == 0 {
        return Some("no time dimension to take the maximum over");
    }
    let mut width = dims[dims.len() - 1];
    if layers.is_empty() || width == 0 {
        return Some("no layers, or no input features");
    }
    for (w, b, _, _) in layers {
        match w.dims() {
            &[inp, out] if inp == width && b.elem_count() == out => width = out,
            _ => return Some("the layers' shapes do not chain"),
        }
        if !w.is_contiguous() || !b.is_contiguous() {
            return Some("a weight is strided");
        }
    }
    None
}

fn mlp_max_fast<T: Float>(x: &Tensor, layers: &[DenseLayer<'_>]) -> Result<Tensor> {
    const OP: &str = "mlp_max";
    // The layers' storages stay locked (read) while their slices are in use.
    let locked: Vec<_> = layers
        .iter()
        .map(|(w, b, _, _)| (w.storage_and_layout(), b.storage_and_layout()))
        .collect();
    let mut weights: Vec<Dense<'_, T>> = Vec::with_capacity(layers.len());
    for (&(w, _, packed, act), ((ws, wl), (bs, bl))) in layers.iter().zip(&locked) {
        let (inp, out) = w.dims2()?;
        let unreadable = || kernel_bug(OP, "a weight is not a contiguous CPU tensor");
        weights.push(Dense {
            w: cpu_slice(ws, wl).ok_or_else(unreadable)?,
            bias: cpu_slice(bs, bl).ok_or_else(unreadable)?,
            packed,
            act,
            inp,
            out,
        });
    }
    let (Some(first), Some(last)) = (weights.first(), weights.last()) else {
        return Err(kernel_bug(OP, "no layers"));
    };
    let (first_in, last_out) = (first.inp, last.out);
    let dims = x.dims();
    let steps = x.dim(dims.len() - 2)?;
    let group_len = steps * first_in;
    let groups = x.elem_count() / group_len;
    let per_task = (MLP_MAX_ROWS / steps).max(1);
    let threads = threads();
    let out = with_slice::<T, _>(OP, x, |xs| {
        let mut out = vec![T::zero(); groups * last_out];
        // One task: `dst` holds the maxima of the groups from `g0` on; `bufs` is scratch, each
        // layer reading the previous one's buffer and writing the other.
        let task = |bufs: &mut [Vec<T>; 2], (chunk, dst): (usize, &mut [T])| -> Result<()> {
            let g0 = chunk * per_task;
            let rows = (dst.len() / last_out) * steps;
            let input = &xs[g0 * group_len..g0 * group_len + rows * first_in];
            let [even, odd] = bufs;
            for (li, layer) in weights.iter().enumerate() {
                match (li, li % 2) {
                    (0, _) => layer.apply(OP, input, rows, 1, even)?,
                    (_, 0) => layer.apply(OP, odd, rows, 1, even)?,
                    _ => layer.apply(OP, even, rows, 1, odd)?,
                }
            }
            let last = if weights.len() % 2 == 1 { even } else { odd };
            for (g, dst) in dst.chunks_exact_mut(last_out).enumerate() {
                max_rows(&last[g * steps * last_out..(g + 1) * steps * last_out], dst);
            }
            Ok(())
        };
        let scratch = || [Vec::new(), Vec::new()];
        let done = if threads > 1 && groups > per_task {
            out.par_chunks_mut(per_task * last_out)
                .enumerate()
                .map_init(scratch, task)
                .collect::<Result<()>>()
        } else {
            let mut bufs = scratch();
            out.chunks_mut(per_task * last_out)
                .enumerate()
                .try_for_each(|c| task(&mut bufs, c))
        };
        done.map(|()| out)
    })??;
    let mut shape = dims[..dims.len() - 2].to_vec();
    shape.push(last_out);
    Ok(Tensor::from_vec(out, shape, x.device())?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{DType, Device};

    fn values(len: usize, k: f32) -> Vec<f32> {
        (0..len)
            .map(|j| ((j as f32 * 0.37 + k).sin()) * 0.4)
            .collect()
    }

    fn bits(t: &Tensor) -> Result<Vec<u32>> {
        Ok(t.flatten_all()?
            .to_vec1::<f32>()?
            .iter()
            .map(|v| if v.is_nan() { u32::MAX } else { v.to_bits() })
            .collect())
    }

    /// The fused kernel and the GEMM with the bias added and the activation applied by candle:
    /// the same products and sums, equal within float32 rounding (GELU within its
    /// approximation's few ulps).
    #[test]
    fn linear_kernel_matches_the_candle_ops() -> Result<()> {
        let dev = Device::Cpu;
        let (inp, out) = (24, 40);
        let w = Tensor::from_vec(values(inp * out, 1.0), (inp, out), &dev)?;
        let b = Tensor::from_vec(values(out, 2.0), out, &dev)?;
        let x = Tensor::from_vec(values(3 * 5 * inp, 3.0), (3, 5, inp), &dev)?;
        let acts = [Activation::Relu, Activation::Elu, Activation::Gelu];
        for act in [None].into_iter().chain(acts.map(Some)) {
            let fast = linear(&x, &w, &b, None, act, Kernels::Required)?;
            let slow = linear(&x, &w, &b, None, act, Kernels::CandleOnly)?;
            assert_eq!(fast.dims(), &[3, 5, out]);
            let diff = (&fast - &slow)?.abs()?.max_all()?.to_scalar::<f32>()?;
            assert!(diff < 1e-6, "{act:?}: {diff}");
        }
        Ok(())
    }

    /// The fused MLP + max kernel against the same layers run one by one on candle's ops and
    /// then reduced: the same dot products, so bit for bit, over a group count that is not a
    /// multiple of the kernel's task size and with a NaN in one input (whatever the layers
    /// make of it, both ways must make the same).
    #[test]
    fn mlp_max_matches_layer_by_layer() -> Result<()> {
        let dev = Device::Cpu;
        let (inp, hidden, out, steps, groups) = (10, 64, 32, 80, 7);
        let w0 = Tensor::from_vec(values(inp * hidden, 1.0), (inp, hidden), &dev)?;
        let b0 = Tensor::from_vec(values(hidden, 2.0), hidden, &dev)?;
        let w1 = Tensor::from_vec(values(hidden * out, 3.0), (hidden, out), &dev)?;
        let b1 = Tensor::from_vec(values(out, 4.0), out, &dev)?;
        let layers = [
            (&w0, &b0, None, Some(Activation::Relu)),
            (&w1, &b1, None, None),
        ];
        let mut x = values(groups * steps * inp, 5.0);
        x[3 * steps * inp + 17] = f32::NAN; // group 3, step 1
        let x = Tensor::from_vec(x, (1, groups, steps, inp), &dev)?;
        let fused = mlp_max(&x, &layers, Kernels::Required)?;
        let stepwise = mlp_max(&x, &layers, Kernels::CandleOnly)?;
        assert_eq!(fused.dims(), &[1, groups, out]);
        assert_eq!(bits(&fused)?, bits(&stepwise)?);
        // Shapes that do not chain are the generic path's to refuse, not the kernel's to
        // misread: `Required` names the op, `Auto` takes candle's ops (which fail on them).
        let bad = [(&w1, &b1, None, None)];
        let e = mlp_max(&x, &bad, Kernels::Required).unwrap_err();
        assert!(e.to_string().contains("`mlp_max`"), "{e}");
        assert!(mlp_max(&x, &bad, Kernels::Auto).is_err());
        Ok(())
    }

    /// `Kernels::Required` turns a kernel that does not apply (here: f16, which the CPU
    /// kernels do not serve) into an error naming the op and why; `Auto` takes candle's ops.
    #[test]
    fn required_kernels_fail_where_they_do_not_apply() -> Result<()> {
        let dev = Device::Cpu;
        let half = |v: Vec<f32>, shape: &[usize]| -> Result<Tensor> {
            Ok(Tensor::from_vec(v, shape, &dev)?.to_dtype(DType::F16)?)
        };
        let (w, b, x) = (
            half(values(3 * 4, 1.0), &[3, 4])?,
            half(values(4, 2.0), &[4])?,
            half(values(2 * 3, 3.0), &[2, 3])?,
        );
        let e = linear(&x, &w, &b, None, None, Kernels::Required).unwrap_err();
        assert_eq!(e.kind(), crate::ErrorKind::Inference);
        let message = e.to_string();
        assert!(
            message.contains("Kernels::Required")
                && message.contains("`linear`")
                && message.contains("f32 nor f64"),
            "{message}"
        );
        assert_eq!(
            linear(&x, &w, &b, None, None, Kernels::Auto)?.dims(),
            &[2, 4]
        );
        let (w, b, x) = (
            w.to_dtype(DType::F32)?,
            b.to_dtype(DType::F32)?,
            x.to_dtype(DType::F32)?,
        );
        assert_eq!(
            linear(&x, &w, &b, None, None, Kernels::Required)?.dims(),
            &[2, 4]
        );
        Ok(())
    }
}
