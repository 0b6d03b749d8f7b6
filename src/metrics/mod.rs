//! Waymo's interaction-prediction metrics (minADE, minFDE, miss rate, overlap rate, mAP, soft
//! mAP) for joint two-agent, scene-level predictions, following the evaluation server's C++
//! (`waymo_open_dataset/metrics/motion_metrics.cc`).
//!
//! Scenarios are scored one by one into a [`MetricsAccumulator`], which pools their statistics
//! per object type and measurement step (and, for mAP, per trajectory type) over the whole
//! dataset; [`MetricsAccumulator::merge`] combines shards exactly and
//! [`MetricsAccumulator::finish`] computes the [`MetricsReport`].
//!
//! ```no_run
//! use jam::metrics::{MetricsAccumulator, MetricsCase, MotionMetricsConfig};
//! let case = MetricsCase::from_json_file("examples/metrics_case.json")?;
//! let config = case.config.unwrap_or_default();
//! let mut acc = MetricsAccumulator::new(config.clone())?;
//! for scenario in &case.scenarios {
//!     acc.add(scenario)?;
//! }
//! println!("{}", acc.finish().table(&config));
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! Where the server's code leaves room (or the brief asks for more), the choices are noted on
//! the items concerned: [`MotionMetricsConfig::validate`], [`EvalScenario`] validation in
//! [`MetricsAccumulator::add`], and [`overlap`].

mod accumulate;
pub mod ap;
mod config;
mod input;
mod joint;
pub mod overlap;
mod report;
mod trajectory_type;

pub use accumulate::{ExactSum, MetricsAccumulator};
pub use config::{MeasurementStepConfig, MotionMetricsConfig};
pub use input::{
    EvalMode, EvalScenario, EvalState, EvalTrack, EvalTrajectory, MetricsCase, ObjectType,
};
pub use report::{BucketMetrics, MetricsReport, breakdown_name};
pub use trajectory_type::{TrajectoryType, classify_track, joint_trajectory_type};
