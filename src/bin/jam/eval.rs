//! `jam eval`: predict and score every scenario of WOMD TFRecord files.

use crate::predict::DEFAULT_WEIGHTS;
use indicatif::{ProgressBar, ProgressStyle};
use jam::eval::baseline::constant_velocity;
use jam::eval::compare::PredictionComparison;
use jam::eval::stats::{EvalStats, weights_fingerprint};
use jam::eval::{
    EvalEvent, EvalOptions, EvalSummary, RecordShard, SkipStage, check_inputs, evaluate_files,
};
use jam::metrics::MotionMetricsConfig;
use jam::{Error, Result};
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
    /// The dense layers' arithmetic: f32 (default, exact), or the faster int8 or bf16 where the
    /// CPU has AVX-512 VNNI / BF16 (which layers took it is printed at load).
    #[arg(long, default_value = "f32", value_parser = str::parse::<jam::Precision>)]
    pub precision: jam::Precision,
    /// Also predict every batch with the weights in this precision and report, after the
    /// metrics, how far --precision's predictions are from these: the share of pairs with the
    /// same mode ranking and the same top mode, and the top mode's endpoint distance (p50,
    /// p99, max). The metrics are --precision's.
    #[arg(long, value_parser = str::parse::<jam::Precision>)]
    pub compare_to: Option<jam::Precision>,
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
        None => Some(crate::predict::load_predictor(
            &args.weights,
            args.precision,
        )?),
        Some(Baseline::ConstantVelocity) => None,
    };
    let reference = match (&args.compare_to, args.baseline) {
        (Some(p), None) => Some(crate::predict::load_predictor(&args.weights, *p)?),
        (Some(_), Some(_)) => {
            return Err(Error::Invalid(
                "--compare-to compares the network's precisions, not a baseline".into(),
            ));
        }
        (None, _) => None,
    };
    let comparison = Mutex::new(PredictionComparison::default());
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
        &|scenes| match (&predictor, &reference) {
            (Some(predictor), Some(reference)) => {
                let predicted = predictor.predict_batch(scenes)?;
                let mut batch = PredictionComparison::default();
                for (r, p) in reference.predict_batch(scenes)?.iter().zip(&predicted) {
                    batch.add(r, p);
                }
                if let Ok(mut c) = comparison.lock() {
                    c.merge(batch);
                }
                Ok(predicted)
            }
            (Some(predictor), None) => predictor.predict_batch(scenes),
            (None, _) => constant_velocity(scenes),
        },
        &on_event,
    );
    bar.finish_and_clear();
    let summary = summary?;
    if let (Some(path), Some(model)) = (&args.stats_out, &model) {
        EvalStats::new(&summary, &args.scenarios, &options, model)?.write(path)?;
        eprintln!("statistics of shard {}: {}", options.shard, path.display());
    }
    let printed = print_summary(&summary, args.json, args.stats_out.is_none());
    if let (Some(to), Ok(c)) = (args.compare_to, comparison.into_inner()) {
        let s = c.summary();
        match args.json {
            true => println!(
                "{}",
                serde_json::json!({ "compare_to": to, "comparison": s })
            ),
            false => println!(
                "{} against {to} on {} pairs: same mode ranking {:.1} %, same top mode {:.1} %; \
                 top-mode endpoint distance p50 {:.3} m, p99 {:.3} m, max {:.3} m",
                args.precision,
                s.pairs,
                100.0 * s.same_ranking,
                100.0 * s.same_top_mode,
                s.endpoint_p50_m,
                s.endpoint_p99_m,
                s.endpoint_max_m
            ),
        }
    }
    printed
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
