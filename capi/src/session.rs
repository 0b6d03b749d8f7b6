//! The session handle: the 10 Hz loop of `jam::session` — tracker frames in, the pairs around
//! an ego (or given pairs) predicted within a deadline out, on an HD map indexed once.

use crate::ffi::{Out, arg, arg_mut, free_handle, into_handle, opt_arg, path, slice};
use crate::predictor::JamPredictor;
use crate::result::{JamPoint, JamResult, map_points};
use crate::scenario::{JamMapPoint, JamScenario};
use crate::status::{Failure, JamStatus, Result, boundary};
use jam_core::scene::HdMap;
use jam_core::scene::input::{MapPoint, TrafficSignal};
use jam_core::session::{
    AroundPolicy, FallbackReason, Frame, FramePrediction, Object, PairOutcome, Session,
    SessionOptions,
};
use jam_core::sources::lanelet2::GeoOrigin;
use jam_core::sources::map::{MapFile, MapOptions};
use std::ffi::{CString, c_char};
use std::time::Duration;

/// A tracker session (opaque): the tracks of the frames observed so far (each agent's last
/// 11 steps on a 10 Hz grid), a static HD map indexed once at creation, and the measured cost
/// per pair that the deadline is planned with. One thread drives a session at a time (every
/// `jam_session_*` call needs exclusive access to it); it may move between threads. The
/// predictor it was made from is shared: any number of sessions, on any threads, may use one
/// predictor at once. The session holds its own reference to the model, so the predictor may
/// be freed before it. Free it with `jam_session_free`.
pub struct JamSession {
    inner: Session,
    /// What the map's reader warned about (`jam_session_map_warnings`).
    map_warnings: Vec<String>,
}

/// How a session runs. `jam_session_options_default()` gives the defaults; a NULL options
/// pointer means them too.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JamSessionOptions {
    /// Time budget of one `jam_session_predict*` call in milliseconds (scene building and
    /// network); negative: no deadline (the default). Pairs that would not finish in time
    /// are returned as constant-velocity fallbacks (`JAM_FALLBACK_DEADLINE`).
    pub deadline_ms: f64,
    /// Most pairs in one network batch (at least 1; default 8).
    pub max_batch: usize,
    /// Fewest observed steps among the last 11 for an agent to be predicted by the network
    /// (0..11; default 2). Pairs with an agent observed less fall back
    /// (`JAM_FALLBACK_SHORT_HISTORY`).
    pub min_history_steps: usize,
}

/// One tracked object of a frame, in the map's global frame. Positions are kept in double
/// precision; the other values are read as the model's float32.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JamObject {
    /// Track id, stable across frames (each id at most once per frame).
    pub id: i64,
    /// Object type, `JAM_OBJECT_*` (0..4).
    pub object_type: i32,
    /// Box centre x (m).
    pub x: f64,
    /// Box centre y (m).
    pub y: f64,
    /// Box centre z (m).
    pub z: f64,
    /// Heading (rad, counter-clockwise from +x).
    pub heading: f64,
    /// Velocity x (m/s, global frame).
    pub vx: f64,
    /// Velocity y (m/s, global frame).
    pub vy: f64,
    /// Box length (m).
    pub length: f64,
    /// Box width (m).
    pub width: f64,
    /// Box height (m).
    pub height: f64,
}

/// The state of the traffic signal controlling a lane, in a frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JamSignal {
    /// Id of the controlled lane.
    pub lane_id: i64,
    /// `JAM_SIGNAL_*` (0..8).
    pub state: i32,
    /// Where the stop line crosses the lane.
    pub stop_point: JamMapPoint,
}

/// What `jam_session_observe` did with a frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JamObserveReport {
    /// The grid step the frame filled (0 for the first frame; step k is k·0.1 s after it).
    pub step: i64,
    /// Steps between this frame and the previous one that had no frame (their agents are
    /// unobserved there).
    pub missed_steps: i64,
    /// Agents held after the frame.
    pub agents: usize,
    /// Agents dropped by this frame (unobserved for the whole 1.1 s window).
    pub dropped: usize,
}

