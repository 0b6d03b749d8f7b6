//! The 10 Hz loop: a [`Session`] keeps the tracks of what a tracker reports frame by frame
//! and a static HD map indexed once, picks the interacting pairs and predicts them within a
//! deadline.
//!
//! ```no_run
//! use jam::session::{AroundPolicy, Frame, Session, SessionOptions};
//! use std::{sync::Arc, time::Duration};
//! # fn tracker() -> Option<Frame> { None }
//! let predictor = Arc::new(jam::Predictor::load("weights/jam_paper_f16.safetensors", &candle_core::Device::Cpu)?);
//! let map = jam::scene::HdMap::default(); // from WOMD, Lanelet2 or the stack's own HD map
//! let options = SessionOptions { deadline: Some(Duration::from_millis(80)), ..SessionOptions::default() };
//! let mut session = Session::new(predictor, &map, options)?;
//! session.warm_up()?;
//! while let Some(frame) = tracker() {
//!     session.observe(&frame)?;
//!     let out = session.predict_around(42, &AroundPolicy::default())?;
//!     for pair in &out.pairs {
//!         println!("{:?}: fallback {:?}", pair.track_ids, pair.fallback());
//!     }
//! }
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! # Frames and the grid
//!
//! The first frame's time starts a 10 Hz grid. A frame within [`GRID_TOLERANCE`] (±20 ms) of
//! a grid step fills that step; a step without a frame is unobserved for every agent
//! (`valid = 0`, WOMD's convention). Each agent keeps the states of the last 11 steps (the
//! model's history window, the current step last). An agent that was not observed in the
//! whole window — for more than 1.0 s — is dropped: it can no longer change any scene.
//!
//! [`Session::observe`] refuses a frame, with a named error and the session unchanged, when
//! its time is not finite, is not after the previous frame's, lies off the grid or on the
//! previous frame's step; when an id appears twice; when a number is not finite (a live
//! frame is the tracker's own output: a NaN there is a bug to report, not data to mask); when
//! an object type is outside WOMD's 0..=4 or a signal state outside 0..=8; and when it holds
//! more than [`crate::limits::MAX_FRAME_OBJECTS`] objects or
//! [`crate::limits::MAX_FRAME_SIGNALS`] signals.
//!
//! # Scenes: exactly the batch path's
//!
//! Every prediction builds its scenes with [`SceneBuilder`] on the session's map index and a
//! scenario made of the held tracks (their 11-step windows) and the current frame's signals,
//! so a replayed WOMD scenario gives, at its current step, the batch path's scenes bit for bit
//! (the tests replay the shared scenarios). Distance ties among neighbours keep the order of
//! the latest frame's objects (a WOMD frame lists them in track order, as the batch path).
//! The map index is spatial: a frame's work depends on what is near the agents, not on the
//! map's size, with the same lanes and crosswalks as a scan of the whole map. On a map larger
//! than a WOMD crop, lane sequences continue along exit lanes that a crop would cut off, as
//! the reference's search would on that larger map.
//!
//! # Deadline and fallbacks
//!
//! With [`SessionOptions::deadline`], pairs run in the given (priority) order, in batches of
//! at most [`SessionOptions::max_batch`]; before each batch the session estimates its cost
//! from the measured cost per pair (scene building and network; the estimate follows a rise
//! at once and a fall slowly) and runs only as many pairs as fit in the time left. The rest
//! are returned as constant-velocity fallbacks marked [`FallbackReason::Deadline`]. Without a
//! measurement yet, one pair runs first (call [`Session::warm_up`] at start-up to measure
//! before the first frame). Pairs whose agent is not observed now or was observed at fewer
//! than [`SessionOptions::min_history_steps`] steps, and pairs whose scene cannot be built,
//! fall back too, with that reason. A frame is never lost to the network: when a batch fails,
//! the pairs predicted before it are kept, and that batch's pairs and the ones after it fall
//! back with [`FallbackReason::Inference`] and the error.
//!
//! # Threads
//!
//! A session is mutable (`observe` and `predict` take `&mut self`): one thread drives it. The
//! [`Predictor`] is shared (`Arc`), and any number of sessions, on any threads, may use one
//! predictor and one map index ([`Session::with_index`]) at once.

