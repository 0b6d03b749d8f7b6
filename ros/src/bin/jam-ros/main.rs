//! `jam-ros`: jam as Autoware's prediction stage (`jam-ros node`) and rosbag2 MCAP replay
//! (`jam-ros bag`).

mod bag;
mod node;
mod stage;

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
    /// A rosbag2 MCAP file replayed through the prediction stage, written back with its
    /// predictions (and the Foxglove scene, jam's HTML viewer on request).
    Bag(bag::Args),
    /// The prediction stage live on DDS: tracked objects and ego odometry in, predicted
    /// objects out.
    Node(node::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: jam::Result<()> = match cli.command {
        Command::Bag(args) => bag::run(args),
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
