//! Evaluating a model on WOMD scenario files: every scenario's test-style pair is built,
//! predicted and scored with Waymo's interaction metrics ([`crate::metrics`]). This is what
//! `jam eval` runs.
//!
//! ```no_run
//! use jam::eval::{EvalOptions, evaluate_files};
//! use jam::Predictor;
//! let predictor = Predictor::load("weights/jam_paper_f16.safetensors", &candle_core::Device::Cpu)?;
//! let options = EvalOptions { jobs: 2, ..EvalOptions::default() };
//! let files = ["womd_scenario_input.tfrecord".into()];
//! let summary = evaluate_files(&files, &options, &|s| predictor.predict_batch(s), &|_| {})?;
//! println!("{}", summary.report().metrics.table(&options.config));
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! # Streaming and threads
//!
//! The calling thread reads the TFRecord files one record at a time and hands the raw records
//! through a bounded queue (two records per worker) to `jobs` worker threads. Each worker
//! decodes its record, builds the scenario's pairs ([`scenario_pairs`]), predicts them in one
//! batch and adds them to its own [`MetricsAccumulator`]; the accumulators are merged at the
//! end ([`MetricsAccumulator::merge`] is exact), so the report is bit-identical whatever `jobs`
//! is and however the records were shared out. Memory holds at most the queued records plus
//! one scenario per worker, whatever the number of files; only the list of skipped items
//! grows, with the number of failures.
//!
//! A record is the unit of work: all pairs of one scenario are predicted in one batch, so the
//! batch composition (which changes the network's last bits, see the golden README) does not
//! depend on the scheduling either.
//!
//! # Failures
//!
//! Nothing that is wrong with one record, scenario or pair stops the evaluation: it becomes a
//! [`Skipped`] entry (with the stage it failed at and why) and the rest is scored. Files that
//! cannot be opened are an error before anything runs. A broken TFRecord framing ends that file
//! (nothing after it can be trusted) with a [`SkipStage::Read`] entry; the next file goes on.
//!
//! # Sharded evaluation
//!
//! [`EvalOptions::shard`] takes every N-th record across the input files ([`RecordShard`]);
//! [`stats::EvalStats`] writes a shard's raw statistics to disk and [`stats::merge`] pools any
//! number of them into the summary a single run over all the inputs gives, bit for bit.

pub mod baseline;
pub mod compare;
mod shard;
pub mod stats;

pub use shard::RecordShard;

use crate::error::{Error, Result};
use crate::metrics::{
    EvalScenario, EvalState, EvalTrack, MetricsAccumulator, MetricsReport, MotionMetricsConfig,
    ObjectType,
};
use crate::modes::JointModes;
use crate::scene::scenario_pairs;
use crate::scene::{PairMode, ScenarioInput, Scene};
use crate::sources::womd::{TfRecordReader, decode_scenario};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, sync_channel};
use std::sync::{Arc, Mutex};

/// Every track of `input` as the metrics read it: all states in the global frame (x, y, box
/// length and width, heading, velocity, validity), the object type from its WOMD code. Fails on
/// an object type outside WOMD's table. A state with a non-finite value is invalid (the rule of
/// [`crate::scene::input`]).
pub fn eval_tracks(input: &ScenarioInput) -> Result<Vec<EvalTrack>> {
    input
        .tracks
        .iter()
        .map(|track| {
            let object_type = ObjectType::from_womd(track.object_type).ok_or_else(|| {
                Error::Invalid(format!(
                    "scenario {}: track {} has object type {}, outside WOMD's 0..=4",
                    input.scenario_id, track.id, track.object_type
                ))
            })?;
            let states = track
                .states
                .iter()
                .map(|s| {
                    if s.is_finite() {
                        *s
                    } else {
                        Default::default()
                    }
                })
                .map(|s| EvalState {
                    x: s.x,
                    y: s.y,
                    length: s.length,
                    width: s.width,
                    heading: s.heading,
                    vx: s.vx,
                    vy: s.vy,
                    valid: s.valid,
                })
                .collect();
            Ok(EvalTrack {
                id: track.id,
                object_type,
                states,
            })
        })
        .collect()
}

