//! The metrics configuration, with Waymo's field names and the challenge values as default.

use crate::error::{Error, Result};
use crate::limits;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One measurement step and its miss thresholds (Waymo's `MeasurementStepConfig`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasurementStepConfig {
    /// The prediction step (0-based, at `prediction_steps_per_second`) the metrics are measured
    /// at, as if it were the last step: 5, 9, 15 are 3, 5, 8 s at 2 Hz.
    pub measurement_step: usize,
    /// Lateral miss threshold (m) before speed scaling.
    pub lateral_miss_threshold: f32,
    /// Longitudinal miss threshold (m) before speed scaling.
    pub longitudinal_miss_threshold: f32,
}

/// Waymo's `MotionMetricsConfig`. Fields left out of a JSON object take the challenge values.
///
/// Single-precision fields are `f32` because they are `float` in Waymo's proto: the server
/// compares in that precision.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotionMetricsConfig {
    /// Track sampling rate (Hz).
    pub track_steps_per_second: usize,
    /// Prediction sampling rate (Hz); must divide `track_steps_per_second`.
    pub prediction_steps_per_second: usize,
    /// History states before the current one (the current state is at this index).
    pub track_history_samples: usize,
    /// Future states after the current one.
    pub track_future_samples: usize,
    /// Below this current speed (m/s) thresholds are scaled by `speed_scale_lower`.
    pub speed_lower_bound: f32,
    /// Above this current speed (m/s) thresholds are scaled by `speed_scale_upper`.
    pub speed_upper_bound: f32,
    /// Threshold scale at low speed.
    pub speed_scale_lower: f32,
    /// Threshold scale at high speed.
    pub speed_scale_upper: f32,
    /// The measurement steps.
    pub step_configurations: Vec<MeasurementStepConfig>,
    /// Modes evaluated per scenario (the first ones in submission order).
    pub max_predictions: usize,
}

impl Default for MotionMetricsConfig {
    /// The interaction challenge's configuration (Waymo's `GetChallengeConfig`).
    fn default() -> Self {
        let step = |measurement_step, lateral, longitudinal| MeasurementStepConfig {
            measurement_step,
            lateral_miss_threshold: lateral,
            longitudinal_miss_threshold: longitudinal,
        };
        MotionMetricsConfig {
            track_steps_per_second: 10,
            prediction_steps_per_second: 2,
            track_history_samples: 10,
            track_future_samples: 80,
            speed_lower_bound: 1.4,
            speed_upper_bound: 11.0,
            speed_scale_lower: 0.5,
            speed_scale_upper: 1.0,
            step_configurations: vec![step(5, 1.0, 2.0), step(9, 1.8, 3.6), step(15, 3.0, 6.0)],
            max_predictions: 6,
        }
    }
}

impl MotionMetricsConfig {
    /// Checks the configuration as Waymo's `ValidateConfig` does, and a little more (see the
    /// notes on each check).
    ///
    /// Beyond Waymo's checks: rates and sample counts are bounded
    /// ([`limits::METRICS_MAX_STEPS_PER_SECOND`], [`limits::METRICS_MAX_TRACK_SAMPLES`]), so
    /// no step index can overflow; the trajectory must have at least 2 points (the overlap
    /// test takes a predicted box's heading from neighbouring points); there must be at least
    /// one measurement step; speed bounds and threshold scales must be finite and the scales
    /// positive (a zero or NaN scale would make every prediction a match or a miss).
    pub fn validate(&self) -> Result<()> {
        let invalid = |msg: String| Err(Error::Invalid(format!("metrics config: {msg}")));
        for (what, value) in [
            ("track_steps_per_second", self.track_steps_per_second),
            (
                "prediction_steps_per_second",
                self.prediction_steps_per_second,
            ),
        ] {
            limits::check(
                "METRICS_MAX_STEPS_PER_SECOND",
                limits::METRICS_MAX_STEPS_PER_SECOND,
                what,
                "metrics config",
                value as u64,
            )?;
        }
        for (what, value) in [
            ("track_history_samples", self.track_history_samples),
            ("track_future_samples", self.track_future_samples),
        ] {
            limits::check(
                "METRICS_MAX_TRACK_SAMPLES",
                limits::METRICS_MAX_TRACK_SAMPLES,
                what,
                "metrics config",
                value as u64,
            )?;
        }
        if self.prediction_steps_per_second == 0 || self.track_steps_per_second == 0 {
            return invalid("sampling rates must be positive".into());
        }
        if self.prediction_steps_per_second > self.track_steps_per_second {
            return invalid(
                "prediction_steps_per_second cannot be greater than track_steps_per_second".into(),
            );
        }
        if !self
            .track_steps_per_second
            .is_multiple_of(self.prediction_steps_per_second)
        {
            return invalid(
                "track_steps_per_second must be an integer multiple of \
                 prediction_steps_per_second"
                    .into(),
            );
        }
        if self.max_predictions == 0 {
            return invalid("max_predictions must be at least 1".into());
        }
        if !(self.speed_lower_bound.is_finite() && self.speed_upper_bound.is_finite()) {
            return invalid("speed bounds must be finite".into());
        }
        // Waymo checks this where the speed scale is computed.
        let ordered = self.speed_lower_bound.partial_cmp(&self.speed_upper_bound);
        if ordered != Some(std::cmp::Ordering::Less) {
            return invalid("speed_upper_bound must be greater than speed_lower_bound".into());
        }
        let scales = [self.speed_scale_lower, self.speed_scale_upper];
        if scales.iter().any(|s| !s.is_finite() || *s <= 0.0) {
            return invalid("speed scales must be finite and positive".into());
        }
        let points = self.trajectory_len();
        if points < 2 {
            return invalid(format!(
                "track_future_samples {} at {} Hz gives {points} prediction points at {} Hz; \
                 at least 2 are needed",
                self.track_future_samples,
                self.track_steps_per_second,
                self.prediction_steps_per_second
            ));
        }
        if self.step_configurations.is_empty() {
            return invalid("step_configurations is empty: nothing would be measured".into());
        }
        let mut seen = std::collections::HashSet::new();
        for step in &self.step_configurations {
            // Waymo accepts measurement_step == points, which would read past the trajectory;
            // we reject it.
            if step.measurement_step >= points {
                return invalid(format!(
                    "measurement_step {} is outside the {points} prediction points",
                    step.measurement_step
                ));
            }
            // Waymo would pool a repeated step into one bucket twice; we reject it.
            if !seen.insert(step.measurement_step) {
                return invalid(format!(
                    "measurement_step {} appears twice",
                    step.measurement_step
                ));
            }
            let thresholds = [
                step.lateral_miss_threshold,
                step.longitudinal_miss_threshold,
            ];
            if thresholds.iter().any(|t| !t.is_finite() || *t < 0.0) {
                return invalid(format!(
                    "measurement_step {}: miss thresholds must be finite and non-negative",
                    step.measurement_step
                ));
            }
        }
        Ok(())
    }

