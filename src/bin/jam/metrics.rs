//! `jam metrics`: Waymo's interaction metrics of the predictions in a JSON case file.

use jam::metrics::{MetricsAccumulator, MetricsCase};
use std::path::PathBuf;

/// Arguments of `jam metrics`.
#[derive(clap::Args)]
pub struct MetricsArgs {
    /// The case file: `{"config": {...optional...}, "scenarios": [...]}` (see
    /// examples/metrics_case.json).
    #[arg(long)]
    pub input: PathBuf,
    /// Print the report as JSON (`{"breakdown": {...}, "avg": {...}, ...}`) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Scores every scenario of the case and prints the report.
pub fn run(args: MetricsArgs) -> jam::Result<()> {
    let case = MetricsCase::from_json_file(&args.input)?;
    let config = case.config.unwrap_or_default();
    let mut accumulator = MetricsAccumulator::new(config)?;
    for scenario in &case.scenarios {
        accumulator.add(scenario)?;
    }
    let report = accumulator.finish();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!("{}", report.table(accumulator.config()));
    }
    Ok(())
}
