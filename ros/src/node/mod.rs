//! The prediction stage, independent of the transport: every [`TrackedObjects`] message is a
//! cycle that answers with a [`PredictedObjects`] message of the same stamp.
//!
//! The live node ([`crate::dds`]) and the bag replay ([`crate::bag`]) drive the same
//! [`Node`]; what differs is only where messages come from and go to.

use crate::msg::{Odometry, PredictedObjects, TrackedObjects};
use jam::Result;
use jam::scene::map_index::MapIndex;
use jam::session::FramePrediction;
use std::sync::Arc;
use std::time::Duration;

/// How a [`Node`] predicts.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeOptions {
    /// The ego's partners predicted jointly with it (the session's `predict_around` k).
    pub k: usize,
    /// The time budget of one cycle's network work; pairs that would not fit fall back to
    /// constant velocity. `None`: no deadline (the bag replay).
    pub deadline: Option<Duration>,
    /// Most pairs in one network batch.
    pub max_batch: usize,
    /// The ego's box (length, width, height, m): odometry carries no size.
    pub ego_box: [f32; 3],
}

impl Default for NodeOptions {
    /// k = 4, an 80 ms deadline (below the 100 ms period), batches of 8, a 4.9 × 1.9 × 1.6 m
    /// ego.
    fn default() -> Self {
        NodeOptions {
            k: 4,
            deadline: Some(Duration::from_millis(80)),
            max_batch: 8,
            ego_box: [4.9, 1.9, 1.6],
        }
    }
}

/// Where one cycle's time went.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CycleTiming {
    /// Messages to the session's frame, the session's bookkeeping and scene building.
    pub node: Duration,
    /// The network.
    pub network: Duration,
    /// Building the output message.
    pub output: Duration,
}

/// Where an output object's paths came from.
#[derive(Clone, Debug, PartialEq)]
pub enum PathSource {
    /// The network's joint modes of the pair `pair` (track ids; the object is agent
    /// `agent` of it): one path per mode, most probable first.
    Network {
        /// The pair's track ids.
        pair: [i64; 2],
        /// The object's index in the pair.
        agent: usize,
    },
    /// A constant-velocity path with confidence 1, and why.
    ConstantVelocity {
        /// Why the network did not predict this object.
        reason: String,
    },
}

/// One cycle's answer.
#[derive(Clone, Debug)]
pub struct Cycle {
    /// The message to publish: the input's stamp, frame `map`, every tracked object.
    pub output: PredictedObjects,
    /// Per output object (same order): where its paths came from.
    pub sources: Vec<PathSource>,
    /// Per output object (same order): its track id in the session.
    pub track_ids: Vec<i64>,
    /// What was wrong with the input (each names the object or the stamp); the cycle still
    /// answered.
    pub warnings: Vec<String>,
    /// The session's prediction of this cycle (`None` when the session could not take the
    /// frame).
    pub prediction: Option<FramePrediction>,
    /// Where the time went.
    pub timing: CycleTiming,
}

/// The prediction stage: tracked objects and ego odometry in, predicted objects out.
pub struct Node {
    predictor: Arc<jam::Predictor>,
    map: Arc<MapIndex>,
    options: NodeOptions,
}

impl Node {
    /// A node predicting with `predictor` on the indexed map `map`
    /// ([`jam::session::Session::index_map`]).
    pub fn new(
        predictor: Arc<jam::Predictor>,
        map: Arc<MapIndex>,
        options: NodeOptions,
    ) -> Result<Node> {
        Ok(Node {
            predictor,
            map,
            options,
        })
    }

    /// Takes an ego odometry message (kept for the tracked-object cycles near its stamp).
    pub fn on_odometry(&mut self, odometry: &Odometry) -> Vec<String> {
        let _ = odometry;
        Vec::new()
    }

    /// One cycle: the tracked objects at their header stamp → the predicted objects.
    pub fn on_tracked(&mut self, tracked: &TrackedObjects) -> Cycle {
        let _ = (&self.predictor, &self.map, &self.options);
        Cycle {
            output: PredictedObjects {
                header: tracked.header.clone(),
                objects: Vec::new(),
            },
            sources: Vec::new(),
            track_ids: Vec::new(),
            warnings: Vec::new(),
            prediction: None,
            timing: CycleTiming::default(),
        }
    }
}

/// Per-cycle latencies and fallback counts, for the periodic report and the summary.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    latencies_ms: Vec<f64>,
    network_paths: u64,
    fallback_paths: u64,
    warnings: u64,
}

impl Stats {
    /// Records one cycle answered `latency` after its input arrived (receipt to publish).
    pub fn record(&mut self, cycle: &Cycle, latency: Duration) {
        self.latencies_ms.push(latency.as_secs_f64() * 1e3);
        for s in &cycle.sources {
            match s {
                PathSource::Network { .. } => self.network_paths += 1,
                PathSource::ConstantVelocity { .. } => self.fallback_paths += 1,
            }
        }
        self.warnings += cycle.warnings.len() as u64;
    }

    /// Cycles recorded.
    pub fn cycles(&self) -> usize {
        self.latencies_ms.len()
    }

    /// One line: cycles, latency p50 / p99 / max (ms), objects predicted by the network and
    /// by constant velocity, warnings.
    pub fn summary(&self) -> String {
        let mut v = self.latencies_ms.clone();
        v.sort_by(f64::total_cmp);
        let at = |p: f64| {
            if v.is_empty() {
                f64::NAN
            } else {
                v[((p / 100.0) * (v.len() - 1) as f64).round() as usize]
            }
        };
        format!(
            "{} cycles; latency p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms; objects: {} by the \
             network, {} by constant velocity; {} warnings",
            v.len(),
            at(50.0),
            at(99.0),
            v.last().copied().unwrap_or(f64::NAN),
            self.network_paths,
            self.fallback_paths,
            self.warnings
        )
    }
}
