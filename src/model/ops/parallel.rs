//! How the kernels share the CPU: one rayon pool, coarse tasks per sequence ([`per_sequence`])
//! with single-threaded kernels inside them ([`serial`]), and element loops split only when
//! they are large enough to pay for the threads ([`apply_parallel`]).
//!
//! The thread count never changes a result: every parallel split partitions independent
//! outputs, so it changes speed alone.

use super::fastmath::vectorized;
use crate::error::Result;
use rayon::prelude::*;

thread_local! {
    /// Set while this thread runs one task of a coarse parallel split (see [`serial`]).
    static SERIAL: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with this thread's kernels single-threaded: for work that is already split
/// into one task per thread at a coarser grain, where nested splits would only add overhead.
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

/// The threads a kernel may split its work over: the rayon pool's, or 1 inside [`serial`].
pub(crate) fn threads() -> usize {
    if SERIAL.get() {
        1
    } else {
        rayon::current_num_threads()
    }
}

/// Runs `f` on every element of `data`, split over `threads` rayon workers when it is large
/// enough to pay for them (an activation after a GEMM is otherwise the serial tail of a layer).
pub(super) fn apply_parallel<T: Send>(data: &mut [T], threads: usize, f: impl Fn(&mut T) + Sync) {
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
