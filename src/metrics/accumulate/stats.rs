//! The raw statistics of a [`MetricsAccumulator`] as plain serde data ([`AccumulatorStats`]),
//! so that shards evaluated apart can be written to disk and merged later, exactly.
//!
//! Every number survives a JSON round trip bit for bit: counts are integers, exact sums are
//! kept as their `f64` partials, and the `f32` AP confidences are written widened to `f64`
//! (exact) so that reading them back never rounds twice (decimal → `f64` → `f32`). Reading
//! checks what a consistent accumulator guarantees and rebuilds the exact sums from their
//! partials, so an edited or foreign file cannot smuggle in an inconsistent state.

use super::{BucketStats, ExactSum, MeanStat, MetricsAccumulator, RateStat};
use crate::error::{Error, Result};
use crate::metrics::ap::{ApStats, PredictionSample};
use crate::metrics::config::MotionMetricsConfig;
use crate::metrics::input::ObjectType;
use crate::metrics::trajectory_type::TrajectoryType;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The pooled statistics of a [`MetricsAccumulator`], without its configuration: per
/// (object type, measurement step) bucket, the counts, the exact sums' partials and the AP
/// samples. Obtained from [`MetricsAccumulator::stats`], turned back into an accumulator by
/// [`MetricsAccumulator::from_stats`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccumulatorStats {
    /// Scenarios added.
    scenarios: u64,
    /// The buckets, in (object type, step) order.
    buckets: Vec<BucketRecord>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct BucketRecord {
    object_type: ObjectType,
    measurement_step: usize,
    scenarios: u64,
    min_ade: MeanRecord,
    min_fde: MeanRecord,
    miss_rate: RateRecord,
    overlap_rate: RateRecord,
    map: Vec<PrRecord>,
    soft_map: Vec<PrRecord>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MeanRecord {
    /// The exact sum's partials: their exact sum is the sum of the measurements.
    partials: Vec<f64>,
    count: u64,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RateRecord {
    events: u64,
    count: u64,
}

/// The samples of one trajectory-type bucket that has any.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PrRecord {
    trajectory_type: TrajectoryType,
    num_trajectories: u64,
    /// `[confidence, true positive]` per sample, the `f32` confidence widened to `f64`.
    samples: Vec<(f64, bool)>,
}

fn invalid(message: impl std::fmt::Display) -> Error {
    Error::Invalid(format!("metric statistics: {message}"))
}

impl MeanRecord {
    fn of(stat: &MeanStat) -> Self {
        MeanRecord {
            partials: stat.sum.partials.clone(),
            count: stat.count,
        }
    }

    fn restore(&self, what: &str) -> Result<MeanStat> {
        let mut sum = ExactSum::default();
        for &p in &self.partials {
            if !p.is_finite() {
                return Err(invalid(format!("{what}: non-finite partial sum {p}")));
            }
            sum.add(p);
        }
        if self.count == 0 && !self.partials.is_empty() {
            return Err(invalid(format!("{what}: a sum without measurements")));
        }
        Ok(MeanStat {
            sum,
            count: self.count,
        })
    }
}

impl RateRecord {
    fn of(stat: &RateStat) -> Self {
        RateRecord {
            events: stat.events,
            count: stat.count,
        }
    }

    fn restore(&self, what: &str) -> Result<RateStat> {
        if self.events > self.count {
            return Err(invalid(format!(
                "{what}: {} events in {} measurements",
                self.events, self.count
            )));
        }
        Ok(RateStat {
            events: self.events,
            count: self.count,
        })
    }
}

/// The trajectory types in bucket order (`TRAJECTORY_TYPES[t.index()] == t`).
const TRAJECTORY_TYPES: [TrajectoryType; TrajectoryType::COUNT] = [
    TrajectoryType::Stationary,
    TrajectoryType::Straight,
    TrajectoryType::StraightRight,
    TrajectoryType::StraightLeft,
    TrajectoryType::RightTurn,
    TrajectoryType::LeftTurn,
    TrajectoryType::LeftUTurn,
    TrajectoryType::RightUTurn,
];

fn pr_records(stats: &ApStats) -> Vec<PrRecord> {
    TRAJECTORY_TYPES
        .iter()
        .zip(&stats.buckets)
        .filter(|(_, b)| b.num_trajectories > 0 || !b.samples.is_empty())
        .map(|(&trajectory_type, b)| PrRecord {
            trajectory_type,
            num_trajectories: b.num_trajectories,
            samples: b
                .samples
                .iter()
                .map(|s| (f64::from(s.confidence), s.true_positive))
                .collect(),
        })
        .collect()
}

fn restore_pr(records: &[PrRecord], what: &str) -> Result<ApStats> {
    let mut stats = ApStats::default();
    let mut seen = [false; TrajectoryType::COUNT];
    for r in records {
        let i = r.trajectory_type.index();
        if std::mem::replace(&mut seen[i], true) {
            return Err(invalid(format!(
                "{what}: trajectory type {:?} listed twice",
                r.trajectory_type
            )));
        }
        let bucket = &mut stats.buckets[i];
        bucket.num_trajectories = r.num_trajectories;
        bucket.samples.reserve(r.samples.len());
        for &(confidence, true_positive) in &r.samples {
            let narrow = confidence as f32;
            if !confidence.is_finite() || f64::from(narrow) != confidence {
                return Err(invalid(format!(
                    "{what}: confidence {confidence} is not a finite single-precision value"
                )));
            }
            bucket
                .samples
                .push(PredictionSample::new(narrow, true_positive));
        }
    }
    Ok(stats)
}

impl MetricsAccumulator {
    /// The raw statistics (everything but the configuration), for writing to disk.
    pub fn stats(&self) -> AccumulatorStats {
        AccumulatorStats {
            scenarios: self.scenarios,
            buckets: self
                .stats
                .iter()
                .map(|(&(object_type, measurement_step), b)| BucketRecord {
                    object_type,
                    measurement_step,
                    scenarios: b.scenarios,
                    min_ade: MeanRecord::of(&b.min_ade),
                    min_fde: MeanRecord::of(&b.min_fde),
                    miss_rate: RateRecord::of(&b.miss_rate),
                    overlap_rate: RateRecord::of(&b.overlap_rate),
                    map: pr_records(&b.map),
                    soft_map: pr_records(&b.soft_map),
                })
                .collect(),
        }
    }

    /// The accumulator that [`MetricsAccumulator::stats`] described, under `config` (which
    /// must be the one it was accumulated with). Fails on an invalid configuration and on
    /// statistics no accumulator can hold: a bucket at a step the configuration does not
    /// measure, a repeated bucket, more events than measurements or measurements than
    /// scenarios, non-finite sums or confidences.
    pub fn from_stats(config: MotionMetricsConfig, stats: &AccumulatorStats) -> Result<Self> {
        let mut acc = MetricsAccumulator::new(config)?;
        let steps: Vec<usize> = acc
            .config
            .step_configurations
            .iter()
            .map(|s| s.measurement_step)
            .collect();
        let mut buckets = BTreeMap::new();
        for r in &stats.buckets {
            let key = (r.object_type, r.measurement_step);
            let what = format!(
                "bucket {} at step {}",
                r.object_type.waymo_name(),
                r.measurement_step
            );
            if !steps.contains(&r.measurement_step) {
                return Err(invalid(format!(
                    "{what}: the configuration measures steps {steps:?} only"
                )));
            }
            if r.scenarios > stats.scenarios {
                return Err(invalid(format!(
                    "{what}: {} scenarios, more than the {} added",
                    r.scenarios, stats.scenarios
                )));
            }
            let bucket = BucketStats {
                scenarios: r.scenarios,
                min_ade: r.min_ade.restore(&format!("{what}, min_ade"))?,
                min_fde: r.min_fde.restore(&format!("{what}, min_fde"))?,
                miss_rate: r.miss_rate.restore(&format!("{what}, miss_rate"))?,
                overlap_rate: r.overlap_rate.restore(&format!("{what}, overlap_rate"))?,
                map: restore_pr(&r.map, &format!("{what}, mAP"))?,
                soft_map: restore_pr(&r.soft_map, &format!("{what}, soft mAP"))?,
            };
            let counts = [
                bucket.min_ade.count,
                bucket.min_fde.count,
                bucket.miss_rate.count,
                bucket.overlap_rate.count,
            ];
            if counts.iter().any(|&c| c > r.scenarios) {
                return Err(invalid(format!(
                    "{what}: more measurements than its {} scenarios",
                    r.scenarios
                )));
            }
            if buckets.insert(key, bucket).is_some() {
                return Err(invalid(format!("{what} is listed twice")));
            }
        }
        acc.stats = buckets;
        acc.scenarios = stats.scenarios;
        Ok(acc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f32 values whose decimal forms are the hard cases (subnormal, extreme, not short).
    const AWKWARD_F32: [f32; 7] = [
        0.1,
        f32::MIN_POSITIVE,
        1.0e-45,
        f32::MAX,
        -0.0,
        16_777_217.0,
        0.333_333_34,
    ];

    fn accumulator_with_samples() -> MetricsAccumulator {
        let mut acc = MetricsAccumulator::new(MotionMetricsConfig::default()).unwrap();
        let mut bucket = BucketStats {
            scenarios: 4,
            ..BucketStats::default()
        };
        for v in [0.1, 1e16, -1e16, 2.5e-8] {
            bucket.min_ade.add(v);
        }
        bucket.min_fde.add(std::f64::consts::PI);
        bucket.miss_rate.add(true);
        bucket.miss_rate.add(false);
        bucket.overlap_rate.add(false);
        let samples = AWKWARD_F32
            .iter()
            .enumerate()
            .map(|(i, &c)| PredictionSample::new(c, i % 2 == 0))
            .collect();
        bucket.map.add(TrajectoryType::LeftTurn, samples);
        acc.stats.insert((ObjectType::Cyclist, 9), bucket);
        acc.scenarios = 4;
        acc
    }

    #[test]
    fn trajectory_types_are_in_bucket_order() {
        for (i, t) in TRAJECTORY_TYPES.iter().enumerate() {
            assert_eq!(t.index(), i, "{t:?}");
        }
    }

    #[test]
    fn statistics_round_trip_through_json_exactly() {
        let acc = accumulator_with_samples();
        let json = serde_json::to_string(&acc.stats()).unwrap();
        let back: AccumulatorStats = serde_json::from_str(&json).unwrap();
        let restored = MetricsAccumulator::from_stats(acc.config().clone(), &back).unwrap();
        assert_eq!(restored, acc);
        assert_eq!(restored.finish(), acc.finish());
        // The confidences are bit for bit the same (-0.0 is stored as 0.0 on entry).
        let bits = |a: &MetricsAccumulator| -> Vec<u32> {
            a.stats[&(ObjectType::Cyclist, 9)].map.buckets[TrajectoryType::LeftTurn.index()]
                .samples
                .iter()
                .map(|s| s.confidence.to_bits())
                .collect()
        };
        assert_eq!(bits(&restored), bits(&acc));
    }

    #[test]
    fn inconsistent_statistics_are_refused() {
        let acc = accumulator_with_samples();
        let stats = acc.stats();
        let config = MotionMetricsConfig::default();
        let edit = |f: &dyn Fn(&mut AccumulatorStats)| {
            let mut s = stats.clone();
            f(&mut s);
            MetricsAccumulator::from_stats(config.clone(), &s)
                .unwrap_err()
                .to_string()
        };
        let e = edit(&|s| s.buckets[0].measurement_step = 7);
        assert!(e.contains("measures steps"), "{e}");
        let e = edit(&|s| s.buckets[0].miss_rate.events = 5);
        assert!(e.contains("events"), "{e}");
        let e = edit(&|s| s.buckets.push(s.buckets[0].clone()));
        assert!(e.contains("twice"), "{e}");
        let e = edit(&|s| s.buckets[0].map[0].samples[0].0 = 0.1f64);
        assert!(e.contains("single-precision"), "{e}");
        let e = edit(&|s| s.buckets[0].scenarios = 5);
        assert!(e.contains("more than the 4 added"), "{e}");
        let e = edit(&|s| s.buckets[0].scenarios = 3);
        assert!(e.contains("more measurements than its 3 scenarios"), "{e}");
        let e = edit(&|s| s.buckets[0].min_fde.count = 0);
        assert!(e.contains("without measurements"), "{e}");
    }
}