mod around;
mod fallback;
mod history;

pub use crate::scene::nearest_pairs;
pub use crate::scene::{Frame, Object};
pub use crate::scene::{GRID_TOLERANCE, STEP_SECONDS};
pub use crate::scene::{closest_approach, predictable};
pub use around::AroundPolicy;
pub use fallback::{FallbackReason, constant_velocity};

use crate::error::{Error, Result};
use crate::limits::{MAX_HD_MAP_FEATURES, MAX_HD_MAP_POINTS, MAX_SESSION_PAIRS, check};
use crate::modes::{JointModes, TrajectoryPoint};
use crate::predictor::Predictor;
use crate::scene::grid_step;
use crate::scene::input::{Track, TrackState, TrafficSignal};
use crate::scene::map_index::{MapIndex, MapParts};
use crate::scene::validate::check_map_limits;
use crate::scene::{
    AgentMapCache, AgentPair, FUTURE, HISTORY, HdMap, PairMode, ScenarioInput, Scene, SceneArrays,
    SceneBuilder, SceneMeta,
};
use history::AgentHistory;
use std::collections::HashMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The factor on the estimated cost of a batch before it is started under a deadline.
const COST_MARGIN: f64 = 1.25;

/// How a [`Session`] runs.
#[derive(Clone, Debug, PartialEq)]
pub struct SessionOptions {
    /// Names the session in scene names and errors.
    pub name: String,
    /// The time budget of one `predict` call (scene building and network), or none.
    pub deadline: Option<Duration>,
    /// Most pairs in one network batch.
    pub max_batch: usize,
    /// Fewest observed steps among the last 11 for an agent to be predicted by the network
    /// (the model imputes the others from the earliest observed state backwards).
    pub min_history_steps: usize,
}

impl Default for SessionOptions {
    /// No deadline, batches of up to 8 pairs, at least 2 observed steps (the current one and
    /// one before: a single detection gives the network no motion of its own).
    fn default() -> Self {
        SessionOptions {
            name: "session".into(),
            deadline: None,
            max_batch: 8,
            min_history_steps: 2,
        }
    }
}

/// What [`Session::observe`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserveReport {
    /// The grid step the frame filled (0 for the first frame).
    pub step: i64,
    /// Steps between this frame and the previous one that had no frame.
    pub missed_steps: i64,
    /// Agents held after the frame.
    pub agents: usize,
    /// Agents dropped by this frame (unobserved for the whole window).
    pub dropped: usize,
}

/// One pair's result.
#[derive(Clone, Debug, PartialEq)]
pub struct PairResult {
    /// Track ids of agents 0 and 1.
    pub track_ids: [i64; 2],
    /// The network's joint modes, or the fallback.
    pub outcome: PairOutcome,
}

/// The network's prediction for a pair, or its fallback.
#[derive(Clone, Debug, PartialEq)]
pub enum PairOutcome {
    /// Joint modes in the map frame (`JointModes::modes[k].agents[a].global`).
    Predicted(Box<JointModes>),
    /// The constant-velocity extrapolation of both agents (map frame), and why.
    Fallback {
        /// Why the network did not run for this pair.
        reason: FallbackReason,
        /// Agents 0 and 1: 80 points, 0.1 s apart, from 0.1 s after now
        /// ([`constant_velocity`]).
        agents: [Vec<TrajectoryPoint>; 2],
    },
}

impl PairResult {
    /// The fallback reason, `None` when the network predicted the pair.
    pub fn fallback(&self) -> Option<&FallbackReason> {
        match &self.outcome {
            PairOutcome::Predicted(_) => None,
            PairOutcome::Fallback { reason, .. } => Some(reason),
        }
    }

    /// The joint modes, when the network predicted the pair.
    pub fn modes(&self) -> Option<&JointModes> {
        match &self.outcome {
            PairOutcome::Predicted(m) => Some(m),
            PairOutcome::Fallback { .. } => None,
        }
    }
}

