//! The metrics per bucket, the averages, and the table printed for people.

use super::config::MotionMetricsConfig;
use super::input::ObjectType;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write;

/// The six metrics of one bucket (or an average of buckets).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BucketMetrics {
    /// Mean over scenarios of the smallest joint ADE (m).
    pub min_ade: f64,
    /// Mean over scenarios of the smallest joint FDE (m).
    pub min_fde: f64,
    /// Fraction of scenarios where no mode matches.
    pub miss_rate: f64,
    /// Fraction of scenarios whose most confident mode overlaps another object.
    pub overlap_rate: f64,
    /// Mean over trajectory-type buckets of the AP (later matches are false positives).
    pub map: f64,
    /// Mean over trajectory-type buckets of the AP with later matches left out.
    pub soft_map: f64,
}

impl BucketMetrics {
    /// The metric-wise mean of `buckets`; `None` when there are none.
    pub fn mean<'a>(buckets: impl IntoIterator<Item = &'a BucketMetrics>) -> Option<Self> {
        let mut total = [0.0f64; 6];
        let mut n = 0usize;
        for b in buckets {
            for (t, v) in total.iter_mut().zip(b.values()) {
                *t += v;
            }
            n += 1;
        }
        (n > 0).then(|| {
            let m = total.map(|t| t / n as f64);
            BucketMetrics {
                min_ade: m[0],
                min_fde: m[1],
                miss_rate: m[2],
                overlap_rate: m[3],
                map: m[4],
                soft_map: m[5],
            }
        })
    }

    fn values(&self) -> [f64; 6] {
        [
            self.min_ade,
            self.min_fde,
            self.miss_rate,
            self.overlap_rate,
            self.map,
            self.soft_map,
        ]
    }
}

/// The metrics of a set of scenarios.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MetricsReport {
    /// Per bucket that has scenarios, keyed by Waymo's breakdown name `TYPE_<OBJECT>_<step>`
    /// (e.g. `TYPE_VEHICLE_5` for 3 s).
    pub breakdown: BTreeMap<String, BucketMetrics>,
    /// The paper's "All (Avg)": the mean over the vehicle, pedestrian and cyclist buckets
    /// present (types × measurement steps). `None` when there are none.
    pub avg: Option<BucketMetrics>,
    /// The mean over the vehicle buckets present. `None` when there are none.
    pub vehicle_avg: Option<BucketMetrics>,
    /// Scenarios scored.
    pub scenarios: u64,
}

/// The object types the averages cover.
const AVERAGED: [ObjectType; 3] = [
    ObjectType::Vehicle,
    ObjectType::Pedestrian,
    ObjectType::Cyclist,
];

/// Waymo's breakdown name of a bucket.
pub fn breakdown_name(object_type: ObjectType, measurement_step: usize) -> String {
    format!("{}_{measurement_step}", object_type.waymo_name())
}

/// Splits a breakdown name into its type and step.
fn parse_breakdown_name(name: &str) -> Option<(ObjectType, usize)> {
    let (prefix, step) = name.rsplit_once('_')?;
    let object_type = ObjectType::ALL
        .into_iter()
        .find(|t| t.waymo_name() == prefix)?;
    Some((object_type, step.parse().ok()?))
}

impl MetricsReport {
    /// The report of the given buckets.
    pub(crate) fn from_buckets(
        buckets: Vec<(ObjectType, usize, BucketMetrics)>,
        scenarios: u64,
    ) -> Self {
        let of_types = |types: &[ObjectType]| {
            BucketMetrics::mean(
                buckets
                    .iter()
                    .filter(|(t, _, _)| types.contains(t))
                    .map(|(_, _, m)| m),
            )
        };
        MetricsReport {
            avg: of_types(&AVERAGED),
            vehicle_avg: of_types(&[ObjectType::Vehicle]),
            breakdown: buckets
                .iter()
                .map(|&(t, s, m)| (breakdown_name(t, s), m))
                .collect(),
            scenarios,
        }
    }

    /// A table for people: one row per bucket (by object type, then measurement step, with the
    /// step's time from `config`), then the averages.
    pub fn table(&self, config: &MotionMetricsConfig) -> String {
        let mut rows: Vec<(&String, &BucketMetrics)> = self.breakdown.iter().collect();
        rows.sort_by_key(|(name, _)| (parse_breakdown_name(name), *name));

        let mut out = String::new();
        let header = [
            "minADE",
            "minFDE",
            "MissRate",
            "OverlapRate",
            "mAP",
            "SoftmAP",
        ];
        let _ = write!(out, "{:<26}", "bucket");
        for h in header {
            let _ = write!(out, "{h:>12}");
        }
        out.push('\n');
        let mut line = |label: &str, m: &BucketMetrics| {
            let _ = write!(out, "{label:<26}");
            for v in m.values() {
                let _ = write!(out, "{v:>12.4}");
            }
            out.push('\n');
        };
        for (name, m) in rows {
            let label = match parse_breakdown_name(name) {
                Some((_, step)) => format!("{name} ({} s)", config.step_seconds(step)),
                None => name.clone(),
            };
            line(&label, m);
        }
        if let Some(m) = &self.vehicle_avg {
            line("Vehicle (Avg)", m);
        }
        if let Some(m) = &self.avg {
            line("All (Avg)", m);
        }
        let _ = write!(out, "{} scenarios", self.scenarios);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        assert_eq!(breakdown_name(ObjectType::Vehicle, 5), "TYPE_VEHICLE_5");
        assert_eq!(
            parse_breakdown_name("TYPE_PEDESTRIAN_15"),
            Some((ObjectType::Pedestrian, 15))
        );
        assert_eq!(parse_breakdown_name("TYPE_CAR_5"), None);
    }

    #[test]
    fn averages_cover_the_three_types() {
        let m = |v: f64| BucketMetrics {
            min_ade: v,
            min_fde: v,
            miss_rate: v,
            overlap_rate: v,
            map: v,
            soft_map: v,
        };
        // Vehicle 1 and 3, pedestrian 5, other 100 (left out): All = 9/3 = 3, Vehicle = 2.
        let report = MetricsReport::from_buckets(
            vec![
                (ObjectType::Vehicle, 5, m(1.0)),
                (ObjectType::Vehicle, 9, m(3.0)),
                (ObjectType::Pedestrian, 5, m(5.0)),
                (ObjectType::Other, 5, m(100.0)),
            ],
            4,
        );
        assert_eq!(report.avg, Some(m(3.0)));
        assert_eq!(report.vehicle_avg, Some(m(2.0)));
        assert_eq!(report.breakdown.len(), 4);
        let table = report.table(&MotionMetricsConfig::default());
        assert!(table.contains("TYPE_VEHICLE_9 (5 s)"), "{table}");
        assert!(table.contains("All (Avg)"), "{table}");
    }
}
