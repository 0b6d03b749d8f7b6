//! The GEMM wrapper behind every dense layer: `gemm`'s kernel over strided operands
//! ([`matmul_into`]), and a Linear layer's weights borrowed as slices ([`Dense`]: bias fill,
//! GEMM, activation).

use super::bridge::with_slice;
use super::element::Act;
use super::lowp::Packed;
use super::parallel::{apply_parallel, threads};
use super::{Activation, kernel_bug};
use crate::error::Result;
use candle_core::Tensor;

/// A matrix operand of [`matmul_into`]: its first element and the strides (in elements)
/// between rows and between columns.
#[derive(Clone, Copy)]
pub(super) struct Operand<T> {
    ptr: *const T,
    row_stride: usize,
    col_stride: usize,
}

impl<T> Operand<T> {
    /// A row-major matrix with `row_stride` elements from one row to the next.
    pub(super) fn rows(ptr: *const T, row_stride: usize) -> Self {
        Operand {
            ptr,
            row_stride,
            col_stride: 1,
        }
    }

    /// The transpose of the row-major matrix at `ptr` (its columns read as rows).
    pub(super) fn transposed(ptr: *const T, row_stride: usize) -> Self {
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
pub(super) unsafe fn matmul_into<T: candle_core::WithDType>(
    (m, n, k): (usize, usize, usize),
    dst: *mut T,
    dst_row_stride: usize,
    accumulate: bool,
    lhs: Operand<T>,
    rhs: Operand<T>,
    beta: T,
    parallelism: ::gemm::Parallelism,
) {
    // SAFETY: forwarded from the caller's contract; gemm reads dst only when accumulating.
    unsafe {
        ::gemm::gemm(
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

/// `act(x @ weight_t + bias)` as a row-major `Vec` (rows of `x` × out), for contiguous CPU
/// tensors of `T` (`op` names the kernel it serves, for its errors).
pub(super) fn dense_vec<T: candle_core::WithDType + Act>(
    op: &str,
    x: &Tensor,
    weight_t: &Tensor,
    bias: &Tensor,
    packed: Option<&Packed>,
    act: Option<Activation>,
) -> Result<Vec<T>> {
    let (inp, out) = weight_t.dims2()?;
    let rows = x.elem_count() / inp.max(1);
    let mut dst = Vec::new();
    with_slice::<T, _>(op, x, |xs| {
        with_slice::<T, _>(op, weight_t, |ws| {
            with_slice::<T, _>(op, bias, |bs| {
                let dense = Dense {
                    w: ws,
                    bias: bs,
                    packed,
                    act,
                    inp,
                    out,
                };
                dense.apply(op, xs, rows, threads(), &mut dst)
            })
        })
    })????;
    Ok(dst)
}

/// A Linear layer's weights borrowed as slices: `w` `[inp, out]` row-major (`Wᵀ`), `bias`
/// `[out]`, their reduced-precision packing if the layer has one (which then does the
/// multiplication), and the activation after it.
pub(super) struct Dense<'a, T> {
    pub(super) w: &'a [T],
    pub(super) bias: &'a [T],
    pub(super) packed: Option<&'a Packed>,
    pub(super) act: Option<Activation>,
    pub(super) inp: usize,
    pub(super) out: usize,
}

impl<T: candle_core::WithDType + Act> Dense<'_, T> {
    /// `dst ← act(src @ w + bias)` for `rows` rows of `src` (row-major, `inp` wide); `dst` is
    /// refilled (its allocation reused). The GEMM splits over `threads` when large. An error
    /// (`op`'s bug) when the lengths do not match the shapes.
    pub(super) fn apply(
        &self,
        op: &str,
        src: &[T],
        rows: usize,
        threads: usize,
        dst: &mut Vec<T>,
    ) -> Result<()> {
        let (inp, out) = (self.inp, self.out);
        if src.len() != rows * inp || self.w.len() != inp * out || self.bias.len() != out {
            return Err(kernel_bug(
                op,
                "a dense layer's lengths do not match its shapes",
            ));
        }
        if let Some(packed) = self.packed {
            dst.clear();
            dst.resize(rows * out, T::zero());
            let (Some(src), Some(dst32)) = (T::as_f32(src), T::as_f32_mut(dst)) else {
                return Err(kernel_bug(op, "a reduced-precision layer given f64 rows"));
            };
            packed.apply(src, rows, dst32, out, false, threads)?;
            apply_activation(dst, self.act, threads);
            return Ok(());
        }
        dst.clear();
        dst.reserve(rows * out);
        for _ in 0..rows {
            dst.extend_from_slice(self.bias);
        }
        let parallelism = if threads > 1 && rows * out * inp > 1 << 16 {
            ::gemm::Parallelism::Rayon(threads)
        } else {
            ::gemm::Parallelism::None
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
        Ok(())
    }
}
