//! Which agents interact with the ego: the rule of [`crate::session::Session::predict_around`].

use crate::scene::closest_approach;
use crate::scene::input::TrackState;
use serde::{Deserialize, Serialize};

/// How [`crate::session::Session::predict_around`] picks the ego's partners.
///
/// The rule, deterministic: every other agent of a type the model predicts (vehicle,
/// pedestrian, cyclist: a pair's agents must be one of these, as WOMD's are) observed at the
/// current step within `max_distance` of the ego is a candidate. Each is ranked by its **closest approach** to
/// the ego over the next `horizon` seconds if both kept their current velocities (the
/// distance `|p + v·t*|` of relative position p and relative velocity v, at
/// `t* = clamp(−p·v / |v|², 0, horizon)`): distance now and closing speed in one number, the
/// quantity that makes two agents interact within the model's horizon. Ties go to the nearer
/// agent now, then the lower track id. The first `k` are paired with the ego as agent 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AroundPolicy {
    /// Partners to pick (pairs to predict).
    pub k: usize,
    /// Only agents within this distance (m) of the ego now are considered.
    pub max_distance: f64,
    /// Look-ahead of the closest-approach ranking (s).
    pub horizon: f64,
}

impl Default for AroundPolicy {
    /// k = 4 partners within 60 m, ranked over the model's 8 s horizon.
    fn default() -> Self {
        AroundPolicy {
            k: 4,
            max_distance: 60.0,
            horizon: 8.0,
        }
    }
}

/// The ranked partners of `ego` among `others` (id, state now): the ids, best first.
pub(crate) fn rank(
    ego: &TrackState,
    others: impl IntoIterator<Item = (i64, TrackState)>,
    policy: &AroundPolicy,
) -> Vec<i64> {
    let mut ranked: Vec<(f64, f64, i64)> = others
        .into_iter()
        .filter(|(_, s)| s.valid)
        .filter_map(|(id, s)| {
            let now = (s.x - ego.x).hypot(s.y - ego.y);
            (now <= policy.max_distance)
                .then(|| (closest_approach(ego, &s, policy.horizon), now, id))
        })
        .collect();
    ranked.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(a.2.cmp(&b.2))
    });
    ranked.into_iter().take(policy.k).map(|r| r.2).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64, y: f64, vx: f32, vy: f32) -> TrackState {
        TrackState {
            x,
            y,
            vx,
            vy,
            valid: true,
            ..TrackState::default()
        }
    }

    #[test]
    fn closest_approach_by_hand() {
        let ego = at(0.0, 0.0, 10.0, 0.0);
        // Head-on at 40 m, closing at 20 m/s, 3 m to the side: passes at 3 m after 2 s.
        assert!((closest_approach(&ego, &at(40.0, 3.0, -10.0, 0.0), 8.0) - 3.0).abs() < 1e-12);
        // Moving away: the closest approach is now (5 m).
        assert!((closest_approach(&ego, &at(-5.0, 0.0, -1.0, 0.0), 8.0) - 5.0).abs() < 1e-12);
        // Same velocity: the gap stays (hypot(3, 4) = 5).
        assert!((closest_approach(&ego, &at(3.0, 4.0, 10.0, 0.0), 8.0) - 5.0).abs() < 1e-12);
        // Closing, but the meeting is beyond the horizon: at t = 8 s, 100 − 8·10 = 20 m.
        assert!((closest_approach(&ego, &at(100.0, 0.0, 0.0, 0.0), 8.0) - 20.0).abs() < 1e-9);
    }

    #[test]
    fn ranking_is_by_closest_approach_then_distance_then_id() {
        let ego = at(0.0, 0.0, 10.0, 0.0);
        let others = vec![
            (1, at(20.0, 0.0, 10.0, 0.0)),  // stays 20 m ahead
            (2, at(40.0, 3.0, -10.0, 0.0)), // passes at 3 m
            (3, at(0.0, 20.0, 10.0, 0.0)),  // stays 20 m aside: ties 1, same distance
            (4, at(15.0, 0.0, 10.0, 0.0)),  // stays 15 m ahead
            (5, at(80.0, 0.0, -10.0, 0.0)), // beyond max_distance now
            (6, TrackState::default()),     // not observed now
        ];
        let policy = AroundPolicy {
            k: 4,
            max_distance: 60.0,
            horizon: 8.0,
        };
        assert_eq!(rank(&ego, others, &policy), vec![2, 4, 1, 3]);
    }
}
