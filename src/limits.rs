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

// ---- Sessions (`jam::session`): the 10 Hz loop's frames and its city-sized map.

/// Most objects in one frame: 900. A tracker reports a few hundred at most; an agent is held
/// for the 11 steps of the history window, so a session holds at most 11 × 900 = 9 900 agents,
/// under [`MAX_TRACKS`].
pub const MAX_FRAME_OBJECTS: u64 = 900;

/// Most traffic-signal states in one frame (as [`MAX_SIGNALS_PER_STEP`]).
pub const MAX_FRAME_SIGNALS: u64 = MAX_SIGNALS_PER_STEP;

/// Most pairs one `Session::predict` call takes (as [`MAX_SCENARIO_PAIRS`]).
pub const MAX_SESSION_PAIRS: u64 = MAX_SCENARIO_PAIRS;

/// Most features (lanes, road lines, road edges, crosswalks, stop signs) of a session's HD map:
/// 10^7, a large city (a WOMD crop holds a few thousand).
pub const MAX_HD_MAP_FEATURES: u64 = 10_000_000;

/// Largest HD-map JSON file ([`crate::sources::map::MapFile::read`]: the `ScenarioInput` JSON of a
/// map, or an `HdMap`'s): 4 GiB, a city-sized map. Parsed, it takes about as much memory as its
/// text.
pub const HD_MAP_JSON_MAX_BYTES: u64 = 4 << 30;

/// Most points of a session's HD map, all features together: 5 × 10^7 (about 5 GB indexed; a
/// WOMD crop holds a few tens of thousands, a city at WOMD's 0.5 m sampling a few million).
pub const MAX_HD_MAP_POINTS: u64 = 50_000_000;

// ---- Lanelet2 maps (OSM XML) and INTERACTION track files (`jam::sources`).
//
// A city-scale Lanelet2 map is a few hundred MB with a few million nodes; the limits sit an
// order of magnitude above that. Counts are checked as the streaming reader meets each element,
// before it is stored.

/// Largest Lanelet2 `.osm` file read: 4 GiB.
pub const LANELET2_MAX_FILE_BYTES: u64 = 4 << 30;

/// Most nodes in a Lanelet2 file: 2^25 (about 33 million; Lanelet2's example map has 2 258).
pub const LANELET2_MAX_NODES: u64 = 1 << 25;

/// Most ways in a Lanelet2 file: 2^23.
pub const LANELET2_MAX_WAYS: u64 = 1 << 23;

/// Most relations (lanelets, areas, regulatory elements) in a Lanelet2 file: 2^22.
pub const LANELET2_MAX_RELATIONS: u64 = 1 << 22;

/// Most members of one relation: 100 000 (a lanelet has 2 to 4, a large area a few hundred).
pub const LANELET2_MAX_MEMBERS: u64 = 100_000;

/// Most node references of one way: 100 000.
pub const LANELET2_MAX_WAY_NODES: u64 = 100_000;

/// Most tags of one way or relation: 1 000.
pub const LANELET2_MAX_TAGS: u64 = 1_000;

/// Deepest XML nesting in a Lanelet2 file: 16 (`osm` › `relation` › `member` is 3).
pub const LANELET2_MAX_DEPTH: u64 = 16;

/// Largest INTERACTION track file (CSV) read: 1 GiB (a recording's file is a few MB).
pub const INTERACTION_MAX_FILE_BYTES: u64 = 1 << 30;

/// Most rows of one INTERACTION track file: 2^24.
pub const INTERACTION_MAX_ROWS: u64 = 1 << 24;

/// Most lane centre-line points the Lanelet2 conversion generates, over all lanes: 2^26
/// (about 1.6 GB of points; Lanelet2's example map needs about 10^5 at 0.5 m).
pub const LANELET2_MAX_LANE_POINTS: u64 = 1 << 26;

/// Geometric work budget of one Lanelet2 conversion (point-to-segment evaluations of the centre
/// lines' midline search and segment pairs of the stop-line crossings): 2^32, some tens of
/// seconds. Lanelet2's example map needs a few million, the example tiled 100 times a few
/// hundred million. Past it the conversion still finishes (simpler centre lines, a warning).
pub const LANELET2_MAX_GEOMETRY_WORK: u64 = 1 << 32;

