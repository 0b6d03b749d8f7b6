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

// ---- Challenge submissions: the tar.gz archives `jam submit` writes and `--check` reads.

/// Size (bytes) at which `jam submit` starts a new archive member: each member is one
/// serialized `MotionChallengeSubmission`, and protobuf refuses messages of 2 GiB or more. A
/// member holds about 1.6 kB per scenario, so the whole interactive test split (~44k scenarios,
/// ~70 MB) fits in one.
pub const SUBMISSION_SHARD_BYTES: u64 = 256 << 20;

/// Largest archive member (bytes) `jam submit --check` reads: protobuf's limit for one message,
/// 2 GiB − 1.
pub const SUBMISSION_MEMBER_BYTES: u64 = (1 << 31) - 1;

/// Most members `jam submit --check` reads from one archive.
pub const SUBMISSION_MEMBERS: u64 = 10_000;
