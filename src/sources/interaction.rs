//! INTERACTION-dataset track files (CSV) → [`Frame`]s, and frames → a [`ScenarioInput`] at a
//! chosen time.
//!
//! Two formats, told apart by their header (columns are found by name):
//! - `vehicle_tracks_*.csv`: `track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width`;
//! - `pedestrian_tracks_*.csv`: `track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy`.
//!
//! Mapping decisions:
//! - **Time**: `timestamp_ms / 1000` seconds; one frame per timestamp (all files merged).
//! - **Ids**: numeric track ids as they are; the pedestrian files' `P<n>` ids become `-n`, so
//!   they never collide with vehicle ids (a negative numeric id, `P0` or `P-n` would: errors).
//! - **Types**: `car`, `truck`, `bus`, `vehicle` → vehicle; `bicycle`, `cyclist` → cyclist;
//!   `pedestrian` and the dataset's combined `pedestrian/bicycle` → pedestrian (the dataset
//!   does not tell them apart, and the pedestrian lane search is the cautious choice); any
//!   other type is an error naming the line and the type. A track whose type changes from one
//!   row to another (between those classes) is an error.
//!
//! Every row has as many fields as the header (an error naming the line otherwise); every
//! number is finite (also as the `f32` the frame stores), `length` and `width` are not
//! negative; the frames are checked as the session checks them ([`Frame::check`]).
//! - **Heading** when the file has no `psi_rad`: the direction of the velocity,
//!   `atan2(vy, vx)`, while the speed is at least [`HEADING_MIN_SPEED`]; below it the heading
//!   seen last on the track is kept (before the first such row, the first heading the track
//!   gets; 0 for a track that never moves that fast).
//! - **Box** when the file has none: 0.8 m × 0.8 m for pedestrians, 1.8 m × 0.8 m for
//!   cyclists. Heights (INTERACTION has none): vehicles 1.5 m, others 1.75 m. z = 0.

use crate::error::{Error, Result};
use crate::limits::{INTERACTION_MAX_FILE_BYTES, INTERACTION_MAX_ROWS, check};
use crate::scene::HdMap;
use crate::scene::input::{ScenarioInput, Track, TrackState, object_type};
use crate::scene::{Frame, Object, STEP_SECONDS};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Speed (m/s) from which a heading is taken from the velocity.
pub const HEADING_MIN_SPEED: f64 = 0.2;

/// Steps of history (10 Hz) a scenario is built with: 11, the reference's.
const HISTORY: usize = crate::scene::HISTORY;

/// The WOMD object type of an INTERACTION `agent_type` (case and surrounding blanks aside),
/// `None` for a type the dataset does not use.
pub fn object_type_of(agent_type: &str) -> Option<i32> {
    match agent_type.trim().to_ascii_lowercase().as_str() {
        "car" | "truck" | "bus" | "vehicle" => Some(object_type::VEHICLE),
        "bicycle" | "cyclist" => Some(object_type::CYCLIST),
        "pedestrian" | "pedestrian/bicycle" => Some(object_type::PEDESTRIAN),
        _ => None,
    }
}

/// A track id: a non-negative integer, or `P<n>` (pedestrian files, n ≥ 1) → `-n`; `None`
/// for anything else (a negative id or `P0` would collide with the other kind's ids).
fn track_id(text: &str) -> Option<i64> {
    let t = text.trim();
    match t.strip_prefix('P').or_else(|| t.strip_prefix('p')) {
        Some(n) => n
            .parse::<i64>()
            .ok()
            .filter(|&n| n >= 1)
            .and_then(i64::checked_neg),
        None => t.parse().ok().filter(|&n: &i64| n >= 0),
    }
}

/// One row, in file order.
struct Row {
    id: i64,
    time_ms: i64,
    object: Object,
    heading_known: bool,
}

/// Reads one track file into rows (`name` names it in errors).
fn parse(text: &str, name: &str) -> Result<Vec<Row>> {
    let mut lines = text.lines();
    let header = Header::read(lines.next(), name)?;
    let mut rows = Vec::new();
    let mut classes: HashMap<i64, (i32, usize)> = HashMap::new();
    for (i, text) in lines.enumerate() {
        if text.trim().is_empty() {
            continue;
        }
        check(
            "INTERACTION_MAX_ROWS",
            INTERACTION_MAX_ROWS,
            "rows",
            name,
            rows.len() as u64 + 1,
        )?;
        let line = Line::split(text, i + 2, &header, name)?;
        rows.push(line.row(&mut classes)?);
    }
    Ok(rows)
}