/// Where an evaluation item failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SkipStage {
    /// The file could not be read: I/O error or broken TFRecord framing (the rest of the file
    /// is not read).
    Read,
    /// The record is not a WOMD `Scenario` proto.
    Decode,
    /// The scenario yields no pair (e.g. a tracks_to_predict list the reference's test mode
    /// cannot handle).
    Scenario,
    /// The scene builder rejected this pair.
    Pair,
    /// The network failed on the scenario's batch.
    Predict,
    /// The metrics rejected the pair's prediction or ground truth.
    Score,
    /// Not a failure: a documented rule left part of the scenario out (a track state with a
    /// non-finite value treated as invalid, a map feature with one left out; see
    /// [`ScenarioInput::warnings`]), and the scenario was still scored.
    Warning,
}

impl SkipStage {
    /// Whether the input itself is broken (read or decode), as opposed to valid data the
    /// pipeline cannot score.
    pub fn is_input_error(self) -> bool {
        matches!(self, SkipStage::Read | SkipStage::Decode)
    }
}

/// Something that was not scored, and why.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Skipped {
    /// The input file.
    pub file: String,
    /// The record's index in the file (0-based), when the failure concerns one record.
    pub record: Option<usize>,
    /// The scenario id, when the record decoded.
    pub scenario_id: Option<String>,
    /// The pair's name (`<scenario>_<a>_<b>_<interest|r>`), for a pair-level failure.
    pub pair: Option<String>,
    /// Where it failed.
    pub stage: SkipStage,
    /// What went wrong.
    pub error: String,
}

impl std::fmt::Display for SkipStage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SkipStage::Read => "read",
            SkipStage::Decode => "decode",
            SkipStage::Scenario => "scenario",
            SkipStage::Pair => "pair",
            SkipStage::Predict => "predict",
            SkipStage::Score => "score",
            SkipStage::Warning => "warning",
        })
    }
}

impl std::fmt::Display for Skipped {
    /// `<file>[, record <i>][, scenario <id>][, pair <name>] (<stage>): <error>`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(r) = self.record {
            write!(f, ", record {r}")?;
        }
        if let Some(id) = &self.scenario_id {
            write!(f, ", scenario {id}")?;
        }
        if let Some(pair) = &self.pair {
            write!(f, ", pair {pair}")?;
        }
        write!(f, " ({}): {}", self.stage, self.error)
    }
}

/// How much was read, scored and skipped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct EvalCounts {
    /// Input files.
    pub files: u64,
    /// TFRecord records read intact.
    pub records: u64,
    /// Records decoded into scenarios.
    pub scenarios: u64,
    /// Pairs predicted and scored (the metrics' "scenarios").
    pub pairs_scored: u64,
    /// Entries in the skipped list that were not scored (every stage but
    /// [`SkipStage::Warning`]).
    pub skipped: u64,
    /// Entries in the skipped list that are warnings ([`SkipStage::Warning`]): a documented rule
    /// left part of a scenario out, and the scenario was still scored.
    #[serde(default)]
    pub warnings: u64,
    /// Skipped entries that are broken input ([`SkipStage::is_input_error`]).
    pub input_errors: u64,
}

impl EvalCounts {
    fn add(&mut self, other: &EvalCounts) {
        self.files += other.files;
        self.records += other.records;
        self.scenarios += other.scenarios;
        self.pairs_scored += other.pairs_scored;
        self.skipped += other.skipped;
        self.warnings += other.warnings;
        self.input_errors += other.input_errors;
    }
}

