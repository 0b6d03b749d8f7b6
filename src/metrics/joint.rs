//! Per-scenario measurements of one joint prediction at each measurement step (Waymo's
//! `ComputeMinAverageDisplacement`, `IsMatch`, `ComputeMissRate`, `ComputeOverlapRate` and
//! the per-scenario half of `ComputeMeanAveragePrecision`).

use super::ap::PredictionSample;
use super::config::{MeasurementStepConfig, MotionMetricsConfig};
use super::input::{EvalTrack, ModeView, ScenarioView};
use super::overlap::OrientedBox;
use super::trajectory_type::{TrajectoryType, classify_track, joint_trajectory_type};

/// What one scenario contributes at one measurement step.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct StepOutcome {
    /// The smallest joint ADE over the modes; `None` when no mode could be measured.
    pub min_ade: Option<f64>,
    /// The smallest joint FDE over the modes; `None` when no mode could be measured.
    pub min_fde: Option<f64>,
    /// `Some(true)` for a miss, `Some(false)` for a hit, `None` when no mode could be matched.
    pub miss: Option<bool>,
    /// Whether the most confident mode's boxes overlap another object's.
    pub overlap: bool,
    /// The mAP bucket and its samples, hard and soft; `None` when the scenario adds nothing.
    pub precision: Option<PrecisionSamples>,
}

/// One scenario's mAP samples.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PrecisionSamples {
    pub trajectory_type: TrajectoryType,
    pub hard: Vec<PredictionSample>,
    pub soft: Vec<PredictionSample>,
}

/// Measures `view` at every measurement step of the configuration, in its order.
pub(crate) fn measure(
    config: &MotionMetricsConfig,
    view: &ScenarioView<'_>,
) -> Vec<(usize, StepOutcome)> {
    // Only the first max_predictions modes, in submission order.
    let modes = &view.modes[..view.modes.len().min(config.max_predictions)];
    // The overlap test up to step s only depends on s through the last point it looks at,
    // so find the first overlapping point once, up to the last measurement step.
    let last = config
        .step_configurations
        .iter()
        .map(|c| c.measurement_step)
        .max()
        .unwrap_or(0);
    let first_overlap = first_overlap_point(config, view, modes, last);
    config
        .step_configurations
        .iter()
        .map(|step| {
            let s = step.measurement_step;
            let min_over_modes = |final_only: bool| {
                modes
                    .iter()
                    .filter_map(|m| joint_displacement(config, view, m, s, final_only))
                    .min_by(f64::total_cmp)
            };
            let matches: Vec<Option<bool>> = modes
                .iter()
                .map(|m| is_match(config, view, m, step))
                .collect();
            let outcome = StepOutcome {
                min_ade: min_over_modes(false),
                min_fde: min_over_modes(true),
                miss: miss(&matches),
                overlap: first_overlap.is_some_and(|i| i <= s),
                precision: precision_samples(config, view, modes, &matches),
            };
            (s, outcome)
        })
        .collect()
}

/// Euclidean error of point `i` against the track, `None` if the track is invalid there.
fn displacement(
    config: &MotionMetricsConfig,
    xy: &[[f32; 2]],
    track: &EvalTrack,
    i: usize,
) -> Option<f64> {
    let gt = &track.states[config.prediction_to_track_step(i)];
    gt.valid
        .then(|| (xy[i][0] as f64 - gt.x).hypot(xy[i][1] as f64 - gt.y))
}

/// The mean error over points `0..=s` with valid ground truth, `None` if there is none.
fn average_displacement(
    config: &MotionMetricsConfig,
    xy: &[[f32; 2]],
    track: &EvalTrack,
    s: usize,
) -> Option<f64> {
    let (sum, count) = (0..=s)
        .filter_map(|i| displacement(config, xy, track, i))
        .fold((0.0, 0usize), |(sum, n), e| (sum + e, n + 1));
    (count > 0).then(|| sum / count as f64)
}

/// A mode's joint ADE (or FDE when `final_only`): the mean over the two agents, `None` when
/// either agent cannot be measured.
fn joint_displacement(
    config: &MotionMetricsConfig,
    view: &ScenarioView<'_>,
    mode: &ModeView<'_>,
    s: usize,
    final_only: bool,
) -> Option<f64> {
    let mut total = 0.0;
    for (xy, track) in mode.xy.iter().zip(view.agents) {
        total += if final_only {
            displacement(config, xy, track, s)?
        } else {
            average_displacement(config, xy, track, s)?
        };
    }
    Some(total / view.agents.len() as f64)
}

/// Whether every agent of the mode is within its speed-scaled lateral and longitudinal
/// thresholds at the step; `None` when an agent's ground truth is invalid there.
fn is_match(
    config: &MotionMetricsConfig,
    view: &ScenarioView<'_>,
    mode: &ModeView<'_>,
    step: &MeasurementStepConfig,
) -> Option<bool> {
    let s = step.measurement_step;
    let mut all_within = true;
    for (xy, track) in mode.xy.iter().zip(view.agents) {
        let gt = &track.states[config.prediction_to_track_step(s)];
        if !gt.valid {
            return None;
        }
        let (dx, dy) = (xy[s][0] as f64 - gt.x, xy[s][1] as f64 - gt.y);
        // Rotate the error into the agent's frame at the step: x longitudinal, y lateral.
        let (sin, cos) = (-(gt.heading as f64)).sin_cos();
        let longitudinal = dx * cos - dy * sin;
        let lateral = dx * sin + dy * cos;
        let current = &track.states[config.current_track_step()];
        let scale = config.speed_scale(current.vx.hypot(current.vy) as f64);
        if (lateral / scale).abs() > step.lateral_miss_threshold as f64
            || (longitudinal / scale).abs() > step.longitudinal_miss_threshold as f64
        {
            all_within = false;
        }
    }
    Some(all_within)
}