/// A track file's header: its column names and where the columns jam reads are.
struct Header<'t> {
    names: Vec<&'t str>,
    id: usize,
    timestamp: usize,
    agent_type: usize,
    x: usize,
    y: usize,
    vx: usize,
    vy: usize,
    psi: Option<usize>,
    length: Option<usize>,
    width: Option<usize>,
}

impl<'t> Header<'t> {
    /// The header line: every name once, the required columns present.
    fn read(line: Option<&'t str>, name: &str) -> Result<Self> {
        let names: Vec<&str> = line
            .ok_or_else(|| Error::format(name, "empty file (no header)"))?
            .split(',')
            .map(str::trim)
            .collect();
        if let Some((i, h)) = names
            .iter()
            .enumerate()
            .find(|&(i, h)| names[..i].contains(h))
        {
            return Err(Error::format(
                name,
                format!("header: column `{h}` appears twice (column {})", i + 1),
            ));
        }
        let col = |key: &str| names.iter().position(|h| *h == key);
        let need = |key: &str| {
            col(key).ok_or_else(|| Error::format(name, format!("header has no `{key}` column")))
        };
        Ok(Header {
            id: need("track_id")?,
            timestamp: need("timestamp_ms")?,
            agent_type: need("agent_type")?,
            x: need("x")?,
            y: need("y")?,
            vx: need("vx")?,
            vy: need("vy")?,
            psi: col("psi_rad"),
            length: col("length"),
            width: col("width"),
            names,
        })
    }
}

/// One data line, split into as many fields as the header has.
struct Line<'a> {
    fields: Vec<&'a str>,
    number: usize,
    header: &'a Header<'a>,
    name: &'a str,
}

impl<'a> Line<'a> {
    fn split(text: &'a str, number: usize, header: &'a Header<'a>, name: &'a str) -> Result<Self> {
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        let expected = header.names.len();
        if fields.len() != expected {
            let how = if fields.len() < expected {
                "too few columns"
            } else {
                "too many columns"
            };
            return Err(Error::format(
                name,
                format!(
                    "line {number}: {how}: {} fields, the header has {expected}",
                    fields.len()
                ),
            ));
        }
        Ok(Line {
            fields,
            number,
            header,
            name,
        })
    }

    fn error(&self, what: String) -> Error {
        Error::format(self.name, format!("line {}: {what}", self.number))
    }

