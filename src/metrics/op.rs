//! The array form of Waymo's metrics op (`py_metrics_ops.motion_metrics`, documented in
//! `waymo_open_dataset/metrics/ops/metrics_ops.cc`): batched arrays in, the scenarios this
//! module scores out, and the op's per-breakdown output order.
//!
//! Notation as Waymo's: B batch rows (one scenario each), M joint predictions per scenario,
//! K modes, N agents per joint prediction, A ground-truth agents, TP prediction points
//! (`trajectory_len()`), TG ground-truth states (`track_len()`).
//!
//! How the arrays become scenarios, as the op's parser does it, with two readings:
//! - Every ground-truth agent with at least one valid state is a track (Waymo drops the agents
//!   with none). An agent that a prediction names is kept even without valid states, and a
//!   prediction's agent is found by its index into the agents — Waymo looks the index up in
//!   the list *after* dropping the invalid agents, which names a different track whenever an
//!   earlier agent was dropped; we take the agent the index names.
//! - Each batch row is its own scenario (`scenario_id` only names it in messages); Waymo
//!   pools rows that share a `scenario_id` into one scenario.
//!
//! This module scores joint predictions of two agents (the interaction challenge): a joint
//! prediction must have exactly two unmasked agents, or none (then it is padding and
//! skipped). Waymo's op aborts the process on out-of-range indices and invalid predictions;
//! we return an error naming the array and the index.

use super::config::MotionMetricsConfig;
use super::input::{EvalMode, EvalScenario, EvalState, EvalTrack, EvalTrajectory, ObjectType};
use super::report::{BucketMetrics, MetricsReport, breakdown_name};
use crate::error::{Error, Result};

/// One input array: its elements, flat in row-major order, and its shape.
#[derive(Clone, Copy, Debug)]
pub struct ArrayRef<'a, T> {
    /// The elements, row-major.
    pub data: &'a [T],
    /// The shape.
    pub shape: &'a [usize],
}

impl<'a, T> ArrayRef<'a, T> {
    /// An array of `shape` over `data`.
    pub fn new(data: &'a [T], shape: &'a [usize]) -> Self {
        ArrayRef { data, shape }
    }
}

/// The inputs of Waymo's `motion_metrics` op, under its names.
#[derive(Clone, Copy, Debug)]
pub struct MotionMetricsInputs<'a> {
    /// `[B, M, K, N, TP, 2]`: predicted x, y.
    pub prediction_trajectory: ArrayRef<'a, f32>,
    /// `[B, M, K]`: the confidence of each mode.
    pub prediction_score: ArrayRef<'a, f32>,
    /// `[B, A, TG, 7]`: x, y, length, width, heading, velocity_x, velocity_y.
    pub ground_truth_trajectory: ArrayRef<'a, f32>,
    /// `[B, A, TG]`: whether each ground-truth state is valid.
    pub ground_truth_is_valid: ArrayRef<'a, bool>,
    /// `[B, M, N]`: the ground-truth agent (index into A) of each predicted agent.
    pub prediction_ground_truth_indices: ArrayRef<'a, i64>,
    /// `[B, M, N]`: whether each entry of `prediction_ground_truth_indices` is used.
    pub prediction_ground_truth_indices_mask: ArrayRef<'a, bool>,
    /// `[B, A]`: WOMD object types (1 vehicle, 2 pedestrian, 3 cyclist, 4 other, 0 unset).
    pub object_type: ArrayRef<'a, i64>,
    /// `[B, A]`: object ids; the agent index when absent (Waymo's default).
    pub object_id: Option<ArrayRef<'a, i64>>,
    /// `[B]`: scenario ids, used in messages; the batch index when absent.
    pub scenario_id: Option<&'a [String]>,
}

/// The dimensions of the inputs, named as in Waymo's documentation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Dims {
    b: usize,
    m: usize,
    k: usize,
    n: usize,
    tp: usize,
    a: usize,
    tg: usize,
}

