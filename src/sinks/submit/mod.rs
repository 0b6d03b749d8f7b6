//! Waymo interaction-challenge submissions: every scenario of WOMD files predicted and written
//! as a serialized `waymo.open_dataset.MotionChallengeSubmission` (`submission_type`
//! INTERACTION_PREDICTION) inside a gzipped tar, as the reference's `submission_interactive.py`
//! builds it. This is what `jam submit` runs.
//!
//! ```no_run
//! use jam::sinks::submit::{SubmissionMetadata, SubmitOptions, parameter_count, write_submission};
//! use jam::Predictor;
//! let predictor = Predictor::load("weights/my_jam.safetensors", &candle_core::Device::Cpu)?;
//! let metadata = SubmissionMetadata {
//!     account_name: "me@example.com".into(),
//!     method_name: "JAM".into(),
//!     ..SubmissionMetadata::new(parameter_count(&predictor))
//! };
//! let files = ["testing_interactive.tfrecord-00000-of-00150".into()];
//! let summary = write_submission(
//!     &files,
//!     "submission.tar.gz".as_ref(),
//!     &metadata,
//!     &SubmitOptions::default(),
//!     &|s| predictor.predict_batch(s),
//!     &|_| {},
//! )?;
//! println!("{} scenarios, {} not submitted", summary.entries, summary.not_submitted.len());
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! # What goes in
//!
//! One entry per scenario record, in input order: its test-style pair ([`PairMode::Test`]:
//! `tracks_to_predict`, with the reference's order swap), its K joint modes in network order,
//! each with the scene-level probability as confidence, 16 points per agent in the global frame
//! under the agents' track ids ([`scenario_entry`]). Every entry is checked against the
//! server's rules ([`validate_entry`], with the scenario's `tracks_to_predict` ids) before it is
//! written; a scenario that cannot be predicted or fails a rule is a [`NotSubmitted`] item with
//! its reason.
//!
//! # Packaging
//!
//! The archive ([`archive`]) holds `submission_00000.bin`, `submission_00001.bin`, … at its top
//! level, each a complete `MotionChallengeSubmission` with the metadata and the next entries,
//! started anew before a member would pass [`crate::limits::SUBMISSION_SHARD_BYTES`].
//!
//! # Threads
//!
//! Records are read in order, predicted `jobs` at a time on worker threads (each scenario alone,
//! in a batch of one, so its numbers do not depend on the scheduling) and written in input
//! order: the archive is byte-identical for every `jobs`.

pub mod archive;
mod check;
mod entry;
pub mod proto;
mod validate;

pub use check::{ArchiveReport, ExpectedScenarios, check_archive, expected_scenarios};
pub use entry::{SUBMISSION_POINTS, scenario_entry, submission_future_step};
pub use validate::{
    EntryProblem, EntrySummary, MAX_MODES, MetadataProblem, is_parameter_count, validate_entry,
    validate_metadata,
};

use crate::error::{Error, Result};
use crate::eval::{PredictFn, check_inputs};
use crate::limits::SUBMISSION_SHARD_BYTES;
use crate::predictor::Predictor;
use crate::scene::scenario_pairs;
use crate::scene::{PairMode, ScenarioInput};
use crate::sources::womd::{TfRecordReader, decode_scenario};
use archive::{ArchiveWriter, MemberInfo};
use proto::{ChallengeScenarioPredictions, MotionChallengeSubmission, SubmissionType};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The metadata of a submission (repeated in every archive member).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SubmissionMetadata {
    /// The e-mail address registered at waymo.com/open (required).
    pub account_name: String,
    /// The method's name on the leaderboard (required).
    pub method_name: String,
    /// Authors.
    pub authors: Vec<String>,
    /// Affiliation.
    pub affiliation: Option<String>,
    /// A short description.
    pub description: Option<String>,
    /// A link to a paper or page.
    pub method_link: Option<String>,
    /// Whether the model uses the lidar data.
    pub uses_lidar_data: bool,
    /// Whether the model uses the camera data.
    pub uses_camera_data: bool,
    /// Whether the model was pre-trained from public LLM/VLMs.
    pub uses_public_model_pretraining: bool,
    /// Those public models, if any.
    pub public_model_names: Vec<String>,
    /// The number of parameters as the server asks for it ([`format_parameter_count`]).
    pub num_model_parameters: String,
}

