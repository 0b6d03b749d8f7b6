//! How far one precision's predictions are from another's, pair by pair: whether the joint
//! modes come out in the same order, and how far apart each agent's top-mode endpoints are
//! (what `jam eval --compare-to` reports next to the metrics).

use crate::modes::JointModes;
use serde::Serialize;

/// The per-pair differences between two predictions of the same scenes, accumulated.
#[derive(Clone, Debug, Default)]
pub struct PredictionComparison {
    pairs: usize,
    same_ranking: usize,
    same_top: usize,
    /// Per agent of every pair: the distance (m) between the two top modes' last points.
    endpoint_m: Vec<f64>,
}

/// The summary of a [`PredictionComparison`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComparisonSummary {
    /// Pairs compared.
    pub pairs: usize,
    /// The share of pairs whose joint modes are in the same order (by network index).
    pub same_ranking: f64,
    /// The share of pairs whose most probable joint mode is the same.
    pub same_top_mode: f64,
    /// The top mode's endpoint distance (m) over every agent of every pair: median, 99th
    /// percentile (nearest rank) and maximum.
    pub endpoint_p50_m: f64,
    /// See [`ComparisonSummary::endpoint_p50_m`].
    pub endpoint_p99_m: f64,
    /// See [`ComparisonSummary::endpoint_p50_m`].
    pub endpoint_max_m: f64,
}

impl PredictionComparison {
    /// Adds one scene's two predictions: `reference` and `other`.
    pub fn add(&mut self, reference: &JointModes, other: &JointModes) {
        self.pairs += 1;
        let order = |m: &JointModes| m.modes.iter().map(|m| m.index).collect::<Vec<_>>();
        let (a, b) = (order(reference), order(other));
        self.same_ranking += usize::from(a == b);
        self.same_top += usize::from(a.first() == b.first());
        if let (Some(r), Some(o)) = (reference.modes.first(), other.modes.first()) {
            for (ra, oa) in r.agents.iter().zip(&o.agents) {
                if let (Some(p), Some(q)) = (ra.scene.last(), oa.scene.last()) {
                    let d = f64::from(p.x - q.x).hypot(f64::from(p.y - q.y));
                    self.endpoint_m.push(d);
                }
            }
        }
    }

    /// Pools another comparison into this one.
    pub fn merge(&mut self, other: PredictionComparison) {
        self.pairs += other.pairs;
        self.same_ranking += other.same_ranking;
        self.same_top += other.same_top;
        self.endpoint_m.extend(other.endpoint_m);
    }

    /// The shares and the endpoint distances' quantiles (NaN with nothing compared).
    pub fn summary(&self) -> ComparisonSummary {
        let mut d = self.endpoint_m.clone();
        d.sort_by(f64::total_cmp);
        let rank = |q: f64| -> f64 {
            match d.len() {
                0 => f64::NAN,
                n => d[((q * n as f64).ceil() as usize).clamp(1, n) - 1],
            }
        };
        let share = |k: usize| k as f64 / self.pairs as f64;
        ComparisonSummary {
            pairs: self.pairs,
            same_ranking: share(self.same_ranking),
            same_top_mode: share(self.same_top),
            endpoint_p50_m: rank(0.5),
            endpoint_p99_m: rank(0.99),
            endpoint_max_m: d.last().copied().unwrap_or(f64::NAN),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::{AgentTrajectory, JointMode, RawOutputs, TrajectoryPoint};

    fn modes(order: &[usize], end: f32) -> JointModes {
        let agent = |x: f32| AgentTrajectory {
            track_id: None,
            scene: vec![TrajectoryPoint {
                x,
                y: 0.0,
                std_x: 1.0,
                std_y: 1.0,
                heading: 0.0,
                speed: 0.0,
            }],
            global: None,
        };
        JointModes {
            name: None,
            scenario_id: None,
            pose: None,
            modes: order
                .iter()
                .map(|&index| JointMode {
                    index,
                    probability: 0.0,
                    agents: [agent(end), agent(2.0 * end)],
                })
                .collect(),
            marginals: [Vec::new(), Vec::new()],
            raw: RawOutputs::default(),
        }
    }

    /// Worked by hand: four pairs, one reordered below the top, one with another top mode;
    /// endpoint distances 0, 0, 0.1, 0.2, 0.3, 0.6, 1, 2 m.
    #[test]
    fn shares_and_endpoint_quantiles_by_hand() {
        let mut c = PredictionComparison::default();
        c.add(&modes(&[0, 1, 2], 0.0), &modes(&[0, 1, 2], 0.0));
        c.add(&modes(&[0, 1, 2], 1.0), &modes(&[0, 2, 1], 1.1));
        let mut other = PredictionComparison::default();
        other.add(&modes(&[2, 0, 1], 1.0), &modes(&[0, 2, 1], 1.3));
        other.add(&modes(&[1, 0, 2], 0.0), &modes(&[1, 0, 2], 1.0));
        c.merge(other);
        let s = c.summary();
        assert_eq!(s.pairs, 4);
        assert_eq!(s.same_ranking, 0.5);
        assert_eq!(s.same_top_mode, 0.75);
        assert!((s.endpoint_p50_m - 0.2).abs() < 1e-6, "{s:?}");
        assert!((s.endpoint_p99_m - 2.0).abs() < 1e-6, "{s:?}");
        assert!((s.endpoint_max_m - 2.0).abs() < 1e-6, "{s:?}");
    }
}
