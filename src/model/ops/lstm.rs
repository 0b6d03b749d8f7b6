//! One layer of `nn.LSTM(batch_first=True)` over all sequences of a batch at once (gate order
//! i, f, g, o; both biases applied).

use super::bridge::with_slice;
use super::element::Float;
use super::fastmath::vectorized;
use super::gemm::{Operand, dense_vec, matmul_into};
use super::linear::linear;
use super::lowp::Packed;
use super::parallel::threads;
use super::{Kernels, Path, by_float, kernel_bug, unfit_cpu_float};
use crate::error::Result;
use candle_core::{D, IndexOp, Tensor};
use rayon::prelude::*;

const OP: &str = "lstm_layer";

/// One LSTM layer: `x` `[N, T, in]`, `input` = (`W_ihᵀ` `[in, 4H]`, both biases summed `[4H]`,
/// their reduced-precision packing if any), `hidden` = (`W_hhᵀ` `[H, 4H]`, its packing if any);
/// returns h at every step `[N, T, H]`. The kernel projects
/// every step's input into the gate buffer in one GEMM; then per step one GEMM adds
/// `h @ W_hhᵀ` into that step's gate rows in place, and the cells update.
pub(crate) fn lstm_layer(
    x: &Tensor,
    input: (&Tensor, &Tensor, Option<&Packed>),
    (hidden_t, hidden_packed): (&Tensor, Option<&Packed>),
    kernels: Kernels,
) -> Result<Tensor> {
    let x = x.contiguous()?;
    let unfit = unfit_cpu_float(&[&x, input.0, input.1, hidden_t]).or_else(|| {
        let fits = match (x.dims(), input.0.dims(), hidden_t.dims()) {
            (&[_, _, inp], &[w_in, four_h], &[hs, hh4]) => {
                inp == w_in && hh4 == four_h && four_h == 4 * hs && input.1.elem_count() == four_h
            }
            _ => false,
        };
        let contiguous = input.0.is_contiguous() && input.1.is_contiguous();
        match (fits, contiguous && hidden_t.is_contiguous()) {
            (false, _) => Some("the shapes are not an LSTM layer's"),
            (true, false) => Some("a weight is strided"),
            (true, true) => None,
        }
    });
    match kernels.choose(OP, unfit)? {
        Path::Fast => by_float!(
            OP,
            x.dtype(),
            lstm_fast(&x, input, (hidden_t, hidden_packed))
        ),
        Path::Generic => {
            // [N, T, 4H], both biases in
            let gates = linear(&x, input.0, input.1, None, None, kernels)?;
            recurrence_generic(&gates, hidden_t)
        }
    }
}

/// The recurrence with candle ops: `gates` `[N, T, 4H]` (the input projections), `hidden_t`
/// `[H, 4H]`.
fn recurrence_generic(gates: &Tensor, hidden_t: &Tensor) -> Result<Tensor> {
    let (n, t, _) = gates.dims3()?;
    let hs = hidden_t.dim(0)?;
    let mut h = Tensor::zeros((n, hs), gates.dtype(), gates.device())?;
    let mut c = h.clone();
    let mut out = Vec::with_capacity(t);
    for step in 0..t {
        let mut g = gates.i((.., step))?;
        if step > 0 {
            g = (g + h.matmul(hidden_t)?)?;
        }
        let gate = |k: usize| g.narrow(D::Minus1, k * hs, hs);
        let i = candle_nn::ops::sigmoid(&gate(0)?)?;
        let f = candle_nn::ops::sigmoid(&gate(1)?)?;
        let cand = gate(2)?.tanh()?;
        let o = candle_nn::ops::sigmoid(&gate(3)?)?;
        c = (f.mul(&c)? + i.mul(&cand)?)?;
        h = o.mul(&c.tanh()?)?;
        out.push(h.clone());
    }
    Ok(Tensor::stack(&out, 1)?)
}

