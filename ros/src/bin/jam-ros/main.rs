//! `jam-ros`: jam as Autoware's prediction stage (`jam-ros node`) and rosbag2 MCAP replay
//! (`jam-ros bag`).

mod node;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "jam-ros",
    version,
    about = "jam as a ROS 2 (Autoware) prediction stage"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The prediction stage live on DDS: tracked objects and ego odometry in, predicted
    /// objects out.
    Node(node::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: jam::Result<()> = match cli.command {
        Command::Node(args) => node::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
