//! The ego from its odometry: Autoware's tracker does not report the ego, so the node adds it
//! to every frame from `/localization/kinematic_state`, at the frame's stamp.

use super::grid::{MAX_INTERPOLATION_GAP, interpolate};
use jam::session::Object;
use std::collections::VecDeque;

/// Odometry kept (s before the newest sample).
const KEPT: f64 = 2.0;

/// How far past its newest sample the ego is extrapolated at constant velocity (s).
pub const MAX_EXTRAPOLATION: f64 = 0.2;

/// The ego's recent states.
#[derive(Clone, Debug, Default)]
pub struct EgoTrack {
    samples: VecDeque<(f64, Object)>,
}

impl EgoTrack {
    /// Keeps the ego state `object` at `time`; a sample not after the newest replaces the
    /// samples from its time on (the localisation restarted or was replayed).
    pub fn push(&mut self, time: f64, object: Object) {
        while self.samples.back().is_some_and(|(t, _)| *t >= time) {
            self.samples.pop_back();
        }
        self.samples.push_back((time, object));
        while self.samples.front().is_some_and(|(t, _)| time - *t > KEPT) {
            self.samples.pop_front();
        }
    }

    /// Whether any sample is held.
    pub fn has_samples(&self) -> bool {
        !self.samples.is_empty()
    }

    /// The ego at `time`: a sample at `time` (within 1 µs) as it is; between two samples at
    /// most [`MAX_INTERPOLATION_GAP`] apart, interpolated; up to [`MAX_EXTRAPOLATION`] past
    /// the newest, moved on at its velocity; otherwise `None`.
    pub fn at(&self, time: f64) -> Option<Object> {
        let after = self.samples.iter().position(|(t, _)| *t >= time - 1e-6);
        match after {
            Some(i) => {
                let (tb, b) = &self.samples[i];
                if (tb - time).abs() <= 1e-6 {
                    return Some(*b);
                }
                let (ta, a) = &self.samples[i.checked_sub(1)?];
                (tb - ta <= MAX_INTERPOLATION_GAP)
                    .then(|| interpolate(a, b, (time - ta) / (tb - ta)))
            }
            None => {
                let (t, s) = self.samples.back()?;
                let dt = time - t;
                (dt <= MAX_EXTRAPOLATION).then_some(Object {
                    x: s.x + s.vx as f64 * dt,
                    y: s.y + s.vy as f64 * dt,
                    ..*s
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64, vx: f32) -> Object {
        Object {
            x,
            vx,
            ..Object::default()
        }
    }

    #[test]
    fn exact_interpolated_extrapolated_or_none() {
        let mut ego = EgoTrack::default();
        ego.push(1.0, at(10.0, 10.0));
        ego.push(1.02, at(10.2, 10.0));
        assert_eq!(ego.at(1.0).unwrap().x, 10.0);
        assert!((ego.at(1.01).unwrap().x - 10.1).abs() < 1e-9);
        // 0.1 s past the newest sample at 10 m/s: 1 m on.
        assert!((ego.at(1.12).unwrap().x - 11.2).abs() < 1e-6);
        assert!(ego.at(1.3).is_none(), "0.28 s past the newest sample");
        assert!(ego.at(0.9).is_none(), "before the oldest sample");
        // A sample back in time replaces the newer ones.
        ego.push(1.01, at(0.0, 0.0));
        assert_eq!(ego.at(1.01).unwrap().x, 0.0);
        assert_eq!(ego.samples.len(), 2);
    }
}
