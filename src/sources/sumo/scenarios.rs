//! SUMO simulations cut into WOMD-style scenarios: windows of [`WINDOW_STEPS`] steps (9.1 s at
//! 10 Hz, current step 10) of the floating-car data on the SUMO map, each with an interacting
//! pair to predict, ready for [`crate::sinks::womd`].
//!
//! ```no_run
//! use jam::sources::sumo::{SumoMap, TlsStates, VehicleTypes, read_fcd};
//! use jam::sources::sumo::scenarios::{CutOptions, cut_scenarios};
//! use jam::sinks::womd::ScenarioWriter;
//! let net = SumoMap::read("jam.net.xml")?;
//! let mut tracks = read_fcd("fcd.xml", &VehicleTypes::read(&["types.add.xml"])?)?;
//! net.add_signals(&mut tracks.frames, &TlsStates::read("tls.xml")?);
//! let cut = cut_scenarios(&net, &tracks.frames, "jam", &CutOptions::default())?;
//! let mut out = ScenarioWriter::create("jam.tfrecord")?;
//! for s in &cut.scenarios {
//!     out.write(&s.input, &s.meta)?;
//! }
//! out.finish()?;
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! # The rules
//!
//! - **Windows** start at the first frame's time and every `stride_s` after it (rounded to
//!   whole milliseconds, at least one step), as long as the window's last step lies within
//!   the frames. Step `k` of a window starting at `t0` is at `t0 + 0.1·k` s; the frame within
//!   [`crate::session::GRID_TOLERANCE`] of it gives the step's states and signals (no frame:
//!   every track invalid there, no signals). Frame times beyond ±[`MAX_TIME_S`] are an error,
//!   and so are more than [`crate::limits::SUMO_MAX_WINDOWS`] windows.
//! - **Map**: the whole SUMO network ([`SumoMap::map`]), unchanged in every scenario: a
//!   simulation's network is what its agents drive on, and the scene builder looks up only
//!   what lies near the pair.
//! - **Tracks**: every object seen at some step of the window, in order of first appearance
//!   (within a frame, file order), with one state per step (invalid and zero where absent).
//! - **The interacting pair**: among the tracks the model predicts (vehicles, pedestrians,
//!   cyclists: [`crate::session::predictable`]) that are valid at all 91 steps (full history
//!   and the 80 future steps), of the pairs in which at least one agent moves at least
//!   [`MIN_PAIR_TRAVEL_M`] between the window's first and last step (two agents waiting in a
//!   queue are close, but nothing happens between them), the two with the smallest closest
//!   approach over the 8 s future
//!   at their current (step 10) velocities ([`crate::session::closest_approach`]); ties go to
//!   the smaller distance at step 10, then to the smaller (lower id, higher id). A window
//!   with fewer than two such tracks is skipped ([`CutScenarios::skipped`]).
//! - **Targets**: `tracks_to_predict` is the pair in track order, `objects_of_interest` their
//!   ids; the SDC (`sdc_track_index`) is agent 0 of the pair as [`crate::scene::PairMode::Test`]
//!   orders it (the second when the first is a vehicle, else the first).
//! - **Proto-only fields** ([`ScenarioMeta`]): `timestamps_seconds` are the simulation times of
//!   the steps; difficulties are 0 (none). The id is `<name>_<window start in ms>`.

use super::SumoMap;
use crate::error::{Error, Result};
use crate::limits::{SUMO_MAX_WINDOWS, check};
use crate::scene::input::ScenarioMeta;
use crate::scene::input::{ScenarioInput, Track, TrackState, object_type};
use crate::scene::{FUTURE, HISTORY, STEP_SECONDS};
use crate::scene::{Frame, GRID_TOLERANCE, closest_approach, predictable};
use std::collections::HashMap;

/// Steps of a scenario: 11 of history (current step 10) and 80 of future, WOMD's 91.
pub const WINDOW_STEPS: usize = HISTORY + FUTURE;

/// How far (m, first to last step of the window) at least one agent of the interacting pair
/// must move.
pub const MIN_PAIR_TRAVEL_M: f64 = 5.0;

/// The latest frame time (s), and the earliest negative one, that windows are cut at: 2^53 ms
/// (about 285 000 years), the milliseconds a float holds exactly.
pub const MAX_TIME_S: f64 = 9_007_199_254_740.992;