impl SubmissionMetadata {
    /// Metadata for a model of `parameters` parameters, the flags false and everything else
    /// empty (the account and method names must still be filled in).
    pub fn new(parameters: u64) -> Self {
        SubmissionMetadata {
            account_name: String::new(),
            method_name: String::new(),
            authors: Vec::new(),
            affiliation: None,
            description: None,
            method_link: None,
            uses_lidar_data: false,
            uses_camera_data: false,
            uses_public_model_pretraining: false,
            public_model_names: Vec::new(),
            num_model_parameters: format_parameter_count(parameters),
        }
    }

    /// The proto's metadata fields (no entries), every flag set.
    pub fn to_proto(&self) -> MotionChallengeSubmission {
        let some = |s: &Option<String>| s.clone().filter(|s| !s.is_empty());
        MotionChallengeSubmission {
            scenario_predictions: Vec::new(),
            submission_type: Some(SubmissionType::InteractionPrediction as i32),
            account_name: Some(self.account_name.clone()),
            unique_method_name: Some(self.method_name.clone()),
            authors: self.authors.clone(),
            affiliation: some(&self.affiliation),
            description: some(&self.description),
            method_link: some(&self.method_link),
            uses_lidar_data: Some(self.uses_lidar_data),
            uses_camera_data: Some(self.uses_camera_data),
            uses_public_model_pretraining: Some(self.uses_public_model_pretraining),
            num_model_parameters: Some(self.num_model_parameters.clone()),
            public_model_names: self.public_model_names.clone(),
        }
    }
}

/// The number of parameters of the loaded model: the elements of its floating-point weights
/// (the integer buffers of a checkpoint are not parameters).
pub fn parameter_count(predictor: &Predictor) -> u64 {
    predictor
        .model()
        .weights()
        .tensors()
        .values()
        .filter(|t| t.dtype().is_float())
        .map(|t| t.elem_count() as u64)
        .sum()
}

/// A parameter count as the server asks for it: three significant digits and a multiplier
/// suffix (K, M, B, T), trailing zeros dropped: 12,202,370 → `12.2M`, 200,000 → `200K`,
/// 999,999 → `1M`; below 1000 the number itself.
pub fn format_parameter_count(parameters: u64) -> String {
    const UNITS: [(&str, f64); 4] = [("K", 1e3), ("M", 1e6), ("B", 1e9), ("T", 1e12)];
    if parameters < 1000 {
        return parameters.to_string();
    }
    let n = parameters as f64;
    let mut unit = UNITS.iter().rposition(|&(_, u)| n >= u).unwrap_or(0);
    loop {
        let (suffix, size) = UNITS[unit];
        let value = n / size;
        let integer_digits = if value >= 100.0 {
            3
        } else if value >= 10.0 {
            2
        } else {
            1
        };
        let text = format!("{value:.*}", 3 - integer_digits);
        // Rounding up to 1000 of this unit is 1 of the next one.
        if text.parse::<f64>().is_ok_and(|v| v >= 1000.0) && unit + 1 < UNITS.len() {
            unit += 1;
            continue;
        }
        let text = if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.')
        } else {
            &text
        };
        return format!("{text}{suffix}");
    }
}

/// What [`write_submission`] does.
#[derive(Clone, Debug, PartialEq)]
pub struct SubmitOptions {
    /// Worker threads (at least 1).
    pub jobs: usize,
    /// Member size at which a new archive member starts (at most
    /// [`crate::limits::SUBMISSION_MEMBER_BYTES`]).
    pub shard_bytes: u64,
    /// Write the archive even when some scenarios cannot be submitted (the server tolerates
    /// only very few missing scenarios).
    pub allow_missing: bool,
}

impl Default for SubmitOptions {
    fn default() -> Self {
        SubmitOptions {
            jobs: 1,
            shard_bytes: SUBMISSION_SHARD_BYTES,
            allow_missing: false,
        }
    }
}

