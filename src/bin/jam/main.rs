//! `jam`: command-line front end of the jam crate.

mod preprocess;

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
    /// Build the reference preprocessing's per-pair `.npz` files from a WOMD scenario TFRecord.
    Preprocess(preprocess::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: jam::Result<()> = match cli.command {
        Command::Preprocess(args) => preprocess::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
