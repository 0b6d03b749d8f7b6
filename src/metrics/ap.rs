//! Precision/recall and average precision over pooled samples (Waymo's `ComputePrCurve`,
//! `ComputeMeanAveragePrecision`, `ComputeMapMetric`).
//!
//! Precision and recall are single precision, as in Waymo's code, so that the envelope's
//! comparisons see the same values.

use super::trajectory_type::TrajectoryType;
use serde::{Deserialize, Serialize};

/// One ranked prediction: its confidence and whether it is a true positive.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PredictionSample {
    /// The mode's raw confidence.
    pub confidence: f32,
    /// Whether the mode counts as a true positive.
    pub true_positive: bool,
}

impl PredictionSample {
    /// A sample; `-0.0` is stored as `0.0` so that the two rank as the tie they are.
    pub fn new(confidence: f32, true_positive: bool) -> Self {
        PredictionSample {
            confidence: if confidence == 0.0 { 0.0 } else { confidence },
            true_positive,
        }
    }
}

/// One point of the precision/recall curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrPoint {
    /// True positives so far over samples so far.
    pub precision: f32,
    /// True positives so far over the number of ground-truth trajectories.
    pub recall: f32,
}

/// Sorts by confidence, highest first; equal confidences put false positives first (the
/// pessimistic order). Samples that compare equal are identical, so the order is unique.
pub fn sort_samples(samples: &mut [PredictionSample]) {
    samples.sort_by(|a, b| {
        b.confidence
            .total_cmp(&a.confidence)
            .then(a.true_positive.cmp(&b.true_positive))
    });
}

/// The precision/recall curve of `samples` (sorted here) against `num_trajectories`
/// ground-truth trajectories.
pub fn pr_curve(samples: &mut [PredictionSample], num_trajectories: u64) -> Vec<PrPoint> {
    sort_samples(samples);
    let mut true_positives = 0u64;
    samples
        .iter()
        .enumerate()
        .map(|(i, s)| {
            true_positives += u64::from(s.true_positive);
            let positives = true_positives as f32;
            PrPoint {
                precision: positives / (i + 1) as f32,
                recall: positives / num_trajectories as f32,
            }
        })
        .collect()
}

/// All-points interpolated average precision: walking the curve from its end, the area under
/// the running maximum of precision. 0 when there are no samples.
pub fn average_precision(samples: &mut [PredictionSample], num_trajectories: u64) -> f64 {
    let curve = pr_curve(samples, num_trajectories);
    let Some(&last) = curve.last() else {
        return 0.0;
    };
    let mut highest = last;
    let mut area = 0.0f64;
    for point in curve.iter().rev() {
        if point.precision > highest.precision {
            area += (highest.precision * (highest.recall - point.recall)) as f64;
            highest = *point;
        }
    }
    // The part left of the highest-precision point reached last.
    area + (highest.recall * highest.precision) as f64
}

/// The samples and ground-truth count of one trajectory-type bucket.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct PrBucket {
    pub samples: Vec<PredictionSample>,
    pub num_trajectories: u64,
}

/// One bucket per trajectory type, pooled over every scenario added.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct ApStats {
    pub buckets: [PrBucket; TrajectoryType::COUNT],
}

impl ApStats {
    /// Adds one scenario's samples to the bucket of its trajectory type.
    pub fn add(&mut self, ty: TrajectoryType, samples: Vec<PredictionSample>) {
        let bucket = &mut self.buckets[ty.index()];
        bucket.samples.extend(samples);
        bucket.num_trajectories += 1;
    }

    /// Pools another shard's samples into these.
    pub fn merge(&mut self, other: ApStats) {
        for (mine, theirs) in self.buckets.iter_mut().zip(other.buckets) {
            mine.samples.extend(theirs.samples);
            mine.num_trajectories += theirs.num_trajectories;
        }
    }