/// Where a scenario failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SubmitStage {
    /// The record could not be read (the rest of its file is not read).
    Read,
    /// The record is not a WOMD `Scenario` proto.
    Decode,
    /// The scenario has no test-style pair, or its scene cannot be built.
    Pair,
    /// The network failed.
    Predict,
    /// The entry breaks a rule of the server's, or repeats a scenario.
    Validate,
}

impl std::fmt::Display for SubmitStage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SubmitStage::Read => "read",
            SubmitStage::Decode => "decode",
            SubmitStage::Pair => "pair",
            SubmitStage::Predict => "predict",
            SubmitStage::Validate => "validate",
        })
    }
}

/// A scenario (or record) that is not in the submission, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotSubmitted {
    /// The input file.
    pub file: String,
    /// The record's index in the file.
    pub record: usize,
    /// The scenario id, when the record decoded.
    pub scenario_id: Option<String>,
    /// Where it failed.
    pub stage: SubmitStage,
    /// Why.
    pub reason: String,
}

impl std::fmt::Display for NotSubmitted {
    /// `<file>, record <i>[, scenario <id>] (<stage>): <reason>`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}, record {}", self.file, self.record)?;
        if let Some(id) = &self.scenario_id {
            write!(f, ", scenario {id}")?;
        }
        write!(f, " ({}): {}", self.stage, self.reason)
    }
}

/// What [`write_submission`] did.
#[derive(Clone, Debug, PartialEq)]
pub struct SubmitSummary {
    /// Records read (intact or not).
    pub records: usize,
    /// Scenario entries (written, or that would have been).
    pub entries: usize,
    /// What could not be submitted, in input order.
    pub not_submitted: Vec<NotSubmitted>,
    /// The archive's members; empty when nothing was written.
    pub members: Vec<MemberInfo>,
    /// Every decoded scenario's `tracks_to_predict` ids, for [`check_archive`] (for a
    /// scenario id read more than once: those of its submitted record, else of its first).
    pub scenarios: ExpectedScenarios,
}

impl SubmitSummary {
    /// Whether the archive was written.
    pub fn written(&self) -> bool {
        !self.members.is_empty()
    }
}

/// The progress callback of [`write_submission`]: called once per record, in input order.
pub type SubmitEventFn<'a> = dyn Fn(&std::result::Result<&str, &NotSubmitted>) + Sync + 'a;

/// The outcome of one record: its entry, or why it has none; and its scenario's ids.
type RecordOutcome = (
    std::result::Result<ChallengeScenarioPredictions, NotSubmitted>,
    Option<(String, Vec<i64>)>,
);

