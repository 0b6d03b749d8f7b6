//! `jam submit`: a Waymo interaction-challenge submission archive from WOMD scenario files, or
//! the check of one.

use crate::predict::DEFAULT_WEIGHTS;
use jam::limits::SUBMISSION_SHARD_BYTES;
use jam::sinks::submit::{
    SubmissionMetadata, SubmitOptions, check_archive, expected_scenarios, parameter_count,
    write_submission,
};
use jam::{Error, Predictor, Result};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

/// Arguments of `jam submit`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// WOMD Scenario TFRecord files (the interactive split's test or validation shards). With
    /// --check: optional, the scenarios to check the archive's ids and coverage against.
    #[arg(num_args = 1.., required_unless_present = "check")]
    pub scenarios: Vec<PathBuf>,
    /// The archive to write (`.tar.gz`).
    #[arg(long, value_name = "FILE.tar.gz", required_unless_present = "check")]
    pub out: Option<PathBuf>,
    /// Re-read this archive and print a validation summary (scenarios, modes, ids, metadata)
    /// instead of writing one; fails if the server would refuse it.
    #[arg(long, value_name = "FILE.tar.gz", conflicts_with = "out")]
    pub check: Option<PathBuf>,
    /// Weights (safetensors or reference .pth); default: the shipped weights, trained on
    /// simulated traffic (weights/README.md).
    #[arg(long, default_value = DEFAULT_WEIGHTS)]
    pub weights: PathBuf,
    /// The e-mail address registered at waymo.com/open (required by the server).
    #[arg(long, value_name = "EMAIL")]
    pub account_name: Option<String>,
    /// The method's (unique) name on the leaderboard (required by the server).
    #[arg(long, value_name = "NAME")]
    pub method_name: Option<String>,
    /// Authors, comma-separated.
    #[arg(long, value_delimiter = ',', value_name = "A,B")]
    pub authors: Vec<String>,
    /// Affiliation.
    #[arg(long)]
    pub affiliation: Option<String>,
    /// A short description of the method.
    #[arg(long)]
    pub description: Option<String>,
    /// A link to the method's paper or page.
    #[arg(long, value_name = "URL")]
    pub method_link: Option<String>,
    /// The model uses the dataset's lidar data.
    #[arg(long)]
    pub uses_lidar_data: bool,
    /// The model uses the dataset's camera data.
    #[arg(long)]
    pub uses_camera_data: bool,
    /// The model was pre-trained from public LLM/VLMs.
    #[arg(long)]
    pub uses_public_model_pretraining: bool,
    /// The public models used (names and configurations), comma-separated or repeated.
    #[arg(long, num_args = 1.., value_delimiter = ',')]
    pub public_model_names: Vec<String>,
    /// Worker threads predicting scenarios; the archive is the same for every N.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: u16,
    /// Write the archive even if some scenarios cannot be submitted (each is reported with its
    /// reason). The server tolerates only a very small number of missing scenarios.
    #[arg(long)]
    pub allow_missing: bool,
    /// Start a new archive member before one would pass this size (bytes).
    #[arg(long, default_value_t = SUBMISSION_SHARD_BYTES, value_name = "BYTES")]
    pub max_member_bytes: u64,
}

/// Runs `jam submit` (or `jam submit --check`).
pub fn run(args: Args) -> Result<()> {
    if let Some(archive) = &args.check {
        return check(archive, &args.scenarios);
    }
    let out = args
        .out
        .clone()
        .ok_or_else(|| Error::Invalid("--out is required".into()))?;
    let predictor = Predictor::load(&args.weights, &candle_core::Device::Cpu)?;
    let metadata = SubmissionMetadata {
        account_name: args.account_name.clone().unwrap_or_default(),
        method_name: args.method_name.clone().unwrap_or_default(),
        authors: args.authors.clone(),
        affiliation: args.affiliation.clone(),
        description: args.description.clone(),
        method_link: args.method_link.clone(),
        uses_lidar_data: args.uses_lidar_data,
        uses_camera_data: args.uses_camera_data,
        uses_public_model_pretraining: args.uses_public_model_pretraining,
        public_model_names: args.public_model_names.clone(),
        ..SubmissionMetadata::new(parameter_count(&predictor))
    };
    if args.weights.as_os_str() == DEFAULT_WEIGHTS {
        eprintln!(
            "note: these are the shipped weights, trained on simulated SUMO traffic, not on WOMD \
             (--weights for a model trained on WOMD)"
        );
    }
    let options = SubmitOptions {
        jobs: usize::from(args.jobs),
        shard_bytes: args.max_member_bytes,
        allow_missing: args.allow_missing,
    };

    let bar = crate::eval::spinner();
    let (done, missing) = (AtomicU64::new(0), AtomicU64::new(0));
    let summary = write_submission(
        &args.scenarios,
        &out,
        &metadata,
        &options,
        &|s| predictor.predict_batch(s),
        &|outcome| {
            done.fetch_add(1, Ordering::Relaxed);
            if let Err(not) = outcome {
                missing.fetch_add(1, Ordering::Relaxed);
                bar.suspend(|| eprintln!("not submitted: {not}"));
            }
            bar.set_message(format!(
                "{} scenarios, {} not submitted",
                done.load(Ordering::Relaxed),
                missing.load(Ordering::Relaxed)
            ));
        },
    );
    bar.finish_and_clear();
    let summary = summary?;
    let missing = summary.not_submitted.len();
    if !summary.written() {
        return Err(Error::Invalid(if summary.entries == 0 {
            format!(
                "nothing to submit: none of the {} records could be submitted (reasons above)",
                summary.records
            )
        } else {
            format!(
                "{missing} of {} records cannot be submitted (reasons above), so nothing was \
                 written; --allow-missing writes the other {} (the server tolerates only a very \
                 small number of missing scenarios)",
                summary.records, summary.entries
            )
        }));
    }
    // Read the archive back: what the server will see.
    let report = check_archive(&out, Some(&summary.scenarios))?;
    println!("{}", report.summary());
    println!(
        "wrote {}: {} scenarios in {} member(s), {missing} not submitted, \
         num_model_parameters {}",
        out.display(),
        summary.entries,
        summary.members.len(),
        metadata.num_model_parameters
    );
    if !report.is_valid() {
        return Err(Error::Invalid(format!(
            "{}: the archive does not pass its own check (see above)",
            out.display()
        )));
    }
    Ok(())
}

/// `jam submit --check ARCHIVE [SCENARIOS...]`.
fn check(archive: &std::path::Path, scenarios: &[PathBuf]) -> Result<()> {
    let expected = if scenarios.is_empty() {
        None
    } else {
        Some(expected_scenarios(scenarios)?)
    };
    let report = check_archive(archive, expected.as_ref())?;
    println!("{}", report.summary());
    if !report.is_valid() {
        return Err(Error::Invalid(format!(
            "{}: the server would refuse this archive (see above)",
            archive.display()
        )));
    }
    if !report.not_in_archive.is_empty() {
        return Err(Error::Invalid(format!(
            "{}: {} of the given scenarios have no entry",
            archive.display(),
            report.not_in_archive.len()
        )));
    }
    Ok(())
}
