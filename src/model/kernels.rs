//! The network's CPU fast paths, f32 and f64 on CPU tensors, and what they share:
//!
//! - **scheduling**: [`serial`], [`per_sequence`] (one task per (row, target agent) sequence
//!   on the rayon pool) and [`threads`];
//! - **bridging** between candle tensors and the CPU slices the kernels read (`with_slice`,
//!   `with_rows`) and the padding filter [`valid_tokens`];
//! - **the GEMM wrapper** behind every dense layer (`dense_vec`: bias fill, GEMM, activation);
//! - **the fused ops**: [`linear`] (GEMM + bias + activation), [`layer_norm`] (with the
//!   residual), [`mlp_max`] (an MLP and a max over time in one pass), [`segment_max`],
//!   [`max_over`], [`lstm_layer`], [`attention`], and the decoder's frame and state kernels
//!   ([`future_frame`], [`scene_frame`], [`proposal_states`]).
//!
//! Each op returns `None` where it does not apply (another device or dtype) and the caller
//! takes candle's general path; [`Kernels::CandleOnly`] takes that path everywhere. Each fast
//! path is the same arithmetic as its candle ops, checked bit for bit or to the last bits by
//! this module's and the layers' tests.

use super::fastmath::vectorized;
use super::layers::Activation;
use crate::error::Result;
use candle_core::{DType, Storage, Tensor};
use rayon::prelude::*;

/// Which implementation the network's layers run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Kernels {
    /// The fast CPU kernels of this module wherever they apply (CPU tensors of matching dtype),
    /// plain candle ops everywhere else.
    #[default]
    Auto,
    /// Plain candle ops everywhere: the device-neutral path that a tensor on another device
    /// would take. Slower on the CPU; it exists so that path can be checked against the
    /// reference on the CPU (the crate enables no GPU backend of candle).
    CandleOnly,
    /// The fast CPU kernels everywhere, or an error: an op whose kernel does not apply (another
    /// device or dtype, or a kernel that declines) fails instead of taking candle's path. For
    /// checking that a run is entirely on the fast path (the golden tests run in this mode too).
    Required,
}

impl Kernels {
    /// Whether the fast CPU kernels may be tried.
    pub(crate) fn fast(self) -> bool {
        matches!(self, Kernels::Auto | Kernels::Required)
    }

    /// Called where `op`'s fast kernel did not run and the generic path would: an error under
    /// [`Kernels::Required`], nothing otherwise.
    pub(crate) fn declined(self, op: &str) -> Result<()> {
        match self {
            Kernels::Required => Err(crate::Error::Invalid(format!(
                "Kernels::Required: the fast `{op}` kernel does not apply here (device, dtype or \
                 shape); use Kernels::Auto to fall back to candle's ops"
            ))),
            Kernels::Auto | Kernels::CandleOnly => Ok(()),
        }
    }
}

thread_local! {
    /// Set while this thread runs one task of a coarse parallel split (see [`serial`]).
    static SERIAL: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with this thread's kernels single-threaded: for work that is already split
/// into one task per thread at a coarser grain, where nested splits would only add overhead.
/// The thread count never changes a result (each kernel's parallel split only partitions
/// independent outputs), so this changes speed alone.
pub(crate) fn serial<R>(f: impl FnOnce() -> R) -> R {
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            SERIAL.set(self.0);
        }
    }
    let _restore = Restore(SERIAL.replace(true));
    f()
}

/// `f(0), f(1), ..., f(count − 1)`: in parallel on the CPU, one task per index with
/// single-threaded kernels inside ([`serial`]); in order on other devices. Each index's work
/// does not depend on how the indices are spread over threads, so neither does any result.
pub(crate) fn per_sequence<T: Send>(
    count: usize,
    device: &candle_core::Device,
    f: impl Fn(usize) -> Result<T> + Sync,
) -> Result<Vec<T>> {
    if device.is_cpu() {
        (0..count)
            .into_par_iter()
            .map(|i| serial(|| f(i)))
            .collect()
    } else {
        (0..count).map(f).collect()
    }
}

/// The rows of `x` `[S, D]` where `mask` `[S]` is 0 (the valid tokens; 1 marks padding), as
/// `[1, L, D]`, with their indices `[L]` for scattering results back.
pub(crate) fn valid_tokens(x: &Tensor, mask: &Tensor) -> Result<(Tensor, Tensor)> {
    let valid: Vec<u32> = mask
        .to_dtype(DType::F32)?
        .to_vec1::<f32>()?
        .iter()
        .enumerate()
        .filter(|(_, m)| **m == 0.0)
        .map(|(i, _)| i as u32)
        .collect();
    let index = Tensor::new(valid.as_slice(), x.device())?;
    Ok((x.index_select(&index, 0)?.unsqueeze(0)?, index))
}

/// The threads a kernel may split its work over: the rayon pool's, or 1 inside [`serial`].
pub(crate) fn threads() -> usize {
    if SERIAL.get() {
        1
    } else {
        rayon::current_num_threads()
    }
}

