//! `jam`: command-line front end of the jam crate.

mod metrics;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "jam", version, about = "JAM joint motion prediction in Rust")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Waymo's interaction metrics (minADE, minFDE, miss rate, overlap rate, mAP, soft mAP)
    /// of the predictions in a JSON case file.
    Metrics(metrics::MetricsArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: jam::Result<()> = match cli.command {
        Command::Metrics(args) => metrics::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