/// How `jam_session_predict_around` picks the ego's partners: every other agent observed now
/// within `max_distance` of the ego, ranked by its closest approach to the ego over the next
/// `horizon` seconds at constant velocities (ties: nearer now, then lower id); the first `k`
/// are paired with the ego as agent 0. `jam_around_policy_default()`: k = 4, 60 m, 8 s.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JamAroundPolicy {
    /// Partners to pick (pairs to predict).
    pub k: usize,
    /// Only agents within this distance (m) of the ego now are considered (>= 0).
    pub max_distance: f64,
    /// Look-ahead of the ranking (s; finite, >= 0).
    pub horizon: f64,
}

/// Why the network did not predict a pair of a session result.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(non_camel_case_types)]
pub enum JamFallbackReason {
    /// Not a fallback: the network predicted the pair.
    JAM_FALLBACK_NONE = 0,
    /// The pair would not have finished within the deadline.
    JAM_FALLBACK_DEADLINE = 1,
    /// An agent (`JamSessionPair.fallback_track_id`) was observed at fewer steps of the last
    /// 11 than `min_history_steps` (`JamSessionPair.observed_steps`).
    JAM_FALLBACK_SHORT_HISTORY = 2,
    /// An agent (`JamSessionPair.fallback_track_id`) is not observed at the current step.
    JAM_FALLBACK_NO_CURRENT_STATE = 3,
    /// The pair's scene could not be built (the reason text holds the error).
    JAM_FALLBACK_SCENE = 4,
    /// The network failed on the pair's batch (the reason text holds the error); the pairs of
    /// the frame's earlier batches keep their predictions.
    JAM_FALLBACK_INFERENCE = 5,
}

/// What a session result holds.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JamSessionResultInfo {
    /// The time of the frame predicted from (s, the tracker's clock).
    pub time: f64,
    /// Its grid step.
    pub step: i64,
    /// Pairs (`jam_session_result_pair` indices 0..num_pairs-1), in the order asked for.
    pub num_pairs: usize,
    /// Pairs the network predicted (the others are fallbacks).
    pub num_predicted: usize,
    /// Milliseconds spent building scenes.
    pub scenes_ms: f64,
    /// Milliseconds spent in the network.
    pub network_ms: f64,
    /// Milliseconds of the whole call.
    pub total_ms: f64,
}

/// One pair of a session result. Everything it points to is owned by the session result and
/// valid until that is freed.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct JamSessionPair {
    /// Track ids of agents 0 and 1.
    pub track_ids: [i64; 2],
    /// Whether the network predicted the pair (`result` is then set).
    pub predicted: bool,
    /// The prediction (global frame), read with the `jam_result_*` functions; NULL for a
    /// fallback. Borrowed from the session result: never pass it to `jam_result_free`.
    pub result: *const JamResult,
    /// `JAM_FALLBACK_NONE` when predicted, else why not.
    pub fallback: JamFallbackReason,
    /// The agent the reason is about (`JAM_FALLBACK_SHORT_HISTORY`,
    /// `JAM_FALLBACK_NO_CURRENT_STATE`); 0 otherwise.
    pub fallback_track_id: i64,
    /// Its observed steps among the last 11 (`JAM_FALLBACK_SHORT_HISTORY`); 0 otherwise.
    pub observed_steps: usize,
    /// The reason as text (NUL-terminated UTF-8), "" when predicted. Never NULL.
    pub reason: *const c_char,
    /// Points per fallback trajectory (80), 0 when predicted.
    pub num_steps: usize,
    /// Fallbacks: per agent (0, 1) `num_steps` points of the constant-velocity
    /// extrapolation of its last observation, 0.1 s apart, the first 0.1 s after now, in the
    /// global frame (heading and speed as observed, sigma_x = sigma_y = 0). NULL when
    /// predicted.
    pub fallback_agents: [*const JamPoint; 2],
}

struct SessionPair {
    track_ids: [i64; 2],
    result: Option<JamResult>,
    fallback: JamFallbackReason,
    fallback_track_id: i64,
    observed_steps: usize,
    reason: CString,
    points: [Vec<JamPoint>; 2],
}

/// The predictions of one `jam_session_predict*` call (opaque): one entry per pair, in the
/// order asked for. Immutable: any number of threads may read it at once; it does not borrow
/// from the session. Free it with `jam_session_result_free`.
pub struct JamSessionResult {
    info: JamSessionResultInfo,
    pairs: Vec<SessionPair>,
}

