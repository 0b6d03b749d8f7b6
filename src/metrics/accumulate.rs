//! Statistics pooled over scenarios (and shards) before the metrics are computed.
//!
//! Every statistic is kept so that the result does not depend on the order scenarios are added
//! or shards merged: counts are integers, sums of errors are exact ([`ExactSum`]), and AP
//! samples are sorted into a unique order before use.
//!
//! The state serialises ([`MetricsAccumulator::to_json`], or serde) so that shards scored in
//! other processes can be sent and merged; the round trip is exact.

use super::ap::ApStats;
use super::config::MotionMetricsConfig;
use super::input::{EvalScenario, ObjectType};
use super::joint::{StepOutcome, measure};
use super::report::{BucketMetrics, MetricsReport};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

mod stats;
pub use stats::AccumulatorStats;

/// A sum of `f64` values held exactly (as non-overlapping partial sums) and rounded once, at
/// the end, to the nearest `f64`: the result is the same in any order of addition.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExactSum {
    /// Non-overlapping partials, in increasing magnitude; their exact sum is the total.
    partials: Vec<f64>,
}

impl ExactSum {
    /// Adds a finite value exactly.
    pub fn add(&mut self, value: f64) {
        let mut x = value;
        let mut kept = 0;
        for j in 0..self.partials.len() {
            let mut y = self.partials[j];
            if x.abs() < y.abs() {
                std::mem::swap(&mut x, &mut y);
            }
            // hi + lo == x + y exactly (two-sum, |x| ≥ |y|).
            let hi = x + y;
            let lo = y - (hi - x);
            if lo != 0.0 {
                self.partials[kept] = lo;
                kept += 1;
            }
            x = hi;
        }
        self.partials.truncate(kept);
        self.partials.push(x);
    }

    /// Adds another exact sum.
    pub fn merge(&mut self, other: &ExactSum) {
        for &p in &other.partials {
            self.add(p);
        }
    }

    /// The total, correctly rounded (ties to even).
    pub fn value(&self) -> f64 {
        let p = &self.partials;
        let Some(mut n) = p.len().checked_sub(1) else {
            return 0.0;
        };
        // Add the partials from the largest down until the sum is inexact.
        let mut hi = p[n];
        let mut lo = 0.0;
        while n > 0 {
            n -= 1;
            let x = hi;
            let y = p[n];
            hi = x + y;
            lo = y - (hi - x);
            if lo != 0.0 {
                break;
            }
        }
        // `hi + lo` is exact but `lo` is exactly half an ulp of `hi` only if the rounding went
        // to even; if the rest has the same sign as `lo`, the true total lies beyond the
        // midpoint and must round the other way.
        if n > 0 && ((lo < 0.0 && p[n - 1] < 0.0) || (lo > 0.0 && p[n - 1] > 0.0)) {
            let y = lo * 2.0;
            let x = hi + y;
            if x - hi == y {
                hi = x;
            }
        }
        hi
    }
}

/// Mean of measurements: exact sum and count.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
struct MeanStat {
    sum: ExactSum,
    count: u64,
}

impl MeanStat {
    fn add(&mut self, value: f64) {
        self.sum.add(value);
        self.count += 1;
    }

    fn merge(&mut self, other: &MeanStat) {
        self.sum.merge(&other.sum);
        self.count += other.count;
    }

    /// 0 without measurements, as Waymo's accumulator.
    fn mean(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum.value() / self.count as f64
        }
    }
}

/// Rate of events: events and measurements.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct RateStat {
    events: u64,
    count: u64,
}

impl RateStat {
    fn add(&mut self, event: bool) {
        self.events += u64::from(event);
        self.count += 1;
    }

    fn merge(&mut self, other: &RateStat) {
        self.events += other.events;
        self.count += other.count;
    }

    fn rate(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.events as f64 / self.count as f64
        }
    }
}

/// Everything pooled for one (object type, measurement step) bucket.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
struct BucketStats {
    scenarios: u64,
    min_ade: MeanStat,
    min_fde: MeanStat,
    miss_rate: RateStat,
    overlap_rate: RateStat,
    map: ApStats,
    soft_map: ApStats,
}