/// Where a `predict` call spent its time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PredictTiming {
    /// Building the scenes (snapshot of the tracks, lane and crosswalk search, normalisation).
    pub scenes: Duration,
    /// The network.
    pub network: Duration,
    /// The whole call.
    pub total: Duration,
}

/// The predictions of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct FramePrediction {
    /// The time of the frame predicted from (s, the tracker's clock).
    pub time: f64,
    /// Its grid step.
    pub step: i64,
    /// One result per pair, in the order asked for (priority order).
    pub pairs: Vec<PairResult>,
    /// Where the time went.
    pub timing: PredictTiming,
}

/// One call of [`Session::predict`] in progress: its pairs and what each got so far.
struct FrameWork<'p> {
    pairs: &'p [(i64, i64)],
    /// The frame's grid step.
    current: i64,
    /// Per pair, once decided.
    results: Vec<Option<PairResult>>,
    cache: AgentMapCache,
    timing: PredictTiming,
}

/// The 10 Hz loop's state: held tracks, the indexed map, the cost estimate (see the
/// [module docs](self)).
pub struct Session {
    predictor: Arc<Predictor>,
    map: Arc<MapIndex>,
    options: SessionOptions,
    origin: Option<f64>,
    last_time: Option<f64>,
    current: Option<i64>,
    agents: Vec<AgentHistory>,
    by_id: HashMap<i64, usize>,
    latest_order: Vec<i64>,
    signals: Vec<TrafficSignal>,
    /// Estimated seconds per pair (scene and network).
    pair_cost: Option<f64>,
}

impl Session {
    /// A session on `map`: checks it against the HD-map limits
    /// ([`crate::limits::MAX_HD_MAP_FEATURES`], [`crate::limits::MAX_HD_MAP_POINTS`]) and
    /// indexes it once ([`Session::index_map`]).
    pub fn new(predictor: Arc<Predictor>, map: &HdMap, options: SessionOptions) -> Result<Self> {
        let index = Self::index_map(map, &options.name)?;
        Self::with_index(predictor, Arc::new(index), options)
    }

    /// Checks and indexes an HD map for sessions (lane rows, lane graph, crosswalk rings, the
    /// spatial grid): the work done once at start-up, shareable between sessions.
    pub fn index_map(map: &HdMap, name: &str) -> Result<MapIndex> {
        let parts = MapParts::of_map(map, name);
        check_map_limits(
            &parts,
            ("MAX_HD_MAP_FEATURES", MAX_HD_MAP_FEATURES),
            ("MAX_HD_MAP_POINTS", MAX_HD_MAP_POINTS),
        )?;
        MapIndex::from_parts(parts)
    }

    /// A session on a map indexed before ([`Session::index_map`]).
    pub fn with_index(
        predictor: Arc<Predictor>,
        map: Arc<MapIndex>,
        options: SessionOptions,
    ) -> Result<Self> {
        if options.max_batch == 0 {
            return Err(Error::Invalid(
                "session: max_batch must be at least 1".into(),
            ));
        }
        if options.min_history_steps > HISTORY {
            return Err(Error::Invalid(format!(
                "session: min_history_steps is {}, more than the {HISTORY} steps of the window",
                options.min_history_steps
            )));
        }
        Ok(Session {
            predictor,
            map,
            options,
            origin: None,
            last_time: None,
            current: None,
            agents: Vec::new(),
            by_id: HashMap::new(),
            latest_order: Vec::new(),
            signals: Vec::new(),
            pair_cost: None,
        })
    }

    /// The options.
    pub fn options(&self) -> &SessionOptions {
        &self.options
    }

    /// Sets the time budget of each `predict` call (`None`: no deadline).
    pub fn set_deadline(&mut self, deadline: Option<Duration>) {
        self.options.deadline = deadline;
    }

    /// The map index (shareable with [`Session::with_index`]).
    pub fn map_index(&self) -> &Arc<MapIndex> {
        &self.map
    }