    /// Column `c` as a finite number.
    fn number(&self, c: usize) -> Result<f64> {
        let f = self.fields[c];
        f.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                self.error(format!(
                    "`{f}` in column `{}` is not a finite number",
                    self.header.names[c]
                ))
            })
    }

    /// Column `c` as a number that stays finite as the `f32` the frame keeps.
    fn small(&self, c: usize) -> Result<f64> {
        let v = self.number(c)?;
        if (v as f32).is_finite() {
            Ok(v)
        } else {
            Err(self.error(format!(
                "`{}` in column `{}` is too large",
                self.fields[c], self.header.names[c]
            )))
        }
    }

    fn optional(&self, c: Option<usize>) -> Result<Option<f64>> {
        c.map(|c| self.small(c)).transpose()
    }

    /// The track id, and the timestamp as whole milliseconds.
    fn id_and_time(&self) -> Result<(i64, i64)> {
        let h = self.header;
        let id = track_id(self.fields[h.id]).ok_or_else(|| {
            self.error(format!(
                "track id `{}` is not an integer ≥ 0 or P<n> with n ≥ 1",
                self.fields[h.id]
            ))
        })?;
        let ts = self.number(h.timestamp)?;
        if ts.fract() != 0.0 || ts.abs() > 1e15 {
            return Err(self.error(format!("timestamp_ms `{ts}` is not a whole number of ms")));
        }
        Ok((id, ts as i64))
    }

    /// The track's WOMD type, the same on every line of the track (`classes`: each track's
    /// type and the line it was first seen on).
    fn class(&self, id: i64, classes: &mut HashMap<i64, (i32, usize)>) -> Result<i32> {
        let agent_type = self.fields[self.header.agent_type];
        let kind = object_type_of(agent_type).ok_or_else(|| {
            self.error(format!(
                "track {id}: unknown agent_type `{agent_type}` (car, truck, bus, vehicle, \
                 bicycle, cyclist, pedestrian, pedestrian/bicycle)"
            ))
        })?;
        match classes.get(&id) {
            Some(&(first, first_line)) if first != kind => Err(self.error(format!(
                "track {id}: agent_type `{agent_type}` is another class than the track's on \
                 line {first_line}"
            ))),
            Some(_) => Ok(kind),
            None => {
                classes.insert(id, (kind, self.number));
                Ok(kind)
            }
        }
    }

    /// The line as a row of its track.
    fn row(&self, classes: &mut HashMap<i64, (i32, usize)>) -> Result<Row> {
        let h = self.header;
        let (id, time_ms) = self.id_and_time()?;
        let kind = self.class(id, classes)?;
        let (vx, vy) = (self.small(h.vx)?, self.small(h.vy)?);
        let psi = self.optional(h.psi)?;
        let (default_len, default_wid) = match kind {
            object_type::PEDESTRIAN => (0.8, 0.8),
            object_type::CYCLIST => (1.8, 0.8),
            _ => (4.5, 1.8),
        };
        let length = self.optional(h.length)?.unwrap_or(default_len);
        let width = self.optional(h.width)?.unwrap_or(default_wid);
        if length < 0.0 || width < 0.0 {
            return Err(self.error(format!(
                "track {id}: a negative box ({length} m × {width} m, length × width)"
            )));
        }
        let (heading, heading_known) = match psi {
            Some(p) => (p, true),
            None if vx.hypot(vy) >= HEADING_MIN_SPEED => (vy.atan2(vx), true),
            None => (0.0, false),
        };
        Ok(Row {
            id,
            time_ms,
            heading_known,
            object: Object {
                id,
                object_type: kind,
                x: self.number(h.x)?,
                y: self.number(h.y)?,
                z: 0.0,
                heading: heading as f32,
                vx: vx as f32,
                vy: vy as f32,
                length: length as f32,
                width: width as f32,
                height: if kind == object_type::VEHICLE {
                    1.5
                } else {
                    1.75
                },
            },
        })
    }
}

/// Fills the headings a row could not take from its velocity (see the module docs).
fn fill_headings(rows: &mut [Row]) {
    let mut by_track: HashMap<i64, Vec<usize>> = HashMap::new();
    for (i, r) in rows.iter().enumerate() {
        by_track.entry(r.id).or_default().push(i);
    }
    for mut idx in by_track.into_values() {
        idx.sort_by_key(|&i| rows[i].time_ms);
        let first = idx
            .iter()
            .find(|&&i| rows[i].heading_known)
            .map(|&i| rows[i].object.heading)
            .unwrap_or(0.0);
        let mut last = first;
        for i in idx {
            if rows[i].heading_known {
                last = rows[i].object.heading;
            } else {
                rows[i].object.heading = last;
            }
        }
    }
}

/// Reads INTERACTION track files (vehicle and/or pedestrian format) into frames sorted by
/// time, one per timestamp. A track id seen twice at one timestamp is an error.
pub fn read_tracks<P: AsRef<Path>>(paths: &[P]) -> Result<Vec<Frame>> {
    let mut frames: BTreeMap<i64, Vec<Object>> = BTreeMap::new();
    for path in paths {
        let path = path.as_ref();
        let name = path.display().to_string();
        let len = std::fs::metadata(path)
            .map_err(|e| Error::io(path, e))?
            .len();
        check(
            "INTERACTION_MAX_FILE_BYTES",
            INTERACTION_MAX_FILE_BYTES,
            "file size",
            &name,
            len,
        )?;
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let text = std::str::from_utf8(&bytes)
            .map_err(|e| Error::format(path, format!("not UTF-8: {e}")))?;
        add_rows(&mut frames, text, &name)?;
    }
    finish(frames, "INTERACTION tracks")
}

/// Reads one track file's text (as [`read_tracks`] does for a file).
pub fn parse_tracks(text: &str, name: &str) -> Result<Vec<Frame>> {
    check(
        "INTERACTION_MAX_FILE_BYTES",
        INTERACTION_MAX_FILE_BYTES,
        "file size",
        name,
        text.len() as u64,
    )?;
    let mut frames = BTreeMap::new();
    add_rows(&mut frames, text, name)?;
    finish(frames, name)
}