fn text(s: String) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}

impl JamSessionResult {
    fn new(prediction: FramePrediction) -> Self {
        let ms = |d: Duration| d.as_secs_f64() * 1000.0;
        let num_predicted = prediction
            .pairs
            .iter()
            .filter(|p| p.fallback().is_none())
            .count();
        let info = JamSessionResultInfo {
            time: prediction.time,
            step: prediction.step,
            num_pairs: prediction.pairs.len(),
            num_predicted,
            scenes_ms: ms(prediction.timing.scenes),
            network_ms: ms(prediction.timing.network),
            total_ms: ms(prediction.timing.total),
        };
        let pairs = prediction
            .pairs
            .into_iter()
            .map(|p| match p.outcome {
                PairOutcome::Predicted(modes) => SessionPair {
                    track_ids: p.track_ids,
                    result: Some(JamResult::new(*modes)),
                    fallback: JamFallbackReason::JAM_FALLBACK_NONE,
                    fallback_track_id: 0,
                    observed_steps: 0,
                    reason: CString::default(),
                    points: [Vec::new(), Vec::new()],
                },
                PairOutcome::Fallback { reason, agents } => {
                    let (code, id, observed) = match &reason {
                        FallbackReason::Deadline => {
                            (JamFallbackReason::JAM_FALLBACK_DEADLINE, 0, 0)
                        }
                        FallbackReason::ShortHistory {
                            track_id,
                            observed_steps,
                        } => (
                            JamFallbackReason::JAM_FALLBACK_SHORT_HISTORY,
                            *track_id,
                            *observed_steps,
                        ),
                        FallbackReason::NoCurrentState { track_id } => (
                            JamFallbackReason::JAM_FALLBACK_NO_CURRENT_STATE,
                            *track_id,
                            0,
                        ),
                        FallbackReason::Scene { .. } => {
                            (JamFallbackReason::JAM_FALLBACK_SCENE, 0, 0)
                        }
                        FallbackReason::Inference { .. } => {
                            (JamFallbackReason::JAM_FALLBACK_INFERENCE, 0, 0)
                        }
                    };
                    SessionPair {
                        track_ids: p.track_ids,
                        result: None,
                        fallback: code,
                        fallback_track_id: id,
                        observed_steps: observed,
                        reason: text(reason.to_string()),
                        points: agents.map(|a| map_points(&a)),
                    }
                }
            })
            .collect();
        JamSessionResult { info, pairs }
    }
}

/// The defaults of `JamSessionOptions`: no deadline (-1), batches of up to 8 pairs, at least
/// 2 observed steps.
#[unsafe(no_mangle)]
pub extern "C" fn jam_session_options_default() -> JamSessionOptions {
    let d = SessionOptions::default();
    JamSessionOptions {
        deadline_ms: d.deadline.map_or(-1.0, |d| d.as_secs_f64() * 1000.0),
        max_batch: d.max_batch,
        min_history_steps: d.min_history_steps,
    }
}

/// The defaults of `JamAroundPolicy`: k = 4 partners within 60 m, ranked over 8 s.
#[unsafe(no_mangle)]
pub extern "C" fn jam_around_policy_default() -> JamAroundPolicy {
    let d = AroundPolicy::default();
    JamAroundPolicy {
        k: d.k,
        max_distance: d.max_distance,
        horizon: d.horizon,
    }
}

/// A deadline in milliseconds: negative is none; NaN, infinite or too large is an error.
fn deadline(ms: f64) -> Result<Option<Duration>> {
    if ms.is_nan() || ms.is_infinite() {
        return Err(Failure::invalid(format!(
            "deadline_ms {ms} is not a finite number (a negative one means no deadline)"
        )));
    }
    if ms < 0.0 {
        return Ok(None);
    }
    Duration::try_from_secs_f64(ms / 1000.0)
        .map(Some)
        .map_err(|_| Failure::invalid(format!("deadline_ms {ms} is too large")))
}