/// Borrows a contiguous CPU tensor's elements, or `None`.
fn with_slice<T: candle_core::WithDType, R>(t: &Tensor, f: impl FnOnce(&[T]) -> R) -> Option<R> {
    let (storage, layout) = t.storage_and_layout();
    Some(f(cpu_slice(&storage, layout)?))
}

/// The elements of a contiguous CPU tensor from its (locked) storage and layout, or `None`.
fn cpu_slice<'a, T: candle_core::WithDType>(
    storage: &'a Storage,
    layout: &candle_core::Layout,
) -> Option<&'a [T]> {
    let Storage::Cpu(cpu) = storage else {
        return None;
    };
    let (start, end) = layout.contiguous_offsets()?;
    cpu.as_slice::<T>().ok()?.get(start..end)
}

trait Act: Copy + Send + Sync + 'static {
    fn apply(self, act: Activation) -> Self;
}

impl Act for f32 {
    #[inline(always)]
    fn apply(self, act: Activation) -> f32 {
        match act {
            Activation::Relu => self.max(0.0),
            Activation::Elu => {
                if self.is_sign_positive() {
                    self
                } else {
                    self.exp() - 1.0
                }
            }
            Activation::Gelu => super::fastmath::gelu(self),
        }
    }
}

impl Act for f64 {
    #[inline(always)]
    fn apply(self, act: Activation) -> f64 {
        match act {
            Activation::Relu => self.max(0.0),
            Activation::Elu => {
                if self.is_sign_positive() {
                    self
                } else {
                    self.exp() - 1.0
                }
            }
            Activation::Gelu => {
                (candle_core::cpu::erf::erf_f64(self * std::f64::consts::FRAC_1_SQRT_2) + 1.0)
                    * 0.5
                    * self
            }
        }
    }
}

/// A matrix operand of [`matmul_into`]: its first element and the strides (in elements)
/// between rows and between columns.
#[derive(Clone, Copy)]
struct Operand<T> {
    ptr: *const T,
    row_stride: usize,
    col_stride: usize,
}

impl<T> Operand<T> {
    /// A row-major matrix with `row_stride` elements from one row to the next.
    fn rows(ptr: *const T, row_stride: usize) -> Self {
        Operand {
            ptr,
            row_stride,
            col_stride: 1,
        }
    }

    /// The transpose of the row-major matrix at `ptr` (its columns read as rows).
    fn transposed(ptr: *const T, row_stride: usize) -> Self {
        Operand {
            ptr,
            row_stride: 1,
            col_stride: row_stride,
        }
    }
}

/// `dst ← beta · lhs · rhs`, plus `dst` itself when `accumulate`: `dst` m × n row-major with
/// `dst_row_stride`, `lhs` m × k, `rhs` k × n.
///
/// # Safety
/// The operands must describe memory valid for those shapes and strides, `dst` writable and
/// not overlapping the others.
#[allow(clippy::too_many_arguments)]
unsafe fn matmul_into<T: candle_core::WithDType>(
    (m, n, k): (usize, usize, usize),
    dst: *mut T,
    dst_row_stride: usize,
    accumulate: bool,
    lhs: Operand<T>,
    rhs: Operand<T>,
    beta: T,
    parallelism: gemm::Parallelism,
) {
    // SAFETY: forwarded from the caller's contract; gemm reads dst only when accumulating.
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            dst,
            1,
            dst_row_stride as isize,
            accumulate,
            lhs.ptr,
            lhs.col_stride as isize,
            lhs.row_stride as isize,
            rhs.ptr,
            rhs.col_stride as isize,
            rhs.row_stride as isize,
            T::one(),
            beta,
            false,
            false,
            false,
            parallelism,
        )
    }
}

/// Runs `f` on every element of `data`, split over `threads` rayon workers when it is large
/// enough to pay for them (an activation after a GEMM is otherwise the serial tail of a layer).
fn apply_parallel<T: Send>(data: &mut [T], threads: usize, f: impl Fn(&mut T) + Sync) {
    const MIN_PARALLEL: usize = 1 << 14;
    if threads > 1 && data.len() >= MIN_PARALLEL {
        let chunk = data.len().div_ceil(threads);
        data.par_chunks_mut(chunk).for_each(|part| {
            vectorized(
                #[inline(always)]
                || map_in_place(part, &f),
            )
        });
    } else {
        vectorized(
            #[inline(always)]
            || map_in_place(data, &f),
        );
    }
}

/// A plain loop (the iterator adaptors' `for_each` is not always inlined, and then does not
/// get the vector instruction set of its caller).
#[inline(always)]
fn map_in_place<T>(data: &mut [T], f: &impl Fn(&mut T)) {
    for v in data.iter_mut() {
        f(v);
    }
}