impl BucketStats {
    fn add(&mut self, outcome: StepOutcome) {
        self.scenarios += 1;
        if let Some(v) = outcome.min_ade {
            self.min_ade.add(v);
        }
        if let Some(v) = outcome.min_fde {
            self.min_fde.add(v);
        }
        if let Some(missed) = outcome.miss {
            self.miss_rate.add(missed);
        }
        self.overlap_rate.add(outcome.overlap);
        if let Some(p) = outcome.precision {
            self.map.add(p.trajectory_type, p.hard);
            self.soft_map.add(p.trajectory_type, p.soft);
        }
    }

    fn merge(&mut self, other: BucketStats) {
        self.scenarios += other.scenarios;
        self.min_ade.merge(&other.min_ade);
        self.min_fde.merge(&other.min_fde);
        self.miss_rate.merge(&other.miss_rate);
        self.overlap_rate.merge(&other.overlap_rate);
        self.map.merge(other.map);
        self.soft_map.merge(other.soft_map);
    }

    fn metrics(&self) -> BucketMetrics {
        BucketMetrics {
            min_ade: self.min_ade.mean(),
            min_fde: self.min_fde.mean(),
            miss_rate: self.miss_rate.rate(),
            overlap_rate: self.overlap_rate.rate(),
            map: self.map.mean_average_precision(),
            soft_map: self.soft_map.mean_average_precision(),
        }
    }
}

/// Pools the statistics of scored scenarios, per object type and measurement step.
///
/// ```
/// use jam::metrics::{MetricsAccumulator, MotionMetricsConfig};
/// let mut acc = MetricsAccumulator::new(MotionMetricsConfig::default())?;
/// // for scenario in scenarios { acc.add(&scenario)?; }
/// let report = acc.finish();
/// assert!(report.breakdown.is_empty());
/// # Ok::<(), jam::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricsAccumulator {
    config: MotionMetricsConfig,
    #[serde(with = "bucket_entries")]
    stats: BTreeMap<(ObjectType, usize), BucketStats>,
    scenarios: u64,
}

