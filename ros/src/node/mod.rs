//! The prediction stage, independent of the transport: every [`TrackedObjects`] message is a
//! cycle that answers with a [`PredictedObjects`] message of the same stamp.
//!
//! The live node and the bag replay drive the same [`Node`]; what differs is only where
//! messages come from and go to.
//!
//! # A cycle
//!
//! 1. **Stamp.** The header stamp is the frame's time. A stamp not after the previous one
//!    (a restarted bag or simulation) is a warning and restarts the history from this frame.
//!    Stamps off the 10 Hz grid re-anchor it: on-grid input goes to the
//!    [`Session`] unchanged, so it gives exactly the session's predictions.
//! 2. **Objects**: every tracked object becomes a session object by ROS
//!    conventions, its UUID a track id stable for as long as it is tracked (ids from 1 on;
//!    the ego is [`EGO_ID`]). An object with a non-finite pose or twist, a zero quaternion, a
//!    negative or non-finite box, or a UUID already seen in this message is a warning and
//!    stays out of the session; it is still answered (constant velocity where its pose and
//!    twist allow, standing still where only its position does, no path otherwise). Past
//!    [`jam::limits::MAX_FRAME_OBJECTS`] objects, the rest stay out of the session (warned).
//! 3. **Ego**: the ego's odometry at the stamp (exact, interpolated, or up to
//!    0.2 s extrapolated) joins the frame as [`EGO_ID`], a vehicle with
//!    [`NodeOptions::ego_box`].
//! 4. **Pairs.** With an ego: the session's `predict_around(ego, k)` (the ego's k most
//!    relevant partners by closest approach; the ego is agent 0, each partner agent 1).
//!    Without one (no odometry yet, or none within 0.2 s): the rule of `jam replay
//!    --lanelet2`, every agent observed at all 11 steps with its nearest such agent, of which
//!    the k closest pairs. Either way only vehicles, pedestrians and cyclists are paired (the
//!    model predicts no other type); the others get constant velocity.
//! 5. **Answer**: every tracked object, in the input's order, with the input's stamp and
//!    frame `map`. An object the network predicted gets one path per joint mode
//!    (up to six, most probable first, confidence = the mode's probability); every other
//!    object, and every fallback, one constant-velocity path with confidence 1. Kinematics,
//!    shape, classification and existence probability are the input's.

mod convert;
mod ego;
mod grid;
mod paths;
mod stats;

pub use convert::{class_of, quaternion_of_yaw, to_map_velocity, womd_type, yaw};
pub use grid::{MAX_INTERPOLATION_GAP, RAW_HISTORY};
pub use paths::TIME_STEP;
pub use stats::Stats;

use crate::msg::{
    Header, Odometry, PredictedObject, PredictedObjectKinematics, PredictedObjects, Time,
    TrackedObject, TrackedObjects,
};
use convert::TrackIds;
use ego::EgoTrack;
use grid::{RawFrames, grid_step};
use jam::limits::MAX_FRAME_OBJECTS;
use jam::modes::JointModes;
use jam::scene::map_index::MapIndex;
use jam::session::{
    AroundPolicy, Frame, FramePrediction, Object, PairOutcome, Session, SessionOptions,
};
use jam::{Error, Result};
use std::collections::{HashMap, HashSet};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The ego's track id in the session (tracked objects get ids from 1 on).
pub const EGO_ID: i64 = 0;

/// Autoware's topic of the tracker's output, the node's input
/// (`autoware_perception_msgs/msg/TrackedObjects`).
pub const TRACKED_TOPIC: &str = "/perception/object_recognition/tracking/objects";
/// Autoware's topic of the ego's state (`nav_msgs/msg/Odometry`).
pub const ODOMETRY_TOPIC: &str = "/localization/kinematic_state";
/// Autoware's topic of the prediction stage's output
/// (`autoware_perception_msgs/msg/PredictedObjects`).
pub const OUTPUT_TOPIC: &str = "/perception/object_recognition/objects";

/// The name of the node's session (in scene names and errors).
pub const SESSION_NAME: &str = "jam-ros";

/// The frame of every output message.
pub const OUTPUT_FRAME: &str = "map";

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
    /// Whether this cycle's stamp re-anchored the 10 Hz grid (its history was resampled).
    pub re_anchored: bool,
}

/// The prediction stage: tracked objects and ego odometry in, predicted objects out (see the
/// [module docs](self)).
pub struct Node {
    predictor: Arc<jam::Predictor>,
    map: Arc<MapIndex>,
    options: NodeOptions,
    session: Option<Session>,
    /// The current grid's origin (the session's first frame).
    origin: f64,
    raw: RawFrames,
    ego: EgoTrack,
    ids: TrackIds,
    last_stamp: Option<f64>,
    pair_cost: Option<Duration>,
}

