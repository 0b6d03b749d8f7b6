//! Per-cycle latencies and counts, for the periodic report and the summary.

use super::{Cycle, PathSource};
use std::time::Duration;

/// Per-cycle latencies and fallback counts, for the periodic report and the summary.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    latencies_ms: Vec<f64>,
    network_paths: u64,
    fallback_paths: u64,
    warnings: u64,
    re_anchors: u64,
}

impl Stats {
    /// Records one cycle answered `latency` after its input arrived (receipt to publish).
    pub fn record(&mut self, cycle: &Cycle, latency: Duration) {
        self.latencies_ms.push(latency.as_secs_f64() * 1e3);
        for s in &cycle.sources {
            match s {
                PathSource::Network { .. } => self.network_paths += 1,
                PathSource::ConstantVelocity { .. } => self.fallback_paths += 1,
            }
        }
        self.warnings += cycle.warnings.len() as u64;
        self.re_anchors += cycle.re_anchored as u64;
    }

    /// Cycles recorded.
    pub fn cycles(&self) -> usize {
        self.latencies_ms.len()
    }

    /// One line: cycles, latency p50 / p99 / max (ms), objects predicted by the network and
    /// by constant velocity, warnings, stamps that re-anchored the grid.
    pub fn summary(&self) -> String {
        let mut v = self.latencies_ms.clone();
        v.sort_by(f64::total_cmp);
        let at = |p: f64| {
            if v.is_empty() {
                f64::NAN
            } else {
                v[((p / 100.0) * (v.len() - 1) as f64).round() as usize]
            }
        };
        format!(
            "{} cycles; latency p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms; objects: {} by the \
             network, {} by constant velocity; {} warnings; {} re-anchored stamps",
            v.len(),
            at(50.0),
            at(99.0),
            v.last().copied().unwrap_or(f64::NAN),
            self.network_paths,
            self.fallback_paths,
            self.warnings,
            self.re_anchors
        )
    }
}
