//! What a tracker hands over every cycle: a [`Frame`] of [`Object`]s and signal states.

use crate::error::{Error, Result};
use crate::limits::{MAX_FRAME_OBJECTS, MAX_FRAME_SIGNALS, check};
use crate::scene::STEP_SECONDS;
use crate::scene::input::{TrackState, TrafficSignal};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;

/// How far (s) a frame's time may lie from its step on the 10 Hz grid
/// ([`STEP_SECONDS`](crate::scene::STEP_SECONDS)): ±20 ms.
pub const GRID_TOLERANCE: f64 = 0.02;

/// One tracked object as the tracker sees it now, in the map's frame.
///
/// The precision is WOMD's: positions `f64`, the rest `f32`, so that a replayed WOMD scenario
/// gives the same numbers as the batch path.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Object {
    /// Track id, stable across frames.
    pub id: i64,
    /// WOMD object type (`jam::scene::input::object_type`): 0 unset, 1 vehicle,
    /// 2 pedestrian, 3 cyclist, 4 other.
    pub object_type: i32,
    /// Box centre x (m).
    pub x: f64,
    /// Box centre y (m).
    pub y: f64,
    /// Box centre z (m).
    pub z: f64,
    /// Heading (rad, from +x).
    pub heading: f32,
    /// Velocity x (m/s).
    pub vx: f32,
    /// Velocity y (m/s).
    pub vy: f32,
    /// Box length (m).
    pub length: f32,
    /// Box width (m).
    pub width: f32,
    /// Box height (m).
    pub height: f32,
}

impl Object {
    /// The observation as an (observed) track state.
    pub fn state(&self) -> TrackState {
        TrackState {
            x: self.x,
            y: self.y,
            z: self.z,
            heading: self.heading,
            vx: self.vx,
            vy: self.vy,
            length: self.length,
            width: self.width,
            height: self.height,
            valid: true,
        }
    }

    /// Track `id` of `object_type` in state `s` (its validity aside).
    pub fn from_state(id: i64, object_type: i32, s: &TrackState) -> Object {
        Object {
            id,
            object_type,
            x: s.x,
            y: s.y,
            z: s.z,
            heading: s.heading,
            vx: s.vx,
            vy: s.vy,
            length: s.length,
            width: s.width,
            height: s.height,
        }
    }
}

/// Everything observed at one instant.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Time of the observation (s, any epoch; strictly increasing across frames).
    pub time: f64,
    /// The objects seen now (each id once).
    pub objects: Vec<Object>,
    /// The traffic-signal states now (lane, state, stop point), as WOMD gives them per step.
    pub signals: Vec<TrafficSignal>,
}

/// The step of a frame at `time` on the 10 Hz grid starting at `origin`, or `None` when the
/// time lies more than [`GRID_TOLERANCE`] from every step (or is not finite).
pub fn grid_step(origin: f64, time: f64) -> Option<i64> {
    let steps = (time - origin) / STEP_SECONDS;
    let k = steps.round();
    if !k.is_finite() || k.abs() > (1u64 << 52) as f64 {
        return None;
    }
    ((time - (origin + k * STEP_SECONDS)).abs() <= GRID_TOLERANCE + 1e-9).then_some(k as i64)
}

impl Frame {
    /// Checks a frame's contents (nothing of the session is read or changed): at most
    /// [`MAX_FRAME_OBJECTS`] objects and [`MAX_FRAME_SIGNALS`] signal states, each track id
    /// once, object types 0..=4 ([`Error::Category`]), finite numbers ([`Error::NonFinite`]),
    /// box sizes not negative ([`Error::Invalid`] naming the object index, track id and
    /// field; 0 is allowed, a tracker's "unknown"), signal states 0..=8 and finite stop
    /// points. `name` starts every message.
    pub fn check(&self, name: &str) -> Result<()> {
        let what = format!("{name}: frame at {} s", self.time);
        check(
            "MAX_FRAME_OBJECTS",
            MAX_FRAME_OBJECTS,
            "objects",
            &what,
            self.objects.len() as u64,
        )?;
        check(
            "MAX_FRAME_SIGNALS",
            MAX_FRAME_SIGNALS,
            "signal states",
            &what,
            self.signals.len() as u64,
        )?;
        let mut ids = HashSet::with_capacity(self.objects.len());
        for (i, o) in self.objects.iter().enumerate() {
            if !ids.insert(o.id) {
                return Err(Error::Invalid(format!(
                    "{what}: track id {} appears twice (object {i})",
                    o.id
                )));
            }
            if !(0..=4).contains(&o.object_type) {
                return Err(Error::Category {
                    what: format!("{what}: object {i} (track id {}) type", o.id),
                    index: vec![i],
                    value: o.object_type as f32,
                    limit: 5,
                });
            }
            let values = [
                ("x", o.x as f32, o.x.is_finite()),
                ("y", o.y as f32, o.y.is_finite()),
                ("z", o.z as f32, o.z.is_finite()),
                ("heading", o.heading, o.heading.is_finite()),
                ("vx", o.vx, o.vx.is_finite()),
                ("vy", o.vy, o.vy.is_finite()),
                ("length", o.length, o.length.is_finite()),
                ("width", o.width, o.width.is_finite()),
                ("height", o.height, o.height.is_finite()),
            ];
            if let Some((field, value, _)) = values.iter().find(|v| !v.2) {
                return Err(Error::NonFinite {
                    what: format!("{what}: object {i} (track id {}) {field}", o.id),
                    index: vec![i],
                    value: *value,
                });
            }
            let sizes = [
                ("length", o.length),
                ("width", o.width),
                ("height", o.height),
            ];
            if let Some((field, value)) = sizes.iter().find(|(_, v)| *v < 0.0) {
                return Err(Error::Invalid(format!(
                    "{what}: object {i} (track id {}) {field} is {value}: a box size cannot be \
                     negative",
                    o.id
                )));
            }
        }
        for (i, s) in self.signals.iter().enumerate() {
            if !(0..=8).contains(&s.state) {
                return Err(Error::Category {
                    what: format!("{what}: signal {i} (lane {}) state", s.lane),
                    index: vec![i],
                    value: s.state as f32,
                    limit: 9,
                });
            }
            let p = &s.stop_point;
            if let Some(v) = [p.x, p.y, p.z].into_iter().find(|v| !v.is_finite()) {
                return Err(Error::NonFinite {
                    what: format!("{what}: signal {i} (lane {}) stop point", s.lane),
                    index: vec![i],
                    value: v as f32,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_steps_within_the_tolerance() {
        assert_eq!(grid_step(5.0, 5.0), Some(0));
        assert_eq!(grid_step(5.0, 5.1), Some(1));
        assert_eq!(grid_step(5.0, 5.119), Some(1));
        assert_eq!(grid_step(5.0, 5.081), Some(1));
        assert_eq!(grid_step(5.0, 5.13), None);
        assert_eq!(grid_step(5.0, 5.05), None);
        assert_eq!(grid_step(0.0, 1000.02), Some(10_000));
        assert_eq!(grid_step(0.0, f64::NAN), None);
    }
}