/// `act` on every element of `data`, over `threads` workers when large (see [`apply_parallel`]).
fn apply_activation<T: Act>(data: &mut [T], act: Option<Activation>, threads: usize) {
    match act {
        // One loop per activation, so that each vectorises.
        Some(Activation::Relu) => apply_parallel(
            data,
            threads,
            #[inline(always)]
            |v| *v = v.apply(Activation::Relu),
        ),
        Some(Activation::Gelu) => apply_parallel(
            data,
            threads,
            #[inline(always)]
            |v| *v = v.apply(Activation::Gelu),
        ),
        Some(Activation::Elu) => apply_parallel(
            data,
            threads,
            #[inline(always)]
            |v| *v = v.apply(Activation::Elu),
        ),
        None => {}
    }
}

fn linear_typed<T: candle_core::WithDType + Act>(
    x: &Tensor,
    weight_t: &Tensor,
    bias: &Tensor,
    act: Option<Activation>,
) -> Option<Tensor> {
    let out = weight_t.dims2().ok()?.1;
    let dst = dense_vec::<T>(x, weight_t, bias, act)?;
    let mut dims = x.dims().to_vec();
    *dims.last_mut()? = out;
    Tensor::from_vec(dst, dims, x.device()).ok()
}

/// `act(x @ weight_t + bias)` as a row-major `Vec` (rows of `x` × out): the body of
/// [`linear`], for kernels that go on working on the result.
fn dense_vec<T: candle_core::WithDType + Act>(
    x: &Tensor,
    weight_t: &Tensor,
    bias: &Tensor,
    act: Option<Activation>,
) -> Option<Vec<T>> {
    let (inp, out) = weight_t.dims2().ok()?;
    let rows = x.elem_count() / inp.max(1);
    let mut dst = Vec::new();
    with_slice::<T, _>(x, |xs| {
        with_slice::<T, _>(weight_t, |ws| {
            with_slice::<T, _>(bias, |bs| {
                let dense = Dense {
                    w: ws,
                    bias: bs,
                    act,
                    inp,
                    out,
                };
                dense.apply(xs, rows, threads(), &mut dst)
            })
        })
    })????;
    Some(dst)
}

/// A Linear layer's weights borrowed as slices: `w` `[inp, out]` row-major (`Wᵀ`), `bias`
/// `[out]`, and the activation after it.
struct Dense<'a, T> {
    w: &'a [T],
    bias: &'a [T],
    act: Option<Activation>,
    inp: usize,
    out: usize,
}

impl<T: candle_core::WithDType + Act> Dense<'_, T> {
    /// `dst ← act(src @ w + bias)` for `rows` rows of `src` (row-major, `inp` wide); `dst` is
    /// refilled (its allocation reused). The GEMM splits over `threads` when large. `None`
    /// when the lengths do not match the shapes.
    fn apply(&self, src: &[T], rows: usize, threads: usize, dst: &mut Vec<T>) -> Option<()> {
        let (inp, out) = (self.inp, self.out);
        if src.len() != rows * inp || self.w.len() != inp * out || self.bias.len() != out {
            return None;
        }
        dst.clear();
        dst.reserve(rows * out);
        for _ in 0..rows {
            dst.extend_from_slice(self.bias);
        }
        let parallelism = if threads > 1 && rows * out * inp > 1 << 16 {
            gemm::Parallelism::Rayon(threads)
        } else {
            gemm::Parallelism::None
        };
        // SAFETY: dst is rows × out, src rows × inp, w inp × out, all row-major and
        // contiguous (lengths checked above); the strides describe exactly those buffers.
        unsafe {
            matmul_into(
                (rows, out, inp),
                dst.as_mut_ptr(),
                out,
                true,
                Operand::rows(src.as_ptr(), inp),
                Operand::rows(self.w.as_ptr(), out),
                T::one(),
                parallelism,
            )
        };
        apply_activation(dst, self.act, threads);
        Some(())
    }
}

/// `act(x @ weight_t + bias)` for contiguous CPU f32/f64 tensors; `None` elsewhere.
pub fn linear(
    x: &Tensor,
    weight_t: &Tensor,
    bias: &Tensor,
    act: Option<Activation>,
) -> Result<Option<Tensor>> {
    if !x.device().is_cpu() || x.dtype() != weight_t.dtype() || x.dtype() != bias.dtype() {
        return Ok(None);
    }
    if x.dim(candle_core::D::Minus1)? != weight_t.dim(0)? {
        return Ok(None);
    }
    Ok(match x.dtype() {
        DType::F32 => linear_typed::<f32>(x, weight_t, bias, act),
        DType::F64 => linear_typed::<f64>(x, weight_t, bias, act),
        _ => None,
    })
}

fn layer_norm_typed<T: candle_core::WithDType>(
    x: &Tensor,
    residual: Option<&Tensor>,
    weight: &Tensor,
    bias: &Tensor,
    eps: f64,
) -> Option<Tensor> {
    let d = weight.elem_count();
    let w: Vec<f64> = with_slice::<T, _>(weight, |w| w.iter().map(|v| v.to_f64()).collect())?;
    let b: Vec<f64> = with_slice::<T, _>(bias, |b| b.iter().map(|v| v.to_f64()).collect())?;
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
    let out = with_slice::<T, _>(x, |xs| match residual {
        Some(r) => with_slice::<T, _>(r, |rs| normalise(xs, Some(rs))),
        None => Some(normalise(xs, None)),
    })??;
    Tensor::from_vec(out, x.dims(), x.device()).ok()
}