/// What [`evaluate_files`] does.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalOptions {
    /// Worker threads (at least 1). Each worker has its own accumulator; the network's matrix
    /// products run on candle's shared rayon pool (`RAYON_NUM_THREADS`, default: the cores)
    /// whatever the number of workers.
    pub jobs: usize,
    /// Which pairs to score: [`PairMode::Test`] (the default: the one interactive pair per
    /// scenario, as the challenge scores) or [`PairMode::Training`] (every pair the reference
    /// preprocessing writes, both orders of each).
    pub pair_mode: PairMode,
    /// The metrics configuration (the challenge's by default).
    pub config: MotionMetricsConfig,
    /// Which records to take (all by default).
    pub shard: RecordShard,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            jobs: 1,
            pair_mode: PairMode::Test,
            config: MotionMetricsConfig::default(),
            shard: RecordShard::default(),
        }
    }
}

/// Progress of [`evaluate_files`], reported as it happens (from the worker threads, so in no
/// particular order across records).
#[derive(Clone, Copy, Debug)]
pub enum EvalEvent<'a> {
    /// The reader opened input file `index` (0-based).
    FileStarted {
        /// The file's index among the inputs.
        index: usize,
        /// The file.
        path: &'a Path,
    },
    /// A record was processed completely: `scored` pairs were added to the metrics and
    /// `skipped` were not (a read error is a record with nothing scored).
    RecordDone {
        /// The scenario id, when the record decoded.
        scenario_id: Option<&'a str>,
        /// Pairs scored.
        scored: usize,
        /// What was skipped.
        skipped: &'a [Skipped],
    },
}

/// The predictor [`evaluate_files`] calls: scenes in, their joint modes out (in order).
pub type PredictFn<'a> = dyn Fn(&[Scene]) -> Result<Vec<JointModes>> + Sync + 'a;

/// The progress callback of [`evaluate_files`].
pub type EventFn<'a> = dyn Fn(EvalEvent<'_>) + Sync + 'a;

/// The result of [`evaluate_files`]: the pooled metrics statistics, the counts and the skipped
/// items (in input order: file, record, pair name).
#[derive(Clone, Debug, PartialEq)]
pub struct EvalSummary {
    /// The statistics of every scored pair.
    pub accumulator: MetricsAccumulator,
    /// Counts.
    pub counts: EvalCounts,
    /// What was not scored.
    pub skipped: Vec<Skipped>,
    /// The sort key of each skipped item (input file, record, position in the record), for
    /// merging summaries in input order.
    order: Vec<SkipKey>,
}

/// The machine-readable report of an evaluation (`jam eval --json`): the metrics report's
/// fields (`breakdown`, `avg`, `vehicle_avg`, `scenarios`, as `jam metrics --json`), plus
/// `counts` and `skipped`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalReport {
    /// The metrics.
    #[serde(flatten)]
    pub metrics: MetricsReport,
    /// Counts.
    pub counts: EvalCounts,
    /// What was not scored, in input order.
    pub skipped: Vec<Skipped>,
}

impl EvalSummary {
    /// The metrics of the scored pairs, with the counts and skipped items.
    pub fn report(&self) -> EvalReport {
        EvalReport {
            metrics: self.accumulator.finish(),
            counts: self.counts,
            skipped: self.skipped.clone(),
        }
    }
}

/// A record on its way to a worker.
struct Job {
    file: usize,
    record: usize,
    bytes: Vec<u8>,
}

/// Sort key of a skipped entry: file, record, then position within the record.
type SkipKey = (usize, usize, usize);

/// One worker's (or the reader's) share of the results.
struct Shard {
    accumulator: MetricsAccumulator,
    counts: EvalCounts,
    skipped: Vec<(SkipKey, Skipped)>,
}

impl Shard {
    fn new(config: &MotionMetricsConfig) -> Result<Shard> {
        Ok(Shard {
            accumulator: MetricsAccumulator::new(config.clone())?,
            counts: EvalCounts::default(),
            skipped: Vec::new(),
        })
    }

    fn merge(&mut self, other: Shard) -> Result<()> {
        self.accumulator.merge(other.accumulator)?;
        self.counts.add(&other.counts);
        self.skipped.extend(other.skipped);
        Ok(())
    }
}