/// How [`cut_scenarios`] cuts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CutOptions {
    /// Seconds between the starts of consecutive windows (at least one step, 0.1 s).
    pub stride_s: f64,
}

impl Default for CutOptions {
    /// A window every 5 s.
    fn default() -> Self {
        CutOptions { stride_s: 5.0 }
    }
}

/// One cut scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct SumoScenario {
    /// The scenario.
    pub input: ScenarioInput,
    /// What its `Scenario` proto holds besides.
    pub meta: ScenarioMeta,
    /// Simulation time of its first step (ms).
    pub start_ms: i64,
}

/// What [`cut_scenarios`] made.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CutScenarios {
    /// One per window with an interacting pair, in time order.
    pub scenarios: Vec<SumoScenario>,
    /// Windows without one (fewer than two predictable tracks valid at every step).
    pub skipped: usize,
}

/// The start times (ms) of the windows of `frames` (sorted by time) with `options`.
pub fn window_starts(frames: &[Frame], options: &CutOptions) -> Result<Vec<i64>> {
    let stride = options.stride_s * 1000.0;
    if !stride.is_finite() || stride.round() < STEP_SECONDS * 1000.0 || stride > 1e12 {
        return Err(Error::Invalid(format!(
            "stride {} s: must be a finite number of seconds, at least {STEP_SECONDS}",
            options.stride_s
        )));
    }
    let stride = stride.round() as i64;
    let (Some(first), Some(last)) = (frames.first(), frames.last()) else {
        return Ok(Vec::new());
    };
    for f in [first, last] {
        if f.time.is_nan() || f.time.abs() > MAX_TIME_S {
            return Err(Error::Invalid(format!(
                "frame time {} s: windows are cut at times within ±{MAX_TIME_S} s",
                f.time
            )));
        }
    }
    let span_ms = ((WINDOW_STEPS - 1) as f64 * STEP_SECONDS * 1000.0).round() as i64;
    let first_ms = (first.time * 1000.0).round() as i64;
    let last_s = last.time + GRID_TOLERANCE;
    // How many windows the loop below makes (give or take one), before it makes any.
    let windows = ((last_s * 1000.0 - (first_ms + span_ms) as f64) / stride as f64).floor() + 1.0;
    if windows > 0.0 {
        check(
            "SUMO_MAX_WINDOWS",
            SUMO_MAX_WINDOWS,
            format_args!("windows of {} ms", stride),
            format_args!("frames from {} s to {} s", first.time, last.time),
            windows as u64,
        )?;
    }
    let mut starts = Vec::new();
    let mut start = first_ms;
    while (start + span_ms) as f64 / 1000.0 <= last_s {
        starts.push(start);
        start += stride;
    }
    Ok(starts)
}

/// The frame within [`GRID_TOLERANCE`] of `t` (the nearer one), if any.
fn frame_at(frames: &[Frame], t: f64) -> Option<&Frame> {
    let i = frames.partition_point(|f| f.time < t);
    [i.checked_sub(1), Some(i)]
        .into_iter()
        .flatten()
        .filter_map(|j| frames.get(j))
        .filter(|f| (f.time - t).abs() <= GRID_TOLERANCE)
        .min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs()))
}

/// A candidate pair's rank: closest approach, distance now, lower id, higher id.
type PairKey = (f64, f64, i64, i64);

