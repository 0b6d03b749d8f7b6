//! `jam.submit` and `jam.submit_check`: the Waymo interaction-challenge submission archive of
//! `jam submit`, and its check (`jam submit --check`).

use crate::convert::type_label;
use crate::errors::{IntoPy, invalid, to_py};
use crate::predictor::PyPredictor;
use jam::sinks::submit::{
    ArchiveReport, NotSubmitted, SubmissionMetadata, SubmitOptions, check_archive,
    expected_scenarios, parameter_count, write_submission,
};
use jam::{Error, PredictorOptions};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The weights `jam submit` uses without `--weights`: the repository's shipped ones, trained on
/// simulated traffic (weights/README.md).
const DEFAULT_WEIGHTS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../weights/jam_sumo_f16.safetensors"
);

/// Reasons listed in the error message when nothing is written.
const REASONS_SHOWN: usize = 10;

/// A loaded predictor: one given by the caller, or one loaded here.
enum Model<'py> {
    Given(PyRef<'py, PyPredictor>),
    Loaded(Box<jam::Predictor>),
}

impl Model<'_> {
    fn get(&self) -> &jam::Predictor {
        match self {
            Model::Given(p) => p.inner(),
            Model::Loaded(p) => p,
        }
    }
}

/// `weights`: None (the shipped weights), a path, or a `jam.Predictor`.
fn model<'py>(py: Python<'py>, weights: Option<&Bound<'py, PyAny>>) -> PyResult<Model<'py>> {
    if let Some(w) = weights
        && let Ok(p) = w.extract::<PyRef<'py, PyPredictor>>()
    {
        return Ok(Model::Given(p));
    }
    let path = match weights {
        Some(w) => w.extract::<PathBuf>().map_err(|_| {
            invalid(
                py,
                format!(
                    "weights: expected None, a path or a jam.Predictor, got {}",
                    type_label(w)
                ),
            )
        })?,
        None => PathBuf::from(DEFAULT_WEIGHTS),
    };
    let loaded = py
        .detach(move || jam::Predictor::load_with(&path, &PredictorOptions::default()))
        .py(py)?;
    Ok(Model::Loaded(Box::new(loaded)))
}

/// One `not_submitted` item as a dict.
fn not_submitted_dict<'py>(py: Python<'py>, n: &NotSubmitted) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("file", &n.file)?;
    d.set_item("record", n.record)?;
    d.set_item("scenario_id", n.scenario_id.as_deref())?;
    d.set_item("stage", n.stage.to_string())?;
    d.set_item("reason", &n.reason)?;
    d.set_item("message", n.to_string())?;
    Ok(d)
}

/// `members` as a list of dicts.
fn members_list<'py>(
    py: Python<'py>,
    members: &[jam::sinks::submit::archive::MemberInfo],
) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for m in members {
        let d = PyDict::new(py);
        d.set_item("name", &m.name)?;
        d.set_item("bytes", m.bytes)?;
        d.set_item("entries", m.entries)?;
        list.append(d)?;
    }
    Ok(list)
}

/// The report of `submit_check` as a dict.
fn report_dict<'py>(py: Python<'py>, r: &ArchiveReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let strings = |items: &[String]| items.to_vec();
    d.set_item("valid", r.is_valid())?;
    d.set_item("members", members_list(py, &r.members)?)?;
    d.set_item("entries", r.entries)?;
    d.set_item("modes", r.modes.clone())?;
    let invalid: Vec<(String, String)> = r
        .invalid
        .iter()
        .map(|(id, p)| (id.clone(), p.to_string()))
        .collect();
    d.set_item("invalid", invalid)?;
    d.set_item("duplicates", strings(&r.duplicates))?;
    d.set_item("ids_checked", r.ids_checked)?;
    d.set_item("unknown", strings(&r.unknown))?;
    d.set_item("not_in_archive", strings(&r.not_in_archive))?;
    d.set_item("nested", strings(&r.nested))?;
    d.set_item("ignored", strings(&r.ignored))?;
    let problems: Vec<String> = r.metadata_problems.iter().map(|p| p.to_string()).collect();
    d.set_item("metadata_problems", problems)?;
    d.set_item("metadata_mismatch", strings(&r.metadata_mismatch))?;
    match &r.metadata {
        None => d.set_item("metadata", py.None())?,
        Some(m) => {
            let md = PyDict::new(py);
            md.set_item("submission_type", m.submission_type)?;
            md.set_item("account_name", m.account_name.as_deref())?;
            md.set_item("unique_method_name", m.unique_method_name.as_deref())?;
            md.set_item("authors", m.authors.clone())?;
            md.set_item("affiliation", m.affiliation.as_deref())?;
            md.set_item("description", m.description.as_deref())?;
            md.set_item("method_link", m.method_link.as_deref())?;
            md.set_item("uses_lidar_data", m.uses_lidar_data)?;
            md.set_item("uses_camera_data", m.uses_camera_data)?;
            md.set_item(
                "uses_public_model_pretraining",
                m.uses_public_model_pretraining,
            )?;
            md.set_item("public_model_names", m.public_model_names.clone())?;
            md.set_item("num_model_parameters", m.num_model_parameters.as_deref())?;
            d.set_item("metadata", md)?;
        }
    }
    d.set_item("summary", r.summary())?;
    Ok(d)
}