/// Checks that every file can be opened (the error names the first that cannot).
pub fn check_inputs(files: &[PathBuf]) -> Result<()> {
    for path in files {
        std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    }
    Ok(())
}

/// Scores every scenario record of `files` with `predict` (see the [module docs](self)).
///
/// Fails before doing anything if `jobs` is 0, the configuration is invalid or a file cannot be
/// opened; everything else that goes wrong is a [`Skipped`] entry of the summary. `on_event` is
/// called as files start and records finish (for progress displays).
pub fn evaluate_files(
    files: &[PathBuf],
    options: &EvalOptions,
    predict: &PredictFn<'_>,
    on_event: &EventFn<'_>,
) -> Result<EvalSummary> {
    if options.jobs == 0 {
        return Err(Error::Invalid("jobs must be at least 1".into()));
    }
    options.config.validate()?;
    options.shard.validate()?;
    check_inputs(files)?;
    let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();

    let mut total = Shard::new(&options.config)?;
    total.counts.files = (0..files.len())
        .filter(|&i| options.shard.takes_file(i))
        .count() as u64;
    let (sender, receiver) = sync_channel::<Job>(2 * options.jobs);
    let receiver = Arc::new(Mutex::new(receiver));
    let shards = std::thread::scope(|scope| -> Result<Vec<Shard>> {
        let workers: Vec<_> = (0..options.jobs)
            .map(|_| {
                let receiver = Arc::clone(&receiver);
                let names = &names;
                scope.spawn(move || worker(&receiver, names, options, predict, on_event))
            })
            .collect();
        // Only the workers hold the receiver now: if they all stop, sending fails.
        drop(receiver);
        let mut reader = Shard::new(&options.config)?;
        // Position of the next record over all files, for `options.shard`.
        let mut position = 0u64;
        'files: for (index, path) in files.iter().enumerate() {
            on_event(EvalEvent::FileStarted { index, path });
            let records = match TfRecordReader::open(path) {
                Ok(r) => r,
                Err(e) => {
                    if options.shard.takes_file(index) {
                        read_error(&mut reader, &names, index, None, e, on_event);
                    }
                    continue;
                }
            };
            for (record, bytes) in records.enumerate() {
                let mine = options.shard.takes_record(position);
                position += 1;
                if !mine {
                    continue;
                }
                match bytes {
                    Ok(bytes) => {
                        reader.counts.records += 1;
                        let job = Job {
                            file: index,
                            record,
                            bytes,
                        };
                        if sender.send(job).is_err() {
                            // Every worker has stopped (only a panic does that); joining
                            // below reports it.
                            break 'files;
                        }
                    }
                    Err(e) => read_error(&mut reader, &names, index, Some(record), e, on_event),
                }
            }
        }
        drop(sender);
        let mut shards = vec![reader];
        for handle in workers {
            let shard = handle
                .join()
                .map_err(|_| Error::Invalid("an evaluation worker thread panicked".into()))??;
            shards.push(shard);
        }
        Ok(shards)
    })?;
    for shard in shards {
        total.merge(shard)?;
    }
    total.skipped.sort_by_key(|(key, _)| *key);
    let (order, skipped) = total.skipped.into_iter().unzip();
    Ok(EvalSummary {
        accumulator: total.accumulator,
        counts: total.counts,
        skipped,
        order,
    })
}

/// Records a read error of file `file` (at `record`, or opening it).
fn read_error(
    shard: &mut Shard,
    names: &[String],
    file: usize,
    record: Option<usize>,
    error: Error,
    on_event: &EventFn<'_>,
) {
    let skipped = Skipped {
        file: names[file].clone(),
        record,
        scenario_id: None,
        pair: None,
        stage: SkipStage::Read,
        error: error.to_string(),
    };
    on_event(EvalEvent::RecordDone {
        scenario_id: None,
        scored: 0,
        skipped: std::slice::from_ref(&skipped),
    });
    shard.counts.skipped += 1;
    shard.counts.input_errors += 1;
    shard
        .skipped
        .push(((file, record.unwrap_or(usize::MAX), 0), skipped));
}

