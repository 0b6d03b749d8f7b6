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
//
// Claimed sizes that are not limits but facts are checked against the bytes actually present:
// an npy shape must need exactly the bytes its entry holds, a tensor must fit in its storage,
// a zip entry must lie inside the archive. Those mismatches are format errors, not limits.

/// Largest weight file read (safetensors or `.pth`): 16 GiB. The paper model is 48 MB in f32.
pub const WEIGHTS_MAX_FILE_BYTES: u64 = 16 << 30;

/// Largest safetensors header (the JSON table of tensors): 16 MiB. The paper model's is about
/// 30 kB; the `safetensors` crate itself stops at 100 MB.
pub const SAFETENSORS_MAX_HEADER_BYTES: u64 = 16 << 20;

/// Largest pickle (`data.pkl`) in a `.pth` archive: 64 MiB. The reference checkpoint's is
/// 31 kB; a checkpoint with optimizer state for a much larger model stays within a few MB.
pub const PTH_MAX_PICKLE_BYTES: u64 = 64 << 20;

/// Most open MARKs on the pickle machine's stack at once: 256 (`torch.save` nests 4 deep).
/// The reader never recurses over pickled values, so deeper value nesting without MARKs costs
/// nothing beyond [`PICKLE_MAX_OBJECTS`].
pub const PICKLE_MAX_DEPTH: u64 = 256;

/// Most memo entries a pickle may create: 2^20 (the reference checkpoint has 1 794).
pub const PICKLE_MAX_MEMO: u64 = 1 << 20;

/// Most values a pickle may create plus references it may store in containers: 2^22 (the
/// reference checkpoint makes about 10^4). Bounds the reader's memory to about 100 MB
/// whatever the memo tricks (a value fetched from the memo is shared, never copied).
pub const PICKLE_MAX_OBJECTS: u64 = 1 << 22;

/// Largest npz file read: 256 MiB. A reference pair file is 270 kB.
pub const NPZ_MAX_FILE_BYTES: u64 = 256 << 20;

/// Largest array (one `.npy` entry, header and data, after inflating) in an npz file:
/// 256 MiB. The largest reference array, `map_lanes`, is 245 kB.
pub const NPZ_MAX_ARRAY_BYTES: u64 = 256 << 20;

/// Largest `.npy` header: 10 000 bytes, numpy's own default (`numpy.lib.format`); numpy
/// writes about 120.
pub const NPY_MAX_HEADER_BYTES: u64 = 10_000;

/// Most dimensions of an `.npy` array: 64, numpy 2's maximum.
pub const NPY_MAX_DIMS: u64 = 64;

/// Most entries in a zip archive (npz, `.pth`): 2^20. The reference checkpoint has 229
/// (one per tensor storage), a pair file 9.
pub const ZIP_MAX_ENTRIES: u64 = 1 << 20;

/// Largest uncompressed size a deflated zip entry may claim per compressed byte: 1 032, the
/// most deflate can encode (a 258-byte match in 2 bits). A larger claim is a lie, and the
/// reader allocates an entry only after this check, so a small file cannot make it reserve
/// more than about a thousand times its own size. The entry is inflated to exactly its
/// claimed size, no further.
pub const ZIP_MAX_DEFLATE_RATIO: u64 = 1032;

/// Largest Scene JSON document: 16 MiB. A full scene (25 k numbers) is under 1 MB even
/// pretty-printed. This also bounds memory: serde spends at most 8 bytes per byte of text
/// (an empty row `[],` becomes a 24-byte `Vec`).
pub const SCENE_JSON_MAX_BYTES: u64 = 16 << 20;

/// Largest metrics JSON document (`jam metrics` input, `jam eval --config`): 4 GiB, about
/// 10^4 WOMD scenarios with every track. Parsed, it takes about as much memory as its text.
pub const METRICS_JSON_MAX_BYTES: u64 = 4 << 30;

/// Deepest nesting of JSON arrays and objects: 32. A scene nests 5 deep, a metrics case 7.
/// (serde_json's own recursion limit, 128, stays behind it as a second guard.)
pub const JSON_MAX_DEPTH: u64 = 32;

/// Highest track or prediction sampling rate in a metrics configuration: 1 000 Hz (WOMD:
/// 10 Hz tracks, 2 Hz predictions).
pub const METRICS_MAX_STEPS_PER_SECOND: u64 = 1000;

/// Most history or future samples per track in a metrics configuration: 10^5 (WOMD: 10 and
/// 80). With [`METRICS_MAX_STEPS_PER_SECOND`] this keeps every step index far from overflow.
pub const METRICS_MAX_TRACK_SAMPLES: u64 = 100_000;

// ---- WOMD: TFRecord framing, Scenario protos, preprocessing search budgets.