fn check_rank<T>(name: &str, array: &ArrayRef<'_, T>, layout: &str) -> Result<()> {
    let rank = layout.split(',').count();
    if array.shape.len() != rank {
        return Err(Error::Invalid(format!(
            "{name}: expected {rank} dimensions [{layout}], found shape {:?}",
            array.shape
        )));
    }
    let elements = array
        .shape
        .iter()
        .try_fold(1usize, |n, &d| n.checked_mul(d));
    if elements != Some(array.data.len()) {
        return Err(Error::Shape {
            what: name.to_string(),
            expected: array.shape.to_vec(),
            found: format!("{} elements", array.data.len()),
        });
    }
    Ok(())
}

fn check_shape<T>(name: &str, array: &ArrayRef<'_, T>, expected: &[usize]) -> Result<()> {
    if array.shape != expected {
        return Err(Error::Shape {
            what: name.to_string(),
            expected: expected.to_vec(),
            found: format!("{:?}", array.shape),
        });
    }
    Ok(())
}

impl MotionMetricsInputs<'_> {
    /// Checks every shape against the others and the configuration.
    fn dims(&self, config: &MotionMetricsConfig) -> Result<Dims> {
        let pt = &self.prediction_trajectory;
        let gt = &self.ground_truth_trajectory;
        check_rank("prediction_trajectory", pt, "B, M, K, N, TP, 2")?;
        check_rank("ground_truth_trajectory", gt, "B, A, TG, 7")?;
        let d = Dims {
            b: pt.shape[0],
            m: pt.shape[1],
            k: pt.shape[2],
            n: pt.shape[3],
            tp: pt.shape[4],
            a: gt.shape[1],
            tg: gt.shape[2],
        };
        let Dims {
            b,
            m,
            k,
            n,
            tp,
            a,
            tg,
        } = d;
        if pt.shape[5] != 2 || tp != config.trajectory_len() {
            return Err(Error::Shape {
                what: format!(
                    "prediction_trajectory (TP = trajectory_len() = {} points of the config)",
                    config.trajectory_len()
                ),
                expected: vec![b, m, k, n, config.trajectory_len(), 2],
                found: format!("{:?}", pt.shape),
            });
        }
        if gt.shape[0] != b || gt.shape[3] != 7 || tg != config.track_len() {
            return Err(Error::Shape {
                what: format!(
                    "ground_truth_trajectory (TG = track_len() = {} states of the config)",
                    config.track_len()
                ),
                expected: vec![b, a, config.track_len(), 7],
                found: format!("{:?}", gt.shape),
            });
        }
        check_rank("prediction_score", &self.prediction_score, "B, M, K")?;
        check_shape("prediction_score", &self.prediction_score, &[b, m, k])?;
        check_rank(
            "ground_truth_is_valid",
            &self.ground_truth_is_valid,
            "B, A, TG",
        )?;
        check_shape(
            "ground_truth_is_valid",
            &self.ground_truth_is_valid,
            &[b, a, tg],
        )?;
        check_rank(
            "prediction_ground_truth_indices",
            &self.prediction_ground_truth_indices,
            "B, M, N",
        )?;
        check_shape(
            "prediction_ground_truth_indices",
            &self.prediction_ground_truth_indices,
            &[b, m, n],
        )?;
        check_rank(
            "prediction_ground_truth_indices_mask",
            &self.prediction_ground_truth_indices_mask,
            "B, M, N",
        )?;
        check_shape(
            "prediction_ground_truth_indices_mask",
            &self.prediction_ground_truth_indices_mask,
            &[b, m, n],
        )?;
        check_rank("object_type", &self.object_type, "B, A")?;
        check_shape("object_type", &self.object_type, &[b, a])?;
        if let Some(ids) = &self.object_id {
            check_rank("object_id", ids, "B, A")?;
            check_shape("object_id", ids, &[b, a])?;
        }
        if let Some(ids) = self.scenario_id
            && ids.len() != b
        {
            return Err(Error::Shape {
                what: "scenario_id".into(),
                expected: vec![b],
                found: format!("[{}]", ids.len()),
            });
        }
        Ok(d)
    }

    /// The scenarios to score: one per batch row and joint prediction (padding predictions,
    /// with every agent masked, are skipped). Fails on inconsistent shapes, an index outside
    /// the agents, an unknown object type, or a joint prediction of other than two agents.
    pub fn scenarios(&self, config: &MotionMetricsConfig) -> Result<Vec<EvalScenario>> {
        let d = self.dims(config)?;
        let mut scenarios = Vec::new();
        for b in 0..d.b {
            let name = match self.scenario_id {
                Some(ids) => ids[b].clone(),
                None => b.to_string(),
            };
            // The agents the joint predictions name, per prediction (None: padding).
            let mut groups: Vec<Option<[usize; 2]>> = Vec::with_capacity(d.m);
            for m in 0..d.m {
                let row = (b * d.m + m) * d.n;
                let mut agents = Vec::with_capacity(2);
                for n in 0..d.n {
                    if !self.prediction_ground_truth_indices_mask.data[row + n] {
                        continue;
                    }
                    let index = self.prediction_ground_truth_indices.data[row + n];
                    let agent = usize::try_from(index).ok().filter(|&i| i < d.a);
                    let Some(agent) = agent else {
                        return Err(Error::Invalid(format!(
                            "prediction_ground_truth_indices[{b}, {m}, {n}] = {index} is \
                             outside the {} agents of ground_truth_trajectory",
                            d.a
                        )));
                    };
                    agents.push(agent);
                }
                groups.push(match agents[..] {
                    [] => None,
                    [first, second] => Some([first, second]),
                    _ => {
                        return Err(Error::Invalid(format!(
                            "scenario {name}: joint prediction {m} has {} unmasked agents in \
                             prediction_ground_truth_indices_mask; jam scores joint \
                             predictions of exactly 2 agents (the interaction challenge)",
                            agents.len()
                        )));
                    }
                });
            }
            let tracks = self.tracks(b, &d, &groups)?;
            for (m, group) in groups.iter().enumerate() {
                let Some(agents) = group else { continue };
                let ids = agents.map(|a| self.id(b, a, &d));
                let modes = (0..d.k)
                    .map(|k| EvalMode {
                        confidence: self.prediction_score.data[(b * d.m + m) * d.k + k],
                        trajectories: (0..d.n)
                            .filter(|&n| {
                                self.prediction_ground_truth_indices_mask.data
                                    [(b * d.m + m) * d.n + n]
                            })
                            .zip(ids)
                            .map(|(n, id)| {
                                let start = ((((b * d.m + m) * d.k + k) * d.n + n) * d.tp) * 2;
                                let xy = self.prediction_trajectory.data[start..start + d.tp * 2]
                                    .chunks_exact(2)
                                    .map(|p| [p[0], p[1]])
                                    .collect();
                                EvalTrajectory { id, xy }
                            })
                            .collect(),
                    })
                    .collect();
                scenarios.push(EvalScenario {
                    scenario_id: if d.m == 1 {
                        name.clone()
                    } else {
                        format!("{name} (joint prediction {m})")
                    },
                    tracks: tracks.clone(),
                    predicted_ids: ids,
                    modes,
                });
            }
        }
        Ok(scenarios)
    }

    fn id(&self, b: usize, a: usize, d: &Dims) -> i64 {
        match &self.object_id {
            Some(ids) => ids.data[b * d.a + a],
            // Waymo's default: the agent index.
            None => a as i64,
        }
    }

    /// The tracks of batch row `b`: the agents with a valid state, and the predicted ones.
    fn tracks(&self, b: usize, d: &Dims, groups: &[Option<[usize; 2]>]) -> Result<Vec<EvalTrack>> {
        let mut tracks = Vec::new();
        for a in 0..d.a {
            let valid = &self.ground_truth_is_valid.data[(b * d.a + a) * d.tg..][..d.tg];
            let predicted = groups.iter().flatten().any(|g| g.contains(&a));
            if !predicted && !valid.iter().any(|&v| v) {
                continue;
            }
            let code = self.object_type.data[b * d.a + a];
            let object_type = i32::try_from(code)
                .ok()
                .and_then(ObjectType::from_womd)
                .ok_or_else(|| Error::Category {
                    what: "object_type (WOMD Track.ObjectType)".into(),
                    index: vec![b, a],
                    value: code as f32,
                    limit: ObjectType::ALL.len(),
                })?;
            let rows = &self.ground_truth_trajectory.data[(b * d.a + a) * d.tg * 7..][..d.tg * 7];
            let states = rows
                .chunks_exact(7)
                .zip(valid)
                .map(|(s, &valid)| EvalState {
                    x: s[0] as f64,
                    y: s[1] as f64,
                    length: s[2],
                    width: s[3],
                    heading: s[4],
                    vx: s[5],
                    vy: s[6],
                    valid,
                })
                .collect();
            tracks.push(EvalTrack {
                id: self.id(b, a, d),
                object_type,
                states,
            });
        }
        Ok(tracks)
    }
}