fn options(options: Option<&JamSessionOptions>) -> Result<SessionOptions> {
    let Some(o) = options else {
        return Ok(SessionOptions::default());
    };
    Ok(SessionOptions {
        deadline: deadline(o.deadline_ms).map_err(|f| f.context("options"))?,
        max_batch: o.max_batch,
        min_history_steps: o.min_history_steps,
        ..SessionOptions::default()
    })
}

/// Indexes `map` and makes the session (the work done once, at creation).
fn new_session(
    predictor: &JamPredictor,
    map: &HdMap,
    options: Option<&JamSessionOptions>,
) -> Result<JamSession> {
    let options = self::options(options)?;
    let inner = Session::new(predictor.inner.clone(), map, options).map_err(Failure::predict)?;
    Ok(JamSession {
        inner,
        map_warnings: Vec::new(),
    })
}

/// The two map-file constructors: their arguments checked, the session made and handed out.
///
/// # Safety
/// As `jam_session_new_from_map_file`.
unsafe fn new_from_map_file(
    predictor: *const JamPredictor,
    path: *const c_char,
    origin: Option<GeoOrigin>,
    options: *const JamSessionOptions,
    out: *mut *mut JamSession,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `predictor` (see the function's docs).
        let predictor = unsafe { arg(predictor, "predictor") }?;
        // SAFETY: the caller's contract for `path` (see the function's docs).
        let path = unsafe { self::path(path, "path") }?;
        // SAFETY: the caller's contract for `options` (see the function's docs).
        let options = unsafe { opt_arg(options, "options") }?;
        let out = Out::new(out, "out")?;
        let session = session_from_map_file(predictor, &path, origin, options)?;
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe { out.write(into_handle(session)) };
        Ok(())
    })
}

/// Reads the map file `path` (with `origin` for a Lanelet2 map) and makes the session, keeping
/// the reader's warnings.
fn session_from_map_file(
    predictor: &JamPredictor,
    path: &std::path::Path,
    origin: Option<GeoOrigin>,
    options: Option<&JamSessionOptions>,
) -> Result<JamSession> {
    let file = MapFile::read(path, &MapOptions { origin }).map_err(Failure::predict)?;
    let map_warnings = file.warnings().to_vec();
    let session = new_session(predictor, file.hd_map(), options)?;
    Ok(JamSession {
        map_warnings,
        ..session
    })
}

/// Creates a session on the map of `map_source`: its lanes, road lines, road edges,
/// crosswalks and stop signs (its tracks and signal states are not used), copied, checked and
/// indexed once here, so that no later call pays for the map's size. `options` may be NULL
/// (the defaults). The scenario may be changed or freed afterwards; the session does not
/// borrow from it or from the predictor.
///
/// On success `*out` receives the session, owned by the caller (free it with
/// `jam_session_free`). Errors: `JAM_ERROR_NULL_ARGUMENT` (`predictor`, `map_source`,
/// `out`); `JAM_ERROR_INVALID_INPUT`: options out of range (a NaN or infinite deadline,
/// `max_batch` 0, `min_history_steps` above 11), a map over the HD-map limits, a lane graph
/// that cannot be indexed.
///
/// # Safety
/// `predictor` and `map_source` are NULL or live handles (nobody changes `map_source` during
/// the call); `options` is NULL or points to a readable `JamSessionOptions`; `out` is NULL or
/// points to writable memory for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_new(
    predictor: *const JamPredictor,
    map_source: *const JamScenario,
    options: *const JamSessionOptions,
    out: *mut *mut JamSession,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `predictor` (see the function's docs).
        let predictor = unsafe { arg(predictor, "predictor") }?;
        // SAFETY: the caller's contract for `map_source` (see the function's docs).
        let scenario = unsafe { arg(map_source, "map_source") }?;
        // SAFETY: the caller's contract for `options` (see the function's docs).
        let options = unsafe { opt_arg(options, "options") }?;
        let out = Out::new(out, "out")?;
        let map = HdMap::from_scenario(&scenario.input);
        let session = new_session(predictor, &map, options)?;
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe { out.write(into_handle(session)) };
        Ok(())
    })
}