/// Predicts every scenario of WOMD TFRecord files and writes the Waymo interaction-challenge
/// submission archive `out` (a gzipped tar of `MotionChallengeSubmission` protos), as
/// `jam submit` does; the archive is the same bytes for every `jobs`. `weights` is a path, a
/// `jam.Predictor`, or None for the shipped weights (trained on simulated traffic). Raises when the metadata is
/// incomplete, a file cannot be opened, or a scenario cannot be submitted (unless
/// `allow_missing`); the archive is read back and checked before this returns a summary dict.
#[pyfunction]
#[pyo3(signature = (
    scenarios, out, *, weights=None, account_name=None, method_name=None, authors=Vec::new(),
    affiliation=None, description=None, method_link=None, uses_lidar_data=false,
    uses_camera_data=false, uses_public_model_pretraining=false, public_model_names=Vec::new(),
    allow_missing=false, jobs=1
))]
#[allow(clippy::too_many_arguments)]
pub fn submit<'py>(
    py: Python<'py>,
    scenarios: Vec<PathBuf>,
    out: PathBuf,
    weights: Option<&Bound<'py, PyAny>>,
    account_name: Option<String>,
    method_name: Option<String>,
    authors: Vec<String>,
    affiliation: Option<String>,
    description: Option<String>,
    method_link: Option<String>,
    uses_lidar_data: bool,
    uses_camera_data: bool,
    uses_public_model_pretraining: bool,
    public_model_names: Vec<String>,
    allow_missing: bool,
    jobs: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let model = model(py, weights)?;
    let predictor = model.get();
    let metadata = SubmissionMetadata {
        account_name: account_name.unwrap_or_default(),
        method_name: method_name.unwrap_or_default(),
        authors,
        affiliation,
        description,
        method_link,
        uses_lidar_data,
        uses_camera_data,
        uses_public_model_pretraining,
        public_model_names,
        ..SubmissionMetadata::new(parameter_count(predictor))
    };
    let options = SubmitOptions {
        jobs,
        allow_missing,
        ..SubmitOptions::default()
    };
    let (summary, report) = py
        .detach(|| -> jam::Result<_> {
            let summary = write_submission(
                &scenarios,
                &out,
                &metadata,
                &options,
                &|s| predictor.predict_batch(s),
                &|_| {},
            )?;
            if !summary.written() {
                return Ok((summary, None));
            }
            // Read the archive back: what the server will see.
            let report = check_archive(&out, Some(&summary.scenarios))?;
            Ok((summary, Some(report)))
        })
        .py(py)?;
    let Some(report) = report else {
        let mut message = if summary.entries == 0 {
            format!(
                "nothing to submit: none of the {} records could be submitted",
                summary.records
            )
        } else {
            format!(
                "{} of {} records cannot be submitted, so nothing was written; \
                 allow_missing=True writes the other {} (the server tolerates only a very small \
                 number of missing scenarios)",
                summary.not_submitted.len(),
                summary.records,
                summary.entries
            )
        };
        for n in summary.not_submitted.iter().take(REASONS_SHOWN) {
            let _ = write!(message, "\n  not submitted: {n}");
        }
        if summary.not_submitted.len() > REASONS_SHOWN {
            let more = summary.not_submitted.len() - REASONS_SHOWN;
            let _ = write!(message, "\n  … and {more} more");
        }
        return Err(to_py(py, Error::Invalid(message)));
    };
    if !report.is_valid() {
        return Err(to_py(
            py,
            Error::Invalid(format!(
                "{}: the archive does not pass its own check:\n{}",
                out.display(),
                report.summary()
            )),
        ));
    }
    let d = PyDict::new(py);
    d.set_item("out", &out)?;
    d.set_item("records", summary.records)?;
    d.set_item("entries", summary.entries)?;
    d.set_item("members", members_list(py, &summary.members)?)?;
    let missing = PyList::empty(py);
    for n in &summary.not_submitted {
        missing.append(not_submitted_dict(py, n)?)?;
    }
    d.set_item("not_submitted", missing)?;
    d.set_item("num_model_parameters", &metadata.num_model_parameters)?;
    d.set_item("check", report_dict(py, &report)?)?;
    Ok(d)
}

/// Re-reads a submission archive and applies the server's rules to it, as
/// `jam submit --check` does; with `scenarios` (WOMD TFRecord files), also checks each entry's
/// ids against its scenario's `tracks_to_predict` and lists the scenarios without an entry.
/// Returns the report as a dict (`valid` is the server's verdict); raises only when the
/// archive or a scenario file cannot be read.
#[pyfunction]
#[pyo3(signature = (path, scenarios=Vec::new()))]
pub fn submit_check<'py>(
    py: Python<'py>,
    path: PathBuf,
    scenarios: Vec<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let report = py
        .detach(|| -> jam::Result<ArchiveReport> {
            let expected = if scenarios.is_empty() {
                None
            } else {
                Some(expected_scenarios(&scenarios)?)
            };
            check_archive(&path, expected.as_ref())
        })
        .py(py)?;
    report_dict(py, &report)
}