/// Predicts every scenario record of `files` with `predict` and writes the submission archive
/// to `out` (see the [module docs](self)). `on_record` is called per record with the scenario
/// id of the entry written or the reason there is none.
///
/// Fails before predicting anything when the metadata breaks a rule or a file cannot be opened.
/// When a scenario cannot be submitted and `allow_missing` is not set, or no entry at all can be
/// made, nothing is written (the summary says why, its `members` empty); the archive is written
/// through a temporary file beside `out`, so `out` is only ever a complete archive.
pub fn write_submission(
    files: &[PathBuf],
    out: &Path,
    metadata: &SubmissionMetadata,
    options: &SubmitOptions,
    predict: &PredictFn<'_>,
    on_record: &SubmitEventFn<'_>,
) -> Result<SubmitSummary> {
    if options.jobs == 0 {
        return Err(Error::Invalid("jobs must be at least 1".into()));
    }
    let header = metadata.to_proto();
    let problems = validate_metadata(&header);
    if !problems.is_empty() {
        let problems: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
        return Err(Error::Invalid(format!(
            "the submission metadata is incomplete: {}",
            problems.join("; ")
        )));
    }
    check_inputs(files)?;
    let mut tmp = out.as_os_str().to_owned();
    tmp.push(".partial");
    let tmp = PathBuf::from(tmp);
    let mut writer = ArchiveWriter::create(&tmp, &header, options.shard_bytes)?;
    let result = fill(files, &mut writer, options, predict, on_record);
    let mut summary = match result {
        Ok(s) => s,
        Err(e) => {
            drop(writer);
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
    };
    let keep = summary.entries > 0 && (summary.not_submitted.is_empty() || options.allow_missing);
    if !keep {
        drop(writer);
        let _ = std::fs::remove_file(&tmp);
        return Ok(summary);
    }
    summary.members = writer.finish()?;
    std::fs::rename(&tmp, out).map_err(|e| Error::io(out, e))?;
    Ok(summary)
}

/// Streams the records of `files` through the workers into `writer`.
fn fill(
    files: &[PathBuf],
    writer: &mut ArchiveWriter,
    options: &SubmitOptions,
    predict: &PredictFn<'_>,
    on_record: &SubmitEventFn<'_>,
) -> Result<SubmitSummary> {
    let mut summary = SubmitSummary {
        records: 0,
        entries: 0,
        not_submitted: Vec::new(),
        members: Vec::new(),
        scenarios: ExpectedScenarios::new(),
    };
    // Where each scenario id was first written: a repeat is refused.
    let mut first_seen: HashMap<String, (usize, usize)> = HashMap::new();
    let chunk = 2 * options.jobs;
    let mut pending: Vec<(usize, usize, Result<Vec<u8>>)> = Vec::with_capacity(chunk);
    let mut drain = |pending: &mut Vec<(usize, usize, Result<Vec<u8>>)>,
                     summary: &mut SubmitSummary|
     -> Result<()> {
        let jobs: Vec<_> = std::mem::take(pending);
        let places: Vec<(usize, usize)> = jobs.iter().map(|(f, r, _)| (*f, *r)).collect();
        let outcomes = map_in_order(jobs, options.jobs, &|(file, record, bytes)| {
            process_record(&files[file], record, bytes, predict)
        });
        for ((file, record), (outcome, ids)) in places.into_iter().zip(outcomes) {
            summary.records += 1;
            let outcome = outcome.and_then(|entry| {
                let id = entry.scenario_id.clone().unwrap_or_default();
                match first_seen.get(&id) {
                    Some(&(f, r)) => Err(NotSubmitted {
                        file: files[file].display().to_string(),
                        record,
                        scenario_id: Some(id),
                        stage: SubmitStage::Validate,
                        reason: format!(
                            "the scenario is already submitted from {}, record {r}",
                            files[f].display()
                        ),
                    }),
                    None => {
                        first_seen.insert(id, (file, record));
                        Ok(entry)
                    }
                }
            });
            // The scenario's ids for the check of the archive: those of the entry written,
            // else (for a scenario not submitted) of its first record.
            if let Some((id, ids)) = ids {
                if outcome.is_ok() {
                    summary.scenarios.insert(id, ids);
                } else {
                    summary.scenarios.entry(id).or_insert(ids);
                }
            }
            match outcome {
                Ok(entry) => {
                    on_record(&Ok(entry.scenario_id.as_deref().unwrap_or_default()));
                    writer.push(&entry)?;
                    summary.entries += 1;
                }
                Err(missing) => {
                    on_record(&Err(&missing));
                    summary.not_submitted.push(missing);
                }
            }
        }
        Ok(())
    };
    for (file, path) in files.iter().enumerate() {
        let records = TfRecordReader::open(path)?;
        for (record, bytes) in records.enumerate() {
            pending.push((file, record, bytes));
            if pending.len() == chunk {
                drain(&mut pending, &mut summary)?;
            }
        }
    }
    drain(&mut pending, &mut summary)?;
    Ok(summary)
}

/// `f` over `items` on up to `jobs` threads, results in the items' order.
fn map_in_order<T: Send, R: Send>(
    items: Vec<T>,
    jobs: usize,
    f: &(dyn Fn(T) -> R + Sync),
) -> Vec<R> {
    if jobs <= 1 || items.len() <= 1 {
        return items.into_iter().map(f).collect();
    }
    let n = items.len();
    let inputs: Vec<Mutex<Option<T>>> = items.into_iter().map(|t| Mutex::new(Some(t))).collect();
    let outputs: Vec<Mutex<Option<R>>> = (0..n).map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..jobs.min(n) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(slot) = inputs.get(i) else { break };
                    let item = slot.lock().ok().and_then(|mut s| s.take());
                    if let Some(item) = item {
                        let result = f(item);
                        if let Ok(mut out) = outputs[i].lock() {
                            *out = Some(result);
                        }
                    }
                }
            });
        }
    });
    // Every slot is filled: each index was taken by exactly one thread, and a panicking
    // thread makes `scope` panic before this point.
    outputs
        .into_iter()
        .filter_map(|m| m.into_inner().ok().flatten())
        .collect()
}