/// A stamp in seconds.
pub fn seconds(t: &Time) -> f64 {
    t.sec as f64 + t.nanosec as f64 * 1e-9
}

/// One input object of a cycle: its track id and its session object, or why it has none.
struct Input {
    id: i64,
    object: std::result::Result<Object, String>,
    in_session: bool,
}

impl Node {
    /// A node predicting with `predictor` on the indexed map `map`
    /// ([`jam::session::Session::index_map`]). Errors: `k` or `max_batch` of 0, an ego box
    /// that is negative or not finite.
    pub fn new(
        predictor: Arc<jam::Predictor>,
        map: Arc<MapIndex>,
        options: NodeOptions,
    ) -> Result<Node> {
        if options.k == 0 || options.max_batch == 0 {
            return Err(Error::Invalid(
                "node: k and max_batch must be at least 1".into(),
            ));
        }
        if !options.ego_box.iter().all(|v| v.is_finite() && *v >= 0.0) {
            return Err(Error::Invalid(format!(
                "node: the ego box {:?} must be finite and not negative",
                options.ego_box
            )));
        }
        let forget = RAW_HISTORY;
        Ok(Node {
            predictor,
            map,
            options,
            session: None,
            origin: 0.0,
            raw: RawFrames::default(),
            ego: EgoTrack::default(),
            ids: TrackIds::new(EGO_ID + 1, forget),
            last_stamp: None,
            pair_cost: None,
        })
    }

    /// The options.
    pub fn options(&self) -> &NodeOptions {
        &self.options
    }

    /// Changes the deadline of the cycles from the next one on.
    pub fn set_deadline(&mut self, deadline: Option<Duration>) {
        self.options.deadline = deadline;
        if let Some(session) = self.session.as_mut() {
            session.set_deadline(deadline);
        }
    }

    /// Measures the cost of one pair (a network pass on a synthetic scene) for the first
    /// cycle's deadline; returns the time it took.
    pub fn warm_up(&mut self) -> Result<Duration> {
        let mut session = self.new_session()?;
        let took = session.warm_up()?;
        self.pair_cost = session.pair_cost();
        Ok(took)
    }

    /// Takes an ego odometry message (kept for the tracked-object cycles near its stamp);
    /// returns what was wrong with it (then it is not used).
    pub fn on_odometry(&mut self, odometry: &Odometry) -> Vec<String> {
        let t = seconds(&odometry.header.stamp);
        match convert::ego_object(EGO_ID, odometry, self.options.ego_box) {
            Ok(ego) => {
                self.ego.push(t, ego);
                Vec::new()
            }
            Err(e) => vec![format!("odometry at {t:.3} s is not used: {e}")],
        }
    }

    /// One cycle: the tracked objects at their header stamp → the predicted objects.
    pub fn on_tracked(&mut self, tracked: &TrackedObjects) -> Cycle {
        let start = Instant::now();
        let t = seconds(&tracked.header.stamp);
        let mut warnings = Vec::new();
        let frame_id = &tracked.header.frame_id;
        if !frame_id.is_empty() && frame_id != OUTPUT_FRAME {
            warnings.push(format!(
                "stamp {t:.3} s: frame `{frame_id}` is taken as the map frame"
            ));
        }
        if let Some(last) = self.last_stamp
            && t <= last
        {
            warnings.push(format!(
                "stamp {t:.3} s is not after the previous {last:.3} s: the history restarts \
                 from this frame"
            ));
            self.restart();
        }
        self.last_stamp = Some(t);
        self.ids.forget_before(t);

        let inputs = self.inputs(t, &tracked.objects, &mut warnings);
        let mut objects: Vec<Object> = inputs
            .iter()
            .filter(|i| i.in_session)
            .filter_map(|i| i.object.as_ref().ok().copied())
            .collect();
        let ego = self.ego.at(t);
        match ego {
            Some(e) => objects.push(e),
            None if self.ego.has_samples() => warnings.push(format!(
                "stamp {t:.3} s: no ego odometry within {} s; pairs among the tracked objects",
                ego::MAX_EXTRAPOLATION
            )),
            None => {}
        }
        let frame = Frame {
            time: t,
            objects,
            signals: Vec::new(),
        };
        let re_anchored = match self.observe(frame) {
            Ok(re_anchored) => re_anchored,
            Err(e) => {
                warnings.push(format!(
                    "stamp {t:.3} s: the session refused the frame: {e}"
                ));
                self.session = None;
                false
            }
        };
        let prediction = self.predict(ego.is_some()).unwrap_or_else(|e| {
            warnings.push(format!(
                "stamp {t:.3} s: no prediction ({e}); every object at constant velocity"
            ));
            None
        });
        let network = prediction
            .as_ref()
            .map_or(Duration::ZERO, |p| p.timing.network);
        let out_start = Instant::now();
        let (objects, sources) = answer(&tracked.objects, &inputs, prediction.as_ref());
        let output = PredictedObjects {
            header: Header {
                stamp: tracked.header.stamp,
                frame_id: OUTPUT_FRAME.into(),
            },
            objects,
        };
        let output_time = out_start.elapsed();
        Cycle {
            output,
            sources,
            track_ids: inputs.iter().map(|i| i.id).collect(),
            warnings,
            prediction,
            timing: CycleTiming {
                node: (out_start - start).saturating_sub(network),
                network,
                output: output_time,
            },
            re_anchored,
        }
    }