/// A worker: takes records until the queue closes.
fn worker(
    receiver: &Mutex<Receiver<Job>>,
    names: &[String],
    options: &EvalOptions,
    predict: &PredictFn<'_>,
    on_event: &EventFn<'_>,
) -> Result<Shard> {
    let mut shard = Shard::new(&options.config)?;
    loop {
        // Hold the lock only to take one job.
        let job = match receiver.lock() {
            Ok(r) => r.recv(),
            Err(_) => break,
        };
        let Ok(job) = job else { break };
        evaluate_record(&mut shard, job, names, options, predict, on_event);
    }
    Ok(shard)
}

/// Decodes, builds, predicts and scores one record into `shard`.
fn evaluate_record(
    shard: &mut Shard,
    job: Job,
    names: &[String],
    options: &EvalOptions,
    predict: &PredictFn<'_>,
    on_event: &EventFn<'_>,
) {
    let file = &names[job.file];
    let mut skipped: Vec<Skipped> = Vec::new();
    let skip = |skipped: &mut Vec<Skipped>,
                scenario_id: Option<&str>,
                pair: Option<&str>,
                stage,
                error: &Error| {
        skipped.push(Skipped {
            file: file.clone(),
            record: Some(job.record),
            scenario_id: scenario_id.map(str::to_string),
            pair: pair.map(str::to_string),
            stage,
            error: error.to_string(),
        });
    };
    let source = format!("{file}: record {}", job.record);
    let mut scored = 0usize;
    let mut scenario_id = None;
    match decode_scenario(&job.bytes, &source) {
        Err(e) => skip(&mut skipped, None, None, SkipStage::Decode, &e),
        Ok(input) => {
            drop(job.bytes);
            shard.counts.scenarios += 1;
            let id = input.scenario_id.clone();
            skipped.extend(input.warnings().into_iter().map(|warning| Skipped {
                file: file.clone(),
                record: Some(job.record),
                scenario_id: Some(id.clone()),
                pair: None,
                stage: SkipStage::Warning,
                error: warning,
            }));
            scored = score_scenario(
                &mut shard.accumulator,
                &input,
                options,
                predict,
                &mut |pair: Option<&str>, stage: SkipStage, e: &Error| {
                    skip(&mut skipped, Some(&id), pair, stage, e)
                },
            );
            scenario_id = Some(id);
        }
    }
    on_event(EvalEvent::RecordDone {
        scenario_id: scenario_id.as_deref(),
        scored,
        skipped: &skipped,
    });
    shard.counts.pairs_scored += scored as u64;
    let warnings = skipped
        .iter()
        .filter(|s| s.stage == SkipStage::Warning)
        .count() as u64;
    shard.counts.warnings += warnings;
    shard.counts.skipped += skipped.len() as u64 - warnings;
    shard.counts.input_errors += skipped.iter().filter(|s| s.stage.is_input_error()).count() as u64;
    shard.skipped.extend(
        skipped
            .into_iter()
            .enumerate()
            .map(|(i, s)| ((job.file, job.record, i), s)),
    );
}

