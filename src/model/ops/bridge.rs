//! Between candle tensors and the CPU slices the kernels read: borrowing a contiguous CPU
//! tensor's elements, and the padding filter the attention blocks share.

use super::kernel_bug;
use crate::error::Result;
use candle_core::{DType, Storage, Tensor};

/// Borrows a contiguous CPU tensor's elements for `f`. An op calls it only on tensors its
/// fitness check admitted and that it made contiguous, so a failure is `op`'s bug.
pub(crate) fn with_slice<T: candle_core::WithDType, R>(
    op: &str,
    t: &Tensor,
    f: impl FnOnce(&[T]) -> R,
) -> Result<R> {
    let (storage, layout) = t.storage_and_layout();
    let slice = cpu_slice(&storage, layout)
        .ok_or_else(|| kernel_bug(op, "an input is not a contiguous CPU tensor of its dtype"))?;
    Ok(f(slice))
}

/// The elements of a contiguous CPU tensor from its (locked) storage and layout, or `None`
/// when it is not one (another device, dtype or a strided layout).
pub(super) fn cpu_slice<'a, T: candle_core::WithDType>(
    storage: &'a Storage,
    layout: &candle_core::Layout,
) -> Option<&'a [T]> {
    let Storage::Cpu(cpu) = storage else {
        return None;
    };
    let (start, end) = layout.contiguous_offsets()?;
    cpu.as_slice::<T>().ok()?.get(start..end)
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