    /// The predictor.
    pub fn predictor(&self) -> &Arc<Predictor> {
        &self.predictor
    }

    /// The current estimate of one pair's cost (scene and network), once measured.
    pub fn pair_cost(&self) -> Option<Duration> {
        self.pair_cost.map(Duration::from_secs_f64)
    }

    /// Sets the estimate of one pair's cost, e.g. to the [`Session::pair_cost`] of a session
    /// on the same predictor that this one replaces (`None`: not measured yet).
    pub fn set_pair_cost(&mut self, cost: Option<Duration>) {
        self.pair_cost = cost.map(|c| c.as_secs_f64());
    }

    /// How many of the last 11 steps track `id` was observed at (`None`: not held).
    pub fn observed_steps(&self, id: i64) -> Option<usize> {
        let current = self.current?;
        let &i = self.by_id.get(&id)?;
        Some(self.agents[i].observed_steps(current))
    }

    /// Whether the session holds track `id` (observed within the last 11 steps).
    pub fn holds(&self, id: i64) -> bool {
        self.by_id.contains_key(&id)
    }

    /// The time and grid step of the latest frame, once one was observed.
    pub fn now(&self) -> Option<(f64, i64)> {
        self.last_time.zip(self.current)
    }

    /// The held agents: (track id, WOMD type, state at the current step — invalid when not
    /// observed now), in the order of the latest frame, then the others.
    pub fn agents(&self) -> Vec<(i64, i32, TrackState)> {
        let Some(current) = self.current else {
            return Vec::new();
        };
        self.ordered()
            .into_iter()
            .map(|i| {
                let a = &self.agents[i];
                (a.id, a.object_type, a.at(current))
            })
            .collect()
    }

    /// Takes one frame (see the [module docs](self) for the grid and what is refused).
    pub fn observe(&mut self, frame: &Frame) -> Result<ObserveReport> {
        let name = &self.options.name;
        let time = frame.time;
        if !time.is_finite() {
            return Err(Error::Invalid(format!(
                "{name}: frame time {time} is not finite"
            )));
        }
        if let Some(last) = self.last_time
            && time <= last
        {
            return Err(Error::Invalid(format!(
                "{name}: frame time {time} s is not after the previous frame's {last} s \
                 (frames must come in time order)"
            )));
        }
        let step = match self.origin {
            None => 0,
            Some(origin) => grid_step(origin, time).ok_or_else(|| {
                Error::Invalid(format!(
                    "{name}: frame time {time} s is off the 10 Hz grid that started at \
                     {origin} s by more than ±{} ms",
                    GRID_TOLERANCE * 1000.0
                ))
            })?,
        };
        if let Some(current) = self.current
            && step <= current
        {
            return Err(Error::Invalid(format!(
                "{name}: frame time {time} s falls on grid step {step}, which the previous \
                 frame already filled"
            )));
        }
        frame.check(name)?;

        // Accepted: apply.
        self.origin.get_or_insert(time);
        let missed = self.current.map_or(0, |c| step - c - 1);
        self.last_time = Some(time);
        self.current = Some(step);
        for object in &frame.objects {
            match self.by_id.get(&object.id) {
                Some(&i) => self.agents[i].observe(object, step),
                None => {
                    self.by_id.insert(object.id, self.agents.len());
                    self.agents.push(AgentHistory::new(object, step));
                }
            }
        }
        let before = self.agents.len();
        let oldest = step - (HISTORY as i64 - 1);
        self.agents.retain(|a| a.last_step >= oldest);
        let dropped = before - self.agents.len();
        if dropped > 0 {
            self.by_id = self
                .agents
                .iter()
                .enumerate()
                .map(|(i, a)| (a.id, i))
                .collect();
        }
        self.latest_order.clear();
        self.latest_order.extend(frame.objects.iter().map(|o| o.id));
        self.signals.clone_from(&frame.signals);
        Ok(ObserveReport {
            step,
            missed_steps: missed,
            agents: self.agents.len(),
            dropped,
        })
    }