/// LayerNorm over the last dimension of `x` (+ `residual`, when given: the post-norm blocks'
/// `norm(x + sublayer(x))` in one pass), statistics in f64, for contiguous CPU f32/f64
/// tensors; `None` elsewhere.
pub fn layer_norm(
    x: &Tensor,
    residual: Option<&Tensor>,
    weight: &Tensor,
    bias: &Tensor,
    eps: f64,
) -> Result<Option<Tensor>> {
    if !x.device().is_cpu() || x.dim(candle_core::D::Minus1)? != weight.elem_count() {
        return Ok(None);
    }
    if x.dtype() != weight.dtype() || x.dtype() != bias.dtype() {
        return Ok(None);
    }
    let residual = match residual {
        Some(r) if r.dims() != x.dims() || r.dtype() != x.dtype() || !r.device().is_cpu() => {
            return Ok(None);
        }
        Some(r) => Some(r.contiguous()?),
        None => None,
    };
    Ok(match x.dtype() {
        DType::F32 => layer_norm_typed::<f32>(x, residual.as_ref(), weight, bias, eps),
        DType::F64 => layer_norm_typed::<f64>(x, residual.as_ref(), weight, bias, eps),
        _ => None,
    })
}

/// One layer of [`mlp_max`]: `weight_t` `[in, out]`, `bias` `[out]`, the activation after it.
pub(crate) type DenseLayer<'a> = (&'a Tensor, &'a Tensor, Option<Activation>);

/// Groups of rows handled by one task of [`mlp_max`]: enough rows for an efficient GEMM, few
/// enough that a task's activations stay in the L2 cache.
const MLP_MAX_ROWS: usize = 320;

