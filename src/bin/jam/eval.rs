//! `jam eval`: predict and score every scenario of WOMD TFRecord files.

use crate::predict::DEFAULT_WEIGHTS;
use indicatif::{ProgressBar, ProgressStyle};
use jam::eval::{EvalEvent, EvalOptions, check_inputs, evaluate_files};
use jam::metrics::MotionMetricsConfig;
use jam::{Error, Predictor, Result};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Duration;

/// Arguments of `jam eval`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// WOMD Scenario TFRecord files (any number; read one record at a time).
    #[arg(required = true, num_args = 1..)]
    pub scenarios: Vec<PathBuf>,
    /// Weights (safetensors or reference .pth); default: the shipped test weights.
    #[arg(long, default_value = DEFAULT_WEIGHTS)]
    pub weights: PathBuf,
    /// Print the report as JSON (`jam metrics --json`'s `breakdown`, `avg`, ... plus `counts`
    /// and `skipped`) instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Worker threads, each scoring whole scenarios into its own accumulator; the results are
    /// merged exactly, so they are the same for every N. The network's matrix products share
    /// one pool of RAYON_NUM_THREADS threads (default: the cores) whatever N; with N ≈ cores,
    /// RAYON_NUM_THREADS=1 runs one scenario per core instead.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: u16,
    /// Metrics configuration (a `MotionMetricsConfig` JSON object; fields left out take the
    /// challenge values); default: the interaction challenge's.
    #[arg(long)]
    pub config: Option<PathBuf>,
}

/// Counters behind the progress bar.
#[derive(Default)]
struct Progress {
    file: usize,
    records: u64,
    pairs: u64,
    skipped: u64,
}

/// Runs `jam eval`. Skipped items are reported on stderr as they happen; the command fails
/// when nothing could be scored or an input could not be read (after printing the report).
pub fn run(args: Args) -> Result<()> {
    let config = match &args.config {
        Some(path) => MotionMetricsConfig::from_json_file(path)?,
        None => MotionMetricsConfig::default(),
    };
    config.validate()?;
    check_inputs(&args.scenarios)?;
    let predictor = Predictor::load(&args.weights, &candle_core::Device::Cpu)?;
    let options = EvalOptions {
        jobs: usize::from(args.jobs),
        config,
        ..EvalOptions::default()
    };

    let files = args.scenarios.len();
    let bar = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::new_spinner();
        if let Ok(style) = ProgressStyle::with_template("{spinner} [{elapsed_precise}] {msg}") {
            bar.set_style(style);
        }
        bar.enable_steady_tick(Duration::from_millis(120));
        bar
    } else {
        ProgressBar::hidden()
    };
    let progress = Mutex::new(Progress::default());
    let show = |p: &Progress| {
        bar.set_message(format!(
            "reading file {}/{files}; {} scenarios done, {} pairs scored, {} skipped",
            p.file, p.records, p.pairs, p.skipped
        ));
    };
    let on_event = |event: EvalEvent<'_>| {
        let Ok(mut p) = progress.lock() else { return };
        match event {
            EvalEvent::FileStarted { index, .. } => p.file = index + 1,
            EvalEvent::RecordDone {
                scored, skipped, ..
            } => {
                p.records += 1;
                p.pairs += scored as u64;
                p.skipped += skipped.len() as u64;
                bar.suspend(|| {
                    for s in skipped {
                        eprintln!("skipped: {s}");
                    }
                });
            }
        }
        show(&p);
    };
    let summary = evaluate_files(
        &args.scenarios,
        &options,
        &|scenes| predictor.predict_batch(scenes),
        &on_event,
    );
    bar.finish_and_clear();
    let summary = summary?;
    let report = summary.report();
    let c = summary.counts;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else if c.pairs_scored > 0 {
        println!("{}", report.metrics.table(&options.config));
    }
    if !args.json {
        println!(
            "{} files, {} records, {} scenarios: {} pairs scored, {} skipped",
            c.files, c.records, c.scenarios, c.pairs_scored, c.skipped
        );
    }
    if c.pairs_scored == 0 {
        return Err(Error::Invalid(format!(
            "nothing could be scored: {} item(s) skipped (reasons above)",
            c.skipped
        )));
    }
    if c.input_errors > 0 {
        return Err(Error::Invalid(format!(
            "{} input record(s) or file(s) could not be read (see above); the report covers \
             the {} pairs that were scored",
            c.input_errors, c.pairs_scored
        )));
    }
    Ok(())
}