/// Builds, predicts and scores the pairs of one scenario into `accumulator`; returns how many
/// were scored and reports each failure (pair name when it concerns one pair) to `skip`.
fn score_scenario(
    accumulator: &mut MetricsAccumulator,
    input: &ScenarioInput,
    options: &EvalOptions,
    predict: &PredictFn<'_>,
    skip: &mut dyn FnMut(Option<&str>, SkipStage, &Error),
) -> usize {
    let pairs = match scenario_pairs(input, options.pair_mode) {
        Ok(p) => p,
        Err(e) => {
            skip(None, SkipStage::Scenario, &e);
            return 0;
        }
    };
    let mut names = Vec::new();
    let mut scenes = Vec::new();
    for pair in pairs {
        match pair.scene {
            Ok(scene) => {
                names.push(pair.name);
                scenes.push(scene);
            }
            Err(e) => skip(Some(&pair.name), SkipStage::Pair, &e),
        }
    }
    if scenes.is_empty() {
        return 0;
    }
    let tracks = match eval_tracks(input) {
        Ok(t) => t,
        Err(e) => {
            names
                .iter()
                .for_each(|n| skip(Some(n), SkipStage::Score, &e));
            return 0;
        }
    };
    let predictions = predict(&scenes).and_then(|p| {
        if p.len() == scenes.len() {
            Ok(p)
        } else {
            Err(Error::Invalid(format!(
                "the predictor returned {} predictions for {} scenes",
                p.len(),
                scenes.len()
            )))
        }
    });
    let predictions = match predictions {
        Ok(p) => p,
        Err(e) => {
            names
                .iter()
                .for_each(|n| skip(Some(n), SkipStage::Predict, &e));
            return 0;
        }
    };
    let config = accumulator.config().clone();
    let mut scored = 0;
    for (name, prediction) in names.iter().zip(&predictions) {
        let added = EvalScenario::from_joint_modes(prediction, tracks.clone(), &config)
            .and_then(|scenario| accumulator.add(&scenario));
        match added {
            Ok(()) => scored += 1,
            Err(e) => skip(Some(name), SkipStage::Score, &e),
        }
    }
    scored
}

#[cfg(test)]
mod tests {
    //! The streaming and merge logic on synthetic scenarios with a stand-in predictor (no
    //! fixtures, no network).

    use super::*;
    use crate::modes::RawOutputs;
    use crate::scene::{FUTURE, HISTORY, STATE_DIM};
    use crate::sources::womd::proto;
    use crate::sources::womd::tfrecord::encode_record;
    use prost::Message;

    /// A vehicle along +x from `(x0, y0)` at step 10 with speed `v`.
    fn track(id: i32, object_type: i32, x0: f64, y0: f64, v: f32) -> proto::Track {
        proto::Track {
            id,
            object_type,
            states: (0..91)
                .map(|t| proto::ObjectState {
                    center_x: x0 + v as f64 * 0.1 * (t as f64 - 10.0),
                    center_y: y0 + 0.02 * (t as f64 - 10.0).powi(2) * (id % 3) as f64,
                    center_z: 0.0,
                    length: 4.5,
                    width: 2.0,
                    height: 1.5,
                    heading: 0.0,
                    velocity_x: v,
                    velocity_y: 0.0,
                    valid: true,
                })
                .collect(),
        }
    }

    /// Scenario `k`: two vehicles (or a vehicle and a pedestrian) on a lane, a parked car.
    fn scenario(k: usize) -> proto::Scenario {
        let lane = proto::MapFeature {
            id: 1,
            feature_data: Some(proto::FeatureData::Lane(proto::LaneCenter {
                speed_limit_mph: 25.0,
                polyline: (0..=300)
                    .map(|i| proto::MapPoint {
                        x: i as f64,
                        y: 50.0,
                        z: 0.0,
                    })
                    .collect(),
                ..Default::default()
            })),
        };
        let second_type = if k.is_multiple_of(2) { 1 } else { 2 };
        proto::Scenario {
            scenario_id: format!("synthetic{k}"),
            current_time_index: 10,
            tracks: vec![
                track(7, 1, 100.0, 50.0, 8.0 + k as f32),
                track(8, second_type, 115.0 + k as f64, 51.0, 5.0),
                track(9, 1, 160.0, 47.0, 0.0),
            ],
            map_features: vec![lane],
            tracks_to_predict: vec![
                proto::RequiredPrediction {
                    track_index: 0,
                    ..Default::default()
                },
                proto::RequiredPrediction {
                    track_index: 1,
                    ..Default::default()
                },
            ],
            objects_of_interest: vec![7, 8],
            ..Default::default()
        }
    }