    /// Agent indices: the latest frame's objects in its order, then the other held agents.
    fn ordered(&self) -> Vec<usize> {
        let mut seen = vec![false; self.agents.len()];
        let mut order = Vec::with_capacity(self.agents.len());
        for id in &self.latest_order {
            if let Some(&i) = self.by_id.get(id) {
                seen[i] = true;
                order.push(i);
            }
        }
        order.extend((0..self.agents.len()).filter(|&i| !seen[i]));
        order
    }

    /// The held tracks as a scenario at its current step (index 10): each agent's window and
    /// the current signals; and track id → track index.
    fn snapshot(&self, current: i64) -> (ScenarioInput, HashMap<i64, usize>) {
        let order = self.ordered();
        let mut index = HashMap::with_capacity(order.len());
        let tracks = order
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let a = &self.agents[i];
                index.insert(a.id, k);
                Track {
                    id: a.id,
                    object_type: a.object_type,
                    states: a.window(current),
                }
            })
            .collect();
        let mut traffic_signals = vec![Vec::new(); HISTORY - 1];
        traffic_signals.push(self.signals.clone());
        let input = ScenarioInput {
            scenario_id: self.options.name.clone(),
            current_time_index: HISTORY - 1,
            tracks,
            traffic_signals,
            ..ScenarioInput::default()
        };
        (input, index)
    }

    /// The scenes [`Session::predict`] would give the network for `pairs` (each, or its
    /// error), without a deadline: for inspection, pictures and tests.
    pub fn scenes(&self, pairs: &[(i64, i64)]) -> Result<Vec<Result<Scene>>> {
        let name = &self.options.name;
        let Some(current) = self.current else {
            return Err(Error::Invalid(format!(
                "{name}: scenes before any frame was observed"
            )));
        };
        let (input, index) = self.snapshot(current);
        let builder = SceneBuilder::with_map(&input, &self.map)?;
        let mut cache = AgentMapCache::default();
        Ok(pairs
            .iter()
            .map(|&(a, b)| {
                let (Some(&ia), Some(&ib)) = (index.get(&a), index.get(&b)) else {
                    return Err(Error::Invalid(format!(
                        "{name}: pair ({a}, {b}): a track id is not held"
                    )));
                };
                let pair = AgentPair {
                    agents: [ia, ib],
                    interest: false,
                };
                let mut scene = builder
                    .build_cached(pair, PairMode::Test, &mut cache)?
                    .to_scene()?;
                scene.meta.name = Some(format!("{name}_{a}_{b}"));
                Ok(scene)
            })
            .collect())
    }

    /// Predicts `pairs` (track ids of agents 0 and 1, in priority order) from the latest
    /// frame, within the deadline. Errors: no frame observed yet, an id not held, a pair of
    /// one agent with itself, more than [`crate::limits::MAX_SESSION_PAIRS`] pairs. A failure
    /// of the network is not an error of the frame: the pairs of the batches before it keep
    /// their predictions, and the failed batch's pairs and those after it fall back with
    /// [`FallbackReason::Inference`].
    pub fn predict(&mut self, pairs: &[(i64, i64)]) -> Result<FramePrediction> {
        let start = Instant::now();
        let (time, current) = self.check_pairs(pairs)?;
        let (input, index) = self.snapshot(current);
        let map = Arc::clone(&self.map);
        let builder = SceneBuilder::with_map(&input, &map)?;
        let mut frame = FrameWork {
            pairs,
            current,
            results: vec![None; pairs.len()],
            cache: AgentMapCache::default(),
            timing: PredictTiming::default(),
        };
        let runnable = self.set_aside_ineligible(&mut frame);
        frame.timing.scenes += start.elapsed();

        let mut next = 0;
        let mut failure = None;
        while next < runnable.len() && failure.is_none() {
            let n = self.batch_size(runnable.len() - next, start);
            if n == 0 {
                break;
            }
            let batch = &runnable[next..next + n];
            failure = self.run_batch(&builder, &index, batch, &mut frame).err();
            next += n;
        }
        // What did not run: the pairs of a failed batch and after it keep the network's error,
        // the others ran out of time.
        let reason = match failure {
            Some(e) => FallbackReason::Inference {
                error: e.to_string(),
            },
            None => FallbackReason::Deadline,
        };
        for (result, &(a, b)) in frame.results.iter_mut().zip(pairs) {
            if result.is_none() {
                *result = Some(self.fallback([a, b], current, reason.clone()));
            }
        }
        frame.timing.total = start.elapsed();
        Ok(FramePrediction {
            time,
            step: current,
            pairs: frame.results.into_iter().flatten().collect(),
            timing: frame.timing,
        })
    }

    /// The checks of [`Session::predict`] on its pairs; the frame's time and step.
    fn check_pairs(&self, pairs: &[(i64, i64)]) -> Result<(f64, i64)> {
        let name = &self.options.name;
        check(
            "MAX_SESSION_PAIRS",
            MAX_SESSION_PAIRS,
            "pairs",
            format_args!("{name}: predict"),
            pairs.len() as u64,
        )?;
        let (Some(time), Some(current)) = (self.last_time, self.current) else {
            return Err(Error::Invalid(format!(
                "{name}: predict before any frame was observed"
            )));
        };
        for &(a, b) in pairs {
            for id in [a, b] {
                if !self.by_id.contains_key(&id) {
                    return Err(Error::Invalid(format!(
                        "{name}: track id {id} is not held (never observed, or dropped after \
                         1.0 s unobserved)"
                    )));
                }
            }
            if a == b {
                return Err(Error::Invalid(format!(
                    "{name}: pair ({a}, {b}) pairs an agent with itself"
                )));
            }
        }
        Ok((time, current))
    }

    /// Gives the pairs that cannot run (an agent unobserved now or with too short a history)
    /// their fallbacks; the indices of the others, in order.
    fn set_aside_ineligible(&self, frame: &mut FrameWork<'_>) -> Vec<usize> {
        let mut runnable = Vec::with_capacity(frame.pairs.len());
        for (i, &(a, b)) in frame.pairs.iter().enumerate() {
            match self.ineligible(a, b, frame.current) {
                Some(reason) => {
                    frame.results[i] = Some(self.fallback([a, b], frame.current, reason))
                }
                None => runnable.push(i),
            }
        }
        runnable
    }

    /// Builds the scenes of the pairs `batch` (indices into `frame.pairs`) and predicts them
    /// in one batch. A pair whose scene cannot be built falls back with the builder's error;
    /// a network error is returned, and the batch's pairs are left without a result.
    fn run_batch(
        &mut self,
        builder: &SceneBuilder<'_>,
        index: &HashMap<i64, usize>,
        batch: &[usize],
        frame: &mut FrameWork<'_>,
    ) -> Result<()> {
        let batch_start = Instant::now();
        let mut scenes = Vec::with_capacity(batch.len());
        let mut slots = Vec::with_capacity(batch.len());
        for &i in batch {
            let (a, b) = frame.pairs[i];
            let pair = AgentPair {
                agents: [index[&a], index[&b]],
                interest: false,
            };
            let built = builder
                .build_cached(pair, PairMode::Test, &mut frame.cache)
                .and_then(|arrays| arrays.to_scene());
            match built {
                Ok(mut scene) => {
                    scene.meta.name = Some(format!("{}_{a}_{b}", self.options.name));
                    scenes.push(scene);
                    slots.push(i);
                }
                Err(e) => {
                    let reason = FallbackReason::Scene {
                        error: e.to_string(),
                    };
                    frame.results[i] = Some(self.fallback([a, b], frame.current, reason));
                }
            }
        }
        let scenes_done = Instant::now();
        frame.timing.scenes += scenes_done - batch_start;
        let predicted = if scenes.is_empty() {
            Ok(Vec::new())
        } else {
            self.predictor.predict_batch(&scenes)
        };
        frame.timing.network += scenes_done.elapsed();
        for (i, m) in slots.into_iter().zip(predicted?) {
            frame.results[i] = Some(PairResult {
                track_ids: frame.pairs[i].into(),
                outcome: PairOutcome::Predicted(Box::new(m)),
            });
        }
        self.learn_cost(batch_start.elapsed(), batch.len());
        Ok(())
    }

    /// Predicts the ego with its `policy.k` most relevant agents (the rule of
    /// [`AroundPolicy`]), ego as agent 0, most relevant first. Errors as
    /// [`Session::predict`], and an ego that is not observed at the current step.
    pub fn predict_around(&mut self, ego: i64, policy: &AroundPolicy) -> Result<FramePrediction> {
        let pairs = self.pairs_around(ego, policy)?;
        self.predict(&pairs)
    }

    /// The pairs [`Session::predict_around`] would predict, most relevant first. Errors: a
    /// policy whose horizon is not finite and >= 0 or whose max_distance is NaN or negative,
    /// no frame observed yet, an ego not observed now.
    pub fn pairs_around(&self, ego: i64, policy: &AroundPolicy) -> Result<Vec<(i64, i64)>> {
        let name = &self.options.name;
        if !(policy.horizon.is_finite() && policy.horizon >= 0.0) {
            return Err(Error::Invalid(format!(
                "{name}: the around policy's horizon {} s is not a finite number >= 0",
                policy.horizon
            )));
        }
        if policy.max_distance.is_nan() || policy.max_distance < 0.0 {
            return Err(Error::Invalid(format!(
                "{name}: the around policy's max_distance {} m is not a number >= 0",
                policy.max_distance
            )));
        }
        let Some(current) = self.current else {
            return Err(Error::Invalid(format!(
                "{name}: predict before any frame was observed"
            )));
        };
        let ego_state = self
            .by_id
            .get(&ego)
            .map(|&i| self.agents[i].at(current))
            .filter(|s| s.valid)
            .ok_or_else(|| {
                Error::Invalid(format!(
                    "{name}: the ego, track id {ego}, is not observed at the current step"
                ))
            })?;
        let others = self
            .agents
            .iter()
            .filter(|a| a.id != ego && predictable(a.object_type))
            .map(|a| (a.id, a.at(current)));
        Ok(around::rank(&ego_state, others, policy)
            .into_iter()
            .map(|other| (ego, other))
            .collect())
    }

    /// The pairs of `jam replay --lanelet2` now: every agent of a predictable type
    /// ([`predictable`]) observed at all 11 steps with its nearest such agent, in the
    /// session's order ([`nearest_pairs`]).
    pub fn full_history_pairs(&self) -> Vec<(i64, i64)> {
        let full: Vec<(i64, [f64; 2])> = self
            .agents()
            .into_iter()
            .filter(|(id, object_type, s)| {
                s.valid && predictable(*object_type) && self.observed_steps(*id) == Some(HISTORY)
            })
            .map(|(id, _, s)| (id, [s.x, s.y]))
            .collect();
        nearest_pairs(&full)
    }

    /// Runs one synthetic pair through the network to measure the cost per pair (and warm
    /// the caches) before the first frame's deadline. Returns the time it took.
    pub fn warm_up(&mut self) -> Result<Duration> {
        let start = Instant::now();
        self.predictor.predict(&warm_up_scene()?)?;
        let took = start.elapsed();
        self.learn_cost(took, 1);
        Ok(took)
    }

    /// Why the network cannot run for (a, b), if it cannot.
    fn ineligible(&self, a: i64, b: i64, current: i64) -> Option<FallbackReason> {
        for id in [a, b] {
            let agent = &self.agents[self.by_id[&id]];
            if !agent.at(current).valid {
                return Some(FallbackReason::NoCurrentState { track_id: id });
            }
            let observed = agent.observed_steps(current);
            if observed < self.options.min_history_steps {
                return Some(FallbackReason::ShortHistory {
                    track_id: id,
                    observed_steps: observed,
                });
            }
        }
        None
    }

    /// The constant-velocity fallback of a pair, from each agent's latest observation.
    fn fallback(&self, ids: [i64; 2], current: i64, reason: FallbackReason) -> PairResult {
        let agents = ids.map(|id| {
            let agent = &self.agents[self.by_id[&id]];
            let last = agent.last_step.min(current);
            let age = (current - last) as f64 * STEP_SECONDS;
            constant_velocity(&agent.at(last), age, FUTURE)
        });
        PairResult {
            track_ids: ids,
            outcome: PairOutcome::Fallback { reason, agents },
        }
    }

    /// How many of the `left` pairs the next batch takes: all that fit the time left by the
    /// cost estimate with a 25 % margin (the run-to-run spread of a forward pass on a busy
    /// host is about 20 %), at most `max_batch`; one when nothing was measured
    /// yet and time is left; all (up to `max_batch`) without a deadline.
    fn batch_size(&self, left: usize, start: Instant) -> usize {
        let cap = left.min(self.options.max_batch);
        let Some(deadline) = self.options.deadline else {
            return cap;
        };
        let remaining = deadline.saturating_sub(start.elapsed()).as_secs_f64();
        if remaining <= 0.0 {
            return 0;
        }
        match self.pair_cost {
            None => 1,
            Some(cost) => ((remaining / (cost * COST_MARGIN)).floor() as usize).min(cap),
        }
    }

    /// Updates the cost per pair from a batch of `n` that took `took`: up at once, down by a
    /// fifth of the difference.
    fn learn_cost(&mut self, took: Duration, n: usize) {
        let per = took.as_secs_f64() / n.max(1) as f64;
        self.pair_cost = Some(match self.pair_cost {
            Some(old) if per < old => 0.8 * old + 0.2 * per,
            _ => per,
        });
    }
}

