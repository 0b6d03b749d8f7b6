//! Waymo's interaction-prediction metrics (minADE, minFDE, miss rate, overlap rate, mAP, soft
//! mAP) for joint two-agent, scene-level predictions, following the evaluation server's C++
//! (`waymo_open_dataset/metrics/motion_metrics.cc`).
//!
//! Scenarios are scored one by one into a [`MetricsAccumulator`], which pools their statistics
//! per object type and measurement step (and, for mAP, per trajectory type) over the whole
//! dataset; [`MetricsAccumulator::merge`] combines shards exactly and
//! [`MetricsAccumulator::finish`] computes the [`MetricsReport`].
//!
//! [`MotionMetricsInputs`] takes the batched arrays of Waymo's metrics op
//! (`py_metrics_ops.motion_metrics`) instead; [`MetricsReport::op_breakdowns`] gives the
//! results in that op's output order.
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
//! # Readings of Waymo's code
//!
//! Where the server's code and its summaries differ, we follow the C++:
//!
//! - **mAP trajectory count.** A scenario adds a ground-truth trajectory to its mAP bucket
//!   only if at least one mode was measurable at the step (`measurement_taken`), not for
//!   every scenario; one whose ground truth is invalid at the step adds nothing.
//! - **Speed scale** uses each agent's own speed at the current step, whether that state is
//!   valid or not (the server does not check), and divides the errors (equivalently,
//!   multiplies the thresholds). A hit is `|error| ≤ threshold`.
//! - **Overlap** uses the most confident mode by *normalised* confidence, the first of equal
//!   ones (`std::max_element`); mAP ranks *raw* confidences. The predicted box's size is the
//!   predicted agent's ground-truth length and width at that step, valid or not; its heading
//!   comes from the neighbouring predicted points. Every track valid at the current step and
//!   at that step is tested, including the other predicted agent, and an overlap needs a
//!   positive intersection area (touching boxes do not overlap). Box sizes are taken by
//!   magnitude (the server's polygon is the same point set when both are negative).
//! - **Precision.** Values the proto holds as `float` (predicted points, confidences, box
//!   sizes, headings, velocities, thresholds) are `f32` here, and the classifier, the
//!   precision/recall curve and the AP are evaluated in the server's mix of single and double
//!   precision. Report values are `f64` (the server rounds them to `float`).
//! - **Ties** among equal confidences within a scenario do not change the samples (the first
//!   match in any order among equals has the same confidence), so the server's unstable sort
//!   is not a source of ambiguity; across scenarios, equal confidences rank false positives
//!   first as the server sorts.
//!
//! Stricter than the server, by choice (each is rejected with a message instead of being
//! scored): more than `max_predictions` modes (the server silently keeps the first ones; the
//! brief asks to reject), a `measurement_step` equal to the number of prediction points (the
//! server's check is off by one and would read past the trajectory), repeated measurement
//! steps, repeated track ids, and non-finite numbers.
//!
//! # Exactness across shards
//!
//! Counts are integers, sums of errors are exact ([`ExactSum`]) and AP samples are sorted
//! into a unique order, so [`MetricsAccumulator::merge`] gives bit-identical results whatever
//! the sharding or order; Waymo's `double` sums may differ from ours in the last bits.

mod accumulate;
pub mod ap;
mod config;
mod input;
mod joint;
pub mod op;
pub mod overlap;
mod report;
mod trajectory_type;

pub use accumulate::{AccumulatorStats, ExactSum, MetricsAccumulator};
pub use config::{MeasurementStepConfig, MotionMetricsConfig};
pub use input::{
    EvalMode, EvalScenario, EvalState, EvalTrack, EvalTrajectory, MetricsCase, ObjectType,
};
pub use op::{ArrayRef, MotionMetricsInputs, op_breakdown_names};
pub use report::{BucketMetrics, MetricsReport, breakdown_name};
pub use trajectory_type::{TrajectoryType, classify_track, joint_trajectory_type};