/// The `tracks_to_predict` track ids of `input`, in proto order (indices out of range left out:
/// pair selection reports them).
fn tracks_to_predict_ids(input: &ScenarioInput) -> Vec<i64> {
    input
        .tracks_to_predict
        .iter()
        .filter_map(|&i| input.tracks.get(i).map(|t| t.id))
        .collect()
}

/// Decodes, predicts and checks one record.
fn process_record(
    path: &Path,
    record: usize,
    bytes: Result<Vec<u8>>,
    predict: &PredictFn<'_>,
) -> RecordOutcome {
    let file = path.display().to_string();
    let fail = |scenario_id: Option<&str>, stage, reason: String| NotSubmitted {
        file: file.clone(),
        record,
        scenario_id: scenario_id.map(str::to_string),
        stage,
        reason,
    };
    let bytes = match bytes {
        Ok(b) => b,
        Err(e) => return (Err(fail(None, SubmitStage::Read, e.to_string())), None),
    };
    let input = match decode_scenario(&bytes, &format!("{file}: record {record}")) {
        Ok(i) => i,
        Err(e) => return (Err(fail(None, SubmitStage::Decode, e.to_string())), None),
    };
    drop(bytes);
    let id = input.scenario_id.clone();
    let expected = tracks_to_predict_ids(&input);
    let known = Some((id.clone(), expected.clone()));
    let fail = |stage, reason: String| (Err(fail(Some(&id), stage, reason)), known.clone());
    let scene = match scenario_pairs(&input, PairMode::Test) {
        Ok(pairs) => match pairs.into_iter().next() {
            Some(pair) => pair.scene,
            None => Err(Error::Invalid("the scenario has no test-style pair".into())),
        },
        Err(e) => Err(e),
    };
    let scene = match scene {
        Ok(s) => s,
        Err(e) => return fail(SubmitStage::Pair, e.to_string()),
    };
    let modes = match predict(std::slice::from_ref(&scene)) {
        Ok(mut m) if m.len() == 1 => m.remove(0),
        Ok(m) => {
            let reason = format!("the predictor returned {} predictions for 1 scene", m.len());
            return fail(SubmitStage::Predict, reason);
        }
        Err(e) => return fail(SubmitStage::Predict, e.to_string()),
    };
    let entry = match scenario_entry(&modes) {
        Ok(e) => e,
        Err(e) => return fail(SubmitStage::Validate, e.to_string()),
    };
    if let Err(problem) = validate_entry(&entry, Some(&expected)) {
        return fail(SubmitStage::Validate, problem.to_string());
    }
    (Ok(entry), known)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_counts_have_three_significant_digits_and_a_suffix() {
        for (n, text) in [
            (12_202_370, "12.2M"),
            (200_000, "200K"),
            (1_500_000, "1.5M"),
            (999_999, "1M"),
            (999, "999"),
            (1_000, "1K"),
            (123_456_789, "123M"),
            (7_250_000_000, "7.25B"),
            (0, "0"),
        ] {
            assert_eq!(format_parameter_count(n), text, "{n}");
            assert!(is_parameter_count(text), "{text}");
        }
    }

    #[test]
    fn map_in_order_keeps_the_order_for_any_number_of_threads() {
        let items: Vec<usize> = (0..37).collect();
        let expected: Vec<usize> = items.iter().map(|i| i * i).collect();
        for jobs in [1, 2, 5, 64] {
            assert_eq!(map_in_order(items.clone(), jobs, &|i| i * i), expected);
        }
    }
}