fn mlp_max_typed<T: Float>(x: &Tensor, layers: &[DenseLayer<'_>], steps: usize) -> Option<Tensor> {
    // The layers' storages stay locked (read) while their slices are in use.
    let locked: Vec<_> = layers
        .iter()
        .map(|(w, b, _)| (w.storage_and_layout(), b.storage_and_layout()))
        .collect();
    let mut weights: Vec<Dense<'_, T>> = Vec::with_capacity(layers.len());
    for (&(w, _, act), ((ws, wl), (bs, bl))) in layers.iter().zip(&locked) {
        let (inp, out) = w.dims2().ok()?;
        if weights.last().is_some_and(|l| l.out != inp) {
            return None;
        }
        weights.push(Dense {
            w: cpu_slice(ws, wl)?,
            bias: cpu_slice(bs, bl)?,
            act,
            inp,
            out,
        });
    }
    let (first_in, last_out) = (weights.first()?.inp, weights.last()?.out);
    let dims = x.dims();
    let group_len = steps * first_in;
    if steps == 0
        || first_in == 0
        || *dims.last()? != first_in
        || !x.elem_count().is_multiple_of(group_len)
    {
        return None;
    }
    let groups = x.elem_count() / group_len;
    let per_task = (MLP_MAX_ROWS / steps).max(1);
    let threads = threads();
    let out = with_slice::<T, _>(x, |xs| {
        let mut out = vec![T::zero(); groups * last_out];
        // One task: `dst` holds the maxima of the groups from `g0` on; `bufs` is scratch, each
        // layer reading the previous one's buffer and writing the other.
        let task = |bufs: &mut [Vec<T>; 2], (chunk, dst): (usize, &mut [T])| -> Option<()> {
            let g0 = chunk * per_task;
            let rows = (dst.len() / last_out) * steps;
            let input = &xs[g0 * group_len..g0 * group_len + rows * first_in];
            let [even, odd] = bufs;
            for (li, layer) in weights.iter().enumerate() {
                match (li, li % 2) {
                    (0, _) => layer.apply(input, rows, 1, even)?,
                    (_, 0) => layer.apply(odd, rows, 1, even)?,
                    _ => layer.apply(even, rows, 1, odd)?,
                }
            }
            let last = if weights.len() % 2 == 1 { even } else { odd };
            for (g, dst) in dst.chunks_exact_mut(last_out).enumerate() {
                max_rows(&last[g * steps * last_out..(g + 1) * steps * last_out], dst);
            }
            Some(())
        };
        let scratch = || [Vec::new(), Vec::new()];
        let done = if threads > 1 && groups > per_task {
            out.par_chunks_mut(per_task * last_out)
                .enumerate()
                .map_init(scratch, task)
                .collect::<Option<()>>()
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
    Tensor::from_vec(out, shape, x.device()).ok()
}

/// `max over the second-to-last dimension of mlp(x)`: `x` `[..., steps, in]` through `layers`
/// (each a Linear with its activation) → `[..., out]`, on the CPU for f32/f64. A few groups of
/// `steps` rows at a time go through every layer and into the maximum while they are in
/// cache, so the full `[..., steps, out]` activation never exists. Each output is the same
/// dot products in the same order as layer by layer, and the maximum is exact. `None` for
/// other devices or dtypes.
pub(crate) fn mlp_max(x: &Tensor, layers: &[DenseLayer<'_>]) -> Result<Option<Tensor>> {
    if !x.device().is_cpu() || x.rank() < 2 || layers.iter().any(|l| l.0.dtype() != x.dtype()) {
        return Ok(None);
    }
    let steps = x.dim(x.rank() - 2)?;
    let x = x.contiguous()?;
    Ok(match x.dtype() {
        DType::F32 => mlp_max_typed::<f32>(&x, layers, steps),
        DType::F64 => mlp_max_typed::<f64>(&x, layers, steps),
        _ => None,
    })
}

/// `dst[j] = max over the rows of block[.., j]` (a NaN propagates); `dst` one row wide.
fn max_rows<T: Float>(block: &[T], dst: &mut [T]) {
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

fn segment_max_typed<T: Float>(
    valid: &[bool],
    features: &Tensor,
    offset: &Tensor,
    segment: usize,
) -> Option<Tensor> {
    let (e, p, d) = features.dims3().ok()?;
    if segment == 0 || p % segment != 0 || valid.len() != e * p || offset.elem_count() != e * d {
        return None;
    }
    let out = with_slice::<T, _>(features, |fs| {
        with_slice::<T, _>(offset, |cs| {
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
    Tensor::from_vec(out, (e * p / segment, d), features.device()).ok()
}

/// `Encoder.segment_map` for one target agent's map, with the map encoder's last broadcast
/// add folded in: `features` `[E, P, D]` plus `offset` (one row per element, `[E, D]` or
/// `[E, 1, D]`), times 1 where `valid` (one flag per point) else 0, max-pooled over each run
/// of `segment` points → `[E·P/segment, D]`. The same products and maximum as the separate
/// candle ops, in one pass. `None` for other devices or dtypes.
pub(crate) fn segment_max(
    valid: &[bool],
    features: &Tensor,
    offset: &Tensor,
    segment: usize,
) -> Result<Option<Tensor>> {
    if !features.device().is_cpu() || features.dtype() != offset.dtype() {
        return Ok(None);
    }
    let (features, offset) = (features.contiguous()?, offset.contiguous()?);
    Ok(match features.dtype() {
        DType::F32 => segment_max_typed::<f32>(valid, &features, &offset, segment),
        DType::F64 => segment_max_typed::<f64>(valid, &features, &offset, segment),
        _ => None,
    })
}

fn future_frame_typed<T: Float>(traj: &Tensor, current: &Tensor) -> Option<Tensor> {
    let (b, n, m, t, f) = traj.dims5().ok()?;
    let (cb, cn, cf) = current.dims3().ok()?;
    if f != 10 || cb != b || cn != n || cf < 3 {
        return None;
    }
    let out = with_slice::<T, _>(traj, |xs| {
        with_slice::<T, _>(current, |cs| {
            let mut out = xs.to_vec();
            for (agent, rows) in out.chunks_exact_mut(m * t * f).enumerate() {
                let h0 = cs[agent * cf + 2];
                let (c, s) = h0.cos_sin();
                for r in rows.chunks_exact_mut(f) {
                    // R(−h0) on (x, y) and (vx, vy), as `inverse_rotate` computes it.
                    let (x, y) = (r[0], r[1]);
                    r[0] = x * c + y * s;
                    r[1] = y * c - x * s;
                    r[4] -= h0;
                    let (vx, vy) = (r[5], r[6]);
                    r[5] = vx * c + vy * s;
                    r[6] = vy * c - vx * s;
                }
            }
            out
        })
    })??;
    Tensor::from_vec(out, traj.dims(), traj.device()).ok()
}

/// The proposal states of `GMMFutureEncoder` in each target agent's frame: `traj`
/// `[B, N, M, T, 10]` with (x, y) and (vx, vy) rotated by −heading (about the origin) and the
/// heading column minus it, `current` `[B, N, 9]` giving the heading (column 2). The same
/// arithmetic as the candle ops, one pass. `None` for other devices or dtypes.
pub(crate) fn future_frame(traj: &Tensor, current: &Tensor) -> Result<Option<Tensor>> {
    if !traj.device().is_cpu() || traj.dtype() != current.dtype() {
        return Ok(None);
    }
    let (traj, current) = (traj.contiguous()?, current.contiguous()?);
    Ok(match traj.dtype() {
        DType::F32 => future_frame_typed::<f32>(&traj, &current),
        DType::F64 => future_frame_typed::<f64>(&traj, &current),
        _ => None,
    })
}

/// The decoders' `to_scene_frame` on the CPU in f32: `gmm` `[N, M, T, 4]`, `state` `[N, S ≥ 3]`;
/// each (x, y) rotated by +yaw and moved by the state's (x, y), the scales kept. The same
/// arithmetic as the candle ops (`x·c − y·s + x0`, `x·s + y·c + y0`). `None` elsewhere.
pub(crate) fn scene_frame(gmm: &Tensor, state: &Tensor) -> Result<Option<Tensor>> {
    if !gmm.device().is_cpu() || gmm.dtype() != DType::F32 || state.dtype() != DType::F32 {
        return Ok(None);
    }
    let (n, m, t, f) = gmm.dims4()?;
    let (sn, sf) = state.dims2()?;
    if f != 4 || sn != n || sf < 3 {
        return Ok(None);
    }
    let (gmm, state) = (gmm.contiguous()?, state.contiguous()?);
    let out = with_slice::<f32, _>(&gmm, |gs| {
        with_slice::<f32, _>(&state, |ss| {
            let mut out = gs.to_vec();
            for (a, rows) in out.chunks_exact_mut(m * t * 4).enumerate() {
                let (x0, y0, yaw) = (ss[a * sf], ss[a * sf + 1], ss[a * sf + 2]);
                let (c, s) = yaw.cos_sin();
                for r in rows.chunks_exact_mut(4) {
                    let (x, y) = (r[0], r[1]);
                    r[0] = (x * c - y * s) + x0;
                    r[1] = (x * s + y * c) + y0;
                }
            }
            out
        })
    })
    .flatten();
    Ok(match out {
        Some(out) => Some(Tensor::from_vec(out, (n, m, t, 4), gmm.device())?),
        None => None,
    })
}

/// `Decoder.gmm_state_process` on the CPU in f32: `gmm` `[B, N, M, T, 4]`, `current`
/// `[B, N, S ≥ 8]` → `[B, N, M, T, 10]`: the 4 inputs, `atan2(dy, max(dx, 1e-3))`, the step
/// differences times `1 / dt` (as candle's affine: `d · (1/dt) + 0`), the current sizes. `None`
/// elsewhere.
pub(crate) fn proposal_states(gmm: &Tensor, current: &Tensor, dt: f64) -> Result<Option<Tensor>> {
    if !gmm.device().is_cpu() || gmm.dtype() != DType::F32 || current.dtype() != DType::F32 {
        return Ok(None);
    }
    let (b, n, m, t, f) = gmm.dims5()?;
    let (cb, cn, cf) = current.dims3()?;
    if f != 4 || cb != b || cn != n || cf < 8 || t == 0 {
        return Ok(None);
    }
    let (gmm, current) = (gmm.contiguous()?, current.contiguous()?);
    let (mul, add) = ((1.0 / dt) as f32, 0.0f32);
    let out = with_slice::<f32, _>(&gmm, |gs| {
        with_slice::<f32, _>(&current, |cs| {
            let mut out = vec![0f32; b * n * m * t * 10];
            for (k, (dst, src)) in out
                .chunks_exact_mut(t * 10)
                .zip(gs.chunks_exact(t * 4))
                .enumerate()
            {
                let agent = &cs[(k / m) * cf..][..cf];
                let (mut px, mut py) = (agent[0], agent[1]);
                for (d, g) in dst.chunks_exact_mut(10).zip(src.chunks_exact(4)) {
                    let (dx, dy) = (g[0] - px, g[1] - py);
                    d[..4].copy_from_slice(g);
                    d[4] = dy.atan2(dx.max(1e-3));
                    d[5] = dx * mul + add;
                    d[6] = dy * mul + add;
                    d[7..10].copy_from_slice(&agent[5..8]);
                    (px, py) = (g[0], g[1]);
                }
            }
            out
        })
    })
    .flatten();
    Ok(match out {
        Some(out) => Some(Tensor::from_vec(out, (b, n, m, t, 10), gmm.device())?),
        None => None,
    })
}

/// `x.max(dim)`: with [`Kernels::Auto`] on the CPU (f32/f64), one contiguous pass per output
/// row, its rows split over the threads when there are many; plain candle ops elsewhere. The
/// maximum is exact whichever order it is taken in, and a NaN propagates.
pub(crate) fn max_over(x: &Tensor, dim: usize, kernels: Kernels) -> Result<Tensor> {
    if kernels.fast() && x.device().is_cpu() {
        let x = x.contiguous()?;
        let out = match x.dtype() {
            DType::F32 => max_over_typed::<f32>(&x, dim),
            DType::F64 => max_over_typed::<f64>(&x, dim),
            _ => None,
        };
        if let Some(out) = out {
            return Ok(out);
        }
    }
    kernels.declined("max_over")?;
    Ok(x.max(dim)?)
}

fn max_over_typed<T: Float>(x: &Tensor, dim: usize) -> Option<Tensor> {
    let dims = x.dims();
    let steps = *dims.get(dim)?;
    let outer: usize = dims[..dim].iter().product();
    let inner: usize = dims[dim + 1..].iter().product();
    if steps == 0 || inner == 0 {
        return None;
    }
    let out = with_slice::<T, _>(x, |xs| {
        let mut out = vec![T::zero(); outer * inner];
        let reduce = |o: usize, dst: &mut [T]| {
            max_rows(&xs[o * steps * inner..(o + 1) * steps * inner], dst)
        };
        if threads() > 1 && xs.len() >= 1 << 16 && outer > 1 {
            out.par_chunks_mut(inner)
                .enumerate()
                .for_each(|(o, dst)| reduce(o, dst));
        } else {
            for (o, dst) in out.chunks_exact_mut(inner).enumerate() {
                reduce(o, dst);
            }
        }
        out
    })?;
    let mut shape = dims.to_vec();
    shape.remove(dim);
    Tensor::from_vec(out, shape, x.device()).ok()
}

/// The element functions the LSTM and attention kernels apply: the vectorising versions of
/// [`super::fastmath`] in f32, libm's in f64.
trait Float: candle_core::WithDType + Act {
    fn exp(self) -> Self;
    fn tanh(self) -> Self;
    fn max(self, other: Self) -> Self;
    /// libm's (as candle's `cos` and `sin` ops).
    fn cos_sin(self) -> (Self, Self);
    #[inline(always)]
    fn sigmoid(self) -> Self {
        Self::one() / (Self::one() + Float::exp(Self::zero() - self))
    }
}

impl Float for f32 {
    #[inline(always)]
    fn exp(self) -> f32 {
        super::fastmath::exp(self)
    }
    #[inline(always)]
    fn tanh(self) -> f32 {
        super::fastmath::tanh(self)
    }
    #[inline(always)]
    fn sigmoid(self) -> f32 {
        super::fastmath::sigmoid(self)
    }
    #[inline(always)]
    fn max(self, other: f32) -> f32 {
        f32::max(self, other)
    }
    fn cos_sin(self) -> (f32, f32) {
        (self.cos(), self.sin())
    }
}

impl Float for f64 {
    fn exp(self) -> f64 {
        f64::exp(self)
    }
    fn tanh(self) -> f64 {
        f64::tanh(self)
    }
    fn max(self, other: f64) -> f64 {
        f64::max(self, other)
    }
    fn cos_sin(self) -> (f64, f64) {
        (self.cos(), self.sin())
    }
}

fn lstm_layer_typed<T: Float>(
    x: &Tensor,
    (w_ih_t, bias): (&Tensor, &Tensor),
    hidden_t: &Tensor,
) -> Option<Tensor> {
    let (n, t, _) = x.dims3().ok()?;
    let four_h = w_ih_t.dims2().ok()?.1;
    // Every step's input projection with both biases, in one GEMM, owned here.
    let gates = dense_vec::<T>(x, w_ih_t, bias, None)?;
    lstm_recurrence_vec(gates, (n, t, four_h), hidden_t)
}

fn lstm_recurrence_vec<T: Float>(
    mut gates: Vec<T>,
    (n, t, four_h): (usize, usize, usize),
    hidden_t: &Tensor,
) -> Option<Tensor> {
    let hs = four_h / 4;
    if gates.len() != n * t * four_h || hidden_t.dims2().ok()? != (hs, four_h) {
        return None;
    }
    let mut h = vec![T::zero(); n * hs];
    let mut c = vec![T::zero(); n * hs];
    let mut out = vec![T::zero(); n * t * hs];
    let threads = threads();
    let parallelism = if threads > 1 {
        gemm::Parallelism::Rayon(threads)
    } else {
        gemm::Parallelism::None
    };
    with_slice::<T, _>(hidden_t, |w| {
        for step in 0..t {
            if step > 0 {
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
    })?;
    Tensor::from_vec(out, (n, t, hs), hidden_t.device()).ok()
}

/// One LSTM layer on the CPU: `x` `[N, T, in]`, `input` = (`W_ihᵀ` `[in, 4H]`, both biases
/// summed `[4H]`), `hidden_t` `[H, 4H]` = `W_hhᵀ`; returns h at every step `[N, T, H]`. One GEMM
/// projects every step's input into the gate buffer; then per step one GEMM adds `h @ W_hhᵀ`
/// into that step's gate rows in place, and the cells update. `None` for other devices or
/// dtypes than CPU f32/f64.
pub fn lstm_layer(
    x: &Tensor,
    input: (&Tensor, &Tensor),
    hidden_t: &Tensor,
) -> Result<Option<Tensor>> {
    let dt = x.dtype();
    if !x.device().is_cpu() || input.0.dtype() != dt || input.1.dtype() != dt {
        return Ok(None);
    }
    if hidden_t.dtype() != dt || x.dim(candle_core::D::Minus1)? != input.0.dim(0)? {
        return Ok(None);
    }
    let x = x.contiguous()?;
    Ok(match dt {
        DType::F32 => lstm_layer_typed::<f32>(&x, input, hidden_t),
        DType::F64 => lstm_layer_typed::<f64>(&x, input, hidden_t),
        _ => None,
    })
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

/// Lanes of [`lanes_reduce`]: one AVX-512 register of f32.
const LANES: usize = 16;

/// `f` folded over `row` from `init`, as `LANES` interleaved partial results combined at the
/// end, so that the loop vectorises (a single accumulator is one dependent chain, a few
/// cycles per element). For `max` the result is exact; a sum is reassociated, within
/// rounding of the one-by-one sum.
#[inline(always)]
fn lanes_reduce<T: Copy>(row: &[T], init: T, f: impl Fn(T, T) -> T) -> T {
    lanes_map_reduce(row, init, |v| v, f)
}

/// [`lanes_reduce`] of `map` of each element (e.g. a sum in f64 of f32 values).
#[inline(always)]
fn lanes_map_reduce<T: Copy, A: Copy>(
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
            gemm::Parallelism::None,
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
            gemm::Parallelism::None,
        )
    };
}

/// A rank-3 CPU tensor `[B, L, D]` as a [`HeadView`], when its last dimension is contiguous
/// and its rows are evenly spaced and do not overlap (a contiguous tensor, or a column range of
/// one), and its storage holds every row.
fn with_rows<T: candle_core::WithDType, R>(
    t: &Tensor,
    f: impl FnOnce(HeadView<'_, T>) -> R,
) -> Option<R> {
    let (storage, layout) = t.storage_and_layout();
    let Storage::Cpu(cpu) = &*storage else {
        return None;
    };
    let (b, l, d) = t.dims3().ok()?;
    let stride = layout.stride();
    // One row per sequence: the row stride is the batch stride (any, when there is one row).
    let row_stride = match (b, l) {
        (1, 1) => d,
        (_, 1) => stride[0],
        _ => stride[1],
    };
    // Rows must not overlap (a broadcast view has stride 0) and batches must follow rows.
    let batches_follow = l == 1 || b == 1 || stride[0] == l * row_stride;
    if (d > 1 && stride[2] != 1) || row_stride < d || !batches_follow {
        return None;
    }
    let data = cpu.as_slice::<T>().ok()?.get(layout.start_offset()..)?;
    if b > 0 && l > 0 && data.len() < (b * l - 1) * row_stride + d {
        return None;
    }
    Some(f(HeadView {
        data,
        len: l,
        row_stride,
    }))
}

fn attention_typed<T: Float>(
    q: &Tensor,
    k: &Tensor,
    v: &Tensor,
    bias: Option<&Tensor>,
    heads: usize,
) -> Option<Tensor> {
    let (b, lq, d) = q.dims3().ok()?;
    let (_, lk, _) = k.dims3().ok()?;
    let head_dim = d / heads;
    let scale = T::from_f64(1.0 / (head_dim as f64).sqrt());
    let bias: Option<Vec<T>> = match bias {
        Some(bias) => {
            let bias = bias.to_dtype(T::DTYPE).ok()?.contiguous().ok()?;
            if bias.elem_count() != bias.dim(0).ok()? * lk {
                return None;
            }
            Some(with_slice::<T, _>(&bias, |s| s.to_vec())?)
        }
        None => None,
    };
    let bias_rows = bias.as_ref().map_or(0, |s| s.len() / lk.max(1));
    if bias.is_some() && bias_rows != b && bias_rows != 1 {
        return None;
    }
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
    Tensor::from_vec(out, (b, lq, d), q.device()).ok()
}

/// Scaled dot-product attention over `heads` heads as `nn.MultiheadAttention` computes it
/// between its projections: `q` `[B, Lq, D]`, `k`, `v` `[B, Lk, D]` (column ranges of a packed
/// projection are fine), `bias` `[B or 1, 1, 1, Lk]` added to the scores (0 or −∞). Returns the
/// heads concatenated, `[B, Lq, D]`, before the output projection. Per (batch, head) one GEMM
/// for the scores and one for the values, the heads in parallel. `None` for other devices or
/// dtypes than CPU f32/f64, or layouts it does not take.
pub fn attention(
    q: &Tensor,
    k: &Tensor,
    v: &Tensor,
    bias: Option<&Tensor>,
    heads: usize,
) -> Result<Option<Tensor>> {
    if !q.device().is_cpu() || q.dtype() != k.dtype() || q.dtype() != v.dtype() {
        return Ok(None);
    }
    let (b, _, d) = q.dims3()?;
    let (bk, _, dk) = k.dims3()?;
    if bk != b || dk != d || v.dims() != k.dims() || heads == 0 || d % heads != 0 {
        return Ok(None);
    }
    Ok(match q.dtype() {
        DType::F32 => attention_typed::<f32>(q, k, v, bias, heads),
        DType::F64 => attention_typed::<f64>(q, k, v, bias, heads),
        _ => None,
    })
}

#[cfg(test)]
mod max_over_tests {
    use super::*;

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
}
