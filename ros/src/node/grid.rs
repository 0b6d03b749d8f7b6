//! Stamps that jitter and drift, onto the session's 10 Hz grid.
//!
//! The session takes frames on a 10 Hz grid (within ±20 ms of a step). A node's stamps are
//! the tracker's: they jitter and drift. A frame on the current grid goes to the session as
//! it is, so on-grid input gives exactly the [`jam::session::Session`] path. A frame off the
//! grid **re-anchors** it: a new grid through the frame's stamp, and the last second of
//! frames resampled onto its steps (linear interpolation of each object between the two
//! frames around a step, the heading along the shorter arc; an object not in both is
//! unobserved at that step) before the frame itself is taken. The node never stalls.

use jam::scene::{Frame, Object, STEP_SECONDS, wrap_to_pi_f64};
use std::collections::VecDeque;

/// How far back the frames are kept for resampling (s): the model's 1.0 s window and the
/// largest gap interpolated over before it.
pub const RAW_HISTORY: f64 = 1.0 + MAX_INTERPOLATION_GAP;

/// Two frames more than this apart (s) are not interpolated between.
pub const MAX_INTERPOLATION_GAP: f64 = 0.35;

/// The step of `time` on the grid through `origin`, or `None` off it (the session's rule).
pub use jam::scene::grid_step;

/// The frames of the last [`RAW_HISTORY`] seconds, as taken (before resampling).
#[derive(Clone, Debug, Default)]
pub struct RawFrames {
    frames: VecDeque<Frame>,
}

impl RawFrames {
    /// Keeps `frame` (the latest), dropping the frames older than [`RAW_HISTORY`] before it.
    pub fn push(&mut self, frame: Frame) {
        let now = frame.time;
        self.frames.push_back(frame);
        while self
            .frames
            .front()
            .is_some_and(|f| now - f.time > RAW_HISTORY + 1e-9)
        {
            self.frames.pop_front();
        }
    }

    /// Forgets every frame.
    pub fn clear(&mut self) {
        self.frames.clear();
    }

    /// The frames on the grid whose last step is `now` (exclusive): the steps
    /// `now − 10·0.1, …, now − 0.1` that lie within the kept frames (the frame at `now`
    /// among them, so that the last steps interpolate towards it), each resampled from them
    /// (steps with no object left out).
    pub fn resampled_before(&self, now: f64) -> Vec<Frame> {
        let steps = jam::scene::HISTORY as i64 - 1;
        (1..=steps)
            .rev()
            .map(|k| now - k as f64 * STEP_SECONDS)
            .filter_map(|t| self.at(t))
            .filter(|f| !f.objects.is_empty())
            .collect()
    }

    /// The frame at time `t` from the kept frames: an object in the frames just before and
    /// just after `t` (at most [`MAX_INTERPOLATION_GAP`] apart) interpolated between them; a
    /// frame at `t` exactly (within 1 µs) taken as it is.
    fn at(&self, t: f64) -> Option<Frame> {
        let after = self.frames.iter().position(|f| f.time >= t - 1e-6)?;
        let b = &self.frames[after];
        if (b.time - t).abs() <= 1e-6 {
            return Some(Frame {
                time: t,
                ..b.clone()
            });
        }
        let a = &self.frames[after.checked_sub(1)?];
        if b.time - a.time > MAX_INTERPOLATION_GAP {
            return None;
        }
        let w = (t - a.time) / (b.time - a.time);
        let objects = a
            .objects
            .iter()
            .filter_map(|oa| {
                let ob = b.objects.iter().find(|o| o.id == oa.id)?;
                Some(interpolate(oa, ob, w))
            })
            .collect();
        // Signals: those of the nearer frame.
        let signals = if w < 0.5 { &a.signals } else { &b.signals };
        Some(Frame {
            time: t,
            objects,
            signals: signals.clone(),
        })
    }
}