// ---- SUMO networks, floating-car data, traffic-light states and vehicle types (`jam::sources::sumo`).
//
// A city-scale SUMO network (`.net.xml`) is a few hundred MB with about a million lanes; an
// hour of floating-car data at 0.1 s for a city is some GB. Counts are checked as the
// streaming reader meets each element, before it is stored.

/// Largest SUMO file read (network, FCD, TLS states, route or additional file): 4 GiB.
pub const SUMO_MAX_FILE_BYTES: u64 = 4 << 30;

/// Deepest XML nesting in a SUMO file: 16 (`net` › `edge` › `lane` › `param` is 4).
pub const SUMO_MAX_DEPTH: u64 = 16;

/// Most edges (normal, internal, crossings, walking areas) in a SUMO network: 2^23.
pub const SUMO_MAX_EDGES: u64 = 1 << 23;

/// Most lanes in a SUMO network, all edges together: 2^24.
pub const SUMO_MAX_LANES: u64 = 1 << 24;

/// Most `<connection>`s in a SUMO network: 2^25.
pub const SUMO_MAX_CONNECTIONS: u64 = 1 << 25;

/// Most points of one lane `shape`: 100 000 (netconvert writes a few to a few hundred).
pub const SUMO_MAX_SHAPE_POINTS: u64 = 100_000;

/// Most lane centre-line points the SUMO conversion generates (every 0.5 m), over all lanes:
/// 2^26, as [`LANELET2_MAX_LANE_POINTS`].
pub const SUMO_MAX_LANE_POINTS: u64 = 1 << 26;

/// Most links of one traffic light (`linkIndex` + 1, the length of a state string): 10 000
/// (a large junction has a few hundred).
pub const SUMO_MAX_TLS_LINKS: u64 = 10_000;

/// Most `<phase>`s of one traffic-light program: 10 000.
pub const SUMO_MAX_TLS_PHASES: u64 = 10_000;

/// Most `<timestep>`s of an FCD file: 2^24 (466 hours at 0.1 s).
pub const SUMO_MAX_TIMESTEPS: u64 = 1 << 24;

/// Most vehicles and persons of one FCD timestep: 100 000.
pub const SUMO_MAX_TIMESTEP_OBJECTS: u64 = 100_000;

/// Most vehicle and person rows of an FCD file, all timesteps together: 2^26 (about 4 GB of
/// objects in memory).
pub const SUMO_MAX_FCD_ROWS: u64 = 1 << 26;

/// Most `<tlsState>` entries of a TLS-states file: 2^24.
pub const SUMO_MAX_TLS_STATES: u64 = 1 << 24;

/// Most `<vType>`s read from route and additional files: 2^20.
pub const SUMO_MAX_VTYPES: u64 = 1 << 20;

/// Most windows cut from one simulation ([`crate::sources::sumo::scenarios::window_starts`]):
/// 2^24, as many as an FCD file of [`SUMO_MAX_TIMESTEPS`] timesteps has at the smallest
/// stride (0.1 s). Two timesteps a year apart would otherwise make 10^8 windows at 0.1 s.
pub const SUMO_MAX_WINDOWS: u64 = 1 << 24;

// ---- Animations (`jam::sinks::render::motion`).

/// Most frames of an animation's timeline (about 17 minutes at 10 Hz).
pub const MAX_ANIMATION_FRAMES: u64 = 10_000;

/// Largest frame of an animation (px, width × height; 4096 × 4096): a GIF holds a few frames'
/// buffers of this size at once while it is drawn.
pub const MAX_ANIMATION_PIXELS: u64 = 1 << 24;

// ---- ROS 2 bags (`jam-ros bag`: rosbag2 MCAP files).

/// Largest record of an MCAP file read (a message, schema, channel or metadata record; inside
/// a chunk each record counts alone, so a chunk may be larger): 256 MiB (a camera image or a
/// point cloud is tens of MB). A record claiming more is refused before it is buffered.
pub const BAG_MAX_RECORD_BYTES: u64 = 256 << 20;

/// Most messages on a replay's input topics (tracked objects and odometry) of one bag: 2^24
/// (over 40 hours of 10 Hz objects and 100 Hz odometry). The replay indexes each, 24 bytes.
pub const BAG_MAX_NODE_MESSAGES: u64 = 1 << 24;

/// Most bytes of input-topic messages a replay holds because the file has them after messages
/// logged later (rosbag2 writes in arrival order, so a recorded bag has few or none): 1 GiB.
pub const BAG_MAX_REORDER_BYTES: u64 = 1 << 30;