/// Creates a session on the map in the file `path`, in the format its name says:
/// - `*.json`: a `jam::ScenarioInput` (what `jam map` writes; only its map is read) or a
///   `jam::HdMap`;
/// - `*.tfrecord` (also sharded names, `*.tfrecord-NNNNN-of-NNNNN`): WOMD Scenario records
///   (the map of the first scenario);
/// - `*.osm`: a Lanelet2 map whose nodes carry local coordinates (`local_x`/`local_y` tags);
///   one in latitude/longitude needs its origin: `jam_session_new_from_map_file_origin`;
/// - `*.net.xml`: a SUMO network (lanes, crossings, traffic lights).
///
/// What the map's reader warned about (items it left out, ...) stays with the session:
/// `jam_session_map_warnings`. Otherwise as `jam_session_new`.
///
/// Errors: `JAM_ERROR_NULL_ARGUMENT` (`predictor`, `path`, `out`); `JAM_ERROR_IO`: a missing
/// or unreadable file; `JAM_ERROR_FORMAT`: a file that does not parse; `JAM_ERROR_LIMIT`: a
/// file over the documented limits; `JAM_ERROR_INVALID_INPUT`: another name, a Lanelet2 node
/// that needs an origin, a file without a map, and as `jam_session_new`.
///
/// # Safety
/// `predictor` is NULL or a live predictor; `path` is NULL or a NUL-terminated string;
/// `options` is NULL or points to a readable `JamSessionOptions`; `out` is NULL or points to
/// writable memory for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_new_from_map_file(
    predictor: *const JamPredictor,
    path: *const c_char,
    options: *const JamSessionOptions,
    out: *mut *mut JamSession,
) -> JamStatus {
    // SAFETY: the caller's contract, which `new_from_map_file` takes as its own.
    unsafe { new_from_map_file(predictor, path, None, options, out) }
}

/// Creates a session on the Lanelet2 map (`*.osm`) in the file `path`, projecting the nodes
/// without local coordinates from the origin (`lat`, `lon`) in degrees (WGS84), as Lanelet2's
/// `UtmProjector(Origin(lat, lon))`: UTM in the origin's zone, minus the origin's UTM
/// coordinates. The INTERACTION dataset's maps take origin (0, 0). Otherwise as
/// `jam_session_new_from_map_file`.
///
/// Errors: as `jam_session_new_from_map_file`; `JAM_ERROR_INVALID_INPUT` also for a file
/// that is not a Lanelet2 map (an origin is never ignored) and an origin outside the
/// projection's range (not finite, or a latitude outside UTM's -80..=84).
///
/// # Safety
/// As `jam_session_new_from_map_file`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_new_from_map_file_origin(
    predictor: *const JamPredictor,
    path: *const c_char,
    lat: f64,
    lon: f64,
    options: *const JamSessionOptions,
    out: *mut *mut JamSession,
) -> JamStatus {
    // SAFETY: the caller's contract, which `new_from_map_file` takes as its own.
    unsafe { new_from_map_file(predictor, path, Some(GeoOrigin { lat, lon }), options, out) }
}

/// What the reader of the session's map file warned about, one line per warning naming the
/// item (a Lanelet2 relation left out, a SUMO lane without a shape, ...), joined by `\n`; ""
/// when there were none, and always for a session made by `jam_session_new`.
///
/// On success `*out` receives a new NUL-terminated string owned by the caller: free it with
/// `jam_string_free`. Errors: `JAM_ERROR_NULL_ARGUMENT` (`session` or `out`).
///
/// # Safety
/// `session` is NULL or a live session no other thread uses during the call; `out` is NULL or
/// points to writable memory for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_map_warnings(
    session: *const JamSession,
    out: *mut *mut c_char,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `session` (see the function's docs).
        let session = unsafe { arg(session, "session") }?;
        let out = Out::new(out, "out")?;
        let text = session.map_warnings.join("\n").replace('\0', "\\0");
        let text =
            CString::new(text).map_err(|_| Failure::internal("a warning with a NUL byte"))?;
        // SAFETY: `out` was checked by `Out::new`; writable (the caller's contract).
        unsafe { out.write(text.into_raw()) };
        Ok(())
    })
}

