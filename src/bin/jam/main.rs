//! `jam`: command-line front end of the jam crate.

mod bench;
mod eval;
mod eval_merge;
mod export;
mod map;
mod metrics;
mod predict;
mod preprocess;
#[cfg(feature = "render")]
mod render;
mod replay;
mod submit;
mod sumo_scenarios;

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
    /// Forward-pass latency (median, min, max, per stage) and peak RSS on one input.
    Bench(bench::Args),
    /// Predict and score (Waymo's interaction metrics) the test-style pair of every scenario
    /// in WOMD Scenario TFRecord files.
    Eval(eval::Args),
    /// Merge the statistics files of sharded `jam eval --stats-out` runs into one report,
    /// exactly as a single run over all their inputs.
    EvalMerge(eval_merge::Args),
    /// Convert a reference checkpoint (.pth) to safetensors.
    ExportWeights(export::Args),
    /// Convert a Lanelet2 map (.osm) or a SUMO network (.net.xml) to ScenarioInput JSON and
    /// print what it became.
    Map(map::Args),
    /// Waymo's interaction metrics (minADE, minFDE, miss rate, overlap rate, mAP, soft mAP)
    /// of the predictions in a JSON case file.
    Metrics(metrics::MetricsArgs),
    /// Predict the joint modes of scenario pairs or reference .npz pair files.
    Predict(predict::Args),
    /// Draw scenario pairs or scenes and their joint modes as PNG/SVG pictures.
    #[cfg(feature = "render")]
    Render(render::Args),
    /// Build the reference preprocessing's per-pair `.npz` files from a WOMD scenario TFRecord.
    Preprocess(preprocess::Args),
    /// Feed WOMD scenarios (or a Lanelet2 map with INTERACTION tracks, or a SUMO network with
    /// its floating-car data) through a `Session`
    /// frame by frame, as a stack would, predicting at every step from the 11th on; print the
    /// latency per frame.
    Replay(replay::Args),
    /// Write a Waymo interaction-challenge submission (a tar.gz of MotionChallengeSubmission
    /// protos) for WOMD scenario files, or check one (--check).
    Submit(submit::Args),
    /// Cut a SUMO simulation (network, floating-car data, signals) into WOMD Scenario
    /// TFRecords: 9.1 s windows, each with its interacting pair to predict.
    SumoScenarios(sumo_scenarios::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Bench(args) => bench::run(args),
        Command::Eval(args) => eval::run(args),
        Command::EvalMerge(args) => eval_merge::run(args),
        Command::ExportWeights(args) => export::run(args),
        Command::Map(args) => map::run(args),
        Command::Metrics(args) => metrics::run(args),
        Command::Predict(args) => predict::run(args),
        Command::Preprocess(args) => preprocess::run(args),
        #[cfg(feature = "render")]
        Command::Render(args) => render::run(args),
        Command::Replay(args) => replay::run(args),
        Command::Submit(args) => submit::run(args),
        Command::SumoScenarios(args) => sumo_scenarios::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