    /// Constant-velocity modes at six speed factors, the faster ones more likely.
    pub(super) fn fake_predict(scenes: &[Scene]) -> Result<Vec<JointModes>> {
        let (m, k, t) = (1, 6, FUTURE);
        Ok(scenes
            .iter()
            .map(|scene| {
                let current = |rows: &[f32]| {
                    let r = &rows[(HISTORY - 1) * STATE_DIM..];
                    (r[0], r[1], r[3], r[4])
                };
                let agents = [
                    current(scene.ego_state()),
                    current(&scene.neighbors_state()[..HISTORY * STATE_DIM]),
                ];
                let mut joint = Vec::with_capacity(2 * k * t * 4);
                for (x, y, vx, vy) in agents {
                    for j in 0..k {
                        let f = 0.7 + 0.1 * j as f32;
                        for s in 0..t {
                            let dt = 0.1 * (s + 1) as f32 * f;
                            joint.extend([x + vx * dt, y + vy * dt, 0.0, 0.0]);
                        }
                    }
                }
                let raw = RawOutputs {
                    marginal_interactions: joint[..t * 4]
                        .iter()
                        .chain(&joint[k * t * 4..(k + 1) * t * 4])
                        .copied()
                        .collect(),
                    marginal_scores: vec![0.0; 2 * m],
                    joint_interactions: joint,
                    joint_scores: (0..2 * k).map(|i| (i % k) as f32 * 0.3).collect(),
                    marginal_modes: m,
                    joint_modes: k,
                    future_len: t,
                };
                JointModes::from_raw(scene, raw)
            })
            .collect())
    }

    /// Six good scenarios, one without tracks_to_predict, one undecodable record; then a second
    /// file of two good scenarios and a truncated record.
    pub(super) fn write_inputs(dir: &Path) -> Vec<PathBuf> {
        let mut first = Vec::new();
        for k in 0..6 {
            if k == 3 {
                let mut bad = scenario(9);
                bad.tracks_to_predict.clear();
                bad.objects_of_interest.clear();
                first.extend(encode_record(&bad.encode_to_vec()));
                // Field 1 with wire type 7, which does not exist.
                first.extend(encode_record(b"\x0f\x00"));
            }
            first.extend(encode_record(&scenario(k).encode_to_vec()));
        }
        let mut second = Vec::new();
        for k in 6..8 {
            second.extend(encode_record(&scenario(k).encode_to_vec()));
        }
        let last = encode_record(&scenario(8).encode_to_vec());
        second.extend(&last[..last.len() / 2]);
        let paths = vec![dir.join("a.tfrecord"), dir.join("b.tfrecord")];
        std::fs::write(&paths[0], first).unwrap();
        std::fs::write(&paths[1], second).unwrap();
        paths
    }