/// Frees a session and sets `*session` to NULL. `session` NULL or `*session` NULL is a no-op
/// (`JAM_OK`). Results it returned stay valid (they own their data).
///
/// # Safety
/// `session` is NULL or points to a pointer that is NULL or came from `jam_session_new*` and
/// has not been freed; no other call is using the session.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_free(session: *mut *mut JamSession) -> JamStatus {
    // SAFETY: the caller's contract for `session`.
    boundary(|| unsafe { free_handle(session, "session") })
}

/// Runs `body` on the session `session` points to (exclusive access).
fn with_session(
    session: *mut JamSession,
    body: impl FnOnce(&mut Session) -> Result<()>,
) -> JamStatus {
    boundary(|| {
        // SAFETY: every caller passes on its own caller's contract: `session` is NULL or a
        // live session that no other thread uses during the call.
        // SAFETY: the caller's contract for `session` (see the function's docs).
        let session = unsafe { arg_mut(session, "session") }?;
        body(&mut session.inner)
    })
}

/// Takes one frame of the tracker: the objects seen at `time` (seconds, any epoch) and the
/// traffic-signal states then. The first frame starts a 10 Hz grid; a frame must lie within
/// ±20 ms of a later grid step than the previous frame's (steps without a frame are
/// unobserved for every agent). Each agent keeps its last 11 steps; an agent unobserved for
/// the whole window is dropped.
///
/// On success `*out` (when `out` is not NULL) receives what the frame did. A refused frame
/// leaves the session exactly as it was. Errors: `JAM_ERROR_NULL_ARGUMENT` (`session`, or an
/// array NULL with a nonzero length); `JAM_ERROR_INVALID_INPUT`: a time that is not finite,
/// not after the previous frame's, off the grid, or on the previous frame's step; an id twice;
/// a non-finite number (also after the conversion to float32); an object type outside 0..4 or
/// a signal state outside 0..8; more than 900 objects or too many signals.
///
/// # Safety
/// `session` is NULL or a live session used by no other thread during the call; `objects`
/// and `signals` are NULL or point to `objects_len` / `signals_len` readable elements; `out`
/// is NULL or points to a writable `JamObserveReport`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_observe(
    session: *mut JamSession,
    time: f64,
    objects: *const JamObject,
    objects_len: usize,
    signals: *const JamSignal,
    signals_len: usize,
    out: *mut JamObserveReport,
) -> JamStatus {
    with_session(session, |s| {
        // SAFETY: the caller's contract for `objects` (see the function's docs).
        let objects = unsafe { slice(objects, objects_len, "objects") }?;
        // SAFETY: the caller's contract for `signals` (see the function's docs).
        let signals = unsafe { slice(signals, signals_len, "signals") }?;
        let out = if out.is_null() {
            None
        } else {
            Some(Out::new(out, "out")?)
        };
        let frame = Frame {
            time,
            objects: objects
                .iter()
                .map(|o| Object {
                    id: o.id,
                    object_type: o.object_type,
                    x: o.x,
                    y: o.y,
                    z: o.z,
                    heading: o.heading as f32,
                    vx: o.vx as f32,
                    vy: o.vy as f32,
                    length: o.length as f32,
                    width: o.width as f32,
                    height: o.height as f32,
                })
                .collect(),
            signals: signals
                .iter()
                .map(|g| TrafficSignal {
                    lane: g.lane_id,
                    state: g.state,
                    stop_point: MapPoint {
                        x: g.stop_point.x,
                        y: g.stop_point.y,
                        z: g.stop_point.z,
                    },
                })
                .collect(),
        };
        let report = s.observe(&frame).map_err(Failure::predict)?;
        if let Some(out) = out {
            let report = JamObserveReport {
                step: report.step,
                missed_steps: report.missed_steps,
                agents: report.agents,
                dropped: report.dropped,
            };
            // SAFETY: `out` points to a writable `JamObserveReport` (the caller's contract).
            unsafe { out.write(report) };
        }
        Ok(())
    })
}