    /// Forgets the tracks' history and the grid; track ids stay, and so does the ego's
    /// odometry (its own stamps going backwards already replaced the newer samples, and the
    /// sample for this stamp may have arrived just before).
    fn restart(&mut self) {
        self.session = None;
        self.raw.clear();
    }

    fn new_session(&self) -> Result<Session> {
        let mut session = Session::with_index(
            Arc::clone(&self.predictor),
            Arc::clone(&self.map),
            SessionOptions {
                name: SESSION_NAME.into(),
                deadline: self.options.deadline,
                max_batch: self.options.max_batch,
                ..SessionOptions::default()
            },
        )?;
        session.set_pair_cost(self.pair_cost);
        Ok(session)
    }

    /// The cycle's objects: track ids and session objects, with the warnings.
    fn inputs(
        &mut self,
        t: f64,
        objects: &[TrackedObject],
        warnings: &mut Vec<String>,
    ) -> Vec<Input> {
        let mut first: HashMap<i64, usize> = HashMap::new();
        let mut in_session = 0u64;
        let mut over_limit = 0usize;
        let mut inputs = Vec::with_capacity(objects.len());
        for (i, o) in objects.iter().enumerate() {
            let id = self.ids.id(&o.object_id, t);
            let object = convert::tracked_object(id, o);
            let mut usable = object.is_ok();
            if let Err(e) = &object {
                warnings.push(format!(
                    "stamp {t:.3} s: object {i} ({}) stays out of the session: {e}",
                    uuid_hex(&o.object_id.uuid)
                ));
            }
            if let Some(&j) = first.get(&id) {
                warnings.push(format!(
                    "stamp {t:.3} s: object {i} ({}) repeats the UUID of object {j}: only the \
                     first is tracked",
                    uuid_hex(&o.object_id.uuid)
                ));
                usable = false;
            } else {
                first.insert(id, i);
            }
            if usable && in_session >= MAX_FRAME_OBJECTS {
                over_limit += 1;
                usable = false;
            }
            in_session += usable as u64;
            inputs.push(Input {
                id,
                object,
                in_session: usable,
            });
        }
        if over_limit > 0 {
            warnings.push(format!(
                "stamp {t:.3} s: {over_limit} objects past the first {MAX_FRAME_OBJECTS} \
                 (jam::limits::MAX_FRAME_OBJECTS) stay out of the session"
            ));
        }
        inputs
    }

    /// Gives the session `frame`: as it is when it lies on the current grid, else on a new
    /// grid through it after the resampled history. Returns whether it re-anchored.
    fn observe(&mut self, frame: Frame) -> Result<bool> {
        let t = frame.time;
        let on_grid = self.session.as_ref().is_some_and(|s| {
            let current = s.now().map(|(_, step)| step);
            grid_step(self.origin, t)
                .zip(current)
                .is_some_and(|(k, c)| k > c)
        });
        let re_anchored = !on_grid && self.session.is_some();
        // Kept first: the steps just before it interpolate towards it.
        self.raw.push(frame.clone());
        if !on_grid {
            let mut session = self.new_session()?;
            let history = self.raw.resampled_before(t);
            self.origin = history.first().map_or(t, |f| f.time);
            for f in &history {
                session.observe(f)?;
            }
            self.session = Some(session);
        }
        if let Some(session) = self.session.as_mut() {
            session.observe(&frame)?;
        }
        Ok(re_anchored)
    }