fn add_rows(frames: &mut BTreeMap<i64, Vec<Object>>, text: &str, name: &str) -> Result<()> {
    let mut rows = parse(text, name)?;
    fill_headings(&mut rows);
    for r in rows {
        frames.entry(r.time_ms).or_default().push(r.object);
    }
    Ok(())
}

/// The frames, one per timestamp, each checked as the session checks frames (`name` names the
/// input in errors).
fn finish(frames: BTreeMap<i64, Vec<Object>>, name: &str) -> Result<Vec<Frame>> {
    let mut out = Vec::with_capacity(frames.len());
    for (ms, objects) in frames {
        let mut seen = std::collections::HashSet::new();
        if let Some(o) = objects.iter().find(|o| !seen.insert(o.id)) {
            return Err(Error::Invalid(format!(
                "{name}: track {} appears twice at timestamp {ms} ms",
                o.id
            )));
        }
        let frame = Frame {
            time: ms as f64 / 1000.0,
            objects,
            signals: Vec::new(),
        };
        frame.check(name)?;
        out.push(frame);
    }
    Ok(out)
}

/// A scenario at time `at` (s): `map`, the 11 steps of history at 10 Hz ending at `at`
/// (current_time_index 10), one track per object seen in them (in order of first
/// appearance), a step valid where a frame lies within 50 ms of it and holds the object, the
/// signals of the current step's frame, and as `tracks_to_predict` the tracks with a valid
/// current state. No future: ground truth is all invalid.
pub fn scenario_at(map: &HdMap, frames: &[Frame], at: f64, id: &str) -> Result<ScenarioInput> {
    if !at.is_finite() {
        return Err(Error::Invalid(format!("time {at} is not finite")));
    }
    let step_frames: Vec<Option<&Frame>> = (0..HISTORY)
        .map(|k| {
            let t = at - (HISTORY - 1 - k) as f64 * STEP_SECONDS;
            // Frames are sorted by time: binary search, then the nearer neighbour.
            let i = frames.partition_point(|f| f.time < t);
            [i.checked_sub(1), Some(i)]
                .into_iter()
                .flatten()
                .filter_map(|j| frames.get(j))
                .filter(|f| (f.time - t).abs() < 0.05)
                .min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs()))
        })
        .collect();
    let mut tracks: Vec<Track> = Vec::new();
    let mut index: HashMap<i64, usize> = HashMap::new();
    for (k, frame) in step_frames.iter().enumerate() {
        let Some(frame) = frame else { continue };
        for o in &frame.objects {
            let i = *index.entry(o.id).or_insert_with(|| {
                tracks.push(Track {
                    id: o.id,
                    object_type: o.object_type,
                    states: vec![TrackState::default(); HISTORY],
                });
                tracks.len() - 1
            });
            tracks[i].states[k] = o.state();
        }
    }
    let tracks_to_predict = (0..tracks.len())
        .filter(|&i| tracks[i].states[HISTORY - 1].valid)
        .collect();
    let mut signals = vec![Vec::new(); HISTORY];
    if let Some(f) = step_frames[HISTORY - 1] {
        signals[HISTORY - 1] = f.signals.clone();
    }
    let mut scenario = map.clone().into_scenario(id);
    scenario.tracks = tracks;
    scenario.tracks_to_predict = tracks_to_predict;
    scenario.traffic_signals = signals;
    Ok(scenario)
}

/// The pairs `jam predict --lanelet2` predicts in a scenario from [`scenario_at`]: every
/// track whose 11 steps up to the current one are valid, in track order, as agent 0 with its nearest other
/// such track (at the current step) as agent 1; a pair already taken the other way round is
/// not repeated.
pub fn full_history_pairs(scenario: &ScenarioInput) -> Vec<[usize; 2]> {
    let current = scenario.current_time_index;
    let full: Vec<usize> = (0..scenario.tracks.len())
        .filter(|&i| {
            let states = &scenario.tracks[i].states;
            states.len() > current
                && current + 1 >= HISTORY
                && states[current + 1 - HISTORY..=current]
                    .iter()
                    .all(|s| s.valid)
        })
        .collect();
    let now = |i: usize| scenario.tracks[i].states[current];
    let agents: Vec<(usize, [f64; 2])> = full.iter().map(|&i| (i, [now(i).x, now(i).y])).collect();
    nearest_pairs(&agents)
        .into_iter()
        .map(|(a, b)| [a, b])
        .collect()
}