/// The interacting pair of `input` by the rule of the module docs (track indices, in track
/// order), over its current step and the [`FUTURE`] steps after it; `None` without one.
pub fn interacting_pair(input: &ScenarioInput) -> Option<[usize; 2]> {
    let current = input.current_time_index;
    let end = current.checked_add(FUTURE)?;
    let full: Vec<usize> = (0..input.tracks.len())
        .filter(|&i| {
            let t = &input.tracks[i];
            predictable(t.object_type)
                && t.states.len() > end
                && t.states[..=end].iter().all(|s| s.valid)
        })
        .collect();
    let moves = |i: usize| {
        let (first, last) = (&input.tracks[i].states[0], &input.tracks[i].states[end]);
        (last.x - first.x).hypot(last.y - first.y) >= MIN_PAIR_TRAVEL_M
    };
    let horizon = FUTURE as f64 * STEP_SECONDS;
    let mut best: Option<(PairKey, [usize; 2])> = None;
    for (k, &a) in full.iter().enumerate() {
        for &b in &full[k + 1..] {
            if !moves(a) && !moves(b) {
                continue;
            }
            let (sa, sb) = (
                &input.tracks[a].states[current],
                &input.tracks[b].states[current],
            );
            let (ia, ib) = (input.tracks[a].id, input.tracks[b].id);
            let key = (
                closest_approach(sa, sb, horizon),
                (sb.x - sa.x).hypot(sb.y - sa.y),
                ia.min(ib),
                ia.max(ib),
            );
            let better = best.as_ref().is_none_or(|(bk, _)| {
                key.0
                    .total_cmp(&bk.0)
                    .then(key.1.total_cmp(&bk.1))
                    .then(key.2.cmp(&bk.2))
                    .then(key.3.cmp(&bk.3))
                    .is_lt()
            });
            if better {
                best = Some((key, [a, b]));
            }
        }
    }
    best.map(|(_, pair)| pair)
}

/// The scenario of the window of `frames` starting at `start_ms` on `net`, named
/// `<name>_<start_ms>`; `None` when it has no interacting pair.
pub fn cut_window(
    net: &SumoMap,
    frames: &[Frame],
    start_ms: i64,
    name: &str,
) -> Option<SumoScenario> {
    let at = |k: usize| start_ms.saturating_add(100 * k as i64) as f64 / 1000.0;
    // The pair is valid at every step, so a window without a frame at its first or last step
    // has none: told before anything is built (a simulation with a long gap has many such).
    if frame_at(frames, at(0)).is_none() || frame_at(frames, at(WINDOW_STEPS - 1)).is_none() {
        return None;
    }
    let times: Vec<f64> = (0..WINDOW_STEPS).map(at).collect();
    let mut tracks: Vec<Track> = Vec::new();
    let mut index: HashMap<i64, usize> = HashMap::new();
    let mut signals = vec![Vec::new(); WINDOW_STEPS];
    for (k, &t) in times.iter().enumerate() {
        let Some(frame) = frame_at(frames, t) else {
            continue;
        };
        signals[k] = frame.signals.clone();
        for o in &frame.objects {
            let i = *index.entry(o.id).or_insert_with(|| {
                tracks.push(Track {
                    id: o.id,
                    object_type: o.object_type,
                    states: vec![TrackState::default(); WINDOW_STEPS],
                });
                tracks.len() - 1
            });
            tracks[i].states[k] = o.state();
        }
    }
    let found = ScenarioInput {
        current_time_index: HISTORY - 1,
        tracks,
        traffic_signals: signals,
        ..ScenarioInput::default()
    };
    let [a, b] = interacting_pair(&found)?;
    // The map is copied only into the windows that are kept.
    let mut input = ScenarioInput {
        current_time_index: HISTORY - 1,
        tracks: found.tracks,
        traffic_signals: found.traffic_signals,
        ..net.map.clone().into_scenario(format!("{name}_{start_ms}"))
    };
    input.tracks_to_predict = vec![a, b];
    input.objects_of_interest = vec![input.tracks[a].id, input.tracks[b].id];
    let sdc = if input.tracks[a].object_type == object_type::VEHICLE {
        b
    } else {
        a
    };
    Some(SumoScenario {
        input,
        meta: ScenarioMeta {
            timestamps_seconds: times,
            sdc_track_index: Some(sdc),
            difficulty: Vec::new(),
        },
        start_ms,
    })
}

/// Every window of `frames` (sorted by time, as [`super::read_fcd`] gives them, with their
/// signals) on `net` as a scenario named `<name>_<start ms>`, by the rules of the module docs.
pub fn cut_scenarios(
    net: &SumoMap,
    frames: &[Frame],
    name: &str,
    options: &CutOptions,
) -> Result<CutScenarios> {
    let mut out = CutScenarios::default();
    for start in window_starts(frames, options)? {
        match cut_window(net, frames, start, name) {
            Some(s) => out.scenarios.push(s),
            None => out.skipped += 1,
        }
    }
    Ok(out)
}
