//! What the scene builder checks on a whole [`ScenarioInput`] before any work: the current
//! step, the limits of [`crate::limits`] and unique track ids; and the warnings of its rules for
//! non-finite values (documented in [`crate::scene::input`]).

use super::input::{ScenarioInput, all_finite};
use super::map_index::{MapParts, crosswalk_too_large};
use crate::error::{Error, Result};
use crate::limits::{
    MAX_CROSSWALK_RING_POINTS, MAX_DYNAMIC_MAP_STATES, MAX_LANE_LINKS, MAX_MAP_FEATURES,
    MAX_MAP_POINTS, MAX_OBJECTS_OF_INTEREST, MAX_POLYLINE_POINTS, MAX_SCENARIO_STATES,
    MAX_SIGNALS_PER_STEP, MAX_TRACK_STATES, MAX_TRACKS, MAX_TRACKS_TO_PREDICT, check,
};
use crate::scene::HISTORY;
use std::collections::HashMap;

/// The checks every entry point of the builder runs first: the current step (10), the limits,
/// and unique track ids.
pub(crate) fn check_scenario(input: &ScenarioInput) -> Result<()> {
    check_current_time(input)?;
    check_limits(input)?;
    check_unique_track_ids(input)
}

/// Checks that the scenario has the reference's fixed 11-step history (current step 10).
fn check_current_time(input: &ScenarioInput) -> Result<()> {
    if input.current_time_index != HISTORY - 1 {
        return Err(Error::Invalid(format!(
            "scenario {}: current_time_index is {}, the reference preprocessing needs {}",
            input.scenario_id,
            input.current_time_index,
            HISTORY - 1
        )));
    }
    Ok(())
}

fn len(n: usize) -> u64 {
    n as u64
}

fn check_limits(input: &ScenarioInput) -> Result<()> {
    let scenario = format!("scenario {}", input.scenario_id);
    let tracks = &input.tracks;
    check(
        "MAX_TRACKS",
        MAX_TRACKS,
        "tracks",
        &scenario,
        len(tracks.len()),
    )?;
    for (i, t) in tracks.iter().enumerate() {
        check(
            "MAX_TRACK_STATES",
            MAX_TRACK_STATES,
            "states",
            format_args!("{scenario}: track id {} (index {i})", t.id),
            len(t.states.len()),
        )?;
    }
    let states = tracks.iter().map(|t| len(t.states.len())).sum();
    check(
        "MAX_SCENARIO_STATES",
        MAX_SCENARIO_STATES,
        "track states (all tracks)",
        &scenario,
        states,
    )?;
    check(
        "MAX_TRACKS_TO_PREDICT",
        MAX_TRACKS_TO_PREDICT,
        "tracks_to_predict",
        &scenario,
        len(input.tracks_to_predict.len()),
    )?;
    check(
        "MAX_OBJECTS_OF_INTEREST",
        MAX_OBJECTS_OF_INTEREST,
        "objects_of_interest",
        &scenario,
        len(input.objects_of_interest.len()),
    )?;

    check_map_limits(
        &MapParts::of_scenario(input),
        ("MAX_MAP_FEATURES", MAX_MAP_FEATURES),
        ("MAX_MAP_POINTS", MAX_MAP_POINTS),
    )?;
    check(
        "MAX_DYNAMIC_MAP_STATES",
        MAX_DYNAMIC_MAP_STATES,
        "traffic-signal steps",
        &scenario,
        len(input.traffic_signals.len()),
    )?;
    for (t, step) in input.traffic_signals.iter().enumerate() {
        check(
            "MAX_SIGNALS_PER_STEP",
            MAX_SIGNALS_PER_STEP,
            "signal lane states",
            format_args!("{scenario}: step {t}"),
            len(step.len()),
        )?;
    }
    Ok(())
}