/// The frames a tracker would have reported for a recorded scenario: one per step, at
/// `0.1 × step` s, with the objects valid at that step (in track order; states with a
/// non-finite value left out, as the batch path treats them as invalid) and the step's
/// signal states.
pub fn scenario_frames(input: &ScenarioInput) -> Vec<Frame> {
    let steps = input
        .tracks
        .iter()
        .map(|t| t.states.len())
        .max()
        .unwrap_or(0);
    (0..steps)
        .map(|step| Frame {
            time: step as f64 * STEP_SECONDS,
            objects: input
                .tracks
                .iter()
                .filter_map(|t| {
                    let s = t.states.get(step)?;
                    (s.valid && s.is_finite()).then(|| Object::from_state(t.id, t.object_type, s))
                })
                .collect(),
            signals: input.traffic_signals.get(step).cloned().unwrap_or_default(),
        })
        .collect()
}

/// A plain two-vehicle scene for [`Session::warm_up`]: both driving along x at 10 m/s, 10 m
/// apart, no map.
fn warm_up_scene() -> Result<Scene> {
    use crate::scene::{
        CROSSWALK_DIM, CROSSWALK_POINTS, CROSSWALKS, LANE_DIM, LANE_POINTS, LANES, NEIGHBORS,
        PREDICTED, STATE_DIM,
    };
    let row = |x: f32| [x, 0.0, 0.0, 10.0, 0.0, 4.5, 2.0, 1.5, 1.0];
    let agent = |x0: f32| -> Vec<f32> {
        (0..HISTORY)
            .flat_map(|t| row(x0 + (t as f32 - 10.0)))
            .collect()
    };
    let mut neighbors_state = vec![0f32; NEIGHBORS * HISTORY * STATE_DIM];
    neighbors_state[..HISTORY * STATE_DIM].copy_from_slice(&agent(10.0));
    Scene::new(
        SceneArrays {
            ego_state: agent(0.0),
            neighbors_state,
            map_lanes: vec![0.0; PREDICTED * LANES * LANE_POINTS * LANE_DIM],
            map_crosswalks: vec![0.0; PREDICTED * CROSSWALKS * CROSSWALK_POINTS * CROSSWALK_DIM],
        },
        SceneMeta::default(),
    )
}
