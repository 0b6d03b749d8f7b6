//! The JSON lines `jam replay` writes: one [`FrameRecord`] per predicted frame.

use crate::session::{FallbackReason, FramePrediction, PairOutcome, PairResult};
use crate::sinks::predictions::{ModeRecord, mode_records, points_record};
use serde::{Deserialize, Serialize};

/// One frame's predictions as a JSON object:
///
/// ```json
/// {"scenario_id": "ee519cf571686d19", "time": 1.0, "step": 10,
///  "pairs": [{"track_ids": [625, 2694], "fallback": null, "frame": "global",
///             "modes": [ ...jam predict's mode records, most probable first... ]}],
///  "latency_ms": {"observe": 0.02, "scenes": 0.4, "network": 31.0, "total": 31.5}}
/// ```
///
/// A fallback pair has `"fallback": {"reason": "<reason>", ...}` — the
/// [`FallbackReason`], typed: `deadline`; `short_history` with `track_id` and
/// `observed_steps`; `no_current_state` with `track_id`; `scene` or `inference` with `error`
/// — and one mode of probability 1 holding the constant-velocity points (standard deviations
/// 0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameRecord {
    /// The scenario (or session) the frame belongs to.
    pub scenario_id: String,
    /// The frame's time (s).
    pub time: f64,
    /// Its grid step (the scenario's step index in a replay).
    pub step: i64,
    /// One record per pair, in priority order.
    pub pairs: Vec<PairRecord>,
    /// Where the frame's time went (ms).
    pub latency_ms: LatencyRecord,
}

/// One pair of a [`FrameRecord`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairRecord {
    /// Track ids of agents 0 and 1.
    pub track_ids: [i64; 2],
    /// `null`, or why the network did not predict the pair.
    pub fallback: Option<FallbackReason>,
    /// `"global"`: the map frame.
    pub frame: String,
    /// The joint modes, most probable first (`jam predict`'s records).
    pub modes: Vec<ModeRecord>,
}

/// Per-frame latency (ms).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LatencyRecord {
    /// `Session::observe`.
    pub observe: f64,
    /// Scene building in `predict`.
    pub scenes: f64,
    /// The network in `predict`.
    pub network: f64,
    /// Observe plus predict.
    pub total: f64,
}

impl PairRecord {
    /// The record of one pair's result.
    pub fn new(result: &PairResult) -> Self {
        let (fallback, modes) = match &result.outcome {
            PairOutcome::Predicted(modes) => (None, mode_records(modes)),
            PairOutcome::Fallback { reason, agents } => {
                let [a, b] = result.track_ids;
                let mode = ModeRecord {
                    index: 0,
                    probability: 1.0,
                    agents: [
                        points_record(Some(a), &agents[0]),
                        points_record(Some(b), &agents[1]),
                    ],
                };
                (Some(reason.clone()), vec![mode])
            }
        };
        PairRecord {
            track_ids: result.track_ids,
            fallback,
            frame: "global".into(),
            modes,
        }
    }
}

impl FrameRecord {
    /// The record of one frame's predictions, with the time its `observe` took.
    pub fn new(scenario_id: &str, prediction: &FramePrediction, observe_ms: f64) -> Self {
        let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
        FrameRecord {
            scenario_id: scenario_id.to_string(),
            time: prediction.time,
            step: prediction.step,
            pairs: prediction.pairs.iter().map(PairRecord::new).collect(),
            latency_ms: LatencyRecord {
                observe: observe_ms,
                scenes: ms(prediction.timing.scenes),
                network: ms(prediction.timing.network),
                total: observe_ms + ms(prediction.timing.total),
            },
        }
    }
}