/// Predicts `pairs_len` pairs from the latest frame: `pairs` holds 2·`pairs_len` track ids,
/// agent 0 then agent 1 of each pair, in priority order (under a deadline the first ones run
/// first). Pairs the network cannot or has no time to predict are constant-velocity
/// fallbacks with the reason. Scenes are the reference preprocessing's (the batch path's, bit
/// for bit, for a replayed scenario); pairs run in batches of at most `max_batch`.
///
/// On success `*out` receives a new session result, owned by the caller (free it with
/// `jam_session_result_free`). Errors: `JAM_ERROR_NULL_ARGUMENT`; `JAM_ERROR_INVALID_INPUT`:
/// no frame observed yet, an id that is not held (never observed, or dropped), a pair of an
/// agent with itself, more than 256 pairs; `JAM_ERROR_INFERENCE`.
///
/// # Safety
/// `session` is NULL or a live session used by no other thread during the call; `pairs` is
/// NULL or points to 2·`pairs_len` readable ids; `out` is NULL or points to writable memory
/// for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_predict(
    session: *mut JamSession,
    pairs: *const i64,
    pairs_len: usize,
    out: *mut *mut JamSessionResult,
) -> JamStatus {
    with_session(session, |s| {
        let ids = pairs_len.checked_mul(2).ok_or_else(|| {
            Failure::invalid(format!("argument `pairs`: {pairs_len} pairs do not fit"))
        })?;
        // SAFETY: the caller's contract for `pairs`.
        let ids = unsafe { slice(pairs, ids, "pairs") }?;
        let out = Out::new(out, "out")?;
        let pairs: Vec<(i64, i64)> = ids.chunks_exact(2).map(|p| (p[0], p[1])).collect();
        let prediction = s.predict(&pairs).map_err(Failure::predict)?;
        let result = JamSessionResult::new(prediction);
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe { out.write(into_handle(result)) };
        Ok(())
    })
}

/// Predicts the ego `ego` (track id) with its most relevant partners by `policy` (NULL: the
/// defaults, `jam_around_policy_default()`), the ego as agent 0 of every pair, most relevant
/// first. Otherwise as `jam_session_predict`; also `JAM_ERROR_INVALID_INPUT` for an ego not
/// observed at the current step and a policy with a NaN or negative `max_distance` or a
/// negative or non-finite `horizon`. No partner in range gives a result with no pairs.
///
/// # Safety
/// `session` is NULL or a live session used by no other thread during the call; `policy` is
/// NULL or points to a readable `JamAroundPolicy`; `out` is NULL or points to writable memory
/// for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_predict_around(
    session: *mut JamSession,
    ego: i64,
    policy: *const JamAroundPolicy,
    out: *mut *mut JamSessionResult,
) -> JamStatus {
    with_session(session, |s| {
        // SAFETY: the caller's contract for `policy`.
        let policy = match unsafe { opt_arg(policy, "policy") }? {
            None => AroundPolicy::default(),
            Some(p) => AroundPolicy {
                k: p.k,
                max_distance: p.max_distance,
                horizon: p.horizon,
            },
        };
        let out = Out::new(out, "out")?;
        let prediction = s.predict_around(ego, &policy).map_err(Failure::predict)?;
        let result = JamSessionResult::new(prediction);
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe { out.write(into_handle(result)) };
        Ok(())
    })
}

/// Sets the time budget of each later `jam_session_predict*` call, in milliseconds; a
/// negative value removes the deadline. 0 gives only fallbacks (`JAM_FALLBACK_DEADLINE`).
/// Errors: `JAM_ERROR_NULL_ARGUMENT`; `JAM_ERROR_INVALID_INPUT` (NaN, infinite or too large;
/// the deadline is then unchanged).
///
/// # Safety
/// `session` is NULL or a live session used by no other thread during the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_set_deadline_ms(
    session: *mut JamSession,
    deadline_ms: f64,
) -> JamStatus {
    with_session(session, |s| {
        s.set_deadline(deadline(deadline_ms)?);
        Ok(())
    })
}

/// Runs one synthetic pair through the network to measure the cost per pair (and warm the
/// caches), so that the first frame's deadline is planned with a measurement; call it at
/// start-up. On success `*took_ms` (when `took_ms` is not NULL) receives the milliseconds it
/// took. Errors: `JAM_ERROR_NULL_ARGUMENT`, `JAM_ERROR_INFERENCE`.
///
/// # Safety
/// `session` is NULL or a live session used by no other thread during the call; `took_ms`
/// is NULL or points to a writable double.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_warm_up(
    session: *mut JamSession,
    took_ms: *mut f64,
) -> JamStatus {
    with_session(session, |s| {
        let out = if took_ms.is_null() {
            None
        } else {
            Some(Out::new(took_ms, "took_ms")?)
        };
        let took = s.warm_up().map_err(Failure::predict)?;
        if let Some(out) = out {
            // SAFETY: `out` points to a writable double (the caller's contract).
            unsafe { out.write(took.as_secs_f64() * 1000.0) };
        }
        Ok(())
    })
}