fn lstm_fast<T: Float>(
    x: &Tensor,
    (w_ih_t, bias, input_packed): (&Tensor, &Tensor, Option<&Packed>),
    (hidden_t, hidden_packed): (&Tensor, Option<&Packed>),
) -> Result<Tensor> {
    let (n, t, _) = x.dims3()?;
    let (hs, four_h) = hidden_t.dims2()?;
    // Every step's input projection with both biases, in one GEMM, owned here.
    let mut gates = dense_vec::<T>(OP, x, w_ih_t, bias, input_packed, None)?;
    if gates.len() != n * t * four_h {
        return Err(kernel_bug(OP, "the gate buffer's length is not N × T × 4H"));
    }
    let mut h = vec![T::zero(); n * hs];
    let mut c = vec![T::zero(); n * hs];
    let mut out = vec![T::zero(); n * t * hs];
    let threads = threads();
    let parallelism = if threads > 1 {
        ::gemm::Parallelism::Rayon(threads)
    } else {
        ::gemm::Parallelism::None
    };
    with_slice::<T, _>(OP, hidden_t, |w| {
        for step in 0..t {
            if let (true, Some(packed)) = (step > 0, hidden_packed) {
                // The same sum in the layer's reduced precision.
                let (Some(h), Some(g)) =
                    (T::as_f32(&h), T::as_f32_mut(&mut gates[step * four_h..]))
                else {
                    return Err(kernel_bug(OP, "a reduced-precision layer given f64 rows"));
                };
                packed.apply(h, n, g, t * four_h, true, threads)?;
            } else if step > 0 {
                // gates[:, step] += h @ W_hhᵀ, written in place in the strided step rows.
                // SAFETY: the destination rows start at `step * 4H` with a row stride of
                // `T * 4H` inside `gates` (n × T × 4H); h is n × H and w is H × 4H, both
                // row-major and contiguous.
                unsafe {
                    matmul_into(
                        (n, four_h, hs),
                        gates.as_mut_ptr().add(step * four_h),
                        t * four_h,
                        true,
                        Operand::rows(h.as_ptr(), hs),
                        Operand::rows(w.as_ptr(), four_h),
                        T::one(),
                        parallelism,
                    )
                };
            }
            // The cell, one sequence per task: gate order i, f, g, o as PyTorch's.
            let cell = |(r, (h_r, c_r)): (usize, (&mut [T], &mut [T]))| {
                let g = &gates[(r * t + step) * four_h..(r * t + step + 1) * four_h];
                let (gi, rest) = g.split_at(hs);
                let (gf, rest) = rest.split_at(hs);
                let (gg, go) = rest.split_at(hs);
                let gates = gi.iter().zip(gf).zip(gg.iter().zip(go));
                vectorized(
                    #[inline(always)]
                    || {
                        for ((h, c), ((&i, &f), (&g, &o))) in
                            h_r.iter_mut().zip(c_r.iter_mut()).zip(gates)
                        {
                            let cell = f.sigmoid() * *c + i.sigmoid() * Float::tanh(g);
                            *c = cell;
                            *h = o.sigmoid() * Float::tanh(cell);
                        }
                    },
                )
            };
            if threads > 1 && n >= 8 {
                h.par_chunks_mut(hs)
                    .zip(c.par_chunks_mut(hs))
                    .enumerate()
                    .for_each(cell);
            } else {
                h.chunks_mut(hs)
                    .zip(c.chunks_mut(hs))
                    .enumerate()
                    .for_each(cell);
            }
            for r in 0..n {
                out[(r * t + step) * hs..(r * t + step + 1) * hs]
                    .copy_from_slice(&h[r * hs..(r + 1) * hs]);
            }
        }
        Ok(())
    })??;
    Ok(Tensor::from_vec(out, (n, t, hs), hidden_t.device())?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;

    /// The kernel and the candle-ops recurrence are two implementations of the same
    /// equations: they must agree (the kernel serves f32/f64 on the CPU, the other the rest).
    #[test]
    fn lstm_kernel_matches_the_generic_recurrence() -> Result<()> {
        let dev = Device::Cpu;
        let (inp, hs, n, t) = (8, 16, 12, 7);
        let values = |len: usize, k: f32| -> Vec<f32> {
            (0..len)
                .map(|j| ((j as f32 * 0.37 + k).sin()) * 0.4)
                .collect()
        };
        let w_ih_t = Tensor::from_vec(values(inp * 4 * hs, 1.0), (inp, 4 * hs), &dev)?;
        let hidden_t = Tensor::from_vec(values(hs * 4 * hs, 2.0), (hs, 4 * hs), &dev)?;
        let bias = Tensor::from_vec(values(4 * hs, 3.0), 4 * hs, &dev)?;
        let x: Vec<f32> = (0..n * t * inp)
            .map(|j| (j as f32 * 0.11).cos() * 2.0)
            .collect();
        let x = Tensor::from_vec(x, (n, t, inp), &dev)?;
        let fast = lstm_layer(
            &x,
            (&w_ih_t, &bias, None),
            (&hidden_t, None),
            Kernels::Required,
        )?;
        let generic = lstm_layer(
            &x,
            (&w_ih_t, &bias, None),
            (&hidden_t, None),
            Kernels::CandleOnly,
        )?;
        assert_eq!(fast.dims(), &[n, t, hs]);
        let diff = (fast - generic)?.abs()?.max_all()?.to_scalar::<f32>()?;
        assert!(diff < 1e-6, "kernel and generic LSTM differ by {diff}");
        Ok(())
    }
}
