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
//
// Measured on the shared WOMD records (`womd/*.tfrecord`, about 1 MB each): at most 257 tracks
// of 91 states (23 387 states), 4 tracks_to_predict, 300 map features, 727 points in the longest
// polyline, 20 000 map points, 91 signal steps of at most 12 lanes.

/// Largest TFRecord record (bytes) the reader accepts. A WOMD `Scenario` record is about 1 MB
/// (a few MB at most); this also bounds what decoding one record can allocate before the
/// counts below are checked. A longer record (its length checksum intact) is skipped without
/// reading it into memory, and reading goes on with the next one.
pub const MAX_TFRECORD_RECORD_BYTES: u64 = 64 << 20;

/// Most tracks in one scenario (WOMD: a few hundred).
pub const MAX_TRACKS: u64 = 10_000;

/// Most states in one track (WOMD: 91, one per step at 10 Hz over 9.1 s).
pub const MAX_TRACK_STATES: u64 = 1_000;

/// Most track states in one scenario, all tracks together (WOMD: a few tens of thousands).
pub const MAX_SCENARIO_STATES: u64 = 1_000_000;

/// Most `tracks_to_predict` entries in one scenario (WOMD: at most 8).
pub const MAX_TRACKS_TO_PREDICT: u64 = 1_000;

/// Most `objects_of_interest` entries in one scenario (WOMD: 0 or 2).
pub const MAX_OBJECTS_OF_INTEREST: u64 = 1_000;

/// Most map features (lanes, road lines, road edges, crosswalks, stop signs, and the kinds
/// that are not read) in one scenario (WOMD: a few hundred to a few thousand).
pub const MAX_MAP_FEATURES: u64 = 100_000;

/// Most points in one polyline or polygon (lane centre, road line, road edge, crosswalk;
/// WOMD: up to a few thousand, sampled every ~0.5 m).
pub const MAX_POLYLINE_POINTS: u64 = 100_000;

/// Most map points in one scenario, all features together (WOMD: a few tens of thousands).
pub const MAX_MAP_POINTS: u64 = 1_000_000;

/// Most entries in one of a lane's lists of links — entry lanes, exit lanes, left or right
/// boundaries, left or right neighbours — and in a stop sign's list of lanes (WOMD: a few).
pub const MAX_LANE_LINKS: u64 = 1_000;

/// Most `dynamic_map_states` (traffic-signal steps) in one scenario (WOMD: 91, one per step).
pub const MAX_DYNAMIC_MAP_STATES: u64 = 1_000;

/// Most signal lane states in one dynamic map state (WOMD: a few tens).
pub const MAX_SIGNALS_PER_STEP: u64 = 10_000;

/// Most entries of all repeated fields of a `Scenario` proto together, at every depth (tracks,
/// states, features, points, links, signals, ...). A backstop on what decoding one record
/// allocates, whichever field the entries are in: an empty sub-message takes 2 bytes in a
/// record and tens of bytes decoded. WOMD: under 50 000.
pub const MAX_SCENARIO_ELEMENTS: u64 = 3_000_000;

/// Most agent pairs one scenario may yield (their scenes are held together; WOMD: at most 56,
/// all ordered pairs of 8 tracks to predict, usually under 20).
pub const MAX_SCENARIO_PAIRS: u64 = 256;

/// Work budget of one agent's lane-sequence search (`map_lanes`): lanes visited by the
/// depth-first search along exit lanes, lanes of the sequences it finds, and lanes compared
/// when dropping overlapping sequences. A small lane graph can have exponentially many paths;
/// on the shared maps an agent needs at most 73 000 (74 sequences at a dense intersection).
pub const MAX_LANE_SEARCH_WORK: u64 = 10_000_000;

/// Most lanes on one path of the lane-sequence search (Python's recursion limit, where the
/// reference raises `RecursionError`; a path ends after 300 points, so only a chain of empty
/// lanes gets this deep).
pub const MAX_LANE_SEARCH_DEPTH: u64 = 1_000;

/// Most points of a crosswalk's densified ring (the reference's `polygon_completion`, two per
/// metre of perimeter): a crosswalk over it (a perimeter over 50 km) is left out of the map,
/// with a warning, as a degenerate polygon.
pub const MAX_CROSSWALK_RING_POINTS: u64 = 100_000;

/// Work budget of matching lane points to their nearest boundary points, per scenario
/// (distances and bounding-box bounds computed by the exact nearest-point search). The shared
/// maps need at most 210 000 (the brute force would compute 2.3 million distances).
pub const MAX_BOUNDARY_MATCH_WORK: u64 = 100_000_000;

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
