//! `jam eval`: predict and score every scenario of WOMD TFRecord files.

use crate::predict::DEFAULT_WEIGHTS;
use indicatif::{ProgressBar, ProgressStyle};
use jam::eval::baseline::constant_velocity;
use jam::eval::stats::{EvalStats, weights_fingerprint};
use jam::eval::{
    EvalEvent, EvalOptions, EvalSummary, RecordShard, SkipStage, check_inputs, evaluate_files,
};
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
    /// Weights (safetensors or reference .pth); default: the shipped weights, trained on
    /// simulated traffic (weights/README.md).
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
    /// Also write this run's raw metric statistics (per-bucket samples and counts, counts,
    /// skipped items) here, for `jam eval-merge`. A shard that scores nothing is then not an
    /// error: the merge decides.
    #[arg(long, value_name = "SHARD.json")]
    pub stats_out: Option<PathBuf>,
    /// Take every N-th record across the input files, starting at record I (0 ≤ I < N), so
    /// that a scheduler can split one file list by record; merge the N shards' --stats-out
    /// files with `jam eval-merge`. Every shard reads (without decoding) all the records of
    /// the list: split by file where you can.
    #[arg(long, value_name = "I/N", default_value = "0/1")]
    pub shard: RecordShard,
    /// Score a baseline instead of the network (--weights is then not read):
    /// `constant-velocity` keeps each target agent's last observed velocity, as one mode.
    #[arg(long, value_enum)]
    pub baseline: Option<Baseline>,
}

/// The baselines `jam eval --baseline` scores with the same metrics code as the network.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Baseline {
    /// One mode per pair: both agents keep their last observed velocity.
    ConstantVelocity,
}

/// Counters behind the progress bar.
#[derive(Default)]
struct Progress {
    file: usize,
    records: u64,
    pairs: u64,
    skipped: u64,
    warnings: u64,
}

/// A progress spinner on stderr when it is a terminal, else a hidden one.
pub fn spinner() -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    if let Ok(style) = ProgressStyle::with_template("{spinner} [{elapsed_precise}] {msg}") {
        bar.set_style(style);
    }
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

/// Runs `jam eval`. Skipped items are reported on stderr as they happen; the command fails
/// when an input could not be read or (without `--stats-out`) nothing could be scored, after
/// printing the report and writing the statistics.
pub fn run(args: Args) -> Result<()> {
    let config = match &args.config {
        Some(path) => MotionMetricsConfig::from_json_file(path)?,
        None => MotionMetricsConfig::default(),
    };
    config.validate()?;
    check_inputs(&args.scenarios)?;
    let predictor = match args.baseline {
        None => Some(Predictor::load(&args.weights, &candle_core::Device::Cpu)?),
        Some(Baseline::ConstantVelocity) => None,
    };
    let model = match (&args.stats_out, args.baseline) {
        (None, _) => None,
        (Some(_), None) => Some(weights_fingerprint(&args.weights)?),
        (Some(_), Some(Baseline::ConstantVelocity)) => Some("baseline:constant-velocity".into()),
    };
    let options = EvalOptions {
        jobs: usize::from(args.jobs),
        config,
        shard: args.shard,
        ..EvalOptions::default()
    };

    let files = args.scenarios.len();
    let bar = spinner();
    let progress = Mutex::new(Progress::default());
    let show = |p: &Progress| {
        bar.set_message(format!(
            "reading file {}/{files}; {} scenarios done, {} pairs scored, {} skipped, {} warnings",
            p.file, p.records, p.pairs, p.skipped, p.warnings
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
                let warnings = skipped
                    .iter()
                    .filter(|s| s.stage == SkipStage::Warning)
                    .count() as u64;
                p.warnings += warnings;
                p.skipped += skipped.len() as u64 - warnings;
                bar.suspend(|| {
                    for s in skipped {
                        match s.stage {
                            SkipStage::Warning => eprintln!("warning: {s}"),
                            _ => eprintln!("skipped: {s}"),
                        }
                    }
                });
            }
        }
        show(&p);
    };
    let summary = evaluate_files(
        &args.scenarios,
        &options,
        &|scenes| match &predictor {
            Some(predictor) => predictor.predict_batch(scenes),
            None => constant_velocity(scenes),
        },
        &on_event,
    );
    bar.finish_and_clear();
    let summary = summary?;
    if let (Some(path), Some(model)) = (&args.stats_out, &model) {
        EvalStats::new(&summary, &args.scenarios, &options, model)?.write(path)?;
        eprintln!("statistics of shard {}: {}", options.shard, path.display());
    }
    print_summary(&summary, args.json, args.stats_out.is_none())
}

/// Prints the report of `summary` (a table and a count line, or `--json`'s JSON) and fails when
/// an input could not be read, or, if `require_scored`, when nothing was scored.
pub fn print_summary(summary: &EvalSummary, json: bool, require_scored: bool) -> Result<()> {
    let report = summary.report();
    let c = summary.counts;
    if json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else if c.pairs_scored > 0 {
        println!("{}", report.metrics.table(summary.accumulator.config()));
    }
    if !json {
        println!(
            "{} files, {} records, {} scenarios: {} pairs scored, {} skipped, {} warnings",
            c.files, c.records, c.scenarios, c.pairs_scored, c.skipped, c.warnings
        );
    }
    if c.pairs_scored == 0 && require_scored {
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