/// A miss unless some mode matches; `None` when no mode could be matched.
fn miss(matches: &[Option<bool>]) -> Option<bool> {
    if matches.contains(&Some(true)) {
        return Some(false);
    }
    matches.iter().any(Option::is_some).then_some(true)
}

/// Confidences normalised to sum 1 (uniform when they sum to 0), in single precision.
fn normalized_confidences(modes: &[ModeView<'_>]) -> Vec<f32> {
    let sum: f32 = modes.iter().map(|m| m.confidence).sum();
    let uniform = 1.0 / modes.len() as f32;
    modes
        .iter()
        .map(|m| {
            if sum == 0.0 {
                uniform
            } else {
                m.confidence / sum
            }
        })
        .collect()
}

/// The heading of a predicted box at point `i`, from the neighbouring points: forward
/// difference at the first point, backward at the last, the mean direction of the two in
/// between.
fn predicted_heading(xy: &[[f32; 2]], i: usize) -> f64 {
    let angle = |from: usize, to: usize| {
        (xy[to][1] as f64 - xy[from][1] as f64).atan2(xy[to][0] as f64 - xy[from][0] as f64)
    };
    if i == 0 {
        angle(0, 1)
    } else if i == xy.len() - 1 {
        angle(i - 1, i)
    } else {
        let (next, previous) = (angle(i, i + 1), angle(i - 1, i));
        (next.sin() + previous.sin()).atan2(next.cos() + previous.cos())
    }
}

fn state_box(x: f64, y: f64, heading: f64, length: f32, width: f32) -> OrientedBox {
    OrientedBox {
        x,
        y,
        heading,
        length: length as f64,
        width: width as f64,
    }
}

/// The first point, up to `last`, at which the most confident mode (the first of equal ones)
/// puts either agent's box over the ground-truth box of another track at the same step; the
/// overlap rate at step s counts an overlap when that point is ≤ s. Only tracks valid at the
/// current step and at that step count; the predicted box takes its agent's ground-truth
/// length and width at that step (valid or not, as the server does).
fn first_overlap_point(
    config: &MotionMetricsConfig,
    view: &ScenarioView<'_>,
    modes: &[ModeView<'_>],
    last: usize,
) -> Option<usize> {
    let confidences = normalized_confidences(modes);
    let mut best = 0;
    for (i, c) in confidences.iter().enumerate() {
        if *c > confidences[best] {
            best = i;
        }
    }
    let mode = &modes[best];
    let current = config.current_track_step();
    let others_now: Vec<&EvalTrack> = view
        .tracks
        .iter()
        .filter(|t| t.states[current].valid)
        .collect();
    (0..=last).find(|&i| {
        let t = config.prediction_to_track_step(i);
        mode.xy.iter().zip(view.agents).any(|(xy, agent)| {
            let size = &agent.states[t];
            let predicted = state_box(
                xy[i][0] as f64,
                xy[i][1] as f64,
                predicted_heading(xy, i),
                size.length,
                size.width,
            );
            others_now
                .iter()
                .filter(|other| other.id != agent.id)
                .map(|other| &other.states[t])
                .filter(|state| state.valid)
                .any(|gt| {
                    predicted.overlaps(&state_box(
                        gt.x,
                        gt.y,
                        gt.heading as f64,
                        gt.length,
                        gt.width,
                    ))
                })
        })
    })
}

/// The mAP samples: modes ranked by raw confidence, each measurable mode a sample; only the
/// first match is a true positive. Hard mAP keeps later matches as false positives, soft mAP
/// leaves them out. `None` when neither agent can be classified or no mode is measurable
/// (the scenario then adds nothing, not even to the trajectory count).
fn precision_samples(
    config: &MotionMetricsConfig,
    view: &ScenarioView<'_>,
    modes: &[ModeView<'_>],
    matches: &[Option<bool>],
) -> Option<PrecisionSamples> {
    let classes = view
        .agents
        .map(|t| classify_track(config.current_track_step(), &t.states));
    let trajectory_type = joint_trajectory_type(&classes)?;

    let mut ranked: Vec<usize> = (0..modes.len()).collect();
    ranked.sort_by(|&a, &b| modes[b].confidence.total_cmp(&modes[a].confidence));
    let (mut hard, mut soft) = (Vec::new(), Vec::new());
    let mut found = false;
    for i in ranked {
        let Some(matched) = matches[i] else { continue };
        let confidence = modes[i].confidence;
        hard.push(PredictionSample::new(confidence, matched && !found));
        if !(matched && found) {
            soft.push(PredictionSample::new(confidence, matched));
        }
        found |= matched;
    }
    (!hard.is_empty()).then_some(PrecisionSamples {
        trajectory_type,
        hard,
        soft,
    })
}
