//! Every limit the crate enforces on sizes that an input claims, in one place.
//!
//! Each limit is checked *before* anything of the claimed size is allocated or iterated, and a
//! breach is reported as [`crate::Error::Limit`], naming the limit, the input and the value.
//! The limits sit far above real Waymo Open Motion Dataset data (a scenario has at most a few
//! hundred tracks of 91 states, a few thousand map features) and far above the reference
//! model's tensors, so no real input comes near them.

use crate::error::{Error, Result};

/// `Ok` when `value <= limit`, else [`Error::Limit`] naming the constant `name`, what was
/// measured and the input it concerns. Call it before allocating or iterating `value` items.
pub(crate) fn check(
    name: &'static str,
    limit: u64,
    what: impl std::fmt::Display,
    input: impl std::fmt::Display,
    value: u64,
) -> Result<()> {
    if value <= limit {
        return Ok(());
    }
    Err(Error::Limit {
        name,
        what: what.to_string(),
        input: input.to_string(),
        value,
        limit,
    })
}

// ---- File formats: weights (safetensors, .pth / pickle), npz / npy / zip, JSON, metrics config.

// ---- WOMD: TFRecord framing, Scenario protos, preprocessing search budgets.