    /// Reads a configuration from a JSON file (fields left out take the challenge values)
    /// and validates it. The file may be at most [`limits::METRICS_JSON_MAX_BYTES`] long.
    pub fn from_json_file(path: impl AsRef<Path>) -> Result<Self> {
        let config: MotionMetricsConfig = crate::formats::json::read(
            path.as_ref(),
            "METRICS_JSON_MAX_BYTES",
            limits::METRICS_JSON_MAX_BYTES,
        )?;
        config.validate()?;
        Ok(config)
    }

    /// Points per predicted trajectory (16 for the challenge).
    pub fn trajectory_len(&self) -> usize {
        self.track_future_samples * self.prediction_steps_per_second / self.track_steps_per_second
    }

    /// States per ground-truth track (91 for the challenge).
    pub fn track_len(&self) -> usize {
        self.track_history_samples + self.track_future_samples + 1
    }

    /// Index of the current state in a track (10 for the challenge).
    pub fn current_track_step(&self) -> usize {
        self.track_history_samples
    }

    /// The track index a prediction point is compared with: `(i + 1) · ratio + current`
    /// (point 0 → 15, point 15 → 90 for the challenge).
    pub fn prediction_to_track_step(&self, prediction_step: usize) -> usize {
        let ratio = self.track_steps_per_second / self.prediction_steps_per_second;
        (prediction_step + 1) * ratio + self.current_track_step()
    }

    /// The threshold scale for an agent moving at `speed` (m/s) at the current step: the lower
    /// scale below the lower bound, the upper one above the upper bound, linear in between.
    pub fn speed_scale(&self, speed: f64) -> f64 {
        let (lo, hi) = (self.speed_lower_bound as f64, self.speed_upper_bound as f64);
        let (scale_lo, scale_hi) = (self.speed_scale_lower as f64, self.speed_scale_upper as f64);
        if speed < lo {
            return scale_lo;
        }
        if speed > hi {
            return scale_hi;
        }
        let fraction = (speed - lo) / (hi - lo);
        scale_lo + (scale_hi - scale_lo) * fraction
    }

    /// Seconds after the current step of a measurement step ((step + 1) / rate).
    pub fn step_seconds(&self, measurement_step: usize) -> f64 {
        (measurement_step + 1) as f64 / self.prediction_steps_per_second as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn challenge_values() {
        let c = MotionMetricsConfig::default();
        c.validate().unwrap();
        assert_eq!(c.trajectory_len(), 16);
        assert_eq!(c.track_len(), 91);
        // Point i ↔ track index (i + 1)·5 + 10.
        assert_eq!(c.prediction_to_track_step(0), 15);
        assert_eq!(c.prediction_to_track_step(15), 90);
        assert_eq!(c.step_seconds(5), 3.0);
        assert_eq!(c.step_seconds(9), 5.0);
        assert_eq!(c.step_seconds(15), 8.0);
    }

    #[test]
    fn partial_json_takes_defaults() {
        let c: MotionMetricsConfig = serde_json::from_str(r#"{"max_predictions": 3}"#).unwrap();
        assert_eq!(c.max_predictions, 3);
        assert_eq!(c.step_configurations.len(), 3);
        assert!(serde_json::from_str::<MotionMetricsConfig>(r#"{"max_prediction": 3}"#).is_err());
    }

    #[test]
    fn invalid_configs_are_rejected() {
        let bad = [
            MotionMetricsConfig {
                prediction_steps_per_second: 3,
                ..Default::default()
            },
            MotionMetricsConfig {
                prediction_steps_per_second: 20,
                ..Default::default()
            },
            MotionMetricsConfig {
                speed_lower_bound: 11.0,
                ..Default::default()
            },
            MotionMetricsConfig {
                max_predictions: 0,
                ..Default::default()
            },
            MotionMetricsConfig {
                step_configurations: vec![MeasurementStepConfig {
                    measurement_step: 16,
                    lateral_miss_threshold: 1.0,
                    longitudinal_miss_threshold: 2.0,
                }],
                ..Default::default()
            },
        ];
        for c in bad {
            assert!(c.validate().is_err(), "{c:?}");
        }
    }
}
