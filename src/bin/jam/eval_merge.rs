//! `jam eval-merge`: pool the statistics files of sharded `jam eval` runs into one report.

use crate::eval::print_summary;
use jam::Result;
use jam::eval::stats::{EvalStats, merge};
use std::path::PathBuf;

/// Arguments of `jam eval-merge`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Statistics files written by `jam eval --stats-out` (any number, any order of record
    /// shards; runs on parts of a file list in that list's order).
    #[arg(required = true, num_args = 1.., value_name = "SHARD.json")]
    pub stats: Vec<PathBuf>,
    /// Print the report as JSON, as `jam eval --json`.
    #[arg(long)]
    pub json: bool,
}

/// Runs `jam eval-merge`: the report is the one a single `jam eval` over all the shards' inputs
/// prints, bit for bit; the skipped items are listed on stderr.
pub fn run(args: Args) -> Result<()> {
    let parts = args
        .stats
        .iter()
        .map(|path| Ok((path.clone(), EvalStats::read(path)?)))
        .collect::<Result<Vec<_>>>()?;
    let summary = merge(&parts)?;
    for s in &summary.skipped {
        eprintln!("skipped: {s}");
    }
    print_summary(&summary, args.json, true)
}