    #[test]
    fn any_number_of_workers_gives_the_same_summary() {
        let dir = tempfile::tempdir().unwrap();
        let files = write_inputs(dir.path());
        let run = |jobs| {
            let options = EvalOptions {
                jobs,
                ..EvalOptions::default()
            };
            let events = Mutex::new((0usize, 0usize));
            let summary = evaluate_files(&files, &options, &fake_predict, &|e| {
                if let EvalEvent::RecordDone { scored, .. } = e {
                    let mut n = events.lock().unwrap();
                    n.0 += 1;
                    n.1 += scored;
                }
            })
            .unwrap();
            (summary, events.into_inner().unwrap())
        };
        let (one, events) = run(1);
        assert_eq!(
            one.counts,
            EvalCounts {
                files: 2,
                records: 10,
                scenarios: 9,
                pairs_scored: 8,
                skipped: 3,
                warnings: 0,
                input_errors: 2,
            }
        );
        // 10 intact records and the truncated one; 8 pairs scored.
        assert_eq!(events, (11, 8));
        let stages: Vec<(SkipStage, Option<usize>)> =
            one.skipped.iter().map(|s| (s.stage, s.record)).collect();
        assert_eq!(
            stages,
            [
                (SkipStage::Scenario, Some(3)),
                (SkipStage::Decode, Some(4)),
                (SkipStage::Read, Some(2)),
            ]
        );
        assert_eq!(one.skipped[0].scenario_id.as_deref(), Some("synthetic9"));
        assert!(one.skipped[2].file.ends_with("b.tfrecord"));
        assert_eq!(one.accumulator.scenarios(), 8);
        let report = one.report();
        assert!(report.metrics.breakdown.contains_key("TYPE_PEDESTRIAN_5"));
        assert!(report.metrics.breakdown.contains_key("TYPE_VEHICLE_15"));
        for jobs in [2, 3, 8] {
            assert_eq!(run(jobs).0, one, "jobs = {jobs}");
        }

        // The same as scoring the good scenarios one by one into one accumulator.
        let mut expected = MetricsAccumulator::new(MotionMetricsConfig::default()).unwrap();
        for k in 0..8 {
            let input = ScenarioInput::from(scenario(k));
            let pairs = scenario_pairs(&input, PairMode::Test).unwrap();
            assert_eq!(pairs.len(), 1);
            let scene = pairs.into_iter().next().unwrap().scene.unwrap();
            let modes = fake_predict(std::slice::from_ref(&scene)).unwrap();
            let s = EvalScenario::from_joint_modes(
                &modes[0],
                eval_tracks(&input).unwrap(),
                &MotionMetricsConfig::default(),
            )
            .unwrap();
            expected.add(&s).unwrap();
        }
        assert_eq!(one.accumulator, expected);
    }

    #[test]
    fn a_missing_file_fails_before_anything_runs() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing.tfrecord");
        let called = Mutex::new(false);
        let err = evaluate_files(
            std::slice::from_ref(&missing),
            &EvalOptions::default(),
            &|_: &[Scene]| {
                *called.lock().unwrap() = true;
                Ok(Vec::new())
            },
            &|_| {},
        )
        .unwrap_err();
        assert!(err.to_string().contains("missing.tfrecord"), "{err}");
        assert!(!*called.lock().unwrap());
        let zero = EvalOptions {
            jobs: 0,
            ..EvalOptions::default()
        };
        assert!(evaluate_files(&[], &zero, &fake_predict, &|_| {}).is_err());
    }

    #[test]
    fn a_failing_predictor_skips_the_pairs() {
        let dir = tempfile::tempdir().unwrap();
        let files = write_inputs(dir.path());
        let summary = evaluate_files(
            &files[1..],
            &EvalOptions::default(),
            &|_: &[Scene]| Err(Error::Invalid("no network today".into())),
            &|_| {},
        )
        .unwrap();
        assert_eq!(summary.counts.pairs_scored, 0);
        assert_eq!(summary.counts.skipped, 3);
        assert_eq!(summary.skipped[0].stage, SkipStage::Predict);
        assert_eq!(
            summary.skipped[0].pair.as_deref(),
            Some("synthetic6_1_0_interest")
        );
        assert!(summary.skipped[0].error.contains("no network today"));
    }

    /// A warning (a non-finite track state treated as invalid) is listed with the skipped
    /// items but counted apart: the scenario was scored.
    #[test]
    fn warnings_are_counted_apart_from_skipped_items() {
        let dir = tempfile::tempdir().unwrap();
        let mut warned = scenario(0);
        warned.tracks[2].states[5].center_x = f64::NAN;
        let path = dir.path().join("warned.tfrecord");
        std::fs::write(&path, encode_record(&warned.encode_to_vec())).unwrap();
        let summary =
            evaluate_files(&[path], &EvalOptions::default(), &fake_predict, &|_| {}).unwrap();
        assert_eq!(summary.counts.pairs_scored, 1);
        assert_eq!(summary.counts.skipped, 0);
        assert_eq!(summary.counts.warnings, 1);
        let [item] = &summary.skipped[..] else {
            panic!("{:?}", summary.skipped)
        };
        assert_eq!(item.stage, SkipStage::Warning);
    }
}