/// Waymo's breakdown names for `config`, in the op's output order: vehicle, pedestrian,
/// cyclist, each over the measurement steps in configuration order (`TYPE_VEHICLE_5`, ...).
pub fn op_breakdown_names(config: &MotionMetricsConfig) -> Vec<String> {
    op_breakdown_keys(config)
        .map(|(t, s)| breakdown_name(t, s))
        .collect()
}

fn op_breakdown_keys(
    config: &MotionMetricsConfig,
) -> impl Iterator<Item = (ObjectType, usize)> + '_ {
    [
        ObjectType::Vehicle,
        ObjectType::Pedestrian,
        ObjectType::Cyclist,
    ]
    .into_iter()
    .flat_map(|t| {
        config
            .step_configurations
            .iter()
            .map(move |s| (t, s.measurement_step))
    })
}

impl MetricsReport {
    /// The report in the op's output order ([`op_breakdown_names`]): each breakdown's name and
    /// metrics, `None` where no scenario was scored (the op writes −1 there).
    pub fn op_breakdowns(
        &self,
        config: &MotionMetricsConfig,
    ) -> Vec<(String, Option<BucketMetrics>)> {
        op_breakdown_keys(config)
            .map(|(t, s)| {
                let name = breakdown_name(t, s);
                let metrics = self.breakdown.get(&name).copied();
                (name, metrics)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{MeasurementStepConfig, MetricsAccumulator};

    /// Waymo's op test configuration: 10 Hz, no history, 4 future states, step 3.
    fn config() -> MotionMetricsConfig {
        MotionMetricsConfig {
            track_steps_per_second: 10,
            prediction_steps_per_second: 10,
            track_history_samples: 0,
            track_future_samples: 4,
            speed_scale_lower: 1.0,
            speed_scale_upper: 1.0,
            step_configurations: vec![MeasurementStepConfig {
                measurement_step: 3,
                lateral_miss_threshold: 1.0,
                longitudinal_miss_threshold: 2.0,
            }],
            ..MotionMetricsConfig::default()
        }
    }

    /// Waymo's op test scenario (`motion_metrics_ops_test.py`): agent 0 along the diagonal,
    /// agent 1 westwards; plus an all-invalid padding agent 2.
    // Waymo's fixture writes π/4 as 0.78539816 and π as 3.14159; we keep its values.
    #[allow(clippy::approx_constant)]
    fn gt() -> (Vec<f32>, Vec<bool>) {
        let mut traj = Vec::new();
        for k in 0..5 {
            let p = 2.0 + 2.0 * k as f32;
            traj.extend([p, p, 1.0, 1.0, 0.785_398_2, 20.0, 20.0]);
        }
        for k in 0..5 {
            traj.extend([-1.0 - k as f32, 0.0, 1.0, 1.0, 3.14159, -10.0, 0.0]);
        }
        traj.extend([0.0; 35]);
        let mut valid = vec![true; 10];
        valid.extend([false; 5]);
        (traj, valid)
    }

    /// One scenario of the op test: the agents of [`gt`], one mode predicting agents 0 and 1.
    fn inputs<'a>(traj: &'a [f32], valid: &'a [bool], pred: &'a [f32]) -> MotionMetricsInputs<'a> {
        MotionMetricsInputs {
            prediction_trajectory: ArrayRef::new(pred, &[1, 1, 1, 2, 4, 2]),
            prediction_score: ArrayRef::new(&[0.5], &[1, 1, 1]),
            ground_truth_trajectory: ArrayRef::new(traj, &[1, 3, 5, 7]),
            ground_truth_is_valid: ArrayRef::new(valid, &[1, 3, 5]),
            prediction_ground_truth_indices: ArrayRef::new(&[0, 1], &[1, 1, 2]),
            prediction_ground_truth_indices_mask: ArrayRef::new(&[true, true], &[1, 1, 2]),
            object_type: ArrayRef::new(&[1, 1, 0], &[1, 3]),
            object_id: None,
            scenario_id: None,
        }
    }

    #[test]
    fn waymo_op_case_no_miss() {
        let (traj, valid) = gt();
        // [1, 1, 1, 2, 4, 2]: both agents exact.
        let pred = [
            4.0, 4.0, 6.0, 6.0, 8.0, 8.0, 10.0, 10.0, -2.0, 0.0, -3.0, 0.0, -4.0, 0.0, -5.0, 0.0,
        ];
        let scenarios = inputs(&traj, &valid, &pred).scenarios(&config()).unwrap();
        assert_eq!(scenarios.len(), 1);
        // The padding agent is dropped, as Waymo's parser does.
        assert_eq!(scenarios[0].tracks.len(), 2);
        assert_eq!(scenarios[0].predicted_ids, [0, 1]);
        let mut acc = MetricsAccumulator::new(config()).unwrap();
        acc.add(&scenarios[0]).unwrap();
        // The state survives a JSON round trip exactly.
        let restored = MetricsAccumulator::from_json(&acc.to_json().unwrap()).unwrap();
        assert_eq!(restored, acc);
        assert!(MetricsAccumulator::from_json("{}").is_err());
        let rows = acc.finish().op_breakdowns(&config());
        let names: Vec<&str> = rows.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            ["TYPE_VEHICLE_3", "TYPE_PEDESTRIAN_3", "TYPE_CYCLIST_3"]
        );
        // Waymo's expected values: miss rate 0, mAP 1 for vehicles; no other buckets.
        let vehicle = rows[0].1.unwrap();
        assert_eq!((vehicle.miss_rate, vehicle.map), (0.0, 1.0));
        assert!(rows[1].1.is_none() && rows[2].1.is_none());
    }