/// Writes what the session result holds (frame time and step, pair counts, timing) to
/// `*out`. Errors: `JAM_ERROR_NULL_ARGUMENT`.
///
/// # Safety
/// `result` is NULL or a live session result; `out` is NULL or points to a writable
/// `JamSessionResultInfo`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_result_info(
    result: *const JamSessionResult,
    out: *mut JamSessionResultInfo,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `result`.
        let result = unsafe { arg(result, "result") }?;
        let out = Out::new(out, "out")?;
        // SAFETY: `out` points to a writable `JamSessionResultInfo` (the caller's contract).
        unsafe { out.write(result.info) };
        Ok(())
    })
}

/// Writes pair `index` (in the order asked for) to `*out`; what it points to belongs to the
/// session result. Errors: `JAM_ERROR_NULL_ARGUMENT`, `JAM_ERROR_INVALID_INPUT` (`index` >=
/// the number of pairs).
///
/// # Safety
/// `result` is NULL or a live session result; `out` is NULL or points to a writable
/// `JamSessionPair`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_result_pair(
    result: *const JamSessionResult,
    index: usize,
    out: *mut JamSessionPair,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `result`.
        let result = unsafe { arg(result, "result") }?;
        let out = Out::new(out, "out")?;
        let Some(p) = result.pairs.get(index) else {
            return Err(Failure::invalid(format!(
                "pair index {index} is outside the result's {} pairs",
                result.pairs.len()
            )));
        };
        let fallback_points = |a: usize| match p.result {
            Some(_) => std::ptr::null(),
            None => p.points[a].as_ptr(),
        };
        let pair = JamSessionPair {
            track_ids: p.track_ids,
            predicted: p.result.is_some(),
            result: p
                .result
                .as_ref()
                .map_or(std::ptr::null(), |r| r as *const JamResult),
            fallback: p.fallback,
            fallback_track_id: p.fallback_track_id,
            observed_steps: p.observed_steps,
            reason: p.reason.as_ptr(),
            num_steps: if p.result.is_some() {
                0
            } else {
                p.points[0].len()
            },
            fallback_agents: [fallback_points(0), fallback_points(1)],
        };
        // SAFETY: `out` points to a writable `JamSessionPair` (the caller's contract).
        unsafe { out.write(pair) };
        Ok(())
    })
}

/// Frees a session result and sets `*result` to NULL; every pointer it handed out (also the
/// pairs' `JamResult`s) becomes invalid. `result` NULL or `*result` NULL is a no-op.
///
/// # Safety
/// `result` is NULL or points to a pointer that is NULL or came from `jam_session_predict*`
/// and has not been freed; no other call is using the result.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_session_result_free(result: *mut *mut JamSessionResult) -> JamStatus {
    // SAFETY: the caller's contract for `result`.
    boundary(|| unsafe { free_handle(result, "result") })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deadlines() {
        assert_eq!(deadline(-1.0).unwrap(), None);
        assert_eq!(deadline(0.0).unwrap(), Some(Duration::ZERO));
        assert_eq!(deadline(80.0).unwrap(), Some(Duration::from_millis(80)));
        assert!(deadline(f64::NAN).is_err());
        assert!(deadline(f64::INFINITY).is_err());
        assert!(deadline(1e300).is_err());
    }

    #[test]
    fn defaults_are_the_cores() {
        let o = jam_session_options_default();
        let d = SessionOptions::default();
        assert_eq!(o.deadline_ms, -1.0);
        assert_eq!(
            (o.max_batch, o.min_history_steps),
            (d.max_batch, d.min_history_steps)
        );
        let p = jam_around_policy_default();
        let d = AroundPolicy::default();
        assert_eq!(
            (p.k, p.max_distance, p.horizon),
            (d.k, d.max_distance, d.horizon)
        );
    }
}