    /// The mean of the APs of the buckets that have samples; 0 when none has.
    pub fn mean_average_precision(&self) -> f64 {
        let aps: Vec<f64> = self
            .buckets
            .iter()
            .filter(|b| !b.samples.is_empty())
            .map(|b| average_precision(&mut b.samples.clone(), b.num_trajectories))
            .collect();
        if aps.is_empty() {
            return 0.0;
        }
        aps.iter().sum::<f64>() / aps.len() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(confidence: f32, tp: bool) -> PredictionSample {
        PredictionSample::new(confidence, tp)
    }

    #[test]
    fn perfect_ranking_is_one() {
        // Two trajectories, both found first: precision 1 up to recall 1.
        let mut v = vec![s(0.9, true), s(0.8, true), s(0.1, false)];
        assert_eq!(average_precision(&mut v, 2), 1.0);
    }

    #[test]
    fn envelope_from_the_end() {
        // Sorted: 0.9 F, 0.8 T, 0.7 T, 0.6 F; 2 trajectories.
        // Curve: (P 0, R 0), (1/2, 1/2), (2/3, 1), (1/2, 1).
        // From the end: highest = (1/2, 1); (2/3, 1) is higher: area += 1/2·(1 − 1) = 0,
        // highest = (2/3, 1); (1/2, 1/2) and (0, 0) are lower. Remainder 1 · 2/3.
        let mut v = vec![s(0.6, false), s(0.8, true), s(0.9, false), s(0.7, true)];
        let ap = average_precision(&mut v, 2);
        assert!((ap - 2.0 / 3.0).abs() < 1e-6, "{ap}");
    }

    #[test]
    fn steps_of_the_envelope_add_up() {
        // Sorted: 0.9 T, 0.8 F, 0.7 T; 3 trajectories.
        // Curve: (1, 1/3), (1/2, 1/3), (2/3, 2/3).
        // From the end: highest = (2/3, 2/3); (1/2, 1/3) lower; (1, 1/3) higher:
        // area += 2/3 · (2/3 − 1/3) = 2/9, highest = (1, 1/3). Remainder 1/3 · 1.
        // AP = 2/9 + 3/9 = 5/9.
        let mut v = vec![s(0.7, true), s(0.9, true), s(0.8, false)];
        let ap = average_precision(&mut v, 3);
        assert!((ap - 5.0 / 9.0).abs() < 1e-6, "{ap}");
    }

    #[test]
    fn waymo_test_values() {
        // Waymo's ComputeMeanAveragePrecision test: 4 trajectories.
        // Sorted: .8 T, .7 T, .5 F, .4 F, .3 T, .2 F.
        // Curve: (1, 1/4), (1, 1/2), (2/3, 1/2), (1/2, 1/2), (3/5, 3/4), (1/2, 3/4).
        // From the end: highest (1/2, 3/4); (3/5, 3/4) higher: + 0; (2/3, 1/2) higher:
        // + 3/5·(3/4 − 1/2) = 3/20; (1, 1/2) higher: + 0; remainder 1/2·1. AP = 0.65.
        let mut v = vec![
            s(0.3, true),
            s(0.7, true),
            s(0.4, false),
            s(0.8, true),
            s(0.5, false),
            s(0.2, false),
        ];
        assert!((average_precision(&mut v, 4) - 0.65).abs() < 1e-6);
        // Waymo's ...EqualConfidences test: 6 trajectories.
        // Sorted: .8 T, then the .5s with false positives first: F, F, F, T, T.
        // Curve: (1, 1/6), (1/2, 1/6), (1/3, 1/6), (1/4, 1/6), (2/5, 1/3), (1/2, 1/2).
        // From the end: highest (1/2, 1/2); (1, 1/6) higher: + 1/2·(1/2 − 1/6) = 1/6;
        // remainder 1/6·1. AP = 1/3.
        let mut v = vec![
            s(0.8, true),
            s(0.5, false),
            s(0.5, true),
            s(0.5, true),
            s(0.5, false),
            s(0.5, false),
        ];
        assert!((average_precision(&mut v, 6) - 1.0 / 3.0).abs() < 1e-6);
    }

    #[test]
    fn ties_put_false_positives_first() {
        // Both at 0.5: the false positive ranks first → curve (0, 0), (1/2, 1); AP = 1/2.
        // Ranked the other way round it would be 1.
        let mut v = vec![s(0.5, true), s(0.5, false)];
        assert_eq!(average_precision(&mut v, 1), 0.5);
        let mut v = vec![s(0.5, false), s(0.5, true)];
        assert_eq!(average_precision(&mut v, 1), 0.5);
    }

    #[test]
    fn negative_zero_ties_with_zero() {
        let mut v = vec![s(0.0, true), s(-0.0, false)];
        assert_eq!(average_precision(&mut v, 1), 0.5);
    }

    #[test]
    fn empty_and_all_false() {
        assert_eq!(average_precision(&mut [], 3), 0.0);
        assert_eq!(average_precision(&mut [s(0.3, false)], 1), 0.0);
    }

    #[test]
    fn map_averages_only_buckets_with_samples() {
        // Straight: AP 1 (one TP for one trajectory); left turn: AP 0 (one FP).
        // Six other buckets are empty and do not count: mAP = (1 + 0) / 2.
        let mut stats = ApStats::default();
        stats.add(TrajectoryType::Straight, vec![s(0.4, true)]);
        stats.add(TrajectoryType::LeftTurn, vec![s(0.4, false)]);
        assert_eq!(stats.mean_average_precision(), 0.5);
        assert_eq!(ApStats::default().mean_average_precision(), 0.0);
    }
}