    #[test]
    fn bad_shapes_and_indices_are_errors() {
        let (traj, valid) = gt();
        let pred = [0.0f32; 16];
        let base = inputs(&traj, &valid, &pred);
        let outside = MotionMetricsInputs {
            prediction_ground_truth_indices: ArrayRef::new(&[0, 3], &[1, 1, 2]),
            ..base
        };
        let e = outside.scenarios(&config()).unwrap_err().to_string();
        assert!(
            e.contains("prediction_ground_truth_indices[0, 0, 1] = 3"),
            "{e}"
        );
        let one_agent = MotionMetricsInputs {
            prediction_ground_truth_indices_mask: ArrayRef::new(&[true, false], &[1, 1, 2]),
            ..base
        };
        let e = one_agent.scenarios(&config()).unwrap_err().to_string();
        assert!(e.contains("1 unmasked agents"), "{e}");
        let long = MotionMetricsInputs {
            prediction_trajectory: ArrayRef::new(&pred, &[1, 1, 1, 2, 8, 1]),
            ..base
        };
        let e = long.scenarios(&config()).unwrap_err().to_string();
        assert!(e.contains("prediction_trajectory"), "{e}");
        let padding = MotionMetricsInputs {
            prediction_ground_truth_indices_mask: ArrayRef::new(&[false, false], &[1, 1, 2]),
            ..base
        };
        assert!(padding.scenarios(&config()).unwrap().is_empty());
    }
}