/// The buckets as a list of `(object type, measurement step, statistics)` (a map with tuple
/// keys has no JSON form).
mod bucket_entries {
    use super::{BTreeMap, BucketStats, ObjectType};
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(
        stats: &BTreeMap<(ObjectType, usize), BucketStats>,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(stats.iter().map(|(&(t, step), b)| (t, step, b)))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<BTreeMap<(ObjectType, usize), BucketStats>, D::Error> {
        let entries = Vec::<(ObjectType, usize, BucketStats)>::deserialize(deserializer)?;
        let mut stats = BTreeMap::new();
        for (t, step, b) in entries {
            if stats.insert((t, step), b).is_some() {
                return Err(serde::de::Error::custom(format!(
                    "bucket ({t:?}, {step}) appears twice"
                )));
            }
        }
        Ok(stats)
    }
}

impl MetricsAccumulator {
    /// An empty accumulator; fails if the configuration is invalid.
    pub fn new(config: MotionMetricsConfig) -> Result<Self> {
        config.validate()?;
        Ok(MetricsAccumulator {
            config,
            stats: BTreeMap::new(),
            scenarios: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &MotionMetricsConfig {
        &self.config
    }

    /// Scenarios added so far (over merged shards too).
    pub fn scenarios(&self) -> u64 {
        self.scenarios
    }

    /// Validates and scores one scenario and pools its statistics. An invalid scenario is
    /// rejected with a message saying what is wrong and leaves the accumulator unchanged.
    ///
    /// The scenario's bucket is the highest-priority object type of its two agents
    /// (vehicle < pedestrian < cyclist).
    pub fn add(&mut self, scenario: &EvalScenario) -> Result<()> {
        let view = scenario.view(&self.config)?;
        let object_type = view.agents[0].object_type.max(view.agents[1].object_type);
        let outcomes = measure(&self.config, &view);
        for (step, outcome) in outcomes {
            self.stats
                .entry((object_type, step))
                .or_default()
                .add(outcome);
        }
        self.scenarios += 1;
        Ok(())
    }

    /// Pools another accumulator's statistics (a shard evaluated apart) into this one. The
    /// result is the same as adding all scenarios to one accumulator, in any order. Fails if
    /// the configurations differ.
    pub fn merge(&mut self, other: MetricsAccumulator) -> Result<()> {
        if other.config != self.config {
            return Err(Error::Invalid(
                "cannot merge metrics accumulated with different configurations".into(),
            ));
        }
        for (key, stats) in other.stats {
            self.stats.entry(key).or_default().merge(stats);
        }
        self.scenarios += other.scenarios;
        Ok(())
    }

    /// The state as JSON, for [`MetricsAccumulator::from_json`] in another process. Exact:
    /// merging the restored state gives the same results as merging this one.
    pub fn to_json(&self) -> Result<String> {
        Ok(serde_json::to_string(self)?)
    }

    /// Restores a state written by [`MetricsAccumulator::to_json`]; fails if the text is not
    /// such a state or its configuration is invalid.
    pub fn from_json(text: &str) -> Result<Self> {
        let acc: MetricsAccumulator = serde_json::from_str(text)
            .map_err(|e| Error::Invalid(format!("not a metrics accumulator state: {e}")))?;
        acc.config.validate()?;
        Ok(acc)
    }

    /// Computes the metrics of every bucket that has scenarios, and the averages.
    pub fn finish(&self) -> MetricsReport {
        let buckets = self
            .stats
            .iter()
            .map(|(&(object_type, step), stats)| (object_type, step, stats.metrics()))
            .collect();
        MetricsReport::from_buckets(buckets, self.scenarios)
    }
}

#[cfg(test)]
mod tests {
    use super::ExactSum;

    fn sum(values: &[f64]) -> f64 {
        let mut s = ExactSum::default();
        values.iter().for_each(|&v| s.add(v));
        s.value()
    }

    #[test]
    fn exact_sum_is_order_independent() {
        // 1e16 + 1 − 1e16 = 1 exactly; naive left-to-right addition gives 0 (1e16 + 1 rounds
        // to 1e16).
        assert_eq!((1e16 + 1.0) - 1e16, 0.0);
        assert_eq!(sum(&[1e16, 1.0, -1e16]), 1.0);
        assert_eq!(sum(&[-1e16, 1e16, 1.0]), 1.0);
        // Ten times 0.1 is exactly 10 · fl(0.1) = 1.0000000000000000555…, which rounds to 1.0;
        // naive addition gives 0.9999999999999999.
        assert_eq!(sum(&[0.1; 10]), 1.0);
        assert_eq!(sum(&[]), 0.0);
    }

    #[test]
    fn exact_sum_merge_equals_one_pass() {
        let values = [0.1, 1e16, 0.3, -1e16, 2.5e-8, 7.0, 1e-300];
        let mut a = ExactSum::default();
        let mut b = ExactSum::default();
        for (i, &v) in values.iter().enumerate() {
            if i % 2 == 0 { a.add(v) } else { b.add(v) }
        }
        let mut ab = a.clone();
        ab.merge(&b);
        b.merge(&a);
        assert_eq!(ab.value(), sum(&values));
        assert_eq!(b.value(), sum(&values));
        let mut reversed = values;
        reversed.reverse();
        assert_eq!(sum(&reversed), sum(&values));
    }

    #[test]
    fn exact_sum_rounds_half_to_even_correctly() {
        // 1 + 2⁻⁵³ + 2⁻¹⁰⁶: exactly above the midpoint between 1 and 1 + 2⁻⁵², so the correctly
        // rounded total is 1 + 2⁻⁵²; without the correction it would be 1.
        let (u, v) = (2f64.powi(-53), 2f64.powi(-106));
        assert_eq!(sum(&[1.0, u, v]), 1.0 + 2f64.powi(-52));
        assert_eq!(sum(&[1.0, u]), 1.0);
    }
}