/// `a` and `b` mixed at weight `w` of `b`: positions and velocities linearly, the heading
/// along the shorter arc, the box and type of the nearer.
pub(crate) fn interpolate(a: &Object, b: &Object, w: f64) -> Object {
    let lerp = |x: f64, y: f64| x + (y - x) * w;
    let lerp32 = |x: f32, y: f32| lerp(x as f64, y as f64) as f32;
    let dh = wrap_to_pi_f64(b.heading as f64 - a.heading as f64);
    let near = if w < 0.5 { a } else { b };
    Object {
        x: lerp(a.x, b.x),
        y: lerp(a.y, b.y),
        z: lerp(a.z, b.z),
        heading: wrap_to_pi_f64(a.heading as f64 + dh * w) as f32,
        vx: lerp32(a.vx, b.vx),
        vy: lerp32(a.vy, b.vy),
        ..*near
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(time: f64, objects: &[(i64, f64, f32)]) -> Frame {
        Frame {
            time,
            objects: objects
                .iter()
                .map(|&(id, x, heading)| Object {
                    id,
                    object_type: 1,
                    x,
                    heading,
                    vx: x as f32,
                    length: 4.0,
                    width: 2.0,
                    height: 1.5,
                    ..Object::default()
                })
                .collect(),
            signals: Vec::new(),
        }
    }

    #[test]
    fn the_grid_is_the_sessions() {
        assert_eq!(grid_step(10.0, 10.0), Some(0));
        assert_eq!(grid_step(10.0, 10.52), Some(5));
        assert_eq!(grid_step(10.0, 10.48), Some(5));
        assert_eq!(grid_step(10.0, 10.53), None);
        assert_eq!(grid_step(10.0, 9.9), Some(-1));
    }

    #[test]
    fn resampling_by_hand() {
        // Frames at 0.00, 0.13, 0.26 (a 130 ms period) resampled onto the grid ending at
        // 0.36: steps 0.06, 0.16 and 0.26 (0.26 exactly on a frame; -0.04 before the first).
        let mut raw = RawFrames::default();
        raw.push(frame(0.0, &[(1, 0.0, 3.0), (2, 5.0, 0.0)]));
        raw.push(frame(0.13, &[(1, 1.3, -3.0), (2, 6.0, 0.0)]));
        raw.push(frame(0.26, &[(1, 2.6, -3.0)]));
        let f = raw.resampled_before(0.36);
        let times: Vec<f64> = f.iter().map(|f| f.time).collect();
        assert_eq!(times.len(), 3, "{times:?}");
        assert!((times[0] - 0.06).abs() < 1e-12 && (times[2] - 0.26).abs() < 1e-12);
        // 0.06 lies 6/13 of the way from 0.00 to 0.13.
        let o1 = f[0].objects.iter().find(|o| o.id == 1).unwrap();
        assert!((o1.x - 0.6).abs() < 1e-9, "{}", o1.x);
        // Heading 3.0 → −3.0 goes the short way round through π: 3.0 + (2π − 6)·6/13.
        let expect = 3.0 + (2.0 * std::f64::consts::PI - 6.0) * 6.0 / 13.0;
        assert!((o1.heading as f64 - expect).abs() < 1e-6, "{}", o1.heading);
        let o2 = f[0].objects.iter().find(|o| o.id == 2).unwrap();
        assert!((o2.x - (5.0 + 6.0 / 13.0)).abs() < 1e-9);
        // At 0.16 object 2 is in 0.13 only: unobserved.
        assert!(f[1].objects.iter().all(|o| o.id == 1));
        // At 0.26 exactly: the frame as it was.
        assert_eq!(f[2].objects, raw.frames[2].objects);
    }

    #[test]
    fn the_last_step_interpolates_towards_the_frame_now() {
        // Frames at 0.26 and now = 0.39: step 0.29 lies 3/13 of the way.
        let mut raw = RawFrames::default();
        raw.push(frame(0.26, &[(1, 2.6, 0.0)]));
        raw.push(frame(0.39, &[(1, 3.9, 0.0)]));
        let f = raw.resampled_before(0.39);
        assert_eq!(f.len(), 1);
        assert!((f[0].time - 0.29).abs() < 1e-12);
        assert!((f[0].objects[0].x - 2.9).abs() < 1e-9);
    }

    #[test]
    fn no_interpolation_over_a_gap() {
        let mut raw = RawFrames::default();
        raw.push(frame(0.0, &[(1, 0.0, 0.0)]));
        raw.push(frame(0.5, &[(1, 5.0, 0.0)]));
        assert!(raw.resampled_before(0.55).is_empty());
    }

    #[test]
    fn old_frames_are_dropped() {
        let mut raw = RawFrames::default();
        for k in 0..30 {
            raw.push(frame(k as f64 * 0.1, &[(1, k as f64, 0.0)]));
        }
        assert_eq!(raw.frames.len(), 14, "1.35 s of 10 Hz frames");
    }
}