    /// The session's prediction of the current frame: around the ego, or of the closest
    /// full-history pairs without one; `None` when no frame was taken.
    fn predict(&mut self, with_ego: bool) -> Result<Option<FramePrediction>> {
        let k = self.options.k;
        let Some(session) = self.session.as_mut() else {
            return Ok(None);
        };
        let prediction = if with_ego {
            let policy = AroundPolicy {
                k,
                ..AroundPolicy::default()
            };
            session.predict_around(EGO_ID, &policy)?
        } else {
            let pairs = closest_full_history_pairs(session, k);
            session.predict(&pairs)?
        };
        self.pair_cost = session.pair_cost();
        Ok(Some(prediction))
    }
}

/// Without an ego: the pairs of `jam replay --lanelet2`
/// ([`Session::full_history_pairs`]), the `k` whose agents are closest now (ties: the rule's
/// order).
fn closest_full_history_pairs(session: &Session, k: usize) -> Vec<(i64, i64)> {
    let at: HashMap<i64, [f64; 2]> = session
        .agents()
        .into_iter()
        .map(|(id, _, s)| (id, [s.x, s.y]))
        .collect();
    let mut pairs = session.full_history_pairs();
    let d = |(a, b): &(i64, i64)| {
        let (p, q) = (at[a], at[b]);
        (p[0] - q[0]).hypot(p[1] - q[1])
    };
    pairs.sort_by(|x, y| d(x).total_cmp(&d(y)));
    pairs.truncate(k);
    pairs
}

/// The answer for every input object, in order, and where each one's paths came from.
fn answer(
    objects: &[TrackedObject],
    inputs: &[Input],
    prediction: Option<&FramePrediction>,
) -> (Vec<PredictedObject>, Vec<PathSource>) {
    // The first pair (in priority order) of each track id: its modes, or why it fell back.
    let mut network: HashMap<i64, (&JointModes, [i64; 2], usize)> = HashMap::new();
    let mut fell_back: HashMap<i64, String> = HashMap::new();
    let mut paired: HashSet<i64> = HashSet::new();
    for pair in prediction.map_or(&[][..], |p| &p.pairs[..]) {
        for (agent, &id) in pair.track_ids.iter().enumerate() {
            if !paired.insert(id) {
                continue;
            }
            match &pair.outcome {
                PairOutcome::Predicted(modes) => {
                    network.insert(id, (modes, pair.track_ids, agent));
                }
                PairOutcome::Fallback { reason, .. } => {
                    fell_back.insert(id, reason.to_string());
                }
            }
        }
    }
    let mut out = Vec::with_capacity(objects.len());
    let mut sources = Vec::with_capacity(objects.len());
    for (o, input) in objects.iter().zip(inputs) {
        let k = &o.kinematics;
        let now = &k.pose_with_covariance.pose;
        let predicted = input
            .in_session
            .then(|| network.get(&input.id))
            .flatten()
            .and_then(|&(modes, pair, agent)| {
                Some((paths::network_paths(now, modes, agent)?, pair, agent))
            });
        let (predicted_paths, source) = match (predicted, &input.object) {
            (Some((paths, pair, agent)), _) => (paths, PathSource::Network { pair, agent }),
            (None, Ok(object)) => {
                let reason = if !input.in_session {
                    "not tracked in the session (see the warnings)".to_string()
                } else if let Some(r) = fell_back.get(&input.id) {
                    r.clone()
                } else {
                    "not paired".to_string()
                };
                (
                    vec![paths::constant_velocity_path(now, object)],
                    PathSource::ConstantVelocity { reason },
                )
            }
            (None, Err(e)) => {
                let p = now.position;
                let paths = if p.x.is_finite() && p.y.is_finite() && p.z.is_finite() {
                    vec![paths::standing_path(now)]
                } else {
                    Vec::new()
                };
                (paths, PathSource::ConstantVelocity { reason: e.clone() })
            }
        };
        out.push(PredictedObject {
            object_id: o.object_id,
            existence_probability: o.existence_probability,
            classification: o.classification.clone(),
            kinematics: PredictedObjectKinematics {
                initial_pose_with_covariance: k.pose_with_covariance,
                initial_twist_with_covariance: k.twist_with_covariance,
                initial_acceleration_with_covariance: k.acceleration_with_covariance,
                predicted_paths,
            },
            shape: o.shape.clone(),
        });
        sources.push(source);
    }
    (out, sources)
}

/// A UUID as 32 hex digits.
pub fn uuid_hex(uuid: &[u8; 16]) -> String {
    uuid.iter().map(|b| format!("{b:02x}")).collect()
}