/// The limits on a map's features, points and links, with the given (name, value) limits on
/// the feature and point counts (a scenario's or a session's HD map's).
pub(crate) fn check_map_limits(
    parts: &MapParts<'_>,
    features_limit: (&'static str, u64),
    points_limit: (&'static str, u64),
) -> Result<()> {
    let features = parts.lanes.len()
        + parts.road_lines.len()
        + parts.road_edges.len()
        + parts.crosswalks.len()
        + parts.stop_signs.len();
    check(
        features_limit.0,
        features_limit.1,
        "map features",
        &parts.name,
        len(features),
    )?;
    let polylines = parts
        .lanes
        .iter()
        .map(|l| ("lane", l.id, &l.polyline))
        .chain(
            parts
                .road_lines
                .iter()
                .map(|r| ("road line", r.id, &r.polyline)),
        )
        .chain(
            parts
                .road_edges
                .iter()
                .map(|r| ("road edge", r.id, &r.polyline)),
        )
        .chain(
            parts
                .crosswalks
                .iter()
                .map(|c| ("crosswalk", c.id, &c.polygon)),
        );
    let mut points = 0;
    for (kind, id, polyline) in polylines {
        check(
            "MAX_POLYLINE_POINTS",
            MAX_POLYLINE_POINTS,
            "points",
            format_args!("{}: {kind} {id}", parts.name),
            len(polyline.len()),
        )?;
        points += len(polyline.len());
    }
    check(
        points_limit.0,
        points_limit.1,
        "map points (all features)",
        &parts.name,
        points,
    )?;
    for lane in parts.lanes {
        let lists = [
            ("entry_lanes", lane.entry_lanes.len()),
            ("exit_lanes", lane.exit_lanes.len()),
            ("left_boundaries", lane.left_boundaries.len()),
            ("right_boundaries", lane.right_boundaries.len()),
            ("left_neighbors", lane.left_neighbors.len()),
            ("right_neighbors", lane.right_neighbors.len()),
        ];
        for (what, n) in lists {
            check(
                "MAX_LANE_LINKS",
                MAX_LANE_LINKS,
                what,
                format_args!("{}: lane {}", parts.name, lane.id),
                len(n),
            )?;
        }
    }
    for sign in parts.stop_signs {
        check(
            "MAX_LANE_LINKS",
            MAX_LANE_LINKS,
            "stop sign lanes",
            format_args!("{}: stop sign {}", parts.name, sign.id),
            len(sign.lanes.len()),
        )?;
    }
    Ok(())
}

/// Two tracks with one id make "the track with id X" (objects of interest, the output's track
/// ids) ambiguous: an error naming the id and both tracks.
fn check_unique_track_ids(input: &ScenarioInput) -> Result<()> {
    let mut seen: HashMap<i64, usize> = HashMap::with_capacity(input.tracks.len());
    for (i, track) in input.tracks.iter().enumerate() {
        if let Some(first) = seen.insert(track.id, i) {
            return Err(Error::Invalid(format!(
                "scenario {}: track id {} is used by two tracks (indices {first} and {i}); \
                 track ids must be unique",
                input.scenario_id, track.id
            )));
        }
    }
    Ok(())
}

impl ScenarioInput {
    /// Where the builder's rules for non-finite numbers apply (documented in
    /// [`crate::scene::input`]): one line per track with a non-finite state (treated as
    /// invalid) and per map feature or signal with a non-finite number (left out); also the
    /// crosswalks left out as degenerate (fewer than 3 vertices, or an outline over
    /// [`MAX_CROSSWALK_RING_POINTS`]). Empty for clean input.
    pub fn warnings(&self) -> Vec<String> {
        let id = &self.scenario_id;
        let mut out = Vec::new();
        for (i, track) in self.tracks.iter().enumerate() {
            let mut bad = track
                .states
                .iter()
                .enumerate()
                .filter(|(_, s)| !s.is_finite());
            if let Some((first, _)) = bad.next() {
                let n = 1 + bad.count();
                out.push(format!(
                    "scenario {id}: track id {} (index {i}): {n} of {} states have a non-finite \
                     value (the first at step {first}); they are treated as invalid",
                    track.id,
                    track.states.len()
                ));
            }
        }
        let left_out = |kind: &str, feature: i64| {
            format!(
                "scenario {id}: {kind} {feature} has a non-finite number; it is left out of \
                 the map"
            )
        };
        for lane in self.lanes.iter().filter(|l| !l.is_finite()) {
            out.push(left_out("lane", lane.id));
        }
        for line in self.road_lines.iter().filter(|r| !all_finite(&r.polyline)) {
            out.push(left_out("road line", line.id));
        }
        for edge in self.road_edges.iter().filter(|r| !all_finite(&r.polyline)) {
            out.push(left_out("road edge", edge.id));
        }
        for crosswalk in &self.crosswalks {
            if !all_finite(&crosswalk.polygon) {
                out.push(left_out("crosswalk", crosswalk.id));
            } else if crosswalk.polygon.len() < 3 {
                out.push(format!(
                    "scenario {id}: crosswalk {} has {} vertices, fewer than a polygon's 3; it \
                     is left out of the map",
                    crosswalk.id,
                    crosswalk.polygon.len()
                ));
            } else if crosswalk_too_large(&crosswalk.polygon) {
                out.push(format!(
                    "scenario {id}: crosswalk {} is degenerate: its densified outline would \
                     have over {MAX_CROSSWALK_RING_POINTS} points \
                     (jam::limits::MAX_CROSSWALK_RING_POINTS); it is left out of the map",
                    crosswalk.id
                ));
            }
        }
        for sign in self.stop_signs.iter().filter(|s| !s.position.is_finite()) {
            out.push(left_out("stop sign", sign.id));
        }
        for (t, step) in self.traffic_signals.iter().enumerate() {
            for signal in step.iter().filter(|s| !s.stop_point.is_finite()) {
                out.push(format!(
                    "scenario {id}: the signal state of lane {} at step {t} has a non-finite \
                     stop point; it is left out",
                    signal.lane
                ));
            }
        }
        out
    }
}