/// The rule of [`full_history_pairs`] on `agents` (key, position now); it lives with the
/// scene's other pair rules.
pub use crate::scene::nearest_pairs;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vehicle_and_pedestrian_files() {
        let veh = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n\
                   1,1,100,car,1,2.5,10,0,0.1,4,1.8\n1,2,200,truck,2,2.5,10,0,0.2,4,1.8\n";
        let f = parse_tracks(veh, "v").unwrap();
        assert_eq!(f.len(), 2);
        assert!((f[1].time - 0.2).abs() < 1e-12);
        let o = f[0].objects[0];
        assert_eq!((o.id, o.object_type, o.length, o.width), (1, 1, 4.0, 1.8));
        assert!((o.heading - 0.1).abs() < 1e-7);
        let ped = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy\n\
                   P3,1,100,pedestrian/bicycle,0,0,0.0,0.1\n\
                   P3,2,200,pedestrian/bicycle,0,0,0,1\n\
                   P3,3,300,pedestrian/bicycle,0,0,0.05,0\n\
                   P3,4,400,pedestrian/bicycle,0,0,-1,0\n";
        let f = parse_tracks(ped, "p").unwrap();
        let h: Vec<f32> = f.iter().map(|fr| fr.objects[0].heading).collect();
        let half_pi = std::f32::consts::FRAC_PI_2;
        // Too slow at 100 ms: the first heading the track gets (north); kept at 300 ms.
        assert_eq!(h, vec![half_pi, half_pi, half_pi, std::f32::consts::PI]);
        assert_eq!(f[0].objects[0].id, -3);
        assert_eq!(f[0].objects[0].object_type, object_type::PEDESTRIAN);
    }

    #[test]
    fn bad_rows_are_named_errors() {
        let head = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy\n";
        for (body, what) in [
            ("1,1,100,car,nan,0,0,0\n", "not a finite number"),
            ("1,1,100,car,0\n", "too few columns"),
            ("x,1,100,car,0,0,0,0\n", "track id"),
            ("1,1,100.5,car,0,0,0,0\n", "whole number"),
            ("1,1,100,car,0,0,0,0\n1,1,100,car,0,0,0,0\n", "twice"),
        ] {
            let err = parse_tracks(&format!("{head}{body}"), "bad").unwrap_err();
            assert!(err.to_string().contains(what), "{body}: {err}");
        }
        assert!(
            parse_tracks("a,b\n", "h")
                .unwrap_err()
                .to_string()
                .contains("track_id")
        );
        assert!(parse_tracks("", "e").is_err());
    }

    #[test]
    fn scenario_steps_and_pairs() {
        let mut text = String::from("track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy\n");
        for k in 1..=20 {
            text += &format!("1,{k},{},car,{k},0,10,0\n", k * 100);
            if k >= 5 {
                text += &format!("2,{k},{},car,{k},5,10,0\n", k * 100);
            }
            if k >= 15 {
                text += &format!("3,{k},{},car,{k},9,10,0\n", k * 100);
            }
        }
        let frames = parse_tracks(&text, "t").unwrap();
        let s = scenario_at(&HdMap::default(), &frames, 1.5, "s").unwrap();
        // Steps 0.5 s … 1.5 s: tracks 1 and 2 in all 11; track 3 only at 1.5 s.
        assert_eq!(s.current_time_index, 10);
        assert_eq!(s.tracks.len(), 3);
        assert!(s.tracks[0].states.iter().all(|st| st.valid));
        assert_eq!(s.tracks[0].states[0].x, 5.0);
        assert_eq!(s.tracks[2].states.iter().filter(|st| st.valid).count(), 1);
        assert_eq!(s.tracks_to_predict, vec![0, 1, 2]);
        assert_eq!(full_history_pairs(&s), vec![[0, 1]]);
        // Tracks shorter than the current step are not paired (and do not panic).
        let mut short = s.clone();
        short.tracks[1].states.truncate(5);
        assert!(full_history_pairs(&short).is_empty());
    }
}
